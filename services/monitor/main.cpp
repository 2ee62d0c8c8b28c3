// mrac-monitor [--once]: a live terminal view discovered purely through DDS.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "monitor.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/guarded_main.hpp"
#include "mrac/service/options.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/service/tool_log.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"mrac-monitor: every joint, the safety state and the gateway, live"};
  mrac::service::CommonOptions common;
  common.log_level = "warn";  // the screen is the output
  mrac::service::add_common_options(app, common);
  mrac::monitor::MonitorOptions options;
  app.add_flag("--once", options.once, "Wait for discovery, print one snapshot and exit");
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "--once: seconds to wait for every topic at most (5)")
      ->check(mrac::service::finite_range(0.1, 5.0));
  app.add_flag("--json", options.json,
               "One JSON object per snapshot, a line each (with --once: one line)");
  app.add_option("--refresh-hz", options.refresh_hz, "Live redraws per second (4)")
      ->check(mrac::service::finite_range(0.2, 30.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv,
                                                {{"--discovery-timeout", "--discovery-timeout-s"}});
      code >= 0) {
    return code;
  }
  if (const int code = mrac::service::init_tool_logging("mrac-monitor", common); code >= 0) {
    return code;
  }
  mrac::service::install_stop_handlers();
  auto participant = mrac::service::make_participant(common, "mrac-monitor");
  if (!participant) {
    std::fprintf(stderr, "mrac-monitor: %s\n", participant.error().message.c_str());
    return 1;
  }
  auto monitor = mrac::monitor::Monitor::create(**participant, options);
  if (!monitor) {
    std::fprintf(stderr, "mrac-monitor: %s\n", monitor.error().message.c_str());
    return 1;
  }
  return (*monitor)->run(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::guarded_main("mrac-monitor", argc, argv, run);
}
