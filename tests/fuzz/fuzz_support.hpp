// Shared by the libFuzzer targets of tests/fuzz: a bounded reader of the fuzz input, the
// property check that reports and aborts (libFuzzer then saves the input as a crash), and the
// CAN E2E CRC recomputed independently of core/can (docs/protocol.md, "E2E protection").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ztrack/can/frame.hpp"

/// Checks a property of the code under test; on failure prints the message and aborts.
#define ZT_FUZZ_CHECK(cond, ...)                                         \
  do {                                                                   \
    if (!(cond)) {                                                       \
      std::fprintf(stderr, "PROPERTY VIOLATED %s:%d: ", __FILE__, __LINE__); \
      std::fprintf(stderr, __VA_ARGS__);                                 \
      std::fprintf(stderr, "\n");                                        \
      std::abort();                                                      \
    }                                                                    \
  } while (0)

namespace ztrack_fuzz {

/// Reads little-endian integers off the fuzz input; past the end every read yields 0.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::size_t left() const { return n_; }
  std::uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32); }
  /// A double from 8 raw bytes (any bit pattern: NaN, inf, subnormal).
  double f64() {
    const std::uint64_t b = u64();
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

/// CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xor-out 0xFF, not reflected), bit by bit, over the id
/// low byte, the id high byte and data bytes 1..7 of f.
inline std::uint8_t crc8_j1850(const ztrack::can::Frame& f) {
  std::uint8_t bytes[9];
  bytes[0] = static_cast<std::uint8_t>(f.id & 0xFFU);
  bytes[1] = static_cast<std::uint8_t>((f.id >> 8) & 0xFFU);
  for (int i = 1; i < 8; ++i) bytes[i + 1] = f.data[static_cast<std::size_t>(i)];
  std::uint8_t crc = 0xFF;
  for (std::uint8_t b : bytes) {
    crc = static_cast<std::uint8_t>(crc ^ b);
    for (int k = 0; k < 8; ++k) {
      crc = (crc & 0x80U) ? static_cast<std::uint8_t>((crc << 1) ^ 0x1DU) : static_cast<std::uint8_t>(crc << 1);
    }
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

}  // namespace ztrack_fuzz
