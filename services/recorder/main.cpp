// mrac-record --out DIR: writes every sample of every topic to DIR/<Topic>.csv.
#include <CLI/CLI.hpp>
#include <string>

#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/service/stop_wait.hpp"
#include "recorder.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  CLI::App& app = main.app;
  mrac::recorder::RecorderOptions options;
  std::string out_dir;
  app.add_option("--out", out_dir, "Folder for <Topic>.csv (created)")->required();
  app.add_option("--flush-interval-s", options.flush_interval_s,
                 "Seconds between flushes; a SIGKILL loses at most this much")
      ->check(mrac::service::finite_range(0.01, 1.0));
  app.add_option("--queue-limit", options.queue_limit,
                 "Samples per topic held between two flushes before any is dropped")
      ->check(CLI::Range(1000, 100000000));
  if (const auto code = main.start()) {
    return *code;
  }
  options.out_dir = out_dir;
  mrac::service::install_stop_handlers();
  mrac::service::block_stop_signals();  // run() takes SIGINT/SIGTERM between its flushes
  auto participant = mrac::service::make_participant(main.common, "mrac-record");
  if (!participant) {
    return mrac::service::failure(participant.error());
  }
  auto recorder = mrac::recorder::Recorder::create(**participant, options);
  if (!recorder) {
    return mrac::service::failure(recorder.error());
  }
  return (*recorder)->run();
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-record",
       .about = "mrac-record: records every topic to one CSV file per topic",
       .report = mrac::service::Report::kStderr,
       .aliases = {{"--flush-interval", "--flush-interval-s"}}},
      argc, argv, run);
}
