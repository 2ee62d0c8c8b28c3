#pragma once
/// Sleeping until a deadline or a stop signal, without polling: for a non-real-time loop (the
/// recorder's flushes, the monitor's redraws) that would otherwise wake every few
/// milliseconds only to look at stop_requested().
#include <chrono>

namespace mrac::service {

/// Blocks SIGINT and SIGTERM in the calling thread and so in every thread it starts later
/// (Fast DDS's): they stay pending until sleep_until_stop_or() takes them. Call it in main,
/// after install_stop_handlers() and before the DDS participant is created.
void block_stop_signals();

/// Sleeps until `deadline` or until a SIGINT/SIGTERM is pending, which becomes
/// request_stop(). Needs block_stop_signals(): a thread started before it (e.g. the --log-file
/// copier of tool logging) may still take a signal; its handler then sets the stop flag and
/// this returns at the deadline, so the stop is only later, never lost.
void sleep_until_stop_or(std::chrono::steady_clock::time_point deadline);

}  // namespace mrac::service
