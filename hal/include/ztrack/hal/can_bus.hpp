// HAL: a CAN bus. One abstract interface; Linux SocketCAN, the in-memory loopback
// and (later) an MCU driver implement it, and the same application code runs above all.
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

class CanBus {
 public:
  virtual ~CanBus() = default;
  /// Queues one frame for transmission; never blocks (Status::CapacityExceeded if the queue is full).
  virtual Status send(const can::Frame& frame) = 0;
  /// Takes one received frame if any; never blocks. Returns false when nothing is pending.
  virtual bool poll(can::Frame& out) = 0;
  /// Replaces the receive filters (n == 0: receive nothing); at most kMaxFilters.
  virtual Status set_filters(const CanFilter* filters, std::size_t n) = 0;
  /// Current bus state (updated from error frames / driver status).
  virtual BusState state() const = 0;

  static constexpr std::size_t kMaxFilters = 16;
};

}  // namespace hal
}  // namespace ztrack
