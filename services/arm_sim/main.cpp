// mrac-arm-sim: the reference arm behind four simulated CiA 402 drives on a CAN bus (docs/can-protocol.md).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "arm_sim_node.hpp"
#include "mrac/can/bus_uri.hpp"
#include "mrac/common/logging.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/config/drive_config.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/rt_cli.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"

namespace {

using namespace mrac;

constexpr const char* kProcess = "mrac-arm-sim";

/// Percentages of the FaultyBus on the send side.
struct TxFaultPercents {
  double drop = 0.0;
  double corrupt = 0.0;
  double wrong_dlc = 0.0;
  double unknown_id = 0.0;
  double duplicate = 0.0;
  double delay = 0.0;
  double delay_ms = 5.0;

  bool any() const {
    return drop > 0 || corrupt > 0 || wrong_dlc > 0 || unknown_id > 0 || duplicate > 0 || delay > 0;
  }
};

void add_fault_options(CLI::App& app, arm_sim::FaultInjection& f, TxFaultPercents& tx,
                       std::optional<double>& emcy_at_s, std::optional<double>& stop_after_s,
                       std::optional<double>& tamper_at_s,
                       std::optional<double>& other_master_at_s) {
  const auto percent = service::finite_range(0.0, 100.0);
  app.add_option("--fault-seed", f.seed, "Seed of every injected random fault");
  app.add_option("--drop-tpdo-percent", f.drop_tpdo_percent, "Drop this % of the TPDOs")
      ->check(percent);
  app.add_option("--emcy-at-s", emcy_at_s,
                 "Drive --emcy-node faults at this time (EMCY 0x8210 and Fault, as after a "
                 "malformed RPDO), once it is NMT operational")
      ->check(service::finite_range(0.0, 1e6));
  app.add_option("--emcy-node", f.emcy_node, "Drive (1-4) of --emcy-at-s")
      ->check(CLI::Range(1, wire::kJointCount));
  app.add_option("--tamper-at-s", tamper_at_s,
                 "Another SDO client sets drive --tamper-node's 0x6007 to 0 at this time")
      ->check(service::finite_range(0.0, 1e6));
  app.add_option("--tamper-node", f.tamper_node, "Drive (1-4) of --tamper-at-s")
      ->check(CLI::Range(1, wire::kJointCount));
  app.add_option("--other-master-at-s", other_master_at_s,
                 "Show the gateway an RPDO it did not send (another master) at this time")
      ->check(service::finite_range(0.0, 1e6));
  app.add_option("--stop-after-s", stop_after_s,
                 "The drives fall silent (send nothing) after this time; the physics goes on")
      ->check(service::finite_range(0.0, 1e6));
  app.add_option("--tx-drop-percent", tx.drop, "Drop this % of every frame sent")->check(percent);
  app.add_option("--tx-corrupt-percent", tx.corrupt, "Flip a data bit in this % of the frames")
      ->check(percent);
  app.add_option("--tx-wrong-dlc-percent", tx.wrong_dlc, "Change the DLC of this % of the frames")
      ->check(percent);
  app.add_option("--tx-unknown-id-percent", tx.unknown_id,
                 "Follow this % of the frames with a frame of unknown id (0x7F0)")
      ->check(percent);
  app.add_option("--tx-duplicate-percent", tx.duplicate, "Send this % of the frames twice")
      ->check(percent);
  app.add_option("--tx-delay-percent", tx.delay, "Delay this % of the frames by --tx-delay-ms")
      ->check(percent);
  app.add_option("--tx-delay-ms", tx.delay_ms, "Hold time of a delayed frame, ms")
      ->check(service::finite_range(0.0, 10000.0));
}

std::optional<can::FaultConfig> tx_fault_config(const TxFaultPercents& tx, std::uint64_t seed) {
  if (!tx.any()) {
    return std::nullopt;
  }
  can::FaultConfig config;
  config.seed = seed;
  config.send = {tx.drop / 100.0,       tx.corrupt / 100.0,   tx.wrong_dlc / 100.0,
                 tx.unknown_id / 100.0, tx.duplicate / 100.0, tx.delay / 100.0};
  config.delay = std::chrono::nanoseconds(static_cast<std::int64_t>(tx.delay_ms * 1e6));
  return config;
}

service::Outcome run(service::Main& main) {
  CLI::App& app = main.app;
  std::string root;
  std::string robot = "deploy/robots/arm4.yaml";
  arm_sim::NodeConfig config;
  double rate_hz = 100.0;
  std::string log_file;
  std::string log_level = "info";
  unsigned domain = 0;
  TxFaultPercents tx;
  std::optional<double> emcy_at_s;
  std::optional<double> stop_after_s;
  std::optional<double> tamper_at_s;
  std::optional<double> other_master_at_s;
  app.add_option("--root", root, "Repository root (default: found from the executable)");
  app.add_option("--robot", robot, "Robot YAML: arm:, drives: and bus: sections");
  app.add_option("--bus", config.bus_uri, std::string("CAN bus: ") + std::string(can::kBusUriForms))
      ->check([](const std::string& uri) {
        auto parsed = can::parse_bus_uri(uri);
        return parsed ? std::string() : parsed.error().message;
      });
  app.add_option("--rate", rate_hz, "Control rate, Hz: the physics per SYNC is 1/rate")
      ->check(service::control_rate());
  app.add_option("--max-cycles", config.max_cycles, "Stop after this many SYNC periods (0: never)");
  app.add_option("--timeout-s", config.timeout_s, "Stop after this many seconds (0: never)")
      ->check(service::finite_range(0.0, 1e7));
  double lockstep_backstop_s = 2.0;
  app.add_flag("--lockstep", config.sync.lockstep,
               "Lock-step run: a SYNC gap is the gateway waiting for its cycle; the physics "
               "waits while the master's heartbeat is heard (free-runs once a drive's consumer "
               "times out, or after --lockstep-backstop-s)");
  app.add_option("--lockstep-backstop-s", lockstep_backstop_s,
                 "Lock-step: free-run after this long without SYNC even with the master heard, s")
      ->check(service::finite_range(0.2, 600.0));
  app.add_option("--bus-log", config.bus_log, "Write every frame to this candump -L file");
  app.add_option("--stats-interval-s", config.stats_interval_s,
                 "Log the frame counts this often, s (0: only at exit)")
      ->check(service::finite_range(0.0, 3600.0));
  app.add_option("--log-file", log_file, "Also log to this file");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--domain", domain, "Accepted for uniform launch files; the simulator uses no DDS")
      ->check(CLI::Range(0, 232));
  service::add_rt_options(app, main.rt);
  add_fault_options(app, config.faults, tx, emcy_at_s, stop_after_s, tamper_at_s,
                    other_master_at_s);
  if (const auto code = main.parse()) {
    return *code;
  }
  if (auto ok = setup_logging(kProcess, log_file, log_level); !ok) {
    std::fprintf(stderr, "%s: %s\n", kProcess, ok.error().message.c_str());
    return service::kExitFailure;
  }
  auto project = service::project_root(root);
  if (!project) {
    return service::bad_input(project.error());
  }
  const std::string robot_path = service::resolve(*project, robot).string();
  auto arm = config::load_arm_model_file(robot_path);
  if (!arm) {
    return service::bad_input(arm.error());
  }
  auto yaml = config::ConfigNode::load_file(robot_path);
  if (!yaml) {
    return service::bad_input(yaml.error());
  }
  auto drives = config::load_drive_config(*yaml);
  if (!drives) {
    return service::bad_input(drives.error());
  }
  auto core = arm_sim::make_core_config(*arm, drives->drives, drives->bus.mapping, rate_hz);
  if (!core) {
    return service::bad_input(robot_path + ": " + core.error().message);
  }
  config.core = *core;
  config.sync.sync_timeout_ns =
      static_cast<std::int64_t>(drives->drives.sync_timeout_ms) * 1'000'000;
  config.sync.lockstep_backstop_ns = static_cast<std::int64_t>(lockstep_backstop_s * 1e9);
  if (static_cast<double>(config.sync.sync_timeout_ns) <= 1e9 / rate_hz) {
    return service::bad_input(
        fmt::format("--rate {} Hz: the control period must be shorter than "
                    "drives.sync_timeout_ms ({} ms) in {}",
                    rate_hz, drives->drives.sync_timeout_ms, robot_path));
  }
  config.faults.emcy_at_s = emcy_at_s;
  config.faults.stop_after_s = stop_after_s;
  config.faults.tamper_at_s = tamper_at_s;
  config.faults.other_master_at_s = other_master_at_s;
  config.faults.tx_faults = tx_fault_config(tx, config.faults.seed);

  service::install_stop_handlers();
  arm_sim::ArmSimNode node(std::move(config));
  if (auto ok = node.configure(); !ok) {
    return service::failure(ok.error());
  }
  service::apply_and_log_rt_options(main.rt);
  spdlog::info("robot {}, mapping {}", robot_path,
               drives->bus.mapping == drive::Mapping::kPacked ? "packed" : "default");
  return node.run();
}

}  // namespace

int main(int argc, char** argv) {
  // Its own --root, --log-file, --log-level and --domain: the simulator uses no DDS.
  return mrac::service::run_main(
      {.program = kProcess,
       .about = "mrac-arm-sim: the reference arm behind four simulated CiA 402 drives (nodes 1-4) "
                "on a CAN bus; one SYNC is one control period",
       .common_options = false,
       .logging = mrac::service::Logging::kNone,
       .aliases = {{"--timeout", "--timeout-s"}}},
      argc, argv, run);
}
