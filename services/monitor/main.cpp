// mrac-monitor [--once]: a live terminal view discovered purely through DDS.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "monitor.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/service/stop_wait.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  CLI::App& app = main.app;
  mrac::monitor::MonitorOptions options;
  app.add_flag("--once", options.once, "Wait for discovery, print one snapshot and exit");
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "--once: seconds to wait for every topic at most (5)")
      ->check(mrac::service::finite_range(0.1, 5.0));
  app.add_flag("--json", options.json,
               "One JSON object per snapshot, a line each (with --once: one line)");
  app.add_option("--refresh-hz", options.refresh_hz, "Live redraws per second (4)")
      ->check(mrac::service::finite_range(0.2, 30.0));
  if (const auto code = main.start()) {
    return *code;
  }
  mrac::service::install_stop_handlers();
  mrac::service::block_stop_signals();  // run() takes SIGINT/SIGTERM while it sleeps
  auto participant = mrac::service::make_participant(main.common, "mrac-monitor");
  if (!participant) {
    return mrac::service::failure(participant.error());
  }
  auto monitor = mrac::monitor::Monitor::create(**participant, options);
  if (!monitor) {
    return mrac::service::failure(monitor.error());
  }
  return (*monitor)->run(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-monitor",
       .about = "mrac-monitor: every joint, the safety state and the gateway, live",
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr,
       .log_level = "warn",  // the screen is the output
       .aliases = {{"--discovery-timeout", "--discovery-timeout-s"}}},
      argc, argv, run);
}
