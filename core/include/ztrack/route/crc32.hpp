// CRC-32/ISO-HDLC (the CRC-32 of Ethernet, zlib and PNG): reflected polynomial 0x04C11DB7
// (0xEDB88320 reversed), init 0xFFFFFFFF, xor-out 0xFFFFFFFF; check value of "123456789"
// is 0xCBF43926. The integrity check of a route message (docs/protocol.md, "Routes").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ztrack {
namespace route {

namespace detail {
/// One byte of the LSB-first (reflected) CRC-32 register update, polynomial 0xEDB88320.
constexpr std::uint32_t crc32_table_entry(std::uint32_t b) {
  std::uint32_t r = b;
  for (int i = 0; i < 8; ++i) r = (r & 1U) != 0U ? ((r >> 1) ^ 0xEDB88320U) : (r >> 1);
  return r;
}
/// The 256-entry lookup table of crc32_table_entry, built at compile time (1 KiB of flash).
constexpr std::array<std::uint32_t, 256> make_crc32_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::size_t i = 0; i < 256; ++i) t[i] = crc32_table_entry(static_cast<std::uint32_t>(i));
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrc32Table = make_crc32_table();
}  // namespace detail

constexpr std::uint32_t kCrc32Init = 0xFFFFFFFFU;
constexpr std::uint32_t kCrc32XorOut = 0xFFFFFFFFU;
constexpr std::uint32_t kCrc32Check = 0xCBF43926U;  ///< crc32_iso_hdlc("123456789")

/// Continues a CRC-32/ISO-HDLC register over n bytes (no init, no xor-out); one table look-up per byte.
constexpr std::uint32_t crc32_update(std::uint32_t reg, const std::uint8_t* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) reg = detail::kCrc32Table[(reg ^ bytes[i]) & 0xFFU] ^ (reg >> 8);
  return reg;
}

/// CRC-32/ISO-HDLC of n bytes (init 0xFFFFFFFF, reflected poly 0xEDB88320, xor-out 0xFFFFFFFF).
constexpr std::uint32_t crc32_iso_hdlc(const std::uint8_t* bytes, std::size_t n) {
  return crc32_update(kCrc32Init, bytes, n) ^ kCrc32XorOut;
}

/// Bitwise reference implementation of crc32_iso_hdlc (no table), for cross-checking.
constexpr std::uint32_t crc32_iso_hdlc_bitwise(const std::uint8_t* bytes, std::size_t n) {
  std::uint32_t r = kCrc32Init;
  for (std::size_t i = 0; i < n; ++i) {
    r ^= bytes[i];
    for (int k = 0; k < 8; ++k) r = (r & 1U) != 0U ? ((r >> 1) ^ 0xEDB88320U) : (r >> 1);
  }
  return r ^ kCrc32XorOut;
}

}  // namespace route
}  // namespace ztrack
