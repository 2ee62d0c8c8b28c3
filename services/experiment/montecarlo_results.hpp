#pragma once
// The Monte-Carlo's per-arm results (montecarlo.cpp fills them) and their report: statistics,
// item 4's targets with the arms that break them, and the JSON (montecarlo_report.cpp).
#include <array>
#include <string>
#include <vector>

#include "montecarlo_onset.hpp"
#include "mrac/control/joint_law.hpp"
#include "mrac/experiment/run_loop.hpp"
#include "random_arm.hpp"
#include "scenario.hpp"

namespace mrac::experiment {

struct McLaw {
  const char* name;
  control::LawId id;
};
/// "pid" is Table 1's PID, the same gains on every arm: the low-gain loop of the comparison.
constexpr std::array<McLaw, 5> kLaws{{{"mrac_dr", control::LawId::kMracDr},
                                      {"pid_zn", control::LawId::kPid},
                                      {"pid", control::LawId::kPid},
                                      {"tde_ntsm", control::LawId::kTdeNtsm},
                                      {"mrac", control::LawId::kMrac}}};
constexpr std::size_t kLawCount = kLaws.size();
constexpr std::size_t kSpeedCount = kSpeeds.size();

struct LawRun {
  bool ran = false;
  std::string error;  // why it did not run
  JointValues rms_deg{};
  JointValues max_abs_error_deg{};
  std::array<bool, kJointCount> diverged_joint{};
  bool diverged = false;
  /// Per joint: the first t with |e| > 10° (NaN: never), and the largest |u| [V] and |d| [V]
  /// (the law's disturbance term) up to then: a cause of the divergence (--diagnose).
  JointValues diverged_at_s{}, max_u_before_v{}, max_d_before_v{};
  /// Per joint, what happened first (montecarlo_onset.hpp); `first_joint` is the joint whose
  /// |e| passed 10° first (-1: none did).
  std::array<DivergenceOnset, kJointCount> onset{};
  int first_joint = -1;
};

struct PlantResult {
  int index = 0;
  ArmDraw draw;
  bool commissioned = false;
  std::string commissioning_error;
  JointValues gain{}, gain_stderr{}, damping{}, damping_stderr{}, gravity{};
  JointValues true_gain{}, true_damping{};
  /// Per joint: the gravity torque at the trajectory's peak (payload step included) over the
  /// stalled motor's torque (static_gravity_load()); the check before the dynamic one.
  JointValues gravity_load{};
  /// Per speed and joint: the torque the trajectory needs over the torque the motor gives at
  /// that speed (torque_load()), the larger of before and after the payload step; > 1: no law
  /// can follow it. `feasible[s]`: every joint <= 1 at speed s.
  std::array<JointValues, kSpeedCount> torque_load{};
  std::array<bool, kSpeedCount> feasible{true, true};
  bool zn_ok = false;
  std::string zn_error;
  JointValues zn_ku{}, zn_tu{};
  std::array<std::array<LawRun, kSpeedCount>, kLawCount> runs{};
  /// --diagnose: mrac_dr from the linearised true model, and from the arm's model with γ = 0.
  std::array<LawRun, kSpeedCount> oracle_runs{}, frozen_runs{};
};

/// --diagnose: one line per arm with the model's K error and each mrac_dr variant's RMS.
void print_diagnosis(const std::vector<PlantResult>& plants);

/// {law: {speed: {"median_deg", "p90_deg", "max_deg", "diverged", "runs"}}} (docs/experiment.md),
/// over every arm or only over those whose motors can drive the trajectory (PlantResult::feasible).
std::string summary_json(const std::vector<PlantResult>& plants, bool feasible_only);
/// One entry of "plants_detail".
std::string plant_json(const PlantResult& p);
/// The statistics table and item 4's targets, with the arms that break each missed target.
void print_report(const std::vector<PlantResult>& plants, bool feasible_only);
/// Diverged arms per law, split by the arm's largest payload.
void print_by_payload(const std::vector<PlantResult>& plants);
/// Per law and speed, the diverged runs by what happened first on the joint that diverged
/// first; then each diverged mrac_dr run with that onset and what pid did on the same arm.
void print_onsets(const std::vector<PlantResult>& plants);

}  // namespace mrac::experiment
