// mrac-experiment: the paper's experiment in one process (issue 3, docs/experiment.md). Every
// law on the simulated arm, RMS beside the paper's Tables 2 and 3, a CSV per run, figures.
//   mrac-experiment [--scenario paper|payload|rate1k] [--out DIR] [--json FILE] [--laws a,b]
//                   [--robot deploy/robots/arm4.yaml] [--control deploy/control/paper.yaml]
//                   [--root R] [--no-figures]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/experiment/run_format.hpp"
#include "mrac/service/guarded_main.hpp"
#include "mrac/service/options.hpp"
#include "mrac/service/paths.hpp"
#include "rms_table.hpp"
#include "scenario.hpp"

namespace {

using namespace mrac;
using namespace mrac::experiment;
namespace fs = std::filesystem;

struct Options {
  std::string scenario = "paper";
  std::string out_dir = "out/experiment";
  std::string json_path;
  std::string laws = "pid,tde_ntsm,mrac,mrac_dr";
  std::string robot = "deploy/robots/arm4.yaml";
  std::string control = "deploy/control/paper.yaml";
  std::string root;
  bool no_figures = false;
};

Result<std::vector<control::LawId>> parse_laws(const std::string& list) {
  std::vector<control::LawId> laws;
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    const auto id = control::parse_law_id(item);
    if (!id) {
      return fail("--laws: unknown law '" + item + "' (pid, tde_ntsm, mrac, mrac_dr)");
    }
    laws.push_back(*id);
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
  for (const fs::path& csv : csvs) {
    command += " " + shell_quoted(csv.string());
  }
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "mrac-experiment: warning: figure %s could not be made\n",
                 png.string().c_str());
  }
}

int run_experiment(const Options& options) {
  const auto scenario = find_scenario(options.scenario);
  if (!scenario) {
    std::fprintf(stderr, "mrac-experiment: unknown scenario '%s' (paper, payload, rate1k)\n",
                 options.scenario.c_str());
    return 2;
  }
  auto law_ids = parse_laws(options.laws);
  auto root = service::project_root(options.root);
  if (!law_ids || !root) {
    std::fprintf(stderr, "mrac-experiment: %s\n",
                 (!law_ids ? law_ids.error() : root.error()).message.c_str());
    return 2;
  }
  auto arm = config::load_arm_model_file(service::resolve(*root, options.robot).string());
  auto laws = load_laws(service::resolve(*root, options.control));
  if (!arm || !laws) {
    std::fprintf(stderr, "mrac-experiment: %s\n",
                 (!arm ? arm.error() : laws.error()).message.c_str());
    return 1;
  }
  const fs::path out_dir(options.out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "mrac-experiment: cannot create %s: %s\n", out_dir.string().c_str(),
                 ec.message().c_str());
    return 1;
  }

  std::vector<RunEntry> runs;
  std::vector<RunEntry> extra_runs;
  for (const Speed& speed : kSpeeds) {
    std::vector<fs::path> csvs;
    for (control::LawId id : *law_ids) {
      const std::string law(control::law_name(id));
      const fs::path csv = out_dir / (scenario->name + "_" + law + "_" + speed.name + ".csv");
      auto summary = run_and_write(*arm, *laws, run_spec(*scenario, id, speed), csv);
      if (!summary) {
        std::fprintf(stderr, "mrac-experiment: %s %s: %s\n", law.c_str(), speed.name,
                     summary.error().message.c_str());
        return 1;
      }
      runs.push_back({.law = law,
                      .speed = speed.name,
                      .period_s = speed.trajectory_period_s,
                      .summary = *summary,
                      .variant = "",
                      .nominal_gain_scale = 1.0,
                      .nominal_damping_scale = 1.0});
      csvs.push_back(csv);
    }
    for (control::LawId id : *law_ids) {
      if (id != control::LawId::kMracDr) {
        continue;
      }
      for (const NominalVariant& variant : kNominalVariants) {
        const fs::path csv = out_dir / (scenario->name + "_mrac_dr_" + variant_tag(variant) + "_" +
                                        speed.name + ".csv");
        auto summary = run_and_write(*arm, with_nominal_scaled(*laws, variant),
                                     run_spec(*scenario, id, speed), csv);
        if (!summary) {
          std::fprintf(stderr, "mrac-experiment: mrac_dr %s %s: %s\n",
                       variant_label(variant).c_str(), speed.name, summary.error().message.c_str());
          return 1;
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
  if (!options.json_path.empty()) {
    std::ofstream json(options.json_path);
    json << experiment_json(scenario->name, runs, extra_runs);
    if (!json) {
      std::fprintf(stderr, "mrac-experiment: cannot write %s\n", options.json_path.c_str());
      return 1;
    }
  }
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"mrac-experiment: every control law on the simulated arm, beside the paper"};
  Options options;
  app.add_option("--scenario", options.scenario, "paper, payload (+0.5 kg at 20 s) or rate1k")
      ->check(CLI::IsMember({"paper", "payload", "rate1k"}));
  app.add_option("--out", options.out_dir, "Folder for the CSV files and figures");
  app.add_option("--json", options.json_path, "Write the RMS summary as JSON here");
  app.add_option("--laws", options.laws, "Comma-separated laws (pid,tde_ntsm,mrac,mrac_dr)");
  app.add_option("--robot", options.robot, "Robot file (its arm: section)");
  app.add_option("--control", options.control, "Control-law parameters");
  app.add_option("--root", options.root, "Repository root (default: found from the executable)");
  app.add_flag("--no-figures", options.no_figures, "Skip tools/plot_runs.py");
  if (const int code = service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  return run_experiment(options);
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::guarded_main("mrac-experiment", argc, argv, run);
}
