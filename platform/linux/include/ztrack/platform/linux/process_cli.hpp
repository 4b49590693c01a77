// Signal helpers shared by the Linux processes (ztrack-ecu, ztrack-sim vehicle and sitl):
// the SIGINT/SIGTERM stop flag. Command lines go through ztrack_cli (cli/).
#pragma once

#include <csignal>

namespace ztrack {
namespace platform {

/// Installs handlers for SIGINT and SIGTERM that set the stop flag; false if sigaction failed.
bool install_stop_signals();

/// The flag SIGINT/SIGTERM set after install_stop_signals() (0 until then); for FixedRateLoop::run.
const volatile std::sig_atomic_t* stop_flag();

/// True once SIGINT or SIGTERM arrived (after install_stop_signals()).
bool stop_requested();

}  // namespace platform
}  // namespace ztrack
