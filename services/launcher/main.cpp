// mrac-launch <launch.yaml> [overrides]: starts every process of the launch file as a direct
// child, supervises and restarts them, and stops them all by PID. See docs/operations.md.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "launcher.hpp"
#include "mrac/common/logging.hpp"
#include "mrac/dds/shm_segments.hpp"
#include "mrac/launch/operator_args.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"

namespace {

using mrac::launcher::LauncherOptions;

// The launcher's codes are the shared ones (mrac/service/exit_codes.hpp).
static_assert(mrac::launcher::kExitOk == mrac::service::kExitOk);
static_assert(mrac::launcher::kExitChildFailed == mrac::service::kExitFailure);
static_assert(mrac::launcher::kExitBadConfig == mrac::service::kExitBadInput);
static_assert(mrac::launcher::kExitTimeout == mrac::service::kExitTimeout);

struct Cli {
  std::string law, trajectory, duration, rate, domain, out, log_level = "info";
  std::string timeout, stop_grace;
  std::string secure, protection;
  std::vector<std::string> sets;
  bool lockstep = false;
  bool dry_run = false;
  bool profiles_only = false;
};

// Collects the overrides and checks the launcher's own numeric options; "" when fine.
std::string collect(const CLI::App& app, const Cli& cli, LauncherOptions& options) {
  const std::pair<const char*, const std::string*> variables[] = {{"--secure", &cli.secure},
                                                                  {"--protection", &cli.protection},
                                                                  {"--law", &cli.law},
                                                                  {"--trajectory", &cli.trajectory},
                                                                  {"--duration-s", &cli.duration},
                                                                  {"--rate", &cli.rate},
                                                                  {"--domain", &cli.domain},
                                                                  {"--out", &cli.out},
                                                                  {"--log-level", &cli.log_level}};
  const char* names[] = {"secure",  "protection", "law", "trajectory", "duration_s",
                         "rate_hz", "domain",     "out", "log_level"};
  for (std::size_t i = 0; i < std::size(variables); ++i) {
    if (app.count(variables[i].first) > 0) {
      options.overrides.push_back({variables[i].first, names[i], *variables[i].second});
    }
  }
  if (cli.lockstep) {
    options.overrides.push_back({"--lockstep", "lockstep", "true"});
  }
  for (const auto& set : cli.sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos) {
      return "--set: '" + set + "' is not NAME=VALUE";
    }
    options.overrides.push_back({"--set", set.substr(0, eq), set.substr(eq + 1)});
  }
  if (app.count("--timeout-s") > 0) {
    auto timeout = mrac::launch::parse_number(cli.timeout);
    if (!timeout || *timeout < 0.0 || *timeout > 86400.0) {
      return "--timeout-s: " + (timeout
                                    ? cli.timeout + " is out of range [0, 86400] s (0: no bound)"
                                    : timeout.error().message);
    }
    options.timeout_s = *timeout;
  }
  if (app.count("--stop-grace-s") > 0) {
    auto grace = mrac::launch::parse_number(cli.stop_grace);
    if (!grace || *grace <= 0.0 || *grace > 60.0) {
      return "--stop-grace-s: " +
             (grace ? cli.stop_grace + " is out of range (0, 60] s" : grace.error().message);
    }
    options.stop_grace_s = *grace;
  }
  return "";
}

/// The statistics topics Fast DDS Monitor shows: latency, throughput, RTPS traffic and losses,
/// heartbeats, acknacks, nackfrags, gaps, data counts, resends, discovery and physical data.
constexpr const char* kStatisticsTopics =
    "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
    "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;"
    "ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
    "RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;DISCOVERY_TOPIC;"
    "PHYSICAL_DATA_TOPIC";

/// Fast DDS segments and ports of dead participants (SIGKILLed children of this or an earlier
/// run) out of /dev/shm; never those of a live process (docs/performance.md).
void remove_dead_shm_segments(const char* when) {
  const auto removed = mrac::dds::remove_dead_shm_segments(mrac::dds::kShmDir, std::chrono::seconds(1));
  if (!removed) {
    spdlog::warn("shared memory {}: {}", when, removed.error().message);
  } else if (removed->segments_removed + removed->ports_removed > 0) {
    spdlog::info("shared memory {}: removed {} segments and {} ports of dead Fast DDS participants "
                 "({} in use)", when, removed->segments_removed, removed->ports_removed,
                 removed->in_use);
  }
}

mrac::service::Outcome run(mrac::service::Main& main) {
  CLI::App& app = main.app;
  LauncherOptions options;
  Cli cli;
  app.add_option("launch_file", options.launch_file, "Launch YAML, e.g. deploy/launch/sim.yaml")
      ->required();
  app.add_option("--law", cli.law, "Control law: mrac, mrac_dr, pid, tde_ntsm")
      ->type_name("{mrac,mrac_dr,pid,tde_ntsm}");
  app.add_option("--trajectory", cli.trajectory, "hold | sine:T=<s>[,A=<deg>]")
      ->type_name("hold|sine:T=S[,A=DEG]");
  app.add_option("--duration-s", cli.duration,
                 "Seconds of trajectory, then the planner holds 1 s and the run ends; 0: until "
                 "stopped (variable duration_s)")
      ->type_name("FLOAT");
  app.add_flag("--lockstep", cli.lockstep, "Lock-step gateway (variable lockstep)");
  app.add_option("--rate", cli.rate, "Control rate in Hz; also the arm simulator's period")
      ->type_name("FLOAT");
  app.add_option("--domain", cli.domain, "DDS domain id [0, 232]")->type_name("UINT");
  app.add_option("--out", cli.out, "Output folder (logs, recording, launch_summary.json)");
  app.add_option("--log-level", cli.log_level, "trace, debug, info, warn, error, off");
  app.add_option("--set", cli.sets, "NAME=VALUE for any variable of the launch file's defaults")
      ->allow_extra_args(false)
      ->type_name("NAME=VALUE");
  app.add_option(
         "--timeout-s", cli.timeout,
         "Wall-clock bound in s (0: none; default 3 x duration_s + 120, none with --duration-s 0)")
      ->type_name("FLOAT");
  app.add_option("--stop-grace-s", cli.stop_grace, "Seconds between SIGTERM and SIGKILL (5)")
      ->type_name("FLOAT");
  app.add_option("--secure", cli.secure,
                 "DDS Security: every DDS process gets its role's identity and permissions from "
                 "this make-pki folder (variable secure; docs/security.md)")
      ->type_name("DIR");
  app.add_option("--protection", cli.protection,
                 "DDS Security rtps_protection_kind: NONE, SIGN, ENCRYPT (variable protection, "
                 "default SIGN)")
      ->type_name("{NONE,SIGN,ENCRYPT}");
  app.add_flag("--no-rt", options.no_rt, "Ignore the CPU affinity and SCHED_FIFO priorities");
  app.add_option("--root", options.root, "Repository root (default: found from the executable)");
  app.add_flag("--dry-run", cli.dry_run, "Print every process's command line and exit");
  app.add_flag("--profiles-only", cli.profiles_only,
               "With --host: write the host's generated DDS profiles to <out>/dds and exit "
               "(for the systemd units)");
  app.add_option("--host", options.host,
                 "Run this host's share of a deployment file (its `hosts`); without it, a "
                 "deployment file only prints what to run where");
  bool statistics = false;
  app.add_flag("--statistics", statistics,
               "Fast DDS statistics DataWriters in every child (for Fast DDS Monitor)");
  std::string footer = "Launch variables checked by mrac-launch:";
  for (const auto& line : mrac::launch::known_variables()) {
    footer += "\n  " + line;
  }
  app.footer(footer +
             "\nExit codes: 0 ok, 1 a process failed, 2 bad arguments or launch file, "
             "3 wall-clock bound reached.\n");
  if (const auto code = main.parse()) {
    return *code;
  }
  if (const std::string error = collect(app, cli, options); !error.empty()) {
    return mrac::service::bad_input(error);
  }
  options.argv = main.argv();
  auto launcher = mrac::launcher::Launcher::configure(options);
  if (!launcher) {
    return mrac::service::bad_input(launcher.error());
  }
  if (!(*launcher)->hosts_plan().empty()) {
    std::fputs((*launcher)->hosts_plan().c_str(), stdout);
    return mrac::launcher::kExitBadConfig;
  }
  if (cli.profiles_only) {
    if (options.host.empty()) {
      return mrac::service::bad_input("--profiles-only needs --host");
    }
    if (auto ok = (*launcher)->write_generated(); !ok) {
      return mrac::service::failure(ok.error());
    }
    std::printf("DDS profiles of host %s written to %s/dds\n", options.host.c_str(),
                (*launcher)->out_dir().c_str());
    return mrac::launcher::kExitOk;
  }
  if (cli.dry_run) {
    (*launcher)->print_plan(stdout);
    return mrac::launcher::kExitOk;
  }
  if (auto ok = (*launcher)->check_executables(); !ok) {
    return mrac::service::bad_input(ok.error());
  }
  const std::string log_file = (*launcher)->out_dir() + "/logs/launch.log";
  if (auto ok = mrac::setup_logging("mrac-launch", log_file, cli.log_level); !ok) {
    return mrac::service::failure(ok.error());
  }
  if (statistics) {
    // Fast DDS enables these statistics DataWriters in every participant created with this
    // variable set; the children inherit it (docs/operations.md, Fast DDS Monitor).
    setenv("FASTDDS_STATISTICS", kStatisticsTopics, 1);
  }
  mrac::service::install_stop_handlers();
  remove_dead_shm_segments("before the run");
  const int code = (*launcher)->run();
  remove_dead_shm_segments("after the run");  // children SIGKILLed after --stop-grace-s
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-launch",
       .about = "mrac-launch: starts the processes of a launch file as direct children",
       .common_options = false,
       .logging = mrac::service::Logging::kNone,
       .report = mrac::service::Report::kStderr,
       .aliases = {{"--duration", "--duration-s"},
                   {"--timeout", "--timeout-s"},
                   {"--stop-grace", "--stop-grace-s"}}},
      argc, argv, run);
}
