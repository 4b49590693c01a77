// CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xor-out 0xFF, no reflection): the E2E
// checksum of every ztrack CAN frame (AUTOSAR E2E profile 1 style).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"

namespace ztrack {
namespace can {

namespace detail {
/// One byte of the MSB-first CRC-8 register update with polynomial 0x1D (CRC-8/SAE-J1850).
constexpr std::uint8_t crc8_j1850_table_entry(std::uint8_t b) {
  std::uint8_t r = b;
  for (int i = 0; i < 8; ++i) {
    r = static_cast<std::uint8_t>((r & 0x80U) != 0U ? ((r << 1) ^ 0x1DU) : (r << 1));
  }
  return r;
}
/// The 256-entry lookup table of crc8_j1850_table_entry, built at compile time.
constexpr std::array<std::uint8_t, 256> make_crc8_j1850_table() {
  std::array<std::uint8_t, 256> t{};
  for (std::size_t i = 0; i < 256; ++i) t[i] = crc8_j1850_table_entry(static_cast<std::uint8_t>(i));
  return t;
}
constexpr std::array<std::uint8_t, 256> kCrc8J1850Table = make_crc8_j1850_table();
}  // namespace detail

constexpr std::uint8_t kCrc8J1850Init = 0xFF;
constexpr std::uint8_t kCrc8J1850XorOut = 0xFF;

/// Continues a CRC-8/SAE-J1850 register over n bytes (no init, no xor-out; protocol E2E CRC, docs/protocol.md).
constexpr std::uint8_t crc8_j1850_update(std::uint8_t reg, const std::uint8_t* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) reg = detail::kCrc8J1850Table[static_cast<std::uint8_t>(reg ^ bytes[i])];
  return reg;
}

/// CRC-8/SAE-J1850 of n bytes: init 0xFF, poly 0x1D, xor-out 0xFF; check value of "123456789" is 0x4B.
constexpr std::uint8_t crc8_j1850(const std::uint8_t* bytes, std::size_t n) {
  return static_cast<std::uint8_t>(crc8_j1850_update(kCrc8J1850Init, bytes, n) ^ kCrc8J1850XorOut);
}

/// Bitwise reference implementation of crc8_j1850 (no table), for cross-checking.
constexpr std::uint8_t crc8_j1850_bitwise(const std::uint8_t* bytes, std::size_t n) {
  std::uint8_t r = kCrc8J1850Init;
  for (std::size_t i = 0; i < n; ++i) {
    r = static_cast<std::uint8_t>(r ^ bytes[i]);
    for (int k = 0; k < 8; ++k) {
      r = static_cast<std::uint8_t>((r & 0x80U) != 0U ? ((r << 1) ^ 0x1DU) : (r << 1));
    }
  }
  return static_cast<std::uint8_t>(r ^ kCrc8J1850XorOut);
}

/// E2E CRC of a ztrack frame: CRC-8/SAE-J1850 over id low byte, id high byte, data[1..7] (docs/protocol.md).
constexpr std::uint8_t frame_crc(std::uint32_t id, const std::array<std::uint8_t, 8>& data) {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(id & 0xFFU),
                                    static_cast<std::uint8_t>((id >> 8) & 0xFFU)};
  std::uint8_t r = crc8_j1850_update(kCrc8J1850Init, id_bytes, 2);
  r = crc8_j1850_update(r, data.data() + 1, 7);
  return static_cast<std::uint8_t>(r ^ kCrc8J1850XorOut);
}

/// E2E CRC of a ztrack frame, computed from the frame's id and data (byte 0 is not covered).
constexpr std::uint8_t frame_crc(const Frame& f) { return frame_crc(f.id, f.data); }

}  // namespace can
}  // namespace ztrack
