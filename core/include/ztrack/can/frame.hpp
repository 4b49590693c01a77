// A classic CAN data frame as the core sees it (no OS types).
#pragma once

#include <array>
#include <cstdint>

namespace ztrack {
namespace can {

/// Receive timestamp of a frame that was not received (built locally, or a backend without a clock).
constexpr std::int64_t kNoTimestamp = -1;

/// Classic CAN frame: 11-bit (or 29-bit if extended) identifier, 0..8 data bytes, and the
/// time the backend received it (HAL clock, microseconds; kNoTimestamp if it was not received).
struct Frame {
  std::uint32_t id{0};
  std::uint8_t len{0};
  bool extended{false};
  std::array<std::uint8_t, 8> data{};
  std::int64_t timestamp_us{kNoTimestamp};  ///< set by hal::CanBus::poll (kernel timestamp on SocketCAN)
};

}  // namespace can
}  // namespace ztrack
