#pragma once
// A simulated drive under test, with helpers that play the master's side by hand.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive::test {

inline constexpr std::int64_t kMs = 1'000'000;

inline SimulatedDriveConfig test_drive_config(std::uint8_t node_id = 2,
                                              Mapping mapping = Mapping::kDefault) {
  SimulatedDriveConfig config;
  config.node_id = node_id;
  config.mapping = mapping;
  config.encoder_resolution_udeg_per_count = 3500;
  config.position_min_counts = -100000;
  config.position_max_counts = 100000;
  config.current_limit_a = 2.0;
  config.params.heartbeat_producer_ms = 100;
  config.params.abort_connection_option = AbortConnectionOption::kQuickStop;
  config.params.quick_stop_option = QuickStopOption::kQuickStopRamp;
  config.params.quick_stop_ramp_v_per_s = 50.0;
  config.params.slow_down_ramp_v_per_s = 10.0;
  config.params.over_current_time_ms = 500;
  return config;
}

class DriveTest : public ::testing::Test {
 protected:
  void make_drive(const SimulatedDriveConfig& config) {
    auto created = SimulatedDrive::create(config);
    ASSERT_TRUE(created.has_value()) << created.error().message;
    drive_.emplace(*created);
    node_ = config.node_id;
  }

  void SetUp() override {
    make_drive(test_drive_config());
    drive_->tick(0);
    take();
  }

  SimulatedDrive& drive() { return *drive_; }

  /// The frames the drive produced since the last take().
  std::vector<CanFrame> take() {
    const auto frames = drive_->tx_frames();
    std::vector<CanFrame> out(frames.begin(), frames.end());
    drive_->clear_tx_frames();
    return out;
  }

  RxResult send(const CanFrame& frame, std::int64_t now_ns = 0) {
    return drive_->handle(frame, now_ns);
  }

  /// One expedited SDO exchange; fails the test unless exactly one response comes back.
  SdoResponse sdo(const SdoRequest& request, std::int64_t now_ns = 0) {
    send(encode_sdo_request(node_, request), now_ns);
    const auto frames = take();
    SdoResponse response;
    EXPECT_EQ(frames.size(), 1u);
    if (frames.size() == 1) {
      EXPECT_EQ(decode_sdo_response(frames[0], node_, response), DecodeStatus::kOk);
    }
    return response;
  }

  SdoResponse upload(std::uint16_t index, std::uint8_t sub_index = 0) {
    return sdo({SdoRequestType::kUpload, index, sub_index, 0, 0, SdoAbortCode::kNone});
  }

  SdoResponse download(std::uint16_t index, std::uint8_t sub_index, std::uint32_t value,
                       std::uint8_t size_bytes, std::int64_t now_ns = 0) {
    return sdo(
        {SdoRequestType::kDownload, index, sub_index, value, size_bytes, SdoAbortCode::kNone},
        now_ns);
  }

  void rpdo(std::uint16_t controlword, std::int16_t voltage_mv, std::int64_t now_ns = 0) {
    send(encode_rpdo1(node_, Rpdo1{controlword, voltage_mv}), now_ns);
  }

  /// NMT start, then shutdown, switch on, enable operation with `voltage_mv`.
  void enable(std::int16_t voltage_mv, std::int64_t now_ns = 0) {
    send(encode_nmt(NmtCommand::kStart, node_), now_ns);
    rpdo(0x0006, 0, now_ns);
    rpdo(0x0007, 0, now_ns);
    rpdo(0x000F, voltage_mv, now_ns);
    ASSERT_EQ(drive_->state(), DriveState::kOperationEnabled);
    take();
  }

  std::optional<SimulatedDrive> drive_;
  std::uint8_t node_ = 2;
};

/// EMCY codes among `frames`.
inline std::vector<std::uint16_t> emcy_codes(const std::vector<CanFrame>& frames) {
  std::vector<std::uint16_t> codes;
  for (const CanFrame& f : frames) {
    Emcy emcy;
    if (decode_emcy(f, emcy) == DecodeStatus::kOk) {
      codes.push_back(emcy.error_code);
    }
  }
  return codes;
}

}  // namespace mrac::drive::test
