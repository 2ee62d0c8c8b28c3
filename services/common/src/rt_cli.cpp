#include "mrac/service/rt_cli.hpp"

#include <spdlog/spdlog.h>

namespace mrac::service {

void add_rt_options(CLI::App& app, rt::RtOptions& options) {
  app.add_option("--fifo-priority", options.fifo_priority, "SCHED_FIFO priority (0 = off)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpus", options.cpus, "CPU affinity, e.g. --cpus 1 or --cpus 0,1")
      ->delimiter(',')
      ->check(CLI::Range(0, 1023));
  app.add_flag("--mlock", options.lock_memory, "mlockall with a prefaulted stack");
}

void apply_and_log_rt_options(const rt::RtOptions& options) {
  for (const auto& warning : rt::apply_rt_options(options)) {
    spdlog::warn("real-time option: {}", warning);
  }
  spdlog::info("real-time options asked: {}; in effect: {}", rt::describe(options),
               rt::describe_effective());
}

}  // namespace mrac::service
