#pragma once
/// SIGINT/SIGTERM handling: a flag the main loop polls, and a self-pipe for poll().

namespace mrac::service {

/// Installs handlers for SIGINT and SIGTERM (and ignores SIGPIPE).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived.
bool stop_requested() noexcept;
/// The signal that requested the stop (0 if none).
int stop_signal() noexcept;
/// Asks the process to stop, as a signal would.
void request_stop() noexcept;

}  // namespace mrac::service
