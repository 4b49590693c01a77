// Pins CRC-8/SAE-J1850: the catalogue check value and the AUTOSAR CRC library's
// published SAE-J1850 examples, table vs bitwise, and the frame E2E coverage.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/can/crc8.hpp"
#include "ztrack/can/messages.hpp"

namespace zc = ztrack::can;

namespace {
constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(zc::crc8_j1850(kCheck, sizeof kCheck) == 0x4B, "CRC-8/SAE-J1850 check value");
}  // namespace

TEST_GROUP(Crc8){};

TEST(Crc8, CheckValue123456789Is0x4B) {
  CHECK_EQUAL(0x4B, zc::crc8_j1850(kCheck, sizeof kCheck));
  CHECK_EQUAL(0x4B, zc::crc8_j1850_bitwise(kCheck, sizeof kCheck));
}

TEST(Crc8, AutosarSaeJ1850Examples) {
  struct Case {
    std::uint8_t data[9];
    std::size_t n;
    std::uint8_t crc;
  };
  const Case cases[] = {
      {{0x00, 0x00, 0x00, 0x00}, 4, 0x59},
      {{0xF2, 0x01, 0x83}, 3, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 4, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 4, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 9, 0xCB},
      {{0x92, 0x6B, 0x55}, 3, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 4, 0x74},
  };
  for (const Case& c : cases) {
    CHECK_EQUAL(c.crc, zc::crc8_j1850(c.data, c.n));
    CHECK_EQUAL(c.crc, zc::crc8_j1850_bitwise(c.data, c.n));
  }
}

TEST(Crc8, TableEqualsBitwiseOnEverySingleByteAndPairs) {
  for (unsigned a = 0; a < 256; ++a) {
    const std::uint8_t one[1] = {static_cast<std::uint8_t>(a)};
    CHECK_EQUAL(zc::crc8_j1850_bitwise(one, 1), zc::crc8_j1850(one, 1));
    for (unsigned b = 0; b < 256; b += 17) {
      const std::uint8_t two[2] = {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
      CHECK_EQUAL(zc::crc8_j1850_bitwise(two, 2), zc::crc8_j1850(two, 2));
    }
  }
}

TEST(Crc8, FrameCrcCoversIdLowHighAndBytes1To7) {
  zc::Frame f{};
  f.id = 0x120;
  f.len = 8;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i);
  const std::uint8_t ref_bytes[9] = {0x20, 0x01, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77};
  CHECK_EQUAL(zc::crc8_j1850_bitwise(ref_bytes, 9), zc::frame_crc(f));
  // Byte 0 is not covered (it holds the CRC).
  const std::uint8_t before = zc::frame_crc(f);
  f.data[0] = 0xA5;
  CHECK_EQUAL(before, zc::frame_crc(f));
  // Every covered bit changes the CRC (single-bit errors are always detected).
  for (std::size_t byte = 1; byte < 8; ++byte) {
    for (unsigned bit = 0; bit < 8; ++bit) {
      zc::Frame g = f;
      g.data[byte] = static_cast<std::uint8_t>(g.data[byte] ^ (1U << bit));
      CHECK(zc::frame_crc(g) != before);
    }
  }
  zc::Frame h = f;
  h.id = 0x121;  // the same payload under another id must not verify
  CHECK(zc::frame_crc(h) != before);
  h.id = 0x220;  // nor under an id differing only in the high byte
  CHECK(zc::frame_crc(h) != before);
}

TEST(Crc8, SealWritesCounterAndCrcThatVerify) {
  zc::Frame f = zc::blank_frame(zc::gen::VehicleState<double>::kMsg);
  f.data[1] = 0xF0;  // high nibble belongs to a signal and must survive
  zc::seal(f, 0x1B);  // counter is taken mod 16
  CHECK_EQUAL(0x0B, zc::alive_counter(f));
  CHECK_EQUAL(0xFB, f.data[1]);
  CHECK(zc::crc_ok(f));
  f.data[5] = static_cast<std::uint8_t>(f.data[5] ^ 0x01);
  CHECK_FALSE(zc::crc_ok(f));
  CHECK_EQUAL(0, zc::next_counter(15));
  CHECK_EQUAL(8, zc::next_counter(7));
  // Resealing replaces every bit of the old counter (a stale low bit must not survive).
  f.data[1] = 0xF1;
  zc::seal(f, 0x0A);
  CHECK_EQUAL(0x0A, zc::alive_counter(f));
  CHECK_EQUAL(0xFA, f.data[1]);
}

// Any length (0..64 bytes, run-time data and length): table == bitwise, the empty message's CRC is
// init ^ xor-out = 0x00, and the register continued over a split equals the CRC of the whole.
TEST(Crc8, AnyLengthTableEqualsBitwiseAndSplitsChain) {
  std::uint8_t buf[64];
  std::uint32_t x = 0x12345678U;
  for (std::uint8_t& b : buf) {
    x = x * 1664525U + 1013904223U;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  volatile std::size_t zero = 0;
  CHECK_EQUAL(0x00, zc::crc8_j1850(buf, zero));
  for (std::size_t n = zero; n <= sizeof buf; ++n) {
    const std::uint8_t whole = zc::crc8_j1850(buf, n);
    CHECK_EQUAL(zc::crc8_j1850_bitwise(buf, n), whole);
    const std::size_t k = n / 3;
    const std::uint8_t reg = zc::crc8_j1850_update(zc::crc8_j1850_update(zc::kCrc8J1850Init, buf, k), buf + k, n - k);
    CHECK_EQUAL(whole, static_cast<std::uint8_t>(reg ^ zc::kCrc8J1850XorOut));
  }
}
