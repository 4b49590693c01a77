// Offline, deterministic replay of an ECU candump log (docs/replay.md): every step record
// of the log runs the ECU step again (run_ecu_step, the function EcuTask runs) on the
// frames the ECU received before it, with their recorded receive timestamps, at the
// recorded step time and with the recorded platform inputs; each frame the step produces
// is compared bit for bit (id, length, data) with the frame the ECU sent (the T lines).
// No bus, no clock, no sleep: time is what the log says. Cost: one EcuApp::step per
// step record, O(lines) overall.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "ztrack/ecu_program/ecu_stack.hpp"

namespace ztrack {
namespace ecu_program {

/// What a replay found.
struct ReplayReport {
  bool log_ok{false};             ///< the log was read to its end (false: `error` says why)
  std::string error;              ///< a malformed log or an identity that is not this ECU's
  std::uint64_t lines{0};
  std::uint64_t steps{0};
  std::uint64_t rx_frames{0};
  std::uint64_t tx_compared{0};   ///< recorded T frames compared with the replayed ones
  std::uint64_t mismatches{0};    ///< steps whose produced frames differ from the recorded ones
  std::uint64_t first_mismatch_step{0};  ///< 1-based step index of the first mismatch (0: none)
  std::string first_difference;   ///< "step K (t=... s, line L): recorded ... replayed ..." of the first
  /// True if the log was read completely and every step produced exactly the recorded frames.
  bool identical() const { return log_ok && mismatches == 0 && steps > 0; }
};

/// Replays the log read from `in` into `ecu` (freshly built from the configuration the log
/// was recorded with). identity != 0 is checked against the log's identity record
/// (ecu_log_identity). `out` (may be null) receives the replayed log in the same format:
/// byte-identical to the input when the replay is identical.
ReplayReport replay_ecu_log(std::FILE* in, Ecu& ecu, std::uint32_t identity, std::FILE* out);

}  // namespace ecu_program
}  // namespace ztrack
