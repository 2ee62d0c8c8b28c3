#pragma once
/// One distributed run rebuilt from its recording, cycle by cycle from seq0 (the first cycle
/// with every drive enabled), in the same form as an mrac-experiment run.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::report {

inline constexpr int kJoints = wire::kJointCount;

struct CycleRow {
  double t_s = 0.0;
  std::array<double, kJoints> theta_d_deg{}, theta_deg{}, e_deg{}, u_v{}, k1{}, k2{}, phi{}, d{};
  std::array<bool, kJoints> have_state{}, have_setpoint{}, have_command{};
};

struct RunSummary {
  std::array<double, kJoints> rms_deg{}, rms_full_deg{}, max_abs_u_v{};
  std::size_t cycles = 0;
  std::size_t incomplete_cycles = 0;  ///< cycles with a missing state, setpoint or command
};

/// Reads <recording>/JointState.csv, JointSetpoint.csv, JointCommand.csv, ControllerStatus.csv.
Result<std::vector<CycleRow>> load_run(const std::string& recording_dir, double period_s,
                                       double duration_s);

/// RMS of e over t > `window_start_s` and over the whole run; max |u|.
RunSummary summarise(const std::vector<CycleRow>& rows, double window_start_s);

/// Writes the experiment's CSV format (t_s, theta_d_deg_1..4, theta_deg_1..4, e_deg_1..4,
/// u_v_1..4, k1_1..4, k2_1..4, phi_1..4, d_1..4).
Result<void> write_run_csv(const std::vector<CycleRow>& rows, const std::string& path);

}  // namespace mrac::report
