// deploy/canopen/drive<N>.eds (CiA 306) against the simulated drive of joint N, configured from
// deploy/robots/arm4.yaml as mrac-arm-sim does (docs/can-protocol.md): every EDS entry the drive
// serves has the EDS size, access and power-up value; an entry it does not serve over SDO is
// one its PDO mapping carries, with the mapped size; every object the drive answers is in the
// EDS.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "arm_sim_core.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/config/drive_config.hpp"
#include "mrac/drive/sdo.hpp"
#include "process.hpp"

namespace mrac {
namespace {

const std::string kRobot = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml";

using Section = std::map<std::string, std::string>;

std::map<std::string, Section> parse_ini(const std::string& text) {
  std::map<std::string, Section> out;
  std::istringstream lines(text);
  Section* current = nullptr;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    if (line.empty() || line[0] == ';') {
      continue;
    }
    if (line[0] == '[' && line.back() == ']') {
      current = &out[line.substr(1, line.size() - 2)];
      continue;
    }
    const auto eq = line.find('=');
    if (current != nullptr && eq != std::string::npos) {
      (*current)[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  return out;
}

std::uint32_t number(const std::string& text) {
  return static_cast<std::uint32_t>(std::strtoul(text.c_str(), nullptr, 0));
}

std::uint8_t size_of(const std::string& data_type) {
  switch (number(data_type)) {
    case 0x0005:
      return 1;   // UNSIGNED8
    case 0x0003:  // INTEGER16
    case 0x0006:  // UNSIGNED16
      return 2;
    case 0x0004:  // INTEGER32
    case 0x0007:  // UNSIGNED32
      return 4;
    default:
      return 0;
  }
}

struct Entry {
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  Section fields;
};

// Every variable of the EDS: plain objects as sub-index 0, records and arrays by sub-index.
std::vector<Entry> entries(const std::map<std::string, Section>& ini) {
  std::vector<Entry> out;
  for (const auto& [name, fields] : ini) {
    if (name.size() < 4 || name.find_first_not_of("0123456789ABCDEFsub") != std::string::npos ||
        !fields.contains("DataType")) {
      continue;
    }
    Entry e;
    e.index = static_cast<std::uint16_t>(std::strtoul(name.substr(0, 4).c_str(), nullptr, 16));
    const auto sub = name.find("sub");
    e.sub_index =
        sub == std::string::npos
            ? 0
            : static_cast<std::uint8_t>(std::strtoul(name.c_str() + sub + 3, nullptr, 10));
    e.fields = fields;
    out.push_back(e);
  }
  return out;
}

/// One expedited SDO exchange over the drive's CAN interface: its single answer.
drive::SdoResponse sdo(drive::SimulatedDrive& sim, const drive::SdoRequest& request) {
  sim.clear_tx_frames();
  sim.handle(drive::encode_sdo_request(sim.node_id(), request), 0);
  drive::SdoResponse response;
  response.type = drive::SdoResponseType::kAbort;
  response.abort_code = drive::SdoAbortCode::kGeneral;
  const auto frames = sim.tx_frames();
  EXPECT_EQ(frames.size(), 1U);
  if (frames.size() == 1) {
    EXPECT_EQ(drive::decode_sdo_response(frames[0], sim.node_id(), response),
              drive::DecodeStatus::kOk);
  }
  sim.clear_tx_frames();
  return response;
}

drive::SdoResponse upload(drive::SimulatedDrive& sim, std::uint16_t index, std::uint8_t sub) {
  return sdo(sim, {drive::SdoRequestType::kUpload, index, sub, 0, 0, drive::SdoAbortCode::kNone});
}

// The object indices a list section ([MandatoryObjects], ...) names.
std::set<std::uint16_t> object_list(const std::map<std::string, Section>& ini,
                                    const std::string& name) {
  std::set<std::uint16_t> out;
  if (!ini.contains(name)) {
    return out;
  }
  for (const auto& [key, value] : ini.at(name)) {
    if (key != "SupportedObjects") {
      out.insert(static_cast<std::uint16_t>(number(value)));
    }
  }
  return out;
}

class EdsTest : public testing::TestWithParam<int> {};

TEST_P(EdsTest, MatchesTheSimulatedDrivesSdoAnswersAndPdoMapping) {
  const int node = GetParam();
  auto arm = config::load_arm_model_file(kRobot);
  ASSERT_TRUE(arm.has_value()) << arm.error().message;
  auto yaml = config::ConfigNode::load_file(kRobot);
  ASSERT_TRUE(yaml.has_value());
  auto drives = config::load_drive_config(*yaml);
  ASSERT_TRUE(drives.has_value()) << drives.error().message;
  auto core = arm_sim::make_core_config(*arm, drives->drives, drive::Mapping::kDefault, 100.0);
  ASSERT_TRUE(core.has_value()) << core.error().message;
  auto created = drive::SimulatedDrive::create(core->drives[static_cast<std::size_t>(node - 1)]);
  ASSERT_TRUE(created.has_value()) << created.error().message;
  drive::SimulatedDrive& sim = *created;
  sim.tick(0);  // boots: the boot-up heartbeat
  sim.clear_tx_frames();

  const std::string path =
      std::string(MRAC_SOURCE_DIR) + "/deploy/canopen/drive" + std::to_string(node) + ".eds";
  const auto ini = parse_ini(test::read_file(path));
  ASSERT_TRUE(ini.contains("DeviceInfo")) << path;
  EXPECT_EQ(number(ini.at("DeviceInfo").at("VendorNumber")), drive::kSimVendorId);
  EXPECT_EQ(number(ini.at("DeviceInfo").at("ProductNumber")), drive::kSimProductCode);

  // CiA 301's mandatory objects, and the object lists agree with the object sections.
  const auto mandatory = object_list(ini, "MandatoryObjects");
  EXPECT_EQ(mandatory, (std::set<std::uint16_t>{0x1000, 0x1001, 0x1018})) << path;
  std::set<std::uint16_t> in_lists = mandatory;
  for (const char* list : {"OptionalObjects", "ManufacturerObjects"}) {
    const auto objects = object_list(ini, list);
    EXPECT_EQ(number(ini.at(list).at("SupportedObjects")), objects.size()) << path << " " << list;
    in_lists.insert(objects.begin(), objects.end());
  }
  EXPECT_EQ(number(ini.at("MandatoryObjects").at("SupportedObjects")), mandatory.size()) << path;
  for (const auto index : in_lists) {
    char section[8];
    std::snprintf(section, sizeof(section), "%04X", unsigned{index});
    EXPECT_TRUE(ini.contains(section)) << path << ": object list names 0x" << section;
  }
  const drive::SdoResponse device_type = upload(sim, 0x1000, 0);
  EXPECT_EQ(device_type.type, drive::SdoResponseType::kUploadData);
  EXPECT_EQ(device_type.value, drive::kSimDeviceType);  // CiA 402, servo drive
  EXPECT_EQ(upload(sim, 0x1001, 0).value, sim.error_register());

  // The drive's PDO mapping entries: index << 16 | sub << 8 | bits.
  std::set<std::uint32_t> mapped;
  for (const auto& object : drive::pdo_mapping_objects(drive::Mapping::kDefault)) {
    for (std::uint8_t i = 0; i < object.count; ++i) {
      mapped.insert(object.entries[i]);
    }
  }
  std::set<std::pair<std::uint16_t, std::uint8_t>> listed;
  std::size_t served = 0;
  for (const auto& e : entries(ini)) {
    char section[16];
    std::snprintf(section, sizeof(section), "[%04Xsub%u]", e.index, unsigned{e.sub_index});
    const std::string where = path + " " + section;
    listed.emplace(e.index, e.sub_index);
    EXPECT_TRUE(in_lists.contains(e.index)) << where << ": in no object list";
    const std::uint8_t size = size_of(e.fields.at("DataType"));
    ASSERT_NE(size, 0) << where << ": unknown DataType";
    const std::string access = e.fields.at("AccessType");
    const bool in_pdo = e.fields.contains("PDOMapping") && e.fields.at("PDOMapping") == "1";
    const std::uint32_t mapping_entry = (static_cast<std::uint32_t>(e.index) << 16U) |
                                        (static_cast<std::uint32_t>(e.sub_index) << 8U) |
                                        (size * 8U);
    EXPECT_EQ(in_pdo, mapped.contains(mapping_entry)) << where << ": PDOMapping";
    const drive::SdoResponse read = upload(sim, e.index, e.sub_index);
    if (read.type == drive::SdoResponseType::kAbort &&
        read.abort_code == drive::SdoAbortCode::kNoObject) {
      EXPECT_TRUE(in_pdo) << where << ": not served over SDO and not in a PDO";
      continue;
    }
    ASSERT_EQ(read.type, drive::SdoResponseType::kUploadData)
        << where << ": abort 0x" << std::hex << static_cast<std::uint32_t>(read.abort_code);
    ++served;
    EXPECT_EQ(read.size_bytes, size) << where << ": size";
    const std::uint32_t mask = size == 4 ? 0xFFFFFFFFU : (1U << (8U * size)) - 1U;
    if (e.fields.contains("DefaultValue")) {
      EXPECT_EQ(read.value & mask, number(e.fields.at("DefaultValue")) & mask)
          << where << ": value";
    }
    const drive::SdoResponse written =
        sdo(sim, {drive::SdoRequestType::kDownload, e.index, e.sub_index, read.value & mask, size,
                  drive::SdoAbortCode::kNone});
    if (access == "rw" || access == "rww") {
      EXPECT_EQ(written.type, drive::SdoResponseType::kDownloadAck) << where << ": writable";
    } else {
      EXPECT_EQ(written.abort_code, drive::SdoAbortCode::kReadOnly) << where << ": " << access;
    }
  }
  EXPECT_GE(served, 20U);
  // The other way round: every object the drive answers is in the EDS.
  for (std::uint32_t index = 0; index <= 0xFFFF; ++index) {
    for (std::uint8_t sub = 0; sub <= 8; ++sub) {
      const drive::SdoResponse r = upload(sim, static_cast<std::uint16_t>(index), sub);
      if (r.type == drive::SdoResponseType::kUploadData) {
        EXPECT_TRUE(listed.contains({static_cast<std::uint16_t>(index), sub}))
            << "object 0x" << std::hex << index << " sub " << int{sub} << " is not in " << path;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Drives, EdsTest, testing::Values(1, 2, 3, 4));

}  // namespace
}  // namespace mrac
