// DDS Security on a participant (docs/security.md): the files of a role, and what the
// permissions made by deploy/security/make-pki allow between real participants in this process.
#include "mrac/dds/security.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"

namespace mrac::dds {
namespace {

using namespace std::chrono_literals;

// make-pki into the build tree, once per test process (it keeps what still verifies).
const std::string& pki() {
  static const std::string dir = [] {
    const std::string d = std::string(MRAC_BIN_DIR) + "/../test-out/security_pki";
    std::filesystem::create_directories(d);
    const std::string command = std::string(MRAC_SOURCE_DIR) + "/deploy/security/make-pki '" + d +
                                "' --rogue > '" + d + ".log' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << "make-pki failed, see " << d << ".log";
    return d;
  }();
  return dir;
}

std::uint32_t domain() { return 100U + static_cast<std::uint32_t>((getpid() + 71) % 100); }

Result<std::unique_ptr<Participant>> participant(const std::string& role,
                                                 const std::string& dir = pki()) {
  ParticipantConfig config;
  config.profile_file = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml";
  config.domain_id = domain();
  config.name = "security-test-" + role;
  if (!role.empty()) {
    auto files = security_files(dir, role, Protection::kSign);
    if (!files) {
      return std::unexpected(files.error());
    }
    config.security = *files;
  }
  return Participant::create(config);
}

TEST(SecurityFiles, ProtectionParsesAnyCaseAndNamesABadValue) {
  EXPECT_EQ(parse_protection("encrypt").value(), Protection::kEncrypt);
  EXPECT_EQ(parse_protection("SIGN").value(), Protection::kSign);
  EXPECT_EQ(parse_protection("None").value(), Protection::kNone);
  const auto bad = parse_protection("AES");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().message, "'AES' is not one of NONE, SIGN, ENCRYPT");
}

TEST(SecurityFiles, AMissingRoleNamesTheRoleAndTheFile) {
  const auto files = security_files(pki(), "nobody", Protection::kSign);
  ASSERT_FALSE(files.has_value());
  EXPECT_NE(files.error().message.find("role 'nobody'"), std::string::npos)
      << files.error().message;
  EXPECT_NE(files.error().message.find("roles/nobody/cert.pem is missing"), std::string::npos)
      << files.error().message;
}

TEST(SecurityParticipant, AnExpiredCertificateIsAnExplicitCreationError) {
  const auto p = participant("joint2", pki() + "/rogue/expired");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("DDS Security role 'joint2'"), std::string::npos)
      << p.error().message;
}

TEST(SecurityParticipant, WritersFollowThePermissionsOfTheRole) {
  auto joint2 = participant("joint2");
  ASSERT_TRUE(joint2.has_value()) << joint2.error().message;
  const auto loop = loop_qos(10ms);
  auto in = [&](int joint) {
    auto qos = loop;
    qos.partition = joint_partition(joint);
    return qos;
  };
  EXPECT_TRUE(Publisher<msg::JointCommand>::create(**joint2, in(2)).has_value());
  EXPECT_FALSE(Publisher<msg::JointCommand>::create(**joint2, in(1)).has_value())
      << "joint 2 may write JointCommand in partition joint2 only";
  EXPECT_FALSE(
      Publisher<msg::SafetyState>::create(**joint2, {QosPreset::kState, {}, {}, {}}).has_value())
      << "only the supervisor writes SafetyState";
  const auto writer_qos = (*joint2)->writer_qos(loop);
  ASSERT_TRUE(writer_qos.has_value());
  EXPECT_EQ(writer_qos->data_sharing().kind(), eprosima::fastdds::dds::OFF);
}

// The gateway's joint-2 reader gets joint 2's command; an unsecured writer on the same domain
// matches nothing.
TEST(SecurityParticipant, TheGatewayReadsJoint2AndAnUnsecuredWriterIsNeverMatched) {
  auto gateway = participant("gateway");
  auto joint2 = participant("joint2");
  auto stranger = participant("");
  ASSERT_TRUE(gateway && joint2 && stranger);
  auto qos = loop_qos(10ms);
  qos.partition = joint_partition(2);
  std::atomic<int> received{0};
  SubscriberCallbacks<msg::JointCommand> callbacks;
  callbacks.on_sample = [&](const msg::JointCommand&, const SampleMeta&) { ++received; };
  auto reader = Subscriber<msg::JointCommand>::create(**gateway, qos, callbacks);
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  auto good = Publisher<msg::JointCommand>::create(**joint2, qos);
  auto bad = Publisher<msg::JointCommand>::create(**stranger, qos);
  ASSERT_TRUE(good && bad);
  ASSERT_TRUE((*good)->wait_for_matched(1, 20s)) << "joint 2 never matched the gateway";
  std::this_thread::sleep_for(2s);  // the stranger had as long as joint 2 and longer
  EXPECT_EQ((*bad)->matched(), 0);
  msg::JointCommand c;
  c.joint_id(2);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE((*bad)->write(c));
  }
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(received.load(), 0) << "an unsecured writer's command arrived";
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE((*good)->write(c));
    std::this_thread::sleep_for(10ms);
  }
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (received.load() < 5 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(received.load(), 5);
}

}  // namespace
}  // namespace mrac::dds
