// mrac-report: RMS tracking errors of a distributed run, from its recording (docs/operations.md).
// Same JSON schema as `mrac-experiment --json`; figures through tools/plot_runs.py.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "mrac/common/text.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/guarded_main.hpp"
#include "mrac/service/options.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/tool_log.hpp"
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

int run(int argc, char** argv) {
  using namespace mrac;
  CLI::App app{"mrac-report: RMS tracking error of a recorded distributed run"};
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
  std::string log_file;
  service::add_log_file_option(app, log_file);
  if (const int code = service::parse_cli(app, argc, argv, {{"--duration", "--duration-s"}});
      code >= 0) {
    return code;
  }
  if (const int code = service::start_tool_log("mrac-report", log_file); code >= 0) {
    return code;
  }
  auto rows = report::load_run(out_dir + "/recording", 1.0 / rate_hz, duration_s);
  if (!rows) {
    std::fprintf(stderr, "mrac-report: %s\n", rows.error().message.c_str());
    return 1;
  }
  const auto summary = report::summarise(*rows, window_start_s);
  const std::string csv = out_dir + "/run.csv";
  if (auto ok = report::write_run_csv(*rows, csv); !ok) {
    std::fprintf(stderr, "mrac-report: %s\n", ok.error().message.c_str());
    return 1;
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
      return 0;
    }
    const std::string command = "/usr/bin/python3 '" + (*project / "tools/plot_runs.py").string() +
                                "' --title 'distributed " + law + " " + speed + "' --out '" +
                                out_dir + "/run.png' '" + csv + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "mrac-report: warning: the figure could not be made (%s)\n",
                   command.c_str());
    }
  }
  return summary.cycles > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::guarded_main("mrac-report", argc, argv, run);
}
