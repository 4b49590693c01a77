// Static description of one CAN message of the ztrack protocol (from hal/dbc/ztrack.dbc).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/can/signal.hpp"

namespace ztrack {
namespace can {

/// Id, length and timing of one message (DBC BO_, GenMsgCycleTime, ZtRxTimeoutMs).
struct MessageSpec {
  const char* name;
  std::uint32_t id;           ///< 11-bit standard identifier
  std::uint8_t len;           ///< data length code (always 8 here)
  std::int64_t period_us;     ///< nominal transmit period
  std::int64_t rx_timeout_us; ///< receiver age limit (0: not received by the ECU)
};

/// One entry of a DBC value table (VAL_): the raw value and its name.
struct ValueName {
  std::int64_t value;
  const char* name;
};

/// A message and its signal table, for table-driven tools (codec, logging).
template <class S>
struct MessageLayout {
  MessageSpec msg;
  const SignalSpec<S>* signals;
  std::size_t n_signals;
};

}  // namespace can
}  // namespace ztrack
