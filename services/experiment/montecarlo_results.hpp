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
};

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
