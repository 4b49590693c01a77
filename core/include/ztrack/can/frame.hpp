// A classic CAN data frame as the core sees it (no OS types).
#pragma once

#include <array>
#include <cstdint>

namespace ztrack {
namespace can {

/// Classic CAN frame: 11-bit (or 29-bit if extended) identifier, 0..8 data bytes.
struct Frame {
  std::uint32_t id{0};
  std::uint8_t len{0};
  bool extended{false};
  std::array<std::uint8_t, 8> data{};
};

}  // namespace can
}  // namespace ztrack
