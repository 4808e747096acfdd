#include "studies/cli/stop_signals.hpp"

#include <csignal>
#include <cstdlib>

#include "studies/cli/commands.hpp"

namespace hmco::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signals{0};

extern "C" void on_signal(int) {
  if (g_signals.fetch_add(1) >= 1) std::_Exit(kExitInterrupted);  // async-signal-safe
  g_stop.store(true);
}

}  // namespace

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::atomic<bool>& stop_flag() { return g_stop; }

}  // namespace hmco::cli
