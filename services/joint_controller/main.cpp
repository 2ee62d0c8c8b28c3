// mrac-joint: one joint's controller process (docs/architecture.md).
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>

#include "joint_node.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/config/warm_start.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/rt_cli.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  using namespace mrac;
  CLI::App& app = main.app;
  joint::JointNodeConfig config;
  std::string law_name = "mrac";
  std::string control_file = "deploy/control/paper.yaml";
  std::string robot = "deploy/robots/arm4.yaml";
  app.add_option("--joint", config.joint_id, "Joint id, 1-4")
      ->required()
      ->check(CLI::Range(1, wire::kJointCount));
  app.add_option("--law", law_name, "Control law")
      ->check(CLI::IsMember({"mrac", "mrac_dr", "pid", "tde_ntsm"}));
  app.add_option("--rate", config.rate_hz, "Control rate, Hz")->check(service::control_rate());
  app.add_option("--control", control_file, "Controller gains YAML");
  app.add_option("--robot", robot, "Robot YAML (joint limits for setpoint checks)");
  app.add_flag("--lockstep", config.lockstep, "Wait for the exact setpoint of every cycle");
  app.add_option("--lockstep-observer", config.lockstep_observer,
                 "Lock-step: the first command also waits for this participant's JointCommand "
                 "reader (e.g. mrac-record)");
  app.add_option("--max-sample-age-s", config.max_sample_age_s, "Reject samples stamped older")
      ->check(service::finite_range(0.001, 60.0));
  bool backup = false;
  app.add_flag("--backup", backup,
               "Run as the joint's standby controller (participant mrac-joint-N-backup, lower "
               "JointCommand ownership strength): it shadows the primary and takes over when "
               "the primary dies");
  std::string state_dir;
  app.add_option("--state-dir", state_dir,
                 "Save the adapted state to DIR/<participant>.yaml (atomic replace) every "
                 "--save-every-s and at a clean shutdown");
  app.add_option("--save-every-s", config.save_every_s, "Seconds between saves; 0 = at shutdown")
      ->check(service::finite_range(0.0, 3600.0));
  std::string warm_start;
  app.add_option("--warm-start", warm_start,
                 "Start the adaptation from a saved state (a --state-dir file); a missing or "
                 "bad file is an error (the last one given counts)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::string fallback = "error";
  app.add_option("--warm-start-fallback", fallback,
                 "cold: start from the configured gains when the --warm-start file is missing "
                 "or bad (logged as a warning)")
      ->check(CLI::IsMember({"error", "cold"}))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  double sync_s = 0.0;
  app.add_option("--sync-s", sync_s,
                 "Run the law this long after activation before writing the first command (a "
                 "restarted primary shadows its backup, then takes over)")
      ->check(service::finite_range(0.0, 60.0))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  if (const auto code = main.parse()) {
    return *code;
  }
  const std::string process = backup ? service::joint_backup_process_name(config.joint_id)
                                     : service::joint_process_name(config.joint_id);
  config.ownership_strength = backup ? mrac::dds::kBackupStrength : mrac::dds::kPrimaryStrength;
  if (const auto code = main.start(process)) {
    return *code;
  }
  const service::ResolvedPaths* paths = &main.paths();  // checked by start()
  auto arm = config::load_arm_model_file(service::resolve(paths->root, robot).string());
  if (!arm) {
    return service::bad_input(arm.error());
  }
  const auto& limits = arm->joints[static_cast<std::size_t>(config.joint_id - 1)];
  config.min_position_rad = rad_from_deg(limits.min_position_deg);
  config.max_position_rad = rad_from_deg(limits.max_position_deg);
  config.max_setpoint_velocity_rad_s = rad_from_deg(limits.velocity_limit_deg_s);

  auto gains =
      config::load_control_config_file(service::resolve(paths->root, control_file).string());
  if (!gains) {
    return service::bad_input(gains.error());
  }
  auto params = config::joint_params(*gains, config.joint_id);
  if (!params) {
    return service::bad_input(params.error());
  }
  const auto law_id = control::parse_law_id(law_name);
  auto law = control::JointLaw::create(*law_id, *params, 1.0 / config.rate_hz);
  if (!law) {
    return service::bad_input(
        fmt::format("{}: joint {}: {}", control_file, config.joint_id, law.error().message));
  }

  if (!warm_start.empty()) {
    const std::string file = service::resolve(paths->root, warm_start).string();
    auto record = config::load_warm_start_file(file);
    Result<void> ok = record ? config::check_warm_start(*record, config.joint_id, *law, file)
                             : Result<void>(std::unexpected(record.error()));
    if (!ok && fallback != "cold") {
      return service::bad_input("--warm-start: " + ok.error().message);
    }
    if (!ok) {
      spdlog::warn("--warm-start: {}; starting cold (--warm-start-fallback cold)",
                   ok.error().message);
    } else {
      config.warm_start = record->state;
      const auto& g = record->state.gains;
      spdlog::info("warm start from {} (saved {:.1f} s ago): k1 {:.6g}, k2 {:.6g}, phi {:.6g}",
                   file, static_cast<double>(realtime_ns() - record->saved_ns) / 1e9,
                   g.k1_v_per_deg, g.k2_v_s_per_deg, g.phi_v_per_deg);
    }
  }
  config.sync_cycles = static_cast<std::uint64_t>(std::llround(sync_s * config.rate_hz));
  if (!state_dir.empty()) {
    const auto dir = service::resolve(paths->root, state_dir);
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) {
      return service::failure("--state-dir " + dir.string() + ": " + error.message());
    }
    config.state_file = (dir / (process + ".yaml")).string();
  }

  service::install_stop_handlers();
  auto participant = service::make_participant(main.common, process);
  if (!participant) {
    return service::failure(participant.error());
  }
  joint::JointNode node(**participant, config, std::move(*law));
  if (auto ok = node.configure(); !ok) {
    return service::failure(ok.error());
  }
  service::apply_and_log_rt_options(main.rt);
  spdlog::info("joint {} running {} at {} Hz{}{} on domain {}", config.joint_id, law_name,
               config.rate_hz, config.lockstep ? " (lock-step)" : "",
               backup ? " as the standby" : "", main.common.domain_id);
  return node.run();
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-joint",
       .about = "mrac-joint: one joint's controller (MRAC, MRAC-DR, PID or TDE-NTSM)",
       .rt_options = true},
      argc, argv, run);
}
