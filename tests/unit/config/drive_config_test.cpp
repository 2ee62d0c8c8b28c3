#include "mrac/config/drive_config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mrac::config {
namespace {

Result<DriveConfig> load(const std::string& text) {
  auto root = ConfigNode::parse(text, "robot.yaml");
  EXPECT_TRUE(root.has_value());
  return load_drive_config(*root);
}

std::string error_of(const std::string& text) {
  auto config = load(text);
  EXPECT_FALSE(config.has_value()) << text;
  return config ? std::string() : config.error().message;
}

TEST(DriveConfig, DefaultsWhenSectionsAreAbsent) {
  auto config = load("arm:\n  anything: 1\n");
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_EQ(config->drives.heartbeat_producer_ms, 100);
  EXPECT_EQ(config->drives.master_heartbeat_consumer_ms, 150);
  EXPECT_EQ(config->drives.abort_connection_option, drive::AbortConnectionOption::kQuickStop);
  EXPECT_EQ(config->bus.uri, "caneth:11898@127.0.0.1:11899");
  EXPECT_EQ(config->bus.mapping, drive::Mapping::kDefault);
  EXPECT_FALSE(config->bus.bitrate_bps.has_value());
}

TEST(DriveConfig, ReadsEveryKey) {
  auto config = load(
      "drives:\n"
      "  heartbeat_producer_ms: 50\n"
      "  master_heartbeat_producer_ms: 20\n"
      "  master_heartbeat_consumer_ms: 60\n"
      "  drive_heartbeat_timeout_ms: 200\n"
      "  abort_connection_option: 1\n"
      "  quick_stop_option: 6\n"
      "  quick_stop_ramp_v_per_s: 25.5\n"
      "  slow_down_ramp_v_per_s: 5\n"
      "  over_current_time_ms: 250\n"
      "  sync_timeout_ms: 40\n"
      "  sdo_timeout_ms: 30\n"
      "bus:\n"
      "  uri: socketcan:can0\n"
      "  mapping: packed\n"
      "  bitrate_bps: 1000000\n");
  ASSERT_TRUE(config.has_value()) << config.error().message;
  const drive::DriveParams& d = config->drives;
  EXPECT_EQ(d.heartbeat_producer_ms, 50);
  EXPECT_EQ(d.master_heartbeat_producer_ms, 20);
  EXPECT_EQ(d.master_heartbeat_consumer_ms, 60);
  EXPECT_EQ(d.drive_heartbeat_timeout_ms, 200);
  EXPECT_EQ(d.abort_connection_option, drive::AbortConnectionOption::kFault);
  EXPECT_EQ(d.quick_stop_option, drive::QuickStopOption::kQuickStopRampStay);
  EXPECT_DOUBLE_EQ(d.quick_stop_ramp_v_per_s, 25.5);
  EXPECT_DOUBLE_EQ(d.slow_down_ramp_v_per_s, 5.0);
  EXPECT_EQ(d.over_current_time_ms, 250u);
  EXPECT_EQ(d.sync_timeout_ms, 40u);
  EXPECT_EQ(d.sdo_timeout_ms, 30u);
  EXPECT_EQ(config->bus.uri, "socketcan:can0");
  EXPECT_EQ(config->bus.mapping, drive::Mapping::kPacked);
  EXPECT_EQ(config->bus.bitrate_bps, 1e6);
}

TEST(DriveConfig, ErrorsNameFileKeyValueAndRange) {
  EXPECT_EQ(error_of("drives:\n  heartbeat_producer_ms: 70000\n"),
            "robot.yaml: drives.heartbeat_producer_ms: 70000 is out of range [1, 65535]");
  EXPECT_EQ(error_of("drives:\n  abort_connection_option: 4\n"),
            "robot.yaml: drives.abort_connection_option: 4 is out of range [0, 3]");
  EXPECT_EQ(error_of("drives:\n  quick_stop_option: 3\n"),
            "robot.yaml: drives.quick_stop_option: 3 is not supported: one of 0, 1, 2, 5, 6");
  EXPECT_EQ(error_of("drives:\n  sync_timeout_ms: -5\n"),
            "robot.yaml: drives.sync_timeout_ms: -5 is out of range [1, 60000]");
  EXPECT_EQ(error_of("drives:\n  over_current_time_ms: soon\n"),
            "robot.yaml: drives.over_current_time_ms: 'soon' is not a whole number");
  EXPECT_EQ(error_of("bus:\n  mapping: compact\n"),
            "robot.yaml: bus.mapping: 'compact' is not one of: default, packed");
  EXPECT_EQ(error_of("bus:\n  bitrate_bps: 2000000\n"),
            "robot.yaml: bus.bitrate_bps: 2000000 is out of range [10000, 1e+06]");
}

TEST(DriveConfig, RejectsUnknownKeysAndBadUri) {
  EXPECT_NE(error_of("drives:\n  heartbeat_producer: 100\n")
                .find("drives.heartbeat_producer: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("bus:\n  bitrate: 1000000\n").find("bus.bitrate: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of("bus:\n  uri: udp:1234\n"),
            "robot.yaml: bus.uri: 'udp:1234' is not caneth:<port>@<host>:<port> or "
            "socketcan:<ifname>");
  EXPECT_EQ(error_of("drives: 3\n"), "robot.yaml: drives: must be a mapping of keys");
}

TEST(DriveConfig, HeartbeatTimeoutsMustExceedTheirPeriods) {
  EXPECT_EQ(error_of("drives:\n  master_heartbeat_producer_ms: 100\n"
                     "  master_heartbeat_consumer_ms: 100\n"),
            "robot.yaml: drives.master_heartbeat_consumer_ms: 100 must exceed "
            "master_heartbeat_producer_ms (100)");
  EXPECT_EQ(error_of("drives:\n  heartbeat_producer_ms: 400\n"),
            "robot.yaml: drives.drive_heartbeat_timeout_ms: 300 must exceed "
            "heartbeat_producer_ms (400)");
}

TEST(DriveConfig, LoadsTheReferenceRobot) {
  auto root = ConfigNode::load_file(std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml");
  ASSERT_TRUE(root.has_value()) << root.error().message;
  auto config = load_drive_config(*root);
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_TRUE(root->has("drives"));
  EXPECT_TRUE(root->has("bus"));
  EXPECT_EQ(config->bus.uri, "caneth:11898@127.0.0.1:11899");
}

}  // namespace
}  // namespace mrac::config
