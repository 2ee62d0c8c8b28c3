#include "mrac/service/signals.hpp"

#include <atomic>
#include <csignal>

namespace mrac::service {
namespace {

std::atomic<int> g_stop_signal{0};

void on_signal(int signal_number) { g_stop_signal.store(signal_number); }

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() noexcept { return g_stop_signal.load() != 0; }
int stop_signal() noexcept { return g_stop_signal.load(); }
void request_stop() noexcept { g_stop_signal.store(SIGTERM); }

}  // namespace mrac::service
