// Command-line and signal helpers shared by the Linux processes (ztrack-ecu,
// ztrack-sim vehicle): whole-string number parsing and the SIGINT/SIGTERM stop flag.
#pragma once

#include <csignal>

namespace ztrack {
namespace platform {

/// Parses all of s as a finite number (strtod); false (out unchanged) for a null or empty string,
/// trailing characters, inf or nan.
bool parse_number(const char* s, double& out);

/// Installs handlers for SIGINT and SIGTERM that set the stop flag; false if sigaction failed.
bool install_stop_signals();

/// The flag SIGINT/SIGTERM set after install_stop_signals() (0 until then); for FixedRateLoop::run.
const volatile std::sig_atomic_t* stop_flag();

/// True once SIGINT or SIGTERM arrived (after install_stop_signals()).
bool stop_requested();

}  // namespace platform
}  // namespace ztrack
