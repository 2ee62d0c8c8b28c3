// mrac-experiment: the paper's experiment in one process (docs/experiment.md). Every
// law on the simulated arm, RMS beside the paper's Tables 2 and 3, a CSV per run, figures.
// `pid_zn` is the PID with classic Ziegler-Nichols gains from the ultimate-gain experiment run
// first on the same plant (docs/arm.md).
//   mrac-experiment [--scenario paper|payload|rate1k] [--out DIR] [--json FILE] [--laws a,b]
//                   [--robot deploy/robots/arm4.yaml] [--control deploy/control/paper.yaml]
//                   [--root R] [--no-figures] [--commission]
// --commission: the arm is commissioned in process first (commission_step.hpp) and mrac_dr and
// mrac start from the commissioned nominal models.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "adaptation_scenarios.hpp"
#include "commission_step.hpp"
#include "montecarlo.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/experiment/run_format.hpp"
#include "mrac/experiment/zn_tuning.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/run_main.hpp"
#include "adaptation_scenarios.hpp"
#include "montecarlo.hpp"
#include "mrac/sim/linearised_joint_model.hpp"
#include "rms_table.hpp"
#include "scenario.hpp"
#include "ultimate_gain_handoff.hpp"

namespace {

using namespace mrac;
using namespace mrac::experiment;
namespace fs = std::filesystem;

struct Options {
  std::string scenario = "paper";
  std::string out_dir = "out/experiment";
  std::string json_path;
  std::string laws = "pid,pid_zn,tde_ntsm,mrac,mrac_dr";
  std::string robot = "deploy/robots/arm4.yaml";
  std::string control = "deploy/control/paper.yaml";
  std::string root;
  bool no_figures = false;
  bool commission = false;
  int plants = 50;          // montecarlo
  std::uint64_t seed = 1;   // montecarlo
  unsigned threads = 0;     // adaptation scenarios and montecarlo; 0 = every core
  bool diagnose = false;    // montecarlo
  std::vector<int> arms;    // montecarlo: only these arms (empty: 0 .. plants - 1)
};

constexpr const char* kPidZn = "pid_zn";

/// One law of the comparison: a control law and its name ("pid_zn" is the PID law).
struct ExperimentLaw {
  std::string name;
  control::LawId id;
};

Result<std::vector<ExperimentLaw>> parse_laws(const std::string& list) {
  std::vector<ExperimentLaw> laws;
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    const auto id =
        item == kPidZn ? std::optional(control::LawId::kPid) : control::parse_law_id(item);
    if (!id) {
      return fail("--laws: unknown law '" + item + "' (pid, pid_zn, tde_ntsm, mrac, mrac_dr)");
    }
    laws.push_back({item, *id});
  }
  if (laws.empty()) {
    return fail("--laws: no law given");
  }
  return laws;
}

Result<JointLawParams> load_laws(const fs::path& path) {
  auto config = config::load_control_config_file(path.string());
  if (!config) {
    return std::unexpected(config.error());
  }
  if (config->joints.size() != kJointCount) {
    return fail(path.string() + ": joints: " + std::to_string(config->joints.size()) +
                " entries, the arm has " + std::to_string(kJointCount));
  }
  JointLawParams laws;
  for (std::size_t j = 0; j < laws.size(); ++j) {
    laws[j] = config->joints[j];
  }
  return laws;
}

std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

/// Runs one spec and writes its CSV; returns the summary.
Result<RunSummary> run_and_write(const sim::ArmModel& arm, const JointLawParams& laws,
                                 const RunSpec& spec, const fs::path& csv) {
  auto result = run(arm, laws, spec);
  if (!result) {
    return std::unexpected(result.error());
  }
  std::ofstream file(csv);
  if (!file) {
    return fail("cannot write " + csv.string());
  }
  write_csv(file, result->cycles);
  if (!file) {
    return fail("error while writing " + csv.string());
  }
  return result->summary;
}

sim::JointVector initial_pose_rad(const sim::ArmModel& arm) {
  sim::JointVector q;
  for (int j = 0; j < kJointCount; ++j) {
    q(j) = rad_from_deg(arm.joints[static_cast<std::size_t>(j)].initial_position_deg);
  }
  return q;
}

/// Ziegler-Nichols on the plant itself: Ku and Tu per joint at the scenario's control period,
/// then Kp = 0.6 Ku, Ti = Tu/2, Td = Tu/8 with a derivative filter Td/10 (at least one period)
/// and the PID's conditional-integration anti-windup.
Result<JointLawParams> zn_laws(const sim::ArmModel& arm, JointLawParams laws,
                               const Scenario& scenario, ExperimentContext& context) {
  OscillationTest test;
  test.control_period_s = scenario.control_period_s;
  std::printf("pid_zn: Ziegler-Nichols ultimate-gain experiment on this plant at %g Hz\n",
              1.0 / scenario.control_period_s);
  auto tuning = zn_tuned_laws(arm, laws, test);
  if (!tuning) {
    return std::unexpected(tuning.error());
  }
  std::printf("  joint  Ku [V/deg]  Tu [s]   Kp [V/deg]  Ki [V/(deg s)]  Kd [V s/deg]\n");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const control::PidGains& gains = tuning->laws[i].pid.gains;
    context.zn_ku_v_per_deg[i] = tuning->ku_v_per_deg[i];
    context.zn_tu_s[i] = tuning->tu_s[i];
    std::printf("  %5zu  %10.4f  %6.3f   %10.4f  %14.4f  %12.5f\n", i + 1,
                tuning->ku_v_per_deg[i], tuning->tu_s[i], gains.kp_v_per_deg,
                gains.ki_v_per_deg_s, gains.kd_v_s_per_deg);
  }
  context.has_zn = true;
  std::printf("\n");
  return tuning->laws;
}

/// mrac_dr's nominal model (the control YAML's datasheet estimate) against the plant's own
/// linearisation at the initial pose, which no law reads.
void print_nominal_errors(const sim::ArmModel& arm, const JointLawParams& laws) {
  std::printf(
      "mrac_dr nominal model (control YAML, datasheet estimate) vs the plant linearised "
      "at the initial pose:\n");
  std::printf(
      "  joint  K0 [deg/s^2/V]  K true   error   a0 [1/s]  a true   error   g_s0  g_s true\n");
  for (int j = 0; j < kJointCount; ++j) {
    const control::NominalJointModel& own = laws[static_cast<std::size_t>(j)].mrac_dr.mrac.nominal;
    const sim::LinearisedJointModel truth =
        sim::linearised_joint_model(arm, j, initial_pose_rad(arm));
    std::printf("  %5d  %14.1f  %7.1f  %+5.0f%%  %9.2f  %6.2f  %+5.0f%%  %5.1f  %7.1f\n", j + 1,
                own.gain_deg_s2_per_v, truth.gain_deg_s2_per_v,
                100.0 * (own.gain_deg_s2_per_v / truth.gain_deg_s2_per_v - 1.0), own.damping_per_s,
                truth.damping_per_s, 100.0 * (own.damping_per_s / truth.damping_per_s - 1.0),
                own.gravity_stiffness_per_s2, truth.gravity_stiffness_per_s2);
  }
  std::printf("\n");
}

/// The grouped bar chart: our RMS beside the paper's, per law and joint, both speeds.
void plot_bars(const fs::path& root, const fs::path& json, const fs::path& png) {
  const std::string command = "/usr/bin/python3 " +
                              shell_quoted((root / "tools/plot_rms_bars.py").string()) + " " +
                              shell_quoted(json.string()) + " --out " + shell_quoted(png.string());
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "mrac-experiment: warning: figure %s could not be made\n",
                 png.string().c_str());
  }
}

/// One figure per speed, all laws overlaid; a failure is only a warning.
void plot(const fs::path& root, const fs::path& out_dir, const Scenario& scenario,
          const Speed& speed, const std::vector<fs::path>& csvs) {
  if (csvs.empty()) {
    return;
  }
  const fs::path png = out_dir / (scenario.name + "_" + speed.name + ".png");
  std::string command =
      "/usr/bin/python3 " + shell_quoted((root / "tools/plot_runs.py").string()) + " --title " +
      shell_quoted(scenario.name + ", " + speed.name +
                   " (T = " + std::to_string(static_cast<int>(speed.trajectory_period_s)) + " s)") +
      " --out " + shell_quoted(png.string());
  if (scenario.payload) {  // the payload step, a dashed line in every panel
    command += " --mark-s " + std::to_string(scenario.payload->time_s);
  }
  for (const fs::path& csv : csvs) {
    command += " " + shell_quoted(csv.string());
  }
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "mrac-experiment: warning: figure %s could not be made\n",
                 png.string().c_str());
  }
}

/// What every scenario reads: the repository root, the arm and the laws; the output folder is
/// created. On failure an exit code (2: no root or a bad file, 1: no folder) and the message
/// printed.
struct Inputs {
  fs::path root;
  sim::ArmModel arm;
  JointLawParams laws;
};
std::optional<int> load_inputs(const Options& options, Inputs& inputs) {
  auto root = service::project_root(options.root);
  if (!root) {
    std::fprintf(stderr, "mrac-experiment: %s\n", root.error().message.c_str());
    return service::kExitBadInput;
  }
  auto arm = config::load_arm_model_file(service::resolve(*root, options.robot).string());
  auto laws = load_laws(service::resolve(*root, options.control));
  if (!arm || !laws) {
    std::fprintf(stderr, "mrac-experiment: %s\n",
                 (!arm ? arm.error() : laws.error()).message.c_str());
    return service::kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "mrac-experiment: cannot create %s: %s\n", options.out_dir.c_str(),
                 ec.message().c_str());
    return service::kExitFailure;
  }
  inputs = {*root, *arm, *laws};
  return std::nullopt;
}

/// The adaptation and Monte-Carlo scenarios (adapt_*, montecarlo), which have their own runs and output.
int run_issue13_scenario(const Options& options) {
  Inputs in;
  if (const auto code = load_inputs(options, in)) {
    return *code;
  }
  if (options.scenario == "montecarlo") {
    std::vector<std::string> mc_laws;  // every law unless --laws says otherwise
    if (options.laws != Options{}.laws) {
      auto ids = parse_laws(options.laws);
      if (!ids) {
        std::fprintf(stderr, "mrac-experiment: %s\n", ids.error().message.c_str());
        return service::kExitBadInput;
      }
      for (const ExperimentLaw& law : *ids) {
        mc_laws.push_back(law.name);
      }
    }
    return run_montecarlo({.arm = in.arm,
                           .laws = in.laws,
                           .plants = options.plants,
                           .seed = options.seed,
                           .out_dir = options.out_dir,
                           .root = in.root,
                           .json_path = options.json_path,
                           .figures = !options.no_figures,
                           .threads = options.threads,
                           .diagnose = options.diagnose,
                           .arms = options.arms,
                           .only_laws = mc_laws});
  }
  print_nominal_errors(in.arm, in.laws);
  return run_adaptation_scenario(options.scenario, {.arm = in.arm,
                                                    .laws = in.laws,
                                                    .out_dir = options.out_dir,
                                                    .root = in.root,
                                                    .json_path = options.json_path,
                                                    .figures = !options.no_figures,
                                                    .threads = options.threads});
}

int run_experiment(const Options& options) {
  if (is_adaptation_scenario(options.scenario) || options.scenario == "montecarlo") {
    return run_issue13_scenario(options);
  }
  const auto scenario = find_scenario(options.scenario);
  if (!scenario) {
    std::fprintf(stderr, "mrac-experiment: unknown scenario '%s' (paper, payload, rate1k)\n",
                 options.scenario.c_str());
    return service::kExitBadInput;
  }
  auto law_ids = parse_laws(options.laws);
  if (!law_ids) {
    std::fprintf(stderr, "mrac-experiment: %s\n", law_ids.error().message.c_str());
    return service::kExitBadInput;
  }
  Inputs in;
  if (const auto code = load_inputs(options, in)) {
    return *code;
  }
  if (options.commission) {
    auto commissioned = commission_step(in.arm, in.laws, scenario->control_period_s, stdout);
    if (!commissioned) {
      std::fprintf(stderr, "mrac-experiment: %s\n", commissioned.error().message.c_str());
      return service::kExitFailure;
    }
    in.laws = *commissioned;
  }
  const fs::path out_dir(options.out_dir);
  const fs::path* root = &in.root;
  const sim::ArmModel* arm = &in.arm;
  const JointLawParams* laws = &in.laws;

  ExperimentContext context;
  context.robot = options.robot;
  for (control::LawId id :
       {control::LawId::kPid, control::LawId::kTdeNtsm, control::LawId::kMrac}) {
    context.paper.push_back({.law = std::string(control::law_name(id)),
                             .table2_deg = *paper_rms_deg(id, kSpeeds[0]),
                             .table3_deg = *paper_rms_deg(id, kSpeeds[1])});
  }
  // The ultimate-gain experiment on this plant: pid_zn's gains, and the measurement of mrac_dr's
  // loop from the ultimate gain where the control YAML turns it on.
  bool wants_zn = false;
  for (const ExperimentLaw& law : *law_ids) {
    wants_zn = wants_zn || law.name == kPidZn ||
               (law.id == control::LawId::kMracDr && uses_ultimate_gain(*laws));
  }
  JointLawParams zn = *laws;
  if (wants_zn) {
    auto tuned = zn_laws(*arm, *laws, *scenario, context);
    if (!tuned) {
      std::fprintf(stderr, "mrac-experiment: %s\n", tuned.error().message.c_str());
      return service::kExitFailure;
    }
    zn = *tuned;
    if (uses_ultimate_gain(*laws)) {
      in.laws = with_measured_ultimate_gain(in.laws, context.zn_ku_v_per_deg, context.zn_tu_s);
      print_ultimate_gain_loops(stdout, in.laws);
    }
  }
  for (const ExperimentLaw& law : *law_ids) {
    if (law.id == control::LawId::kMracDr && !options.commission) {
      print_nominal_errors(*arm, *laws);
      break;
    }
  }

  std::vector<RunEntry> runs;
  std::vector<RunEntry> extra_runs;
  for (const Speed& speed : kSpeeds) {
    std::vector<fs::path> csvs;
    for (const ExperimentLaw& law : *law_ids) {
      const fs::path csv = out_dir / (scenario->name + "_" + law.name + "_" + speed.name + ".csv");
      auto summary = run_and_write(*arm, law.name == kPidZn ? zn : *laws,
                                   run_spec(*scenario, law.id, speed), csv);
      if (!summary) {
        std::fprintf(stderr, "mrac-experiment: %s %s: %s\n", law.name.c_str(), speed.name,
                     summary.error().message.c_str());
        return service::kExitFailure;
      }
      runs.push_back({.law = law.name,
                      .speed = speed.name,
                      .period_s = speed.trajectory_period_s,
                      .summary = *summary,
                      .variant = "",
                      .nominal_gain_scale = 1.0,
                      .nominal_damping_scale = 1.0});
      csvs.push_back(csv);
    }
    for (const ExperimentLaw& law : *law_ids) {
      if (law.id != control::LawId::kMracDr) {
        continue;
      }
      for (const NominalVariant& variant : kNominalVariants) {
        const fs::path csv = out_dir / (scenario->name + "_mrac_dr_" + variant_tag(variant) + "_" +
                                        speed.name + ".csv");
        auto summary = run_and_write(*arm, with_nominal_scaled(*laws, variant),
                                     run_spec(*scenario, law.id, speed), csv);
        if (!summary) {
          std::fprintf(stderr, "mrac-experiment: mrac_dr %s %s: %s\n",
                       variant_label(variant).c_str(), speed.name, summary.error().message.c_str());
          return service::kExitFailure;
        }
        extra_runs.push_back({.law = "mrac_dr",
                              .speed = speed.name,
                              .period_s = speed.trajectory_period_s,
                              .summary = *summary,
                              .variant = "nominal " + variant_label(variant),
                              .nominal_gain_scale = variant.gain_scale,
                              .nominal_damping_scale = variant.damping_scale});
      }
    }
    if (!options.no_figures) {
      plot(*root, out_dir, *scenario, speed, csvs);
    }
  }

  print_rms_table(stdout, *scenario, runs, extra_runs);
  const std::string summary = experiment_json(scenario->name, context, runs, extra_runs);
  const fs::path json_path = options.json_path.empty()
                                 ? out_dir / (scenario->name + "_summary.json")
                                 : fs::path(options.json_path);
  std::ofstream json(json_path);
  json << summary;
  json.close();
  if (!json) {
    std::fprintf(stderr, "mrac-experiment: cannot write %s\n", json_path.string().c_str());
    return service::kExitFailure;
  }
  if (!options.no_figures) {
    plot_bars(*root, json_path, out_dir / (scenario->name + "_rms_bars.png"));
  }
  return service::kExitOk;
}

service::Outcome run(service::Main& main) {
  CLI::App& app = main.app;
  Options options;
  app.add_option("--scenario", options.scenario,
                 "paper, payload (+0.5 kg at 20 s), rate1k, adapt_start, adapt_noise, "
                 "adapt_payload or montecarlo")
      ->check(CLI::IsMember(
          {"paper", "payload", "rate1k", "adapt_start", "adapt_noise", "adapt_payload", "montecarlo"}));
  app.add_option("--plants", options.plants, "montecarlo: number of random arms")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", options.seed, "montecarlo: seed of the random arms");
  app.add_option("--threads", options.threads,
                 "adapt_* and montecarlo: worker threads (0 = every core)");
  app.add_flag("--diagnose", options.diagnose,
               "montecarlo: per arm, mrac_dr also with gamma = 0 and from the simulator's "
               "linearised model (a diagnostic: no result row uses it)");
  app.add_option("--arms", options.arms,
                 "montecarlo: run only these arms of the seed's sequence (indices from 0), e.g. "
                 "3,12,14, in place of 0 .. plants - 1")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber)
      ->type_name("INDEX,...");
  app.add_option("--out", options.out_dir, "Folder for the CSV files and figures");
  app.add_option("--json", options.json_path,
                 "Write the RMS summary as JSON here (default: OUT/<scenario>_summary.json)");
  app.add_option("--laws", options.laws, "Comma-separated laws (pid,pid_zn,tde_ntsm,mrac,mrac_dr)")
      ->type_name("LAW,...");
  app.add_option("--robot", options.robot, "Robot file (its arm: section)");
  app.add_option("--control", options.control, "Control-law parameters");
  app.add_option("--root", options.root, "Repository root (default: found from the executable)");
  app.add_flag("--no-figures", options.no_figures, "Skip tools/plot_runs.py");
  app.add_flag("--commission", options.commission,
               "Commission the arm in process first; mrac_dr and mrac use the identified models");
  if (const auto code = main.start()) {
    return *code;
  }
  return run_experiment(options);
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-experiment",
       .about = "mrac-experiment: every control law on the simulated arm, beside the paper",
       .common_options = false,
       .log_file_option = true,
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr},
      argc, argv, run);
}
