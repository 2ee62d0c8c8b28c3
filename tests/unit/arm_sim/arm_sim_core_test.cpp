// The pure core of mrac-arm-sim, without a bus: one SYNC is one control period of the libs/sim
// arm, brakes and voltages follow the drives, every frame is counted once, nothing allocates.
#include "arm_sim_core.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "count_allocations.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/config/drive_config.hpp"
#include "mrac/drive/pdo.hpp"

namespace mrac::arm_sim {
namespace {

using drive::CanFrame;
using drive::DriveState;

constexpr std::int64_t kMs = 1'000'000;
// The idealised arm (no sensor noise): the reference arm below must see the same samples.
const std::string kRobot = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4_ideal.yaml";

sim::ArmModel arm_model() {
  auto arm = config::load_arm_model_file(kRobot);
  EXPECT_TRUE(arm.has_value()) << arm.error().message;
  return *arm;
}

drive::DriveParams drive_params() {
  auto yaml = config::ConfigNode::load_file(kRobot);
  EXPECT_TRUE(yaml.has_value());
  auto drives = config::load_drive_config(*yaml);
  EXPECT_TRUE(drives.has_value()) << drives.error().message;
  return drives->drives;
}

/// A core and a simulated clock; frames go in as the gateway would send them.
class CoreHarness {
 public:
  explicit CoreHarness(const sim::ArmModel& arm, double rate_hz = 100.0)
      : period_ns_(static_cast<std::int64_t>(1e9 / rate_hz)) {
    auto config = make_core_config(arm, drive_params(), drive::Mapping::kDefault, rate_hz);
    EXPECT_TRUE(config.has_value()) << config.error().message;
    auto core = ArmSimCore::create(*config);
    EXPECT_TRUE(core.has_value()) << core.error().message;
    core_.emplace(std::move(*core));
    core_->tick(now_ns_);  // boot-up
    take();
  }

  ArmSimCore& core() { return *core_; }
  std::int64_t now() const { return now_ns_; }

  std::size_t take() {
    tx_count_ = core_->take_tx(tx_);
    return tx_count_;
  }
  std::span<const CanFrame> tx() const { return {tx_.data(), tx_count_}; }

  FrameOutcome send(const CanFrame& frame) { return core_->handle(frame, now_ns_); }

  /// RPDO1 to every drive, then SYNC; returns the frames of that SYNC.
  std::span<const CanFrame> cycle(std::uint16_t controlword, double volts) {
    now_ns_ += period_ns_;
    for (std::uint8_t node = 1; node <= kDriveCount; ++node) {
      send(drive::encode_rpdo1(node, {controlword, drive::voltage_to_mv(volts)}));
    }
    core_->tick(now_ns_);
    take();
    EXPECT_EQ(send(drive::encode_sync()), FrameOutcome::kSync);
    core_->sync(now_ns_);
    take();
    return tx();
  }

  /// NMT start and the enable sequence at 0 V (three SYNC periods); true when every drive
  /// reached Operation enabled.
  bool enable() {
    send(drive::encode_nmt(drive::NmtCommand::kStart, 0));
    for (const std::uint16_t word :
         {std::uint16_t{0x0006}, std::uint16_t{0x0007}, std::uint16_t{0x000F}}) {
      cycle(word, 0.0);
    }
    bool all = true;
    for (int j = 0; j < kDriveCount; ++j) {
      all &= core_->drive(j).state() == DriveState::kOperationEnabled;
    }
    return all;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t now_ns_ = 0;
  std::optional<ArmSimCore> core_;
  std::array<CanFrame, kMaxTxFrames> tx_{};
  std::size_t tx_count_ = 0;
};

TEST(ArmSimCore, EverySyncIntegratesOnePeriodExactlyLikeTheInProcessArm) {
  const sim::ArmModel model = arm_model();
  CoreHarness h(model);
  ASSERT_TRUE(h.enable());
  sim::Arm reference(model);
  std::array<std::int32_t, kDriveCount> previous{};
  for (int k = 0; k < 50; ++k) {
    const auto frames = h.cycle(0x000F, 1.0);
    for (int j = 0; j < kDriveCount; ++j) {
      reference.set_command_v(j, 1.0);
      reference.set_brake(j, false);
    }
    reference.advance(0.01);
    ASSERT_EQ(frames.size(), 8U) << "TPDO1 and TPDO2 of four drives, nothing else";
    for (int j = 0; j < kDriveCount; ++j) {
      const auto node = static_cast<std::uint8_t>(j + 1);
      drive::Tpdo1 tpdo1;
      drive::Tpdo2 tpdo2;
      ASSERT_EQ(drive::decode_tpdo1(frames[2 * static_cast<std::size_t>(j)], node, tpdo1),
                drive::DecodeStatus::kOk);
      ASSERT_EQ(drive::decode_tpdo2(frames[2 * static_cast<std::size_t>(j) + 1], node, tpdo2),
                drive::DecodeStatus::kOk);
      const std::int32_t counts = reference.encoder_counts(j);
      EXPECT_EQ(tpdo1.position_counts, counts) << "joint " << j + 1 << " cycle " << k;
      EXPECT_EQ(tpdo2.velocity_counts_s, (counts - previous[static_cast<std::size_t>(j)]) * 100)
          << "velocity actual = delta counts / period";
      EXPECT_EQ(tpdo1.voltage_mv, 1000);
      EXPECT_EQ(tpdo1.statusword & 0x6F, 0x27) << "Operation enabled";
      previous[static_cast<std::size_t>(j)] = counts;
    }
  }
  for (int j = 0; j < kDriveCount; ++j) {
    EXPECT_GT(previous[static_cast<std::size_t>(j)], 0) << "+1 V moves joint " << j + 1 << " up";
  }
  EXPECT_EQ(h.core().sync_periods(), 53U);
}

TEST(ArmSimCore, DrivesThatAreNotEnabledApplyZeroVoltsAndTheirBrakesHoldAgainstGravity) {
  sim::ArmModel model = arm_model();
  model.joints[1].initial_position_deg = 45.0;  // joint 2 leaning forward: gravity pulls
  CoreHarness h(model);
  h.send(drive::encode_nmt(drive::NmtCommand::kStart, 0));
  const std::int32_t start = h.core().arm().encoder_counts(1);
  for (int k = 0; k < 100; ++k) {
    h.cycle(0x0006, 5.0);  // shutdown: Ready to switch on, no voltage
  }
  EXPECT_EQ(h.core().drive(1).state(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(h.core().drive(1).voltage_v(), 0.0);
  EXPECT_TRUE(h.core().arm().brake_holding(1));
  EXPECT_EQ(h.core().arm().encoder_counts(1), start);
}

TEST(ArmSimCore, FreeRunningAdvancesThePhysicsWithoutTpdos) {
  CoreHarness h(arm_model());
  ASSERT_TRUE(h.enable());
  h.cycle(0x000F, 2.0);
  const std::int32_t before = h.core().arm().encoder_counts(0);
  for (int k = 0; k < 10; ++k) {
    h.core().free_run(h.now());
  }
  EXPECT_EQ(h.take(), 0U);
  EXPECT_EQ(h.core().free_run_periods(), 10U);
  EXPECT_GT(h.core().arm().encoder_counts(0), before) << "the last command is held";
}

TEST(ArmSimCore, CountsEveryReceivedFrameOnceByKind) {
  CoreHarness h(arm_model());
  EXPECT_EQ(h.send(drive::encode_nmt(drive::NmtCommand::kStart, 0)), FrameOutcome::kAccepted);
  EXPECT_EQ(h.send(CanFrame{.id = 0x080, .dlc = 1}), FrameOutcome::kWrongDlc) << "SYNC, DLC 1";
  EXPECT_EQ(h.send(CanFrame{.id = 0x080, .dlc = 0, .extended = true}), FrameOutcome::kNotClassic);
  EXPECT_EQ(h.send(CanFrame{.id = 0x201, .dlc = 0, .rtr = true}), FrameOutcome::kNotClassic);
  EXPECT_EQ(h.send(CanFrame{.id = 0x7F0, .dlc = 2}), FrameOutcome::kIgnored) << "unknown id";
  EXPECT_EQ(h.send(CanFrame{.id = 0x202, .dlc = 3}), FrameOutcome::kWrongDlc) << "RPDO1";
  EXPECT_EQ(h.send(CanFrame{.id = 0x603, .dlc = 8, .data = {0xE0}}), FrameOutcome::kBadContent)
      << "SDO with a reserved command specifier";
  EXPECT_EQ(h.send(drive::encode_sync()), FrameOutcome::kSync);
  const FrameCounts& c = h.core().counts();
  EXPECT_EQ(c.frames, 8U);
  EXPECT_EQ(c.accepted, 1U);
  EXPECT_EQ(c.syncs, 1U);
  EXPECT_EQ(c.ignored, 1U);
  EXPECT_EQ(c.not_classic, 2U);
  EXPECT_EQ(c.wrong_dlc, 2U);
  EXPECT_EQ(c.bad_content, 1U);
  EXPECT_EQ(h.core().drive(1).state(), DriveState::kFaultReactionActive)
      << "a malformed RPDO in Operational faults the drive";
}

TEST(ArmSimCore, InjectedPdoFaultSendsEmcy8210AndFaultsOnlyThatDrive) {
  CoreHarness h(arm_model());
  EXPECT_FALSE(h.core().inject_pdo_fault(3, h.now())) << "not before NMT operational";
  ASSERT_TRUE(h.enable());
  ASSERT_TRUE(h.core().inject_pdo_fault(3, h.now()));
  h.take();
  drive::Emcy emcy;
  ASSERT_EQ(h.tx().size(), 1U);
  ASSERT_EQ(drive::decode_emcy(h.tx()[0], emcy), drive::DecodeStatus::kOk);
  EXPECT_EQ(emcy.node_id, 3);
  EXPECT_EQ(emcy.error_code, drive::emcy::kPdoLength);
  h.cycle(0x000F, 1.0);
  EXPECT_EQ(h.core().drive(2).state(), DriveState::kFault);
  EXPECT_EQ(h.core().drive(0).state(), DriveState::kOperationEnabled);
}

TEST(ArmSimCore, AJointOnItsHardStopIsOutsideThePositionWindow) {
  sim::ArmModel model = arm_model();
  model.joints[3].initial_position_deg = model.joints[3].max_position_deg;
  CoreHarness h(model);
  EXPECT_FALSE(h.enable());  // the first SYNC samples the joint on its stop
  EXPECT_EQ(h.core().drive(3).state(), DriveState::kFault);
  EXPECT_EQ(h.core().drive(3).last_emcy_code(), drive::emcy::kPositionLimit);
  EXPECT_EQ(h.core().drive(2).state(), DriveState::kOperationEnabled);
}

TEST(ArmSimCore, DriveConfigurationComesFromTheArmSection) {
  auto config = make_core_config(arm_model(), drive_params(), drive::Mapping::kDefault, 250.0);
  ASSERT_TRUE(config.has_value());
  EXPECT_DOUBLE_EQ(config->period_s, 0.004);
  EXPECT_EQ(config->drives[0].encoder_resolution_udeg_per_count, 30000U);
  EXPECT_EQ(config->drives[3].encoder_resolution_udeg_per_count, 5500U);
  EXPECT_EQ(config->drives[0].position_max_counts, 5666) << "round(170 / 0.03) - 1";
  EXPECT_EQ(config->drives[1].position_min_counts, -34285) << "round(-120 / 0.0035) + 1";
  EXPECT_DOUBLE_EQ(config->drives[2].current_limit_a, 3.3);
  EXPECT_EQ(config->drives[2].node_id, 3);
}

TEST(ArmSimCore, ResolutionThatIsNotWholeMicroDegreesIsRejectedWithTheJointNamed) {
  sim::ArmModel model = arm_model();
  model.joints[2].encoder_resolution_deg = 0.00351234;
  auto config = make_core_config(model, drive_params(), drive::Mapping::kDefault, 100.0);
  ASSERT_FALSE(config.has_value());
  EXPECT_NE(config.error().message.find("joint 3"), std::string::npos) << config.error().message;
  EXPECT_NE(config.error().message.find("encoder_resolution_deg"), std::string::npos);
}

// The simulator sleeps until the earliest drive timer (mrac-arm-sim's wait budget): after the
// boot at 0 ms that is every drive's first heartbeat, one producer period later.
TEST(ArmSimCore, NextTimerIsTheEarliestDriveHeartbeat) {
  CoreHarness h(arm_model());
  const std::int64_t producer_ns = std::int64_t{drive_params().heartbeat_producer_ms} * kMs;

  EXPECT_EQ(h.core().next_timer_ns(h.now()), h.now() + producer_ns);
  h.core().tick(h.now() + producer_ns - 1);
  EXPECT_EQ(h.take(), 0u);
  h.core().tick(h.now() + producer_ns);
  EXPECT_EQ(h.take(), static_cast<std::size_t>(kDriveCount));  // one heartbeat per drive
  EXPECT_EQ(h.core().next_timer_ns(h.now() + producer_ns), h.now() + 2 * producer_ns);
}

TEST(ArmSimCore, SteadyStateCycleAllocatesNothing) {
  CoreHarness h(arm_model());
  ASSERT_TRUE(h.enable());
  const long before = counted_allocations();
  for (int k = 0; k < 100; ++k) {
    h.cycle(0x000F, 0.5);
    h.core().free_run(h.now());
  }
  EXPECT_EQ(counted_allocations() - before, 0);
}

}  // namespace
}  // namespace mrac::arm_sim
