// mrac-zn-tune: Ziegler–Nichols' closed-loop method on the simulated arm (docs/experiment.md). For each
// joint it finds the ultimate gain Ku and period Tu of a proportional loop, then prints the
// PID gains Kp = 0.6·Ku, Ti = Tu/2, Td = Tu/8 beside the paper's Table 1.
#include <cstdio>

#include "mrac/config/arm_config.hpp"
#include "mrac/control/pid.hpp"
#include "mrac/experiment/zn_tuning.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/run_main.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  using namespace mrac;
  CLI::App& app = main.app;
  std::string robot = "deploy/robots/arm4.yaml";
  std::string root;
  experiment::OscillationTest test;
  double rate_hz = 100.0;
  app.add_option("--robot", robot, "Robot file (its arm: section)");
  app.add_option("--root", root, "Repository root (default: found from the executable)");
  app.add_option("--rate", rate_hz, "Control rate, Hz")->check(service::control_rate());
  app.add_option("--step-deg", test.step_deg, "Setpoint step, deg")
      ->check(service::finite_range(0.01, 30.0));
  if (const auto code = main.start()) {
    return *code;
  }
  test.control_period_s = 1.0 / rate_hz;
  auto project = service::project_root(root);
  if (!project) {
    return service::bad_input(project.error());
  }
  auto model = config::load_arm_model_file(service::resolve(*project, robot).string());
  if (!model) {
    return service::bad_input(model.error());
  }
  constexpr double kPaperKp[4] = {0.552, 0.17, 0.15, 0.122};
  constexpr double kPaperKd[4] = {0.006, 0.004, 0.0039, 0.0015};
  std::printf("Ziegler-Nichols (closed loop) on the simulated arm at %.0f Hz, step %.2f deg\n",
              rate_hz, test.step_deg);
  std::printf(
      "joint   Ku [V/deg]  Tu [s]   Kp [V/deg]  Ki [V/(deg s)]  Kd [V s/deg]   paper Kp, Ki, Kd\n");
  int failures = 0;
  for (int j = 0; j < 4; ++j) {
    const auto ult = experiment::find_ultimate_gain(*model, j, test);
    if (!ult.found) {
      std::printf("%5d   no sustained oscillation found in the gain range\n", j + 1);
      ++failures;
      continue;
    }
    const auto g = control::ziegler_nichols(ult.ku_v_per_deg, ult.tu_s);
    std::printf("%5d   %10.4f  %6.3f   %10.4f  %14.4f  %12.5f   %.3f, 0, %.4f\n", j + 1,
                ult.ku_v_per_deg, ult.tu_s, g.kp_v_per_deg, g.ki_v_per_deg_s, g.kd_v_s_per_deg,
                kPaperKp[j], kPaperKd[j]);
  }
  return failures == 0 ? service::kExitOk : service::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-zn-tune",
       .about = "mrac-zn-tune: Ziegler-Nichols ultimate-gain experiment on the simulated arm",
       .common_options = false,
       .log_file_option = true,
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr},
      argc, argv, run);
}
