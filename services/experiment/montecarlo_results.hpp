#pragma once
// The Monte-Carlo's per-arm results (montecarlo.cpp fills them) and their report: statistics,
// item 4's targets with the arms that break them, and the JSON (montecarlo_report.cpp).
#include <array>
#include <string>
#include <vector>

#include "mrac/control/joint_law.hpp"
#include "mrac/experiment/run_loop.hpp"
#include "random_arm.hpp"
#include "scenario.hpp"

namespace mrac::experiment {

struct McLaw {
  const char* name;
  control::LawId id;
};
constexpr std::array<McLaw, 4> kLaws{{{"mrac_dr", control::LawId::kMracDr},
                                      {"pid_zn", control::LawId::kPid},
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
};

struct PlantResult {
  int index = 0;
  ArmDraw draw;
  bool commissioned = false;
  std::string commissioning_error;
  JointValues gain{}, gain_stderr{}, damping{}, damping_stderr{}, gravity{};
  JointValues true_gain{}, true_damping{};
  /// Per joint: the largest gravity torque along the trajectory (payload step included) over
  /// the motor's largest torque (current limit, or stall at full voltage); > 1: no law can hold
  /// the arm there.
  JointValues gravity_load{};
  bool feasible = true;
  bool zn_ok = false;
  std::string zn_error;
  JointValues zn_ku{}, zn_tu{};
  std::array<std::array<LawRun, kSpeedCount>, kLawCount> runs{};
  /// --diagnose: mrac_dr from the linearised true model, and from the arm's model with γ = 0.
  std::array<LawRun, kSpeedCount> oracle_runs{}, frozen_runs{};
};

/// --diagnose: one line per arm with the model's K error and each mrac_dr variant's RMS.
void print_diagnosis(const std::vector<PlantResult>& plants);

/// {law: {speed: {"median_deg", "p90_deg", "max_deg", "diverged", "runs"}}} (docs/experiment.md), over
/// every arm or only over those that can hold their own gravity.
std::string summary_json(const std::vector<PlantResult>& plants, bool feasible_only);
/// One entry of "plants_detail".
std::string plant_json(const PlantResult& p);
/// The statistics table and item 4's targets, with the arms that break each missed target.
void print_report(const std::vector<PlantResult>& plants, bool feasible_only);
/// Diverged arms per law, split by the arm's largest payload.
void print_by_payload(const std::vector<PlantResult>& plants);

}  // namespace mrac::experiment
