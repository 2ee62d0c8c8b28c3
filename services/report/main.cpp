// mrac-report: RMS tracking errors of a distributed run, from its recording (docs/operations.md).
// Same JSON schema as `mrac-experiment --json`; figures through tools/plot_runs.py.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "mrac/common/text.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/run_main.hpp"
#include "run_table.hpp"

namespace {

std::string json_array(const std::array<double, mrac::report::kJoints>& v) {
  std::string out = "[";
  for (std::size_t j = 0; j < v.size(); ++j) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6f", v[j]);
    out += (j ? ", " : "") + std::string(buf);
  }
  return out + "]";
}

mrac::service::Outcome run(mrac::service::Main& main) {
  using namespace mrac;
  CLI::App& app = main.app;
  std::string out_dir;
  std::string root;
  double rate_hz = 100.0;
  double duration_s = 40.0;
  double window_start_s = 2.0;
  double trajectory_period_s = 20.0;
  std::string law = "mrac";
  std::string speed = "slow";
  std::string scenario = "distributed";
  std::string json_path;
  bool figures = false;
  app.add_option("out", out_dir, "The run's output folder (holds recording/)")->required();
  app.add_option("--root", root, "Repository root (for tools/plot_runs.py)");
  app.add_option("--rate", rate_hz, "Control rate of the run, Hz")->check(service::control_rate());
  app.add_option("--duration-s", duration_s, "Trajectory seconds to evaluate")
      ->check(service::finite_range(0.1, 100000.0));
  app.add_option("--window-start-s", window_start_s, "RMS over t > this")
      ->check(service::finite_range(0.0, 100000.0));
  app.add_option("--period-s", trajectory_period_s, "The sinusoid's period T (label)")
      ->check(service::finite_range(0.01, 10000.0));
  app.add_option("--law", law, "Law label")
      ->check(CLI::IsMember({"pid", "tde_ntsm", "mrac", "mrac_dr"}));
  app.add_option("--speed", speed, "Speed label")->check(CLI::IsMember({"slow", "fast"}));
  app.add_option("--scenario", scenario, "Scenario label")->type_name("SCENARIO");
  app.add_option("--json", json_path, "Write the experiment JSON schema here");
  app.add_flag("--figures", figures, "Write <out>/run.png with tools/plot_runs.py");
  if (const auto code = main.start()) {
    return *code;
  }
  auto rows = report::load_run(out_dir + "/recording", 1.0 / rate_hz, duration_s);
  if (!rows) {
    return service::failure(rows.error());  // the run's data, not a configuration
  }
  const auto summary = report::summarise(*rows, window_start_s);
  const std::string csv = out_dir + "/run.csv";
  if (auto ok = report::write_run_csv(*rows, csv); !ok) {
    return service::failure(ok.error());
  }
  std::printf("%-9s %-5s cycles %zu (incomplete %zu)  rms_deg %s  rms_full_deg %s  max|u| %s\n",
              law.c_str(), speed.c_str(), summary.cycles, summary.incomplete_cycles,
              json_array(summary.rms_deg).c_str(), json_array(summary.rms_full_deg).c_str(),
              json_array(summary.max_abs_u_v).c_str());
  if (!json_path.empty()) {
    std::ofstream json(json_path);
    json << "{\"scenario\": " << json_string(scenario)
         << ", \"runs\": [{\"law\": " << json_string(law) << ", \"speed\": " << json_string(speed)
         << ", \"period_s\": " << number_text(trajectory_period_s, 6)
         << ", \"rms_deg\": " << json_array(summary.rms_deg)
         << ", \"rms_full_deg\": " << json_array(summary.rms_full_deg)
         << ", \"max_abs_u_v\": " << json_array(summary.max_abs_u_v)
         << ", \"cycles\": " << summary.cycles
         << ", \"incomplete_cycles\": " << summary.incomplete_cycles << "}], \"extra_runs\": []}\n";
  }
  if (figures) {
    auto project = service::project_root(root);
    if (!project) {
      std::fprintf(stderr, "mrac-report: warning: no figures: %s\n",
                   project.error().message.c_str());
      return service::kExitOk;
    }
    const std::string command = "/usr/bin/python3 '" + (*project / "tools/plot_runs.py").string() +
                                "' --title 'distributed " + law + " " + speed + "' --out '" +
                                out_dir + "/run.png' '" + csv + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "mrac-report: warning: the figure could not be made (%s)\n",
                   command.c_str());
    }
  }
  return summary.cycles > 0 ? service::kExitOk : service::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-report",
       .about = "mrac-report: RMS tracking error of a recorded distributed run",
       .common_options = false,
       .log_file_option = true,
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr,
       .aliases = {{"--duration", "--duration-s"}}},
      argc, argv, run);
}
