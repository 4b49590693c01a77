// The ECU's candump -L log (ztrack-ecu --candump FILE, docs/replay.md): every frame the
// ECU received (R, with its receive timestamp, in the order it was handed to the step),
// one step record per control step (pseudo interface "ztrack", id 0x002: the step time
// and the platform inputs of ecu_step.hpp), then the frames the step sent (T, stamped
// with the step time). ztrack-replay feeds such a log back into the same step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu_program/ecu_step.hpp"
#include "ztrack/platform/linux/candump_log.hpp"

namespace ztrack {
namespace ecu_program {

/// What a step record holds: the step's inputs, how many frames were received and
/// produced, and which produced frames the bus refused (bit i: frame i, not logged as T).
struct StepRecord {
  StepInputs in{};
  std::uint8_t n_rx{0};
  std::uint8_t n_tx{0};
  std::uint8_t tx_failed_mask{0};
};

/// The 8 data bytes of a step record: [0] bit 0 bus off, bits 1..3 tx_failed_mask;
/// [1] local stop reason; [2..5] overruns (little endian); [6] n_rx; [7] n_tx.
void encode_step_record(const StepRecord& r, std::uint8_t out[8]);
/// Inverse of encode_step_record for the record line's data (len 8); now_us is the line's
/// HAL time. False for a wrong length or a local stop reason other than None/LocalStopRequest/Shutdown.
bool decode_step_record(const std::uint8_t* data, std::uint8_t len, std::int64_t now_us, StepRecord& out);

/// The ECU configuration as it was run, as a 32-bit FNV-1a hash: the configuration file's
/// bytes, then the effective period and tracking-error trip level (after --rate and
/// --error-limit). A replay refuses a log whose identity is not its own.
std::uint32_t ecu_log_identity(const std::string& config_text, const config::EcuProgramConfig& cfg);
/// Reads the file at `path` into `text`; false with a message.
bool read_text_file(const std::string& path, std::string& text, std::string& error);

/// Writes the ECU's log through a CandumpWriter.
class EcuCandumpRecorder {
 public:
  EcuCandumpRecorder(platform::CandumpWriter& w, const char* iface) : w_(w), iface_(iface) {}
  /// The identity record (after CandumpWriter::open).
  void begin(std::uint32_t identity, std::int64_t period_us);
  /// One step: the received frames (R), the step record, the sent frames (T); flushes.
  void step(const StepInputs& in, const can::Frame* rx, std::size_t n_rx, const can::Frame* tx, std::size_t n_tx,
            std::uint8_t tx_failed_mask);

 private:
  platform::CandumpWriter& w_;
  const char* iface_;
};

}  // namespace ecu_program
}  // namespace ztrack
