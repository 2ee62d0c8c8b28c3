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
#include "montecarlo_feasibility.hpp"
#include "montecarlo_onset.hpp"
#include "montecarlo_results.hpp"
#include "mrac/common/text.hpp"
#include "mrac/control/mrac_dr.hpp"
#include "mrac/experiment/commissioning.hpp"
#include "mrac/experiment/zn_tuning.hpp"
#include "mrac/sim/arm_dynamics.hpp"
#include "mrac/sim/linearised_joint_model.hpp"
#include "parallel.hpp"
#include "random_arm.hpp"
#include "scenario.hpp"
#include "ultimate_gain_handoff.hpp"

namespace mrac::experiment {
namespace {

namespace fs = std::filesystem;

constexpr double kDivergedDeg = 10.0;  // |e| above this at any time (docs/experiment.md)
/// mrac_dr in the Monte-Carlo: paper.yaml as committed, with the observer back-off. The robust
/// variant diverged after the payload step (its e-modification leaks the gains back to the
/// unloaded prior; docs/experiment.md, adapt_payload).
constexpr AdaptationVariant kMracDrVariant = AdaptationVariant::kConfigured;
/// Confidence box width when the control YAML leaves it off: a commissioned model has one.
constexpr double kDefaultConfidenceSigmas = 4.0;

/// The nominal model mrac_dr and mrac start from: the arm commissioned in process
/// (docs/experiment.md, item 1, branch ident), or the control YAML's datasheet estimate when
/// commissioning fails. The seam where the model source is chosen.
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
  for (std::size_t j = 0; j < kJointCount; ++j) {
    out.diverged_at_s[j] = std::nan("");
    for (const CycleRecord& c : result->cycles) {
      out.max_u_before_v[j] = std::max(out.max_u_before_v[j], std::abs(c.u_v[j]));
      out.max_d_before_v[j] = std::max(out.max_d_before_v[j], std::abs(c.d[j]));
      if (!(std::abs(c.e_deg[j]) <= kDivergedDeg)) {
        out.diverged_at_s[j] = c.t_s;
        break;
      }
    }
  }
  const double voltage_limit_v = arm.command_limit_v;
  double first_s = INFINITY;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    out.onset[j] = divergence_onset(result->cycles, j, kDivergedDeg, voltage_limit_v);
    if (out.onset[j].diverged_at_s < first_s) {
      first_s = out.onset[j].diverged_at_s;
      out.first_joint = static_cast<int>(j);
    }
  }
  std::array<std::optional<control::GainBounds>, kJointCount> none{};
  const GainBoundCheck bounds = check_gain_bounds(
      result->cycles, id == control::LawId::kMracDr ? mrac_dr_bounds(laws) : none);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool gains_ok =
        id == control::LawId::kPid || id == control::LawId::kTdeNtsm || bounds.inside[j];
    out.diverged_joint[j] =
        !(out.max_abs_error_deg[j] <= kDivergedDeg) || !gains_ok || !std::isfinite(out.rms_deg[j]);
    out.diverged = out.diverged || out.diverged_joint[j];
  }
  return out;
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
  const double largest_payload_kg = arm.payload_kg + (plant.draw.payload_step ? 0.5 : 0.0);
  plant.gravity_load = static_gravity_load(arm, largest_payload_kg, SineTrajectory{});
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    const SineTrajectory trajectory{.period_s = kSpeeds[s].trajectory_period_s};
    const JointValues before = torque_load(arm, arm.payload_kg, trajectory);
    const JointValues after = torque_load(arm, largest_payload_kg, trajectory);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      plant.torque_load[s][j] = std::max(before[j], after[j]);
      plant.feasible[s] = plant.feasible[s] && plant.torque_load[s][j] <= 1.0;
    }
  }
  std::array<sim::LinearisedJointModel, kJointCount> truth{};
  for (std::size_t j = 0; j < kJointCount; ++j) {  // reported only; only --diagnose runs it
    truth[j] = sim::linearised_joint_model(arm, static_cast<int>(j), q0);
    plant.true_gain[j] = truth[j].gain_deg_s2_per_v;
    plant.true_damping[j] = truth[j].damping_per_s;
  }
  const auto selected = [&](const std::string& name) {
    return input.only_laws.empty() ||
           std::find(input.only_laws.begin(), input.only_laws.end(), name) != input.only_laws.end();
  };
  OscillationTest test;
  test.bisection_steps = 12;
  Result<ZnTuning> zn = std::unexpected(Error{"not selected (--laws)"});
  if (selected("pid_zn") || selected("mrac_dr")) {  // mrac_dr's loop takes Ku and Tu too
    zn = zn_tuned_laws(arm, input.laws, test);
  }
  plant.zn_ok = zn.has_value();
  if (zn) {
    plant.zn_ku = zn->ku_v_per_deg;
    plant.zn_tu = zn->tu_s;
  } else {
    plant.zn_error = zn.error().message;
  }
  // mrac_dr's loop from the ultimate gain takes this arm's measurement; without one, it is off.
  const JointLawParams measured_laws =
      zn ? with_measured_ultimate_gain(input.laws, zn->ku_v_per_deg, zn->tu_s)
         : without_ultimate_gain(input.laws);
  const JointLawParams model_laws =
      with_variant(nominal_laws(arm, measured_laws, plant), kMracDrVariant);
  if (input.diagnose) {
    ArmModels oracle{};
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ident::JointModelEstimate& m = oracle[j].model;
      m.gain_deg_s2_per_v = {truth[j].gain_deg_s2_per_v, 0.0};
      m.damping_per_s = {truth[j].damping_per_s, 0.0};
      m.gravity_stiffness_per_s2 = {truth[j].gravity_stiffness_per_s2, 0.0};
    }
    const JointLawParams oracle_laws =
        with_variant(with_commissioned_nominal(measured_laws, oracle), kMracDrVariant);
    const JointLawParams frozen_laws = with_variant(model_laws, AdaptationVariant::kFrozen);
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      plant.oracle_runs[s] =
          run_law(arm, oracle_laws, control::LawId::kMracDr, kSpeeds[s], plant.draw.payload_step);
      plant.frozen_runs[s] =
          run_law(arm, frozen_laws, control::LawId::kMracDr, kSpeeds[s], plant.draw.payload_step);
    }
  }
  for (std::size_t l = 0; l < kLawCount; ++l) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const std::string name = kLaws[l].name;
      if (!selected(name)) {
        plant.runs[l][s].error = "not selected (--laws)";
        continue;
      }
      const bool is_zn = name == "pid_zn";
      if (is_zn && !zn) {
        plant.runs[l][s].error = plant.zn_error;
        continue;
      }
      // pid: Table 1's gains as configured, the same on every arm.
      const JointLawParams& laws = is_zn ? zn->laws : (name == "pid" ? input.laws : model_laws);
      plant.runs[l][s] = run_law(arm, laws, kLaws[l].id, kSpeeds[s], plant.draw.payload_step);
    }
  }
  return plant;
}

}  // namespace

int run_montecarlo(const MonteCarloInput& input) {
  const auto started = std::chrono::steady_clock::now();
  std::vector<int> indices = input.arms;
  if (indices.empty()) {
    for (int i = 0; i < input.plants; ++i) {
      indices.push_back(i);
    }
  }
  const int count = static_cast<int>(indices.size());
  std::vector<PlantResult> plants(indices.size());
  parallel_for(plants.size(), input.threads,
               [&](std::size_t i) { plants[i] = run_plant(input, indices[i]); });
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
      count, static_cast<unsigned long long>(input.seed), elapsed_s, variant_name(kMracDrVariant),
      commissioned, count - commissioned);
  for (const PlantResult& p : plants) {
    if (!p.commissioned) {
      std::printf("  arm %d: commissioning failed: %s\n", p.index, p.commissioning_error.c_str());
    }
  }
  const std::string summary = summary_json(plants, false);
  print_report(plants, false);
  std::array<int, kSpeedCount> feasible{};
  int static_ok = 0;
  for (const PlantResult& p : plants) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      feasible[s] += p.feasible[s] ? 1 : 0;
    }
    bool holds = true;
    for (double load : p.gravity_load) {
      holds = holds && load <= 1.0;
    }
    static_ok += holds ? 1 : 0;
  }
  std::printf(
      "\nFeasible arms: the motors give the torque the trajectory needs (rigid-body dynamics, "
      "friction, back-EMF at 24 V, current limit, payload step included) on every joint: %d of "
      "%d slow, %d of %d fast (the static gravity check alone passes %d); the same over the "
      "feasible arms only:\n",
      feasible[0], count, feasible[1], count, static_ok);
  for (const PlantResult& p : plants) {
    if (!p.feasible[0] || !p.feasible[1]) {
      std::printf("  arm %d is not: torque needed / available slow %s, fast %s\n", p.index,
                  json_array(p.torque_load[0], 3).c_str(), json_array(p.torque_load[1], 3).c_str());
    }
  }
  print_report(plants, true);
  print_by_payload(plants);
  print_onsets(plants);
  if (input.diagnose) {
    print_diagnosis(plants);
  }
  const std::string summary_feasible = summary_json(plants, true);

  std::string json = "{\"scenario\": \"montecarlo\", \"plants\": " + std::to_string(count) +
                     ", \"seed\": " + std::to_string(input.seed) + ", \"summary\": " + summary +
                     ", \"mrac_dr_variant\": \"" + variant_name(kMracDrVariant) +
                     "\", \"commissioned_plants\": " + std::to_string(commissioned) +
                     ", \"wall_time_s\": " + std::to_string(elapsed_s) +
                     ", \"feasible_plants\": {\"slow\": " + std::to_string(feasible[0]) +
                     ", \"fast\": " + std::to_string(feasible[1]) + "}" +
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
