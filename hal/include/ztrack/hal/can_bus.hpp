// HAL: a CAN bus. One abstract interface; Linux SocketCAN, the in-memory loopback
// and (later) an MCU driver implement it, and the same application code runs above all
// (ArduPilot AP_HAL style: frames carry their receive timestamp, backends report their
// statistics through the interface, housekeeping is one service() call per loop).
// Every backend passes the one contract suite tests/hal/can_bus_contract.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace hal {

/// Controller error state as reported by the bus (ISO 11898 fault confinement).
enum class BusState : std::uint8_t { Ok, ErrorPassive, BusOff, Down };

/// Acceptance filter: a received frame passes if (frame.id & mask) == (id & mask).
struct CanFilter {
  std::uint32_t id{0};
  std::uint32_t mask{0};
};

/// What a backend counted since it was constructed (never reset, not even by a re-open).
/// Every send() call lands in exactly one tx_* counter.
struct BusStatistics {
  std::uint64_t tx_frames{0};       ///< send() == Ok: frames handed to the bus
  std::uint64_t tx_invalid{0};      ///< send() == InvalidArgument: bad id or length (frame never sent)
  std::uint64_t tx_full{0};         ///< send() == CapacityExceeded: transmit queue full
  std::uint64_t tx_failed{0};       ///< send() == NotReady or another error: bus down/off, driver error
  std::uint64_t rx_frames{0};       ///< data frames handed to the caller by poll()
  std::uint64_t rx_dropped{0};      ///< frames lost before poll(): receive-queue overflow / kernel drops
  std::uint64_t rx_filtered{0};     ///< frames the acceptance filters rejected (0 where the kernel filters unseen)
  std::uint64_t error_frames{0};    ///< error frames / controller error reports folded into state()
  std::uint64_t bus_off_events{0};  ///< transitions into BusOff
  std::uint64_t down_events{0};     ///< transitions into Down (interface down, socket lost)
  std::uint64_t reopens{0};         ///< successful re-opens after Down
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  /// Queues one frame for transmission; never blocks. Ok; CapacityExceeded if the queue is
  /// full; NotReady if the bus is BusOff/Down; InvalidArgument for an id above 11 (29) bits
  /// or len > 8. The frame's timestamp_us is ignored.
  virtual Status send(const can::Frame& frame) = 0;
  /// Takes one received data frame if any; never blocks. Returns false when nothing is
  /// pending. out.timestamp_us is the frame's receive time on the HAL clock
  /// (CLOCK_MONOTONIC-like, microseconds; kernel timestamp on SocketCAN), or
  /// can::kNoTimestamp when the backend has no clock. Cost: O(1) per frame.
  virtual bool poll(can::Frame& out) = 0;
  /// Replaces the receive filters (n == 0: receive nothing); at most kMaxFilters
  /// (InvalidArgument otherwise, filters unchanged).
  virtual Status set_filters(const CanFilter* filters, std::size_t n) = 0;
  /// Current bus state (updated from error frames / driver status).
  virtual BusState state() const = 0;
  /// Counters since construction (see BusStatistics); O(1), no side effect.
  virtual BusStatistics statistics() const = 0;
  /// Housekeeping, once per loop at monotonic time now_us: error frames, re-open after
  /// the interface went down and up. Never blocks; a backend with nothing to do does nothing.
  virtual void service(std::int64_t now_us) = 0;
  /// Human-readable reason of the last failure ("" if none), e.g. "recv: Network is down".
  virtual const char* last_error() const = 0;

  static constexpr std::size_t kMaxFilters = 16;
};

}  // namespace hal
}  // namespace ztrack
