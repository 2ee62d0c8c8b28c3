#include "arm_sim_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mrac/drive/cia301.hpp"
#include "mrac/drive/sdo_client.hpp"

namespace mrac::arm_sim {
namespace {

constexpr double kMicroDegPerDeg = 1e6;

std::string joint_key(int index, const char* key) {
  return "arm.joints[" + std::to_string(index) + "] (joint " + std::to_string(index + 1) + ")." +
         key;
}

}  // namespace

Result<CoreConfig> make_core_config(const sim::ArmModel& arm, const drive::DriveParams& drives,
                                    drive::Mapping mapping, double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    return fail("the control rate must be a positive number of Hz");
  }
  CoreConfig config;
  config.arm = arm;
  config.period_s = 1.0 / rate_hz;
  for (int j = 0; j < kDriveCount; ++j) {
    const sim::JointParameters& joint = arm.joints[static_cast<std::size_t>(j)];
    const double resolution_udeg = joint.encoder_resolution_deg * kMicroDegPerDeg;
    const double whole_udeg = std::round(resolution_udeg);
    if (!(whole_udeg >= 1.0) || whole_udeg > std::numeric_limits<std::uint32_t>::max() ||
        std::abs(resolution_udeg - whole_udeg) > 1e-6 * whole_udeg) {
      return fail(joint_key(j, "encoder_resolution_deg") + ": " +
                  std::to_string(joint.encoder_resolution_deg) +
                  " is not a whole number of micro-degrees, which object 0x2000 carries");
    }
    const double min_counts = std::round(joint.min_position_deg / joint.encoder_resolution_deg);
    const double max_counts = std::round(joint.max_position_deg / joint.encoder_resolution_deg);
    constexpr double kLowest = std::numeric_limits<std::int32_t>::min() + 1.0;
    constexpr double kHighest = std::numeric_limits<std::int32_t>::max() - 1.0;
    if (min_counts < kLowest || max_counts > kHighest || max_counts - min_counts < 3.0) {
      return fail(joint_key(j, "min_position_deg/max_position_deg") +
                  ": the limits do not fit a 32-bit count window of at least 3 counts");
    }
    drive::SimulatedDriveConfig& d = config.drives[static_cast<std::size_t>(j)];
    d.node_id = static_cast<std::uint8_t>(j + 1);
    d.mapping = mapping;
    d.params = drives;
    d.encoder_resolution_udeg_per_count = static_cast<std::uint32_t>(whole_udeg);
    d.position_min_counts = static_cast<std::int32_t>(min_counts) + 1;
    d.position_max_counts = static_cast<std::int32_t>(max_counts) - 1;
    d.current_limit_a = joint.current_limit_a;
  }
  return config;
}

Result<ArmSimCore> ArmSimCore::create(const CoreConfig& config) {
  if (!std::isfinite(config.period_s) || config.period_s <= 0.0) {
    return fail("the control period must be positive");
  }
  std::vector<drive::SimulatedDrive> drives;
  drives.reserve(kDriveCount);
  for (const auto& drive_config : config.drives) {
    auto created = drive::SimulatedDrive::create(drive_config);
    if (!created) {
      return std::unexpected(created.error());
    }
    drives.push_back(*created);
  }
  return ArmSimCore(config, std::move(drives));
}

ArmSimCore::ArmSimCore(const CoreConfig& config, std::vector<drive::SimulatedDrive> drives)
    : arm_(config.arm), drives_(std::move(drives)), period_s_(config.period_s) {
  for (int j = 0; j < kDriveCount; ++j) {
    previous_counts_[static_cast<std::size_t>(j)] = arm_.encoder_counts(j);
  }
}

FrameOutcome ArmSimCore::handle(const drive::CanFrame& frame, std::int64_t now_ns) noexcept {
  ++counts_.frames;
  if (drive::is_classic_data(frame) && frame.id == drive::kSyncCobId) {
    switch (drive::decode_sync(frame)) {
      case drive::DecodeStatus::kOk:
        ++counts_.syncs;
        return FrameOutcome::kSync;
      case drive::DecodeStatus::kWrongDlc:
        ++counts_.wrong_dlc;
        return FrameOutcome::kWrongDlc;
      default:
        ++counts_.bad_content;
        return FrameOutcome::kBadContent;
    }
  }
  bool accepted = false;
  drive::RxResult worst = drive::RxResult::kIgnored;
  for (auto& d : drives_) {
    const drive::RxResult result = d.handle(frame, now_ns);
    if (result == drive::RxResult::kAccepted) {
      accepted = true;
    } else if (result != drive::RxResult::kIgnored && worst == drive::RxResult::kIgnored) {
      worst = result;  // the first drive's verdict: a frame is bad in one way
    }
  }
  if (accepted) {
    ++counts_.accepted;
    return FrameOutcome::kAccepted;
  }
  switch (worst) {
    case drive::RxResult::kNotClassic:
      ++counts_.not_classic;
      return FrameOutcome::kNotClassic;
    case drive::RxResult::kWrongDlc:
      ++counts_.wrong_dlc;
      return FrameOutcome::kWrongDlc;
    case drive::RxResult::kBadContent:
      ++counts_.bad_content;
      return FrameOutcome::kBadContent;
    default:
      ++counts_.ignored;
      return FrameOutcome::kIgnored;
  }
}

void ArmSimCore::tick(std::int64_t now_ns) noexcept {
  for (auto& d : drives_) {
    d.tick(now_ns);
  }
}

std::int64_t ArmSimCore::next_timer_ns(std::int64_t now_ns) const noexcept {
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  for (const auto& d : drives_) {
    next = std::min(next, d.next_timer_ns(now_ns));
  }
  return next;
}

std::array<drive::MotorSample, kDriveCount> ArmSimCore::step_physics() noexcept {
  for (int j = 0; j < kDriveCount; ++j) {
    const auto& d = drives_[static_cast<std::size_t>(j)];
    arm_.set_command_v(j, d.voltage_v());
    arm_.set_brake(j, d.brake_engaged());
  }
  arm_.advance(period_s_);
  const sim::JointVector current_a = arm_.current_a();
  std::array<drive::MotorSample, kDriveCount> measurements{};
  for (int j = 0; j < kDriveCount; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const std::int32_t counts = arm_.encoder_counts(j);
    const double delta_counts =
        static_cast<double>(counts) - static_cast<double>(previous_counts_[k]);
    previous_counts_[k] = counts;
    measurements[k] = {counts, delta_counts / period_s_, drives_[k].voltage_v(), current_a(j)};
  }
  return measurements;
}

void ArmSimCore::sync(std::int64_t now_ns) noexcept {
  const auto measurements = step_physics();
  ++sync_periods_;
  for (std::size_t k = 0; k < drives_.size(); ++k) {
    drives_[k].on_sync(measurements[k], now_ns);
  }
}

void ArmSimCore::free_run(std::int64_t now_ns) noexcept {
  const auto measurements = step_physics();
  ++free_run_periods_;
  for (std::size_t k = 0; k < drives_.size(); ++k) {
    drives_[k].measure(measurements[k], now_ns);
  }
}

bool ArmSimCore::inject_pdo_fault(std::uint8_t node_id, std::int64_t now_ns) noexcept {
  if (node_id < 1 || node_id > kDriveCount) {
    return false;
  }
  auto& d = drives_[static_cast<std::size_t>(node_id - 1)];
  if (d.nmt_state() != drive::NmtState::kOperational) {
    return false;
  }
  // A one-byte RPDO is malformed under both mappings.
  const drive::CanFrame malformed{.id = drive::kRpdo1Base + node_id, .dlc = 1};
  d.handle(malformed, now_ns);
  return d.state() == drive::DriveState::kFaultReactionActive ||
         d.state() == drive::DriveState::kFault;
}

bool ArmSimCore::inject_parameter_change(std::uint8_t node_id, std::int64_t now_ns) noexcept {
  if (node_id < 1 || node_id > kDriveCount) {
    return false;
  }
  drive::SdoClient other_client(node_id, 0);
  const auto request = other_client.write(0x6007, 0, 0, 2, now_ns);
  return request && drives_[static_cast<std::size_t>(node_id - 1)].handle(*request, now_ns) ==
                        drive::RxResult::kAccepted;
}

std::size_t ArmSimCore::take_tx(std::span<drive::CanFrame> out) noexcept {
  std::size_t written = 0;
  for (auto& d : drives_) {
    const auto frames = d.tx_frames();
    if (written + frames.size() > out.size()) {
      break;
    }
    for (const auto& frame : frames) {
      out[written++] = frame;
    }
    d.clear_tx_frames();
  }
  return written;
}

std::uint64_t ArmSimCore::tx_overflows() const noexcept {
  std::uint64_t dropped = 0;
  for (const auto& d : drives_) {
    dropped += d.tx_dropped();
  }
  return dropped;
}

}  // namespace mrac::arm_sim
