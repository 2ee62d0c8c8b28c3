// mrac-gateway: the I/O gateway and cycle master (docs/architecture.md, docs/can-protocol.md).
#include <spdlog/spdlog.h>

#include <vector>

#include "bus_master.hpp"
#include "gateway_node.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/can/bus_uri.hpp"
#include "mrac/can/can_bus.hpp"
#include "mrac/common/units.hpp"
#include "mrac/config/drive_config.hpp"
#include "mrac/drive/bus_load.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/rt_cli.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"

namespace {

using namespace mrac;

// The bus from the robot file (or --bus), with an optional candump -L log.
Result<std::unique_ptr<can::CanBus>> open_bus(const std::string& uri, const std::string& log_path) {
  auto bus = can::open_bus(uri);
  if (!bus || log_path.empty()) {
    return bus;
  }
  auto writer = can::BusLogWriter::open(log_path, "can0");
  if (!writer) {
    return std::unexpected(writer.error());
  }
  return std::unique_ptr<can::CanBus>(
      std::make_unique<can::BusLoggingBus>(std::move(*bus), std::move(*writer)));
}

// Warns above 70 % and refuses above 100 % of a physical bus (docs/performance.md).
Result<void> check_bus_load(const drive::BusParams& bus, double rate_hz) {
  if (!bus.bitrate_bps) {
    return {};
  }
  const double load = drive::bus_load(bus.mapping, rate_hz, *bus.bitrate_bps);
  const char* mapping = bus.mapping == drive::Mapping::kDefault ? "default" : "packed";
  if (load > 1.0) {
    return fail("bus load of the " + std::string(mapping) + " mapping at " +
                std::to_string(rate_hz) + " Hz is " + std::to_string(load * 100.0) + " % of " +
                std::to_string(*bus.bitrate_bps) +
                " bit/s: it does not fit (use bus.mapping: packed or a lower --rate)");
  }
  if (load > 0.7) {
    spdlog::warn("bus load of the {} mapping at {} Hz is {:.1f} % of {} bit/s (over 70 %)", mapping,
                 rate_hz, load * 100.0, *bus.bitrate_bps);
  } else {
    spdlog::info("bus load of the {} mapping at {} Hz: {:.1f} %", mapping, rate_hz, load * 100.0);
  }
  return {};
}

service::Outcome run(service::Main& main) {
  CLI::App& app = main.app;
  gateway::GatewayConfig config;
  std::string robot = "deploy/robots/arm4.yaml";
  std::string bus_uri;
  std::string bus_log;
  double bring_up_timeout_s = 10.0;
  app.add_option("--robot", robot, "Robot YAML (drives: and bus: sections)");
  app.add_option("--bus", bus_uri,
                 "Bus URI, overrides bus.uri (caneth:<lport>@<host>:<port> | socketcan:<if>)")
      ->check([](const std::string& uri) {  // a bad --bus is a usage error (exit 2)
        auto parsed = can::parse_bus_uri(uri);
        return parsed ? std::string() : parsed.error().message;
      });
  app.add_option("--rate", config.rate_hz, "Cycle rate, Hz")
      ->check(service::control_rate());
  app.add_flag("--lockstep", config.lockstep,
               "Send the next SYNC as soon as every command arrived");
  app.add_option("--budget", config.budget_fraction, "Command budget, fraction of the period")
      ->check(service::finite_range(0.1, 0.95));
  app.add_option("--max-late-cycles", config.max_late_cycles,
                 "Late commands replaced by the last one")
      ->check(CLI::Range(0, 100));
  app.add_option("--lockstep-timeout-s", config.lockstep_timeout_s)
      ->check(service::finite_range(0.01, 600.0));
  app.add_option("--lockstep-observer", config.lockstep_observer,
                 "Lock-step: cycle 1 also waits for this participant's JointState readers "
                 "(e.g. mrac-record)");
  app.add_option("--safety-timeout-s", config.safety_timeout_s, "No SafetyState this long: stop")
      ->check(service::finite_range(0.01, 60.0));
  app.add_option("--stop-timeout-s", config.stop_timeout_s, "Cat 1: disable drives after this")
      ->check(service::finite_range(0.01, 60.0));
  app.add_option("--max-cycles", config.max_cycles, "Stop after this many cycles (0 = never)");
  app.add_option("--stats-json", config.stats_json, "Write cycle statistics here at exit");
  app.add_option("--bus-log", bus_log, "Write a candump -L log of the bus here");
  app.add_option("--bring-up-timeout-s", bring_up_timeout_s)
      ->check(service::finite_range(0.1, 600.0));
  std::vector<int> standby_joints;
  app.add_option("--standby", standby_joints,
                 "Joints with a standby controller (participant mrac-joint-N-backup), e.g. 1,2,3,4")
      ->delimiter(',')
      ->check(CLI::Range(1, wire::kJointCount));
  if (const auto code = main.start()) {
    return *code;
  }
  for (const int joint : standby_joints) {
    config.standby[static_cast<std::size_t>(joint - 1)] = true;
  }
  const service::ResolvedPaths* paths = &main.paths();  // checked by start()
  const std::string robot_path = service::resolve(paths->root, robot).string();
  auto root = config::ConfigNode::load_file(robot_path);
  if (!root) {
    return service::bad_input(root.error());
  }
  auto drive_config = config::load_drive_config(*root);
  if (!drive_config) {
    return service::bad_input(drive_config.error());
  }
  if (!bus_uri.empty()) {
    drive_config->bus.uri = bus_uri;
  }
  if (auto ok = check_bus_load(drive_config->bus, config.rate_hz); !ok) {
    return service::bad_input(ok.error());  // the robot file's bus at --rate
  }
  config.drive_heartbeat_timeout_s = drive_config->drives.drive_heartbeat_timeout_ms / 1000.0;

  service::install_stop_handlers();
  auto bus = open_bus(drive_config->bus.uri, bus_log);
  if (!bus) {
    return service::failure(bus.error());
  }
  auto participant = service::make_participant(main.common, "mrac-gateway");
  if (!participant) {
    return service::failure(participant.error());
  }
  gateway::BusMaster master(std::move(*bus), drive_config->drives, drive_config->bus.mapping);
  gateway::GatewayNode node(**participant, master, config);
  if (auto ok = node.configure(); !ok) {
    return service::failure(ok.error());
  }
  spdlog::info("bringing up the drives on {}", drive_config->bus.uri);
  if (auto ok = master.bring_up(ns_from_s(bring_up_timeout_s)); !ok) {
    return service::failure("bring-up failed: " + ok.error().message);
  }
  service::apply_and_log_rt_options(main.rt);
  spdlog::info("cycling at {} Hz{} on domain {}", config.rate_hz,
               config.lockstep ? " (lock-step)" : "", main.common.domain_id);
  return node.run();  // service::kExitTimeout after a lock-step timeout
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-gateway",
       .about = "mrac-gateway: CANopen master and cycle master, bridging CAN and DDS",
       .rt_options = true},
      argc, argv, run);
}
