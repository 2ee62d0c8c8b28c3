#include "adaptation_scenarios.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <vector>

#include "adaptation_variants.hpp"
#include "mrac/common/text.hpp"
#include "mrac/control/mrac_dr.hpp"
#include "mrac/experiment/run_format.hpp"
#include "mrac/sim/linearised_joint_model.hpp"
#include "parallel.hpp"
#include "scenario.hpp"

namespace mrac::experiment {
namespace {

namespace fs = std::filesystem;

constexpr double kDivergedDeg = 10.0;  // |e| above this at any time: diverged (docs/experiment.md)

struct Job {
  AdaptationVariant variant;
  GainStart start;
  const Speed* speed;
  JointLawParams laws;
  RunSpec spec;
};

struct Outcome {
  Result<RunResult> result = fail("not run");
};

std::vector<Outcome> run_jobs(const sim::ArmModel& arm, const std::vector<Job>& jobs,
                              unsigned threads) {
  std::vector<Outcome> outcomes(jobs.size());
  parallel_for(jobs.size(), threads, [&](std::size_t i) {
    outcomes[i].result = run(arm, jobs[i].laws, jobs[i].spec);
  });
  return outcomes;
}

bool write_text(const fs::path& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  file.close();
  if (!file) {
    std::fprintf(stderr, "mrac-experiment: cannot write %s\n", path.string().c_str());
    return false;
  }
  return true;
}

fs::path json_path(const AdaptationScenarioInput& input, const std::string& scenario) {
  return input.json_path.empty() ? input.out_dir / (scenario + "_summary.json")
                                 : fs::path(input.json_path);
}

void print_row(const char* label, const JointValues& values) {
  std::printf("  %-34s", label);
  for (double v : values) {
    std::printf(" %8.4f", v);
  }
  std::printf("\n");
}

int first_error(const std::vector<Job>& jobs, const std::vector<Outcome>& outcomes) {
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!outcomes[i].result) {
      std::fprintf(stderr, "mrac-experiment: mrac_dr %s %s %s: %s\n",
                   variant_name(jobs[i].variant), jobs[i].start.name, jobs[i].speed->name,
                   outcomes[i].result.error().message.c_str());
      return 1;
    }
  }
  return 0;
}

// ---------------------------------------------------------------- adapt_start
int adapt_start(const AdaptationScenarioInput& input) {
  const Scenario paper = *find_scenario("paper");
  std::vector<Job> jobs;
  for (AdaptationVariant variant : kModificationVariants) {
    for (const GainStart& start : kGainStarts) {
      for (const Speed& speed : kSpeeds) {
        jobs.push_back({variant, start, &speed,
                        with_start(with_variant(input.laws, variant), start),
                        run_spec(paper, control::LawId::kMracDr, speed)});
      }
    }
  }
  const std::vector<Outcome> outcomes = run_jobs(input.arm, jobs, input.threads);
  if (const int code = first_error(jobs, outcomes); code != 0) {
    return code;
  }
  std::printf(
      "adapt_start: mrac_dr from poor initial gains; RMS [deg] over 30-40 s and its ratio to "
      "the same variant started from the nominal gains (target <= 1.5)\n");
  std::string json = "{\"scenario\": \"adapt_start\", \"window_s\": [30, 40], \"runs\": [";
  int failures = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    // The converged reference: same variant and speed, nominal start (jobs are ordered so).
    const std::size_t reference = i - (i % (kGainStarts.size() * kSpeeds.size())) +
                                  (i % kSpeeds.size());
    const JointValues rms = window_rms_deg(outcomes[i].result->cycles, 30.0, 40.0);
    const JointValues base = window_rms_deg(outcomes[reference].result->cycles, 30.0, 40.0);
    const JointValues worst = max_abs_error_deg(outcomes[i].result->cycles);
    JointValues ratio{};
    bool pass = true;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ratio[j] = rms[j] / base[j];
      pass = pass && std::isfinite(ratio[j]) && ratio[j] <= 1.5;
    }
    failures += pass ? 0 : 1;
    const std::string label =
        std::string(variant_name(job.variant)) + " " + job.start.name + " " + job.speed->name;
    print_row(label.c_str(), rms);
    print_row(pass ? "    ratio (ok)" : "    ratio (MISSED)", ratio);
    print_row("    max |e| over the run", worst);
    json +=
        std::string(i > 0 ? ", " : "") + "{\"variant\": " + json_string(variant_name(job.variant)) +
        ", \"start\": " + json_string(job.start.name) +
        ", \"speed\": " + json_string(job.speed->name) + ", \"rms_deg\": " + json_array(rms, 6) +
        ", \"ratio_to_converged\": " + json_array(ratio, 6) +
        ", \"max_abs_error_deg\": " + json_array(worst, 6) +
        ", \"within_1_5\": " + (pass ? "true" : "false") + "}";
  }
  json += "]}\n";
  std::printf("adapt_start: %d of %zu runs miss the 1.5x target\n", failures, jobs.size());
  return write_text(json_path(input, "adapt_start"), json) ? 0 : 1;
}

// ---------------------------------------------------------------- adapt_noise
int adapt_noise(const AdaptationScenarioInput& input) {
  sim::ArmModel arm = input.arm;
  for (sim::JointParameters& joint : arm.joints) {
    joint.position_noise_deg = 0.1;
  }
  Scenario long_run = *find_scenario("paper");
  long_run.duration_s = 600.0;
  std::vector<AdaptationVariant> variants{AdaptationVariant::kFrozen};
  variants.insert(variants.end(), kModificationVariants.begin(), kModificationVariants.end());
  std::vector<Job> jobs;
  for (AdaptationVariant variant : variants) {
    for (const Speed& speed : kSpeeds) {
      jobs.push_back({variant, kGainStarts[0], &speed, with_variant(input.laws, variant),
                      run_spec(long_run, control::LawId::kMracDr, speed)});
    }
  }
  const std::vector<Outcome> outcomes = run_jobs(arm, jobs, input.threads);
  if (const int code = first_error(jobs, outcomes); code != 0) {
    return code;
  }
  std::printf(
      "adapt_noise: sigma = 0.1 deg on every joint, 600 s; RMS [deg] over 60-120 s and "
      "540-600 s (target: last <= 1.2x), gains inside their bounds, max |e| < 10 deg\n");
  std::string json = "{\"scenario\": \"adapt_noise\", \"noise_deg\": 0.1, \"duration_s\": 600, "
                     "\"runs\": [";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    const auto& cycles = outcomes[i].result->cycles;
    const JointValues early = window_rms_deg(cycles, 60.0, 120.0);
    const JointValues late = window_rms_deg(cycles, 540.0, 600.0);
    const JointValues worst = max_abs_error_deg(cycles);
    const GainBoundCheck bounds = check_gain_bounds(cycles, mrac_dr_bounds(job.laws));
    JointValues ratio{};
    bool pass = true;
    bool inside = true;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ratio[j] = late[j] / early[j];
      inside = inside && bounds.inside[j];
      pass = pass && ratio[j] <= 1.2 && worst[j] <= kDivergedDeg && bounds.inside[j];
    }
    const std::string label = std::string(variant_name(job.variant)) + " " + job.speed->name;
    print_row((label + " 60-120 s").c_str(), early);
    print_row("    540-600 s", late);
    print_row(pass ? "    ratio (ok)" : "    ratio (MISSED)", ratio);
    print_row("    max |e|", worst);
    print_row(inside ? "    time on a bound (inside)" : "    time on a bound (OUTSIDE)",
              bounds.time_on_bound);
    json +=
        std::string(i > 0 ? ", " : "") + "{\"variant\": " + json_string(variant_name(job.variant)) +
        ", \"speed\": " + json_string(job.speed->name) +
        ", \"rms_60_120_deg\": " + json_array(early, 6) +
        ", \"rms_540_600_deg\": " + json_array(late, 6) + ", \"ratio\": " + json_array(ratio, 6) +
        ", \"max_abs_error_deg\": " + json_array(worst, 6) +
        ", \"gains_inside_bounds\": " + (inside ? "true" : "false") +
        ", \"time_on_bound\": " + json_array(bounds.time_on_bound, 6) +
        ", \"pass\": " + (pass ? "true" : "false") + "}";
  }
  json += "]}\n";
  return write_text(json_path(input, "adapt_noise"), json) ? 0 : 1;
}

// ---------------------------------------------------------------- adapt_payload
// The ideal gains of the plant mrac_dr adapts against: the true linearised joint (which no law
// reads) with or without the payload, by the rule of control::adapted_model().
std::string ideal_json(const sim::ArmModel& arm, const JointLawParams& laws, double payload_kg) {
  sim::ArmModel loaded = arm;
  loaded.payload_kg += payload_kg;
  sim::JointVector q;
  for (int j = 0; j < kJointCount; ++j) {
    q(j) = arm.joints[static_cast<std::size_t>(j)].initial_position_deg * std::numbers::pi / 180.0;
  }
  std::string json = "[";
  for (int j = 0; j < kJointCount; ++j) {
    const sim::LinearisedJointModel truth = sim::linearised_joint_model(loaded, j, q);
    control::MracDrParams p = laws[static_cast<std::size_t>(j)].mrac_dr;
    p.mrac.nominal = {truth.gain_deg_s2_per_v, truth.damping_per_s,
                      truth.gravity_stiffness_per_s2};
    const control::MracParams model = control::adapted_model(p);
    const control::AdaptiveGains g =
        control::ideal_gains(model.nominal, model.reference_model.natural_frequency_rad_s,
                             model.reference_model.damping_ratio);
    json += std::string(j > 0 ? ", " : "") + "{\"k1\": " + json_number(g.k1_v_per_deg, 6) +
            ", \"k2\": " + json_number(g.k2_v_s_per_deg, 6) +
            ", \"phi\": " + json_number(g.phi_v_per_deg, 6) + "}";
  }
  return json + "]";
}

int adapt_payload(const AdaptationScenarioInput& input) {
  const Scenario payload = *find_scenario("payload");
  const std::vector<AdaptationVariant> variants{
      AdaptationVariant::kFrozen, AdaptationVariant::kConfigured, AdaptationVariant::kEModification,
      AdaptationVariant::kDeadZone, AdaptationVariant::kNormalised, AdaptationVariant::kRobust};
  std::vector<Job> jobs;
  for (AdaptationVariant variant : variants) {
    for (const Speed& speed : kSpeeds) {
      jobs.push_back({variant, kGainStarts[0], &speed, with_variant(input.laws, variant),
                      run_spec(payload, control::LawId::kMracDr, speed)});
    }
  }
  const std::vector<Outcome> outcomes = run_jobs(input.arm, jobs, input.threads);
  if (const int code = first_error(jobs, outcomes); code != 0) {
    return code;
  }
  std::printf(
      "adapt_payload: +%.1f kg at %.0f s; RMS [deg] over 20-40 s; adapted against gamma = 0\n",
      payload.payload->mass_kg, payload.payload->time_s);
  std::string json = "{\"scenario\": \"adapt_payload\", \"ideal_before\": " +
                     ideal_json(input.arm, input.laws, 0.0) + ", \"ideal_after\": " +
                     ideal_json(input.arm, input.laws, payload.payload->mass_kg) +
                     ", \"payload_time_s\": " + std::to_string(payload.payload->time_s) +
                     ", \"runs\": [";
  std::vector<fs::path> csvs;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    const auto& cycles = outcomes[i].result->cycles;
    const JointValues rms = window_rms_deg(cycles, 20.0, 40.0);
    const JointValues frozen = window_rms_deg(outcomes[i % kSpeeds.size()].result->cycles, 20.0,
                                              40.0);  // γ = 0 comes first
    const JointValues worst = max_abs_error_deg(cycles);
    const std::string label = std::string(variant_name(job.variant)) + " " + job.speed->name;
    JointValues gain{};
    for (std::size_t j = 0; j < kJointCount; ++j) {
      gain[j] = frozen[j] / rms[j];
    }
    print_row(label.c_str(), rms);
    print_row("    gamma0 RMS / this RMS", gain);
    const fs::path csv = input.out_dir / ("adapt_payload_" + std::string(variant_name(job.variant)) +
                                          "_" + job.speed->name + ".csv");
    std::ofstream file(csv);
    write_csv(file, cycles);
    csvs.push_back(csv);
    json +=
        std::string(i > 0 ? ", " : "") + "{\"variant\": " + json_string(variant_name(job.variant)) +
        ", \"speed\": " + json_string(job.speed->name) + ", \"rms_deg\": " + json_array(rms, 6) +
        ", \"gamma0_over_this\": " + json_array(gain, 6) +
        ", \"max_abs_error_deg\": " + json_array(worst, 6) +
        ", \"csv\": " + json_string(csv.string()) + "}";
  }
  json += "]}\n";
  const fs::path summary = json_path(input, "adapt_payload");
  if (!write_text(summary, json)) {
    return 1;
  }
  if (input.figures) {
    const fs::path png = input.out_dir / "adapt_payload_gains.png";
    const std::string command = "/usr/bin/python3 '" + (input.root / "tools/plot_gains.py").string() +
                                "' '" + summary.string() + "' --out '" + png.string() + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "mrac-experiment: warning: figure %s could not be made\n",
                   png.string().c_str());
    }
  }
  return 0;
}

}  // namespace

bool is_adaptation_scenario(const std::string& name) noexcept {
  return name == "adapt_start" || name == "adapt_noise" || name == "adapt_payload";
}

int run_adaptation_scenario(const std::string& name, const AdaptationScenarioInput& given) {
  // These scenarios measure the adaptation itself: mrac_dr's loop guard (docs/mrac_dr.md) would
  // hand a joint to its PID and freeze the gains, so it is off here.
  AdaptationScenarioInput input = given;
  for (control::LawParams& joint : input.laws) {
    joint.mrac_dr.loop_guard.trip_error_deg = 0.0;
  }
  if (name == "adapt_start") {
    return adapt_start(input);
  }
  if (name == "adapt_noise") {
    return adapt_noise(input);
  }
  return adapt_payload(input);
}

}  // namespace mrac::experiment
