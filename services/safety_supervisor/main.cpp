// mrac-supervisor: the safety supervisor (docs/safety.md).
#include <spdlog/spdlog.h>

#include <cmath>
#include <vector>

#include "mrac/common/units.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/rt_cli.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"
#include "supervisor_node.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  using namespace mrac;
  CLI::App& app = main.app;
  std::string robot = "deploy/robots/arm4.yaml";
  double rate_hz = 100.0;
  double following_error_deg = 5.0;
  double silence_ms = 0.0;
  double saturation_s = 2.0;
  double stop_timeout_s = 3.0;
  bool no_auto_run = false;
  bool lockstep = false;
  double lockstep_backstop_s = 2.0;
  app.add_option("--robot", robot, "Robot YAML (joint limits)");
  app.add_option("--rate", rate_hz, "Control rate of the system, Hz")
      ->check(service::control_rate());
  app.add_option("--following-error-deg", following_error_deg, "Following error limit, deg")
      ->check(service::finite_range(0.01, 90.0));
  app.add_option("--silence-ms", silence_ms,
                 "A loop writer silent this long is dead (default max(10 periods, 50 ms))")
      ->check(service::finite_range(1.0, 10000.0));
  app.add_option("--saturation-s", saturation_s, "Longest allowed command saturation, s")
      ->check(service::finite_range(0.01, 60.0));
  app.add_option("--stop-timeout-s", stop_timeout_s, "STOPPING -> STOPPED at the latest, s")
      ->check(service::finite_range(0.1, 60.0));
  app.add_flag("--no-auto-run", no_auto_run, "Stay READY until a reset command");
  app.add_flag("--lockstep", lockstep,
               "Lock-step run: silence counts the gateway's cycles (--silence-ms in periods), "
               "with the wall-clock backstop --lockstep-backstop-s");
  app.add_option("--lockstep-backstop-s", lockstep_backstop_s,
                 "Lock-step: a writer the cycle waits for, quiet this long, is dead, s")
      ->check(service::finite_range(0.2, 600.0));
  std::vector<int> standby_joints;
  app.add_option("--standby", standby_joints,
                 "Joints with a standby controller (participant mrac-joint-N-backup), e.g. 1,2,3,4")
      ->delimiter(',')
      ->check(CLI::Range(1, wire::kJointCount));
  if (const auto code = main.start()) {
    return *code;
  }
  const service::ResolvedPaths* paths = &main.paths();  // checked by start()
  auto arm = config::load_arm_model_file(service::resolve(paths->root, robot).string());
  if (!arm) {
    return service::bad_input(arm.error());
  }
  supervisor::NodeConfig config;
  config.rate_hz = rate_hz;
  config.control_rate_hz = rate_hz;
  for (const int joint : standby_joints) {
    config.standby[static_cast<std::size_t>(joint - 1)] = true;
  }
  for (std::size_t i = 0; i < safety::kJointCount; ++i) {
    const auto& j = arm->joints[i];
    config.safety.limits[i] = {rad_from_deg(j.min_position_deg), rad_from_deg(j.max_position_deg),
                               rad_from_deg(j.velocity_limit_deg_s)};
  }
  config.safety.max_following_error_rad = rad_from_deg(following_error_deg);
  const double default_silence_ms = std::max(10.0 * 1000.0 / rate_hz, 50.0);
  const double chosen_silence_ms = silence_ms > 0 ? silence_ms : default_silence_ms;
  config.safety.silence_timeout_ns = static_cast<std::int64_t>(chosen_silence_ms * 1e6);
  config.safety.lockstep = lockstep;
  config.safety.silence_cycles = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::lround(chosen_silence_ms * rate_hz / 1000.0)));
  config.safety.lockstep_backstop_ns = static_cast<std::int64_t>(lockstep_backstop_s * 1e9);
  config.safety.saturation_timeout_ns = static_cast<std::int64_t>(saturation_s * 1e9);
  config.safety.stop_timeout_ns = static_cast<std::int64_t>(stop_timeout_s * 1e9);
  config.safety.auto_run = !no_auto_run;

  service::install_stop_handlers();
  auto participant = service::make_participant(main.common, "mrac-supervisor");
  if (!participant) {
    return service::failure(participant.error());
  }
  supervisor::SupervisorNode node(**participant, config);
  if (auto ok = node.configure(); !ok) {
    return service::failure(ok.error());
  }
  service::apply_and_log_rt_options(main.rt);
  if (lockstep) {
    spdlog::info(
        "supervising at {} Hz on domain {} (lock-step: silence after {} cycles, or {} s "
        "waited for)",
        rate_hz, main.common.domain_id, config.safety.silence_cycles, lockstep_backstop_s);
  } else {
    spdlog::info("supervising at {} Hz on domain {}", rate_hz, main.common.domain_id);
  }
  return node.run();
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-supervisor",
       .about = "mrac-supervisor: watches every process and limit, publishes SafetyState",
       .rt_options = true},
      argc, argv, run);
}
