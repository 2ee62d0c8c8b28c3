#include "montecarlo.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "adaptation_variants.hpp"
#include "mrac/control/mrac_dr.hpp"
#include "mrac/experiment/commissioning.hpp"
#include "mrac/experiment/zn_tuning.hpp"
#include "mrac/sim/arm_dynamics.hpp"
#include "mrac/sim/nominal_joint_model.hpp"
#include "parallel.hpp"
#include "random_arm.hpp"
#include "scenario.hpp"

namespace mrac::experiment {
namespace {

namespace fs = std::filesystem;

constexpr double kDivergedDeg = 10.0;  // |e| above this at any time (issue 13)
/// mrac_dr's modifications in the Monte-Carlo (docs/experiment.md: the robust variant).
constexpr AdaptationVariant kMracDrVariant = AdaptationVariant::kRobust;
/// Confidence box width when the control YAML leaves it off: a commissioned model has one.
constexpr double kDefaultConfidenceSigmas = 4.0;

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

/// The nominal model mrac_dr and mrac start from: the arm commissioned in process (issue 13,
/// item 1, branch ident), or the control YAML's datasheet estimate when commissioning fails.
/// The seam where the model source is chosen.
JointLawParams nominal_laws(const sim::ArmModel& arm, const JointLawParams& base,
                            PlantResult& plant) {
  CommissioningSpec spec;
  spec.seed = plant.draw.noise_seed;
  auto models = commission_in_process(arm, spec);
  if (!models) {
    plant.commissioning_error = models.error().message;
    return base;  // datasheet-level model of the calibrated arm
  }
  plant.commissioned = true;
  JointLawParams laws = with_commissioned_nominal(base, *models);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const ident::JointModelEstimate& m = (*models)[j].model;
    plant.gain[j] = m.gain_deg_s2_per_v.value;
    plant.gain_stderr[j] = m.gain_deg_s2_per_v.standard_error;
    plant.damping[j] = m.damping_per_s.value;
    plant.damping_stderr[j] = m.damping_per_s.standard_error;
    plant.gravity[j] = m.gravity_stiffness_per_s2.value;
    control::MracDrParams& dr = laws[j].mrac_dr;
    dr.confidence = {.gain_stderr_deg_s2_per_v = m.gain_deg_s2_per_v.standard_error,
                     .damping_stderr_per_s = m.damping_per_s.standard_error};
    if (dr.confidence_box.sigmas <= 0.0) {
      dr.confidence_box.sigmas = kDefaultConfidenceSigmas;
    }
  }
  return laws;
}

LawRun run_law(const sim::ArmModel& arm, const JointLawParams& laws, control::LawId id,
               const Speed& speed, bool payload_step) {
  Scenario scenario = *find_scenario("paper");
  if (payload_step) {
    scenario.payload = PayloadStep{20.0, 0.5};
  }
  LawRun out;
  auto result = run(arm, laws, run_spec(scenario, id, speed));
  if (!result) {
    out.error = result.error().message;
    return out;
  }
  out.ran = true;
  out.rms_deg = result->summary.rms_deg;
  out.max_abs_error_deg = max_abs_error_deg(result->cycles);
  std::array<std::optional<control::GainBounds>, kJointCount> none{};
  const GainBoundCheck bounds = check_gain_bounds(
      result->cycles, id == control::LawId::kMracDr ? mrac_dr_bounds(laws) : none);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool gains_ok = id == control::LawId::kPid || id == control::LawId::kTdeNtsm ||
                          bounds.inside[j];
    out.diverged_joint[j] = !(out.max_abs_error_deg[j] <= kDivergedDeg) || !gains_ok ||
                            !std::isfinite(out.rms_deg[j]);
    out.diverged = out.diverged || out.diverged_joint[j];
  }
  return out;
}

// The trajectory moves every joint in phase, q = x·[30°, 30°, 30°, 30°] with x in [−1, 1].
JointValues gravity_load(const sim::ArmModel& arm, double payload_kg) {
  const sim::ArmDynamics dynamics(arm, payload_kg);
  JointValues worst{};
  for (int k = -20; k <= 20; ++k) {
    const sim::JointVector q =
        sim::JointVector::Constant(k / 20.0 * 30.0 * std::numbers::pi / 180.0);
    const sim::JointVector g = dynamics.gravity_torque(q);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      worst[j] = std::max(worst[j], std::abs(g(static_cast<int>(j))));
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const sim::JointParameters& joint = arm.joints[j];
    const double current_a = std::min(
        joint.current_limit_a, arm.driver_gain_v_per_v * arm.command_limit_v / joint.resistance_ohm);
    worst[j] /= current_a * joint.torque_constant_nm_per_a * joint.gear_ratio * arm.gear_efficiency;
  }
  return worst;
}

PlantResult run_plant(const MonteCarloInput& input, int index) {
  PlantResult plant;
  plant.index = index;
  plant.draw = draw_arm(input.seed, index);
  const sim::ArmModel arm = apply_draw(input.arm, plant.draw);
  sim::JointVector q0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    q0(static_cast<int>(j)) = arm.joints[j].initial_position_deg * std::numbers::pi / 180.0;
  }
  plant.gravity_load =
      gravity_load(arm, arm.payload_kg + (plant.draw.payload_step ? 0.5 : 0.0));
  for (double load : plant.gravity_load) {
    plant.feasible = plant.feasible && load <= 1.0;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {  // reported only; no law reads it
    const sim::NominalJointModel truth = sim::nominal_joint_model(arm, static_cast<int>(j), q0);
    plant.true_gain[j] = truth.gain_deg_s2_per_v;
    plant.true_damping[j] = truth.damping_per_s;
  }
  const JointLawParams model_laws = with_variant(nominal_laws(arm, input.laws, plant),
                                                 kMracDrVariant);
  OscillationTest test;
  test.bisection_steps = 12;
  auto zn = zn_tuned_laws(arm, input.laws, test);
  plant.zn_ok = zn.has_value();
  if (zn) {
    plant.zn_ku = zn->ku_v_per_deg;
    plant.zn_tu = zn->tu_s;
  } else {
    plant.zn_error = zn.error().message;
  }
  for (std::size_t l = 0; l < kLawCount; ++l) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const bool is_zn = std::string(kLaws[l].name) == "pid_zn";
      if (is_zn && !zn) {
        plant.runs[l][s].error = plant.zn_error;
        continue;
      }
      const JointLawParams& laws = is_zn ? zn->laws : model_laws;
      plant.runs[l][s] = run_law(arm, laws, kLaws[l].id, kSpeeds[s], plant.draw.payload_step);
    }
  }
  return plant;
}

// Linear interpolation between order statistics.
double quantile(std::vector<double> values, double q) {
  if (values.empty()) {
    return std::nan("");
  }
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto low = static_cast<std::size_t>(std::floor(at));
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (at - static_cast<double>(low)) * (values[high] - values[low]);
}

struct Stats {
  JointValues median{}, p90{}, max{};
  int diverged = 0;
  int runs = 0;
};

Stats stats(const std::vector<PlantResult>& plants, std::size_t law, std::size_t speed,
            bool feasible_only = false) {
  Stats out;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    std::vector<double> rms;
    for (const PlantResult& p : plants) {
      const LawRun& r = p.runs[law][speed];
      if (r.ran && (p.feasible || !feasible_only)) {
        // A diverged run's RMS may be huge or NaN; it enters as +inf so it sorts last.
        rms.push_back(std::isfinite(r.rms_deg[j]) ? r.rms_deg[j] : INFINITY);
      }
    }
    out.median[j] = quantile(rms, 0.5);
    out.p90[j] = quantile(rms, 0.9);
    out.max[j] = rms.empty() ? std::nan("") : *std::max_element(rms.begin(), rms.end());
  }
  for (const PlantResult& p : plants) {
    const LawRun& r = p.runs[law][speed];
    const bool counted = r.ran && (p.feasible || !feasible_only);
    out.runs += counted ? 1 : 0;
    out.diverged += counted && r.diverged ? 1 : 0;
  }
  return out;
}

/// {law: {speed: {"median_deg", "p90_deg", "max_deg", "diverged", "runs"}}} (issue 13).
std::string summary_json(const std::vector<PlantResult>& plants, bool feasible_only) {
  std::string json = "{";
  for (std::size_t l = 0; l < kLawCount; ++l) {
    json += std::string(l > 0 ? ", " : "") + "\"" + kLaws[l].name + "\": {";
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const Stats st = stats(plants, l, s, feasible_only);
      json += std::string(s > 0 ? ", " : "") + "\"" + kSpeeds[s].name + "\": {\"median_deg\": " +
              json_values(st.median) + ", \"p90_deg\": " + json_values(st.p90) +
              ", \"max_deg\": " + json_values(st.max) + ", \"diverged\": " +
              std::to_string(st.diverged) + ", \"runs\": " + std::to_string(st.runs) + "}";
    }
    json += "}";
  }
  return json + "}";
}

std::string text_of(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

std::string plant_json(const PlantResult& p) {
  std::string json = "{\"index\": " + std::to_string(p.index) + ", \"draw\": " +
                     draw_json(p.draw) + ", \"nominal_source\": " +
                     text_of(p.commissioned ? "commissioned" : "datasheet (commissioning failed)") +
                     ", \"commissioning_error\": " + text_of(p.commissioning_error);
  if (p.commissioned) {
    json += ", \"commissioned\": {\"gain_deg_s2_per_v\": " + json_values(p.gain) +
            ", \"gain_stderr\": " + json_values(p.gain_stderr) + ", \"damping_per_s\": " +
            json_values(p.damping) + ", \"damping_stderr\": " + json_values(p.damping_stderr) +
            ", \"gravity_stiffness_per_s2\": " + json_values(p.gravity) + "}";
  }
  json += ", \"true_linearised\": {\"gain_deg_s2_per_v\": " + json_values(p.true_gain) +
          ", \"damping_per_s\": " + json_values(p.true_damping) + "}";
  json += ", \"gravity_load\": " + json_values(p.gravity_load) + ", \"feasible\": " +
          (p.feasible ? "true" : "false");
  json += ", \"zn\": {\"ku_v_per_deg\": " + json_values(p.zn_ku) + ", \"tu_s\": " +
          json_values(p.zn_tu) + ", \"error\": " + text_of(p.zn_error) + "}, \"runs\": {";
  for (std::size_t l = 0; l < kLawCount; ++l) {
    json += std::string(l > 0 ? ", " : "") + "\"" + kLaws[l].name + "\": {";
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const LawRun& r = p.runs[l][s];
      json += std::string(s > 0 ? ", " : "") + "\"" + kSpeeds[s].name + "\": {\"ran\": " +
              (r.ran ? "true" : "false") + ", \"rms_deg\": " + json_values(r.rms_deg) +
              ", \"max_abs_error_deg\": " + json_values(r.max_abs_error_deg) +
              ", \"diverged\": " + (r.diverged ? "true" : "false") +
              ", \"error\": " + text_of(r.error) + "}";
    }
    json += "}";
  }
  return json + "}}";
}

std::size_t law_index(const char* name) {
  for (std::size_t l = 0; l < kLawCount; ++l) {
    if (std::string(kLaws[l].name) == name) {
      return l;
    }
  }
  return 0;
}

/// The arms that break target 1 on one joint and speed: mrac_dr's RMS above the better of
/// pid_zn and tde_ntsm, worst ratio first, with what was drawn for that joint.
void print_breakers(const std::vector<PlantResult>& plants, std::size_t speed, std::size_t j,
                    bool feasible_only) {
  struct Breaker {
    double ratio;
    const PlantResult* plant;
  };
  std::vector<Breaker> breakers;
  const std::size_t dr = law_index("mrac_dr");
  const std::size_t zn = law_index("pid_zn");
  const std::size_t tde = law_index("tde_ntsm");
  for (const PlantResult& p : plants) {
    const LawRun& r = p.runs[dr][speed];
    if (feasible_only && !p.feasible) {
      continue;
    }
    double best = INFINITY;
    for (std::size_t other : {zn, tde}) {
      if (p.runs[other][speed].ran) {
        best = std::min(best, p.runs[other][speed].rms_deg[j]);
      }
    }
    if (r.ran && !(r.rms_deg[j] <= best)) {
      breakers.push_back({r.rms_deg[j] / best, &p});
    }
  }
  std::sort(breakers.begin(), breakers.end(),
            [](const Breaker& a, const Breaker& b) { return a.ratio > b.ratio; });
  std::printf("      %zu arms have mrac_dr above min(pid_zn, tde_ntsm); worst:\n",
              breakers.size());
  for (std::size_t k = 0; k < std::min<std::size_t>(breakers.size(), 4); ++k) {
    const PlantResult& p = *breakers[k].plant;
    std::array<char, 64> k_error{};
    if (p.commissioned) {
      std::snprintf(k_error.data(), k_error.size(), "commissioned K %+.0f%% of the true K",
                    100.0 * (p.gain[j] / p.true_gain[j] - 1.0));
    } else {
      std::snprintf(k_error.data(), k_error.size(), "not commissioned (datasheet model)");
    }
    std::printf(
        "        arm %3d: x%.1f; K x%.2f, mass x%.2f, inertia x%.2f, friction x%.2f, dead time "
        "x%.2f, noise %.3f deg, payload %.2f kg%s; gravity load %.2f; %s\n",
        p.index, breakers[k].ratio, p.draw.motor_gain_scale[j], p.draw.link_mass_scale[j],
        p.draw.link_inertia_scale[j], p.draw.friction_scale[j], p.draw.dead_time_scale[j],
        p.draw.noise_deg[j], p.draw.payload_kg, p.draw.payload_step ? " + step" : "",
        p.gravity_load[j], k_error.data());
  }
}

/// The statistics table and item 4's targets over every arm, or only over the arms that can
/// hold their own gravity (`feasible_only`), with the arms that break each missed target.
void print_report(const std::vector<PlantResult>& plants, bool feasible_only) {
  std::array<std::array<Stats, kSpeedCount>, kLawCount> table{};
  for (std::size_t l = 0; l < kLawCount; ++l) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      table[l][s] = stats(plants, l, s, feasible_only);
    }
  }
  std::printf("\nRMS tracking error [deg] over t > 2 s      joint 1  joint 2  joint 3  joint 4\n");
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    std::printf("%s (T = %.0f s)\n", kSpeeds[s].name, kSpeeds[s].trajectory_period_s);
    for (std::size_t l = 0; l < kLawCount; ++l) {
      const Stats& st = table[l][s];
      for (const auto& [label, values] : {std::pair{"median", &st.median},
                                          std::pair{"p90", &st.p90}, std::pair{"max", &st.max}}) {
        std::printf("  %-9s %-7s", label == std::string("median") ? kLaws[l].name : "", label);
        std::printf("                    ");
        for (double v : *values) {
          std::printf(" %8.4f", v);
        }
        std::printf("\n");
      }
      std::printf("  %-9s diverged %d of %d runs\n", "", st.diverged, st.runs);
    }
  }

  // Item 4's targets.
  const std::size_t dr = law_index("mrac_dr");
  const std::size_t zn = law_index("pid_zn");
  const std::size_t tde = law_index("tde_ntsm");
  std::printf("\nTargets (issue 13, item 4)%s:\n", feasible_only ? ", feasible arms" : "");
  int dr_diverged = 0;
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    dr_diverged += table[dr][s].diverged;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double bound = std::min(table[zn][s].p90[j], table[tde][s].p90[j]);
      const bool met = table[dr][s].p90[j] <= bound;
      std::printf("  p90 %s joint %zu: mrac_dr %.4f <= min(pid_zn %.4f, tde_ntsm %.4f): %s\n",
                  kSpeeds[s].name, j + 1, table[dr][s].p90[j], table[zn][s].p90[j],
                  table[tde][s].p90[j], met ? "met" : "MISSED");
      if (!met) {
        print_breakers(plants, s, j, feasible_only);
      }
    }
  }
  std::printf("  diverged mrac_dr runs: %d (target 0): %s\n", dr_diverged,
              dr_diverged == 0 ? "met" : "MISSED");
  for (const PlantResult& p : plants) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const LawRun& r = p.runs[dr][s];
      if (r.ran && r.diverged && (p.feasible || !feasible_only)) {
        std::printf("      arm %d %s: max |e| %s\n", p.index, kSpeeds[s].name,
                    json_values(r.max_abs_error_deg).c_str());
      }
    }
  }
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const bool met = table[dr][s].median[j] <= 0.5 * table[zn][s].median[j];
      std::printf("  median %s joint %zu: mrac_dr %.4f <= half of pid_zn %.4f: %s\n",
                  kSpeeds[s].name, j + 1, table[dr][s].median[j], table[zn][s].median[j],
                  met ? "met" : "MISSED");
    }
  }

}

/// Diverged arms (at either speed) per law, split by the arm's largest payload (start + step):
/// the payload is what most often breaks an arm this light.
void print_by_payload(const std::vector<PlantResult>& plants) {
  constexpr double kSplitKg = 0.4;
  std::printf("\nDiverged arms (either speed) by the largest payload, below / from %.1f kg:\n",
              kSplitKg);
  for (std::size_t l = 0; l < kLawCount; ++l) {
    std::array<int, 2> diverged{};
    std::array<int, 2> ran{};
    for (const PlantResult& p : plants) {
      const double payload_kg = p.draw.payload_kg + (p.draw.payload_step ? 0.5 : 0.0);
      const std::size_t heavy = payload_kg >= kSplitKg ? 1 : 0;
      const LawRun& slow = p.runs[l][0];
      const LawRun& fast = p.runs[l][1];
      ran[heavy] += slow.ran || fast.ran ? 1 : 0;
      diverged[heavy] += slow.diverged || fast.diverged ? 1 : 0;
    }
    std::printf("  %-9s %3d of %3d   /   %3d of %3d\n", kLaws[l].name, diverged[0], ran[0],
                diverged[1], ran[1]);
  }
}

}  // namespace

int run_montecarlo(const MonteCarloInput& input) {
  const auto started = std::chrono::steady_clock::now();
  std::vector<PlantResult> plants(static_cast<std::size_t>(input.plants));
  parallel_for(plants.size(), input.threads, [&](std::size_t i) {
    plants[i] = run_plant(input, static_cast<int>(i));
  });
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  int commissioned = 0;
  for (const PlantResult& p : plants) {
    commissioned += p.commissioned ? 1 : 0;
  }
  std::printf(
      "montecarlo: %d arms around the calibrated arm, seed %llu, %.1f s wall; mrac_dr (%s "
      "variant) and mrac from the commissioned model on %d arms, the datasheet estimate on %d "
      "(commissioning failed)\n",
      input.plants, static_cast<unsigned long long>(input.seed), elapsed_s,
      variant_name(kMracDrVariant), commissioned, input.plants - commissioned);
  for (const PlantResult& p : plants) {
    if (!p.commissioned) {
      std::printf("  arm %d: commissioning failed: %s\n", p.index, p.commissioning_error.c_str());
    }
  }
  const std::string summary = summary_json(plants, false);
  print_report(plants, false);
  int feasible = 0;
  for (const PlantResult& p : plants) {
    feasible += p.feasible ? 1 : 0;
  }
  std::printf(
      "\n%d of %d arms can hold their own gravity along the trajectory (gravity torque <= the "
      "motor's largest torque on every joint); the same over those arms only:\n",
      feasible, input.plants);
  for (const PlantResult& p : plants) {
    if (!p.feasible) {
      std::printf("  arm %d cannot: gravity load / motor torque %s\n", p.index,
                  json_values(p.gravity_load).c_str());
    }
  }
  print_report(plants, true);
  print_by_payload(plants);
  const std::string summary_feasible = summary_json(plants, true);

  std::string json = "{\"scenario\": \"montecarlo\", \"plants\": " + std::to_string(input.plants) +
                     ", \"seed\": " + std::to_string(input.seed) + ", \"summary\": " + summary +
                     ", \"mrac_dr_variant\": \"" + variant_name(kMracDrVariant) +
                     "\", \"commissioned_plants\": " + std::to_string(commissioned) +
                     ", \"wall_time_s\": " + std::to_string(elapsed_s) +
                     ", \"feasible_plants\": " + std::to_string(feasible) +
                     ", \"summary_feasible\": " + summary_feasible + ", \"plants_detail\": [";
  for (std::size_t i = 0; i < plants.size(); ++i) {
    json += (i > 0 ? ", " : "") + plant_json(plants[i]);
  }
  json += "]}\n";
  const fs::path path = input.json_path.empty() ? input.out_dir / "montecarlo_summary.json"
                                                : fs::path(input.json_path);
  std::ofstream file(path);
  file << json;
  file.close();
  if (!file) {
    std::fprintf(stderr, "mrac-experiment: cannot write %s\n", path.string().c_str());
    return 1;
  }
  if (input.figures) {
    const fs::path png = input.out_dir / "montecarlo_boxplot.png";
    const std::string command = "/usr/bin/python3 '" +
                                (input.root / "tools/plot_montecarlo.py").string() + "' '" +
                                path.string() + "' --out '" + png.string() + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "mrac-experiment: warning: figure %s could not be made\n",
                   png.string().c_str());
    }
  }
  return 0;
}

}  // namespace mrac::experiment
