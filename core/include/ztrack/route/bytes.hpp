// A read-only byte range (pointer + size): what the message authenticator hashes, as a
// gather list, without copying the parts into one buffer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ztrack {
namespace route {

/// Read-only view of size bytes at data (data may be null when size is 0).
struct ConstBytes {
  const std::uint8_t* data{nullptr};
  std::size_t size{0};
};

/// Writes v at p as 2 bytes, little-endian.
constexpr void put_u16_le(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>((v >> 8) & 0xFFU);
}
/// Writes v at p as 4 bytes, little-endian.
constexpr void put_u32_le(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
}
/// Reads 2 little-endian bytes at p.
constexpr std::uint16_t get_u16_le(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
/// Reads 4 little-endian bytes at p.
constexpr std::uint32_t get_u32_le(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
/// Two's-complement reinterpretation of a 16-bit wire value.
constexpr std::int16_t as_i16(std::uint16_t u) {
  return u >= 0x8000U ? static_cast<std::int16_t>(static_cast<std::int32_t>(u) - 0x10000) : static_cast<std::int16_t>(u);
}
/// Two's-complement reinterpretation of a 32-bit wire value.
constexpr std::int32_t as_i32(std::uint32_t u) {
  return u >= 0x80000000U ? static_cast<std::int32_t>(static_cast<std::int64_t>(u) - 0x100000000LL)
                          : static_cast<std::int32_t>(u);
}

}  // namespace route
}  // namespace ztrack
