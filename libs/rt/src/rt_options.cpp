#include "mrac/rt/rt_options.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <cstring>

namespace mrac::rt {
namespace {

// Touches the stack so that its pages are resident before the loop starts.
void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  unsigned char probe[kChunk];
  std::memset(probe, 0, kChunk);
  asm volatile("" : : "r"(probe) : "memory");  // keep the writes
  if (bytes > kChunk) {
    prefault_stack(bytes - kChunk);
  }
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

std::vector<std::string> apply_rt_options(const RtOptions& options) {
  std::vector<std::string> warnings;
  if (!options.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : options.cpus) {
      if (cpu >= 0 && cpu < CPU_SETSIZE) {
        CPU_SET(static_cast<std::size_t>(cpu), &set);
      }
    }
    if (sched_setaffinity(0, sizeof(set), &set) != 0) {
      warnings.push_back("CPU affinity refused (" + errno_text() + "); running on any CPU");
    }
  }
  if (options.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      warnings.push_back("mlockall refused (" + errno_text() + "); memory may page");
    } else {
      prefault_stack(options.prefault_stack_bytes);
    }
  }
  if (options.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = options.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      warnings.push_back("SCHED_FIFO priority " + std::to_string(options.fifo_priority) +
                         " refused (" + errno_text() + "); running SCHED_OTHER");
    }
  }
  return warnings;
}

std::string describe(const RtOptions& options) {
  std::string cpus;
  for (int cpu : options.cpus) {
    cpus += (cpus.empty() ? "" : ",") + std::to_string(cpu);
  }
  return "cpus=" + (cpus.empty() ? std::string("any") : cpus) +
         " fifo=" + std::to_string(options.fifo_priority) +
         " mlock=" + (options.lock_memory ? "on" : "off");
}

std::string describe_effective() {
  const int policy = sched_getscheduler(0);
  sched_param param{};
  sched_getparam(0, &param);
  std::string text = policy == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(param.sched_priority)
                     : policy == SCHED_RR ? "SCHED_RR " + std::to_string(param.sched_priority)
                                          : std::string("SCHED_OTHER");
  cpu_set_t set;
  CPU_ZERO(&set);
  std::string cpus;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int online = CPU_COUNT(&set);
    for (int cpu = 0; cpu < CPU_SETSIZE && online > 0; ++cpu) {
      if (CPU_ISSET(static_cast<std::size_t>(cpu), &set)) {
        cpus += (cpus.empty() ? "" : ",") + std::to_string(cpu);
      }
    }
  }
  text += ", cpus " + (cpus.empty() ? std::string("?") : cpus);
  // VmLck in /proc/self/status: non-zero once mlockall is in effect.
  std::ifstream status("/proc/self/status");
  std::string line;
  bool locked = false;
  while (std::getline(status, line)) {
    if (line.starts_with("VmLck:")) {
      locked = std::strtol(line.c_str() + 6, nullptr, 10) > 0;
    }
  }
  return text + (locked ? ", memory locked" : ", memory not locked");
}

}  // namespace mrac::rt
