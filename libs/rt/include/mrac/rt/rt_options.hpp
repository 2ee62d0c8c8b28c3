#pragma once
/// Real-time process options: SCHED_FIFO priority, CPU affinity, mlockall with a prefaulted
/// stack. Where the OS refuses, the option is skipped with a warning, never silently.
#include <cstddef>
#include <string>
#include <vector>

namespace mrac::rt {

struct RtOptions {
  int fifo_priority = 0;         ///< 1-99 for SCHED_FIFO; 0 = leave the scheduler alone
  std::vector<int> cpus;         ///< CPU affinity; empty = any
  bool lock_memory = false;      ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes = 256 * 1024;  ///< touched after mlockall
};

/// Applies the options to the calling thread/process. Returns one warning per option that
/// the OS refused (empty when everything applied).
std::vector<std::string> apply_rt_options(const RtOptions& options);

/// "cpus=0,1 fifo=80 mlock=on" for logs: what was asked.
std::string describe(const RtOptions& options);

/// What is in effect for the calling thread, whoever set it (the launcher sets a child's
/// priority and affinity itself): "SCHED_FIFO 55, cpus 1, memory locked".
std::string describe_effective();

}  // namespace mrac::rt
