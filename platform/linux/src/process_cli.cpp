#include "ztrack/platform/linux/process_cli.hpp"

#include <signal.h>

namespace ztrack {
namespace platform {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }
}  // namespace

bool install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  return sigaction(SIGINT, &sa, nullptr) == 0 && sigaction(SIGTERM, &sa, nullptr) == 0;
}

const volatile std::sig_atomic_t* stop_flag() { return &g_stop; }

bool stop_requested() { return g_stop != 0; }

}  // namespace platform
}  // namespace ztrack
