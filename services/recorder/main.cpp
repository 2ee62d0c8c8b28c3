// mrac-record --out DIR: writes every sample of every topic to DIR/<Topic>.csv.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/guarded_main.hpp"
#include "mrac/service/options.hpp"
#include "mrac/service/signals.hpp"
#include "recorder.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"mrac-record: records every topic to one CSV file per topic"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  mrac::recorder::RecorderOptions options;
  std::string out_dir;
  app.add_option("--out", out_dir, "Folder for <Topic>.csv (created)")->required();
  app.add_option("--flush-interval-s", options.flush_interval_s,
                 "Seconds between flushes; a SIGKILL loses at most this much")
      ->check(mrac::service::finite_range(0.01, 1.0));
  app.add_option("--queue-limit", options.queue_limit,
                 "Samples per topic held between two flushes before any is dropped")
      ->check(CLI::Range(1000, 100000000));
  if (const int code =
          mrac::service::parse_cli(app, argc, argv, {{"--flush-interval", "--flush-interval-s"}});
      code >= 0) {
    return code;
  }
  if (const int code = mrac::service::init_logging("mrac-record", common); code >= 0) {
    return code;
  }
  options.out_dir = out_dir;
  mrac::service::install_stop_handlers();
  auto participant = mrac::service::make_participant(common, "mrac-record");
  if (!participant) {
    std::fprintf(stderr, "mrac-record: %s\n", participant.error().message.c_str());
    return 1;
  }
  auto recorder = mrac::recorder::Recorder::create(**participant, options);
  if (!recorder) {
    std::fprintf(stderr, "mrac-record: %s\n", recorder.error().message.c_str());
    return 1;
  }
  return (*recorder)->run();
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::guarded_main("mrac-record", argc, argv, run);
}
