#pragma once
/// The experiment's output formats, shared with the distributed mrac-report: the per-run CSV
/// and the `--json` summary (docs/experiment.md).
#include <ostream>
#include <string>
#include <vector>

#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

/// The CSV header: t_s, then theta_d_deg_1..4, theta_deg_1..4, e_deg_1..4, u_v_1..4,
/// k1_1..4, k2_1..4, phi_1..4, d_1..4.
std::string csv_header();

/// Writes the header and one row per cycle.
void write_csv(std::ostream& out, const std::vector<CycleRecord>& cycles);

/// One entry of `runs` or `extra_runs`.
struct RunEntry {
  std::string law;        ///< "pid", "tde_ntsm", "mrac" or "mrac_dr"
  std::string speed;      ///< "slow" or "fast"
  double period_s = 0.0;  ///< the trajectory's period T
  RunSummary summary;
  /// extra_runs only: what differs from the law's configured parameters ("" in runs).
  std::string variant;
  double nominal_gain_scale = 1.0;     ///< K0 used / K0 configured
  double nominal_damping_scale = 1.0;  ///< a0 used / a0 configured
};

/// {"scenario": ..., "runs": [...], "extra_runs": [...]}; a run is {"law", "speed",
/// "period_s", "rms_deg", "rms_full_deg", "max_abs_u_v"}, an extra run adds "variant",
/// "nominal_gain_scale" and "nominal_damping_scale".
std::string experiment_json(const std::string& scenario, const std::vector<RunEntry>& runs,
                            const std::vector<RunEntry>& extra_runs);

/// The paper's RMS errors of one law [deg]: Table 2 (slow) and Table 3 (fast).
struct PaperRow {
  std::string law;
  JointValues table2_deg{};
  JointValues table3_deg{};
};

/// What mrac-experiment adds to that summary for the calibrated arm (docs/experiment.md).
struct ExperimentContext {
  std::string robot;    ///< path of the robot YAML
  bool has_zn = false;  ///< the ultimate-gain experiment ran (pid_zn)
  JointValues zn_ku_v_per_deg{};
  JointValues zn_tu_s{};
  std::vector<PaperRow> paper;
};

/// As above, with "robot", "zn": {"ku_v_per_deg", "tu_s"} (when has_zn) and
/// "paper": {"table2": {law: [4]}, "table3": {law: [4]}} after "scenario".
std::string experiment_json(const std::string& scenario, const ExperimentContext& context,
                            const std::vector<RunEntry>& runs,
                            const std::vector<RunEntry>& extra_runs);

}  // namespace mrac::experiment
