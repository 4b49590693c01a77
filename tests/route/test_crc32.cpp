// Pins CRC-32/ISO-HDLC: the catalogue check value 0xCBF43926, further published values,
// table = bitwise, and the incremental update.
#include "CppUTest/TestHarness.h"

#include <cstdint>
#include <cstring>

#include "ztrack/route/crc32.hpp"

namespace zr = ztrack::route;

namespace {
constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(zr::crc32_iso_hdlc(kCheck, sizeof kCheck) == 0xCBF43926U, "CRC-32/ISO-HDLC check value");
const std::uint8_t* bytes(const char* s) { return reinterpret_cast<const std::uint8_t*>(s); }
}  // namespace

TEST_GROUP(Crc32){};

TEST(Crc32, CheckValue123456789Is0xCBF43926) {
  UNSIGNED_LONGS_EQUAL(0xCBF43926UL, zr::crc32_iso_hdlc(kCheck, sizeof kCheck));
  UNSIGNED_LONGS_EQUAL(0xCBF43926UL, zr::crc32_iso_hdlc_bitwise(kCheck, sizeof kCheck));
  UNSIGNED_LONGS_EQUAL(zr::kCrc32Check, zr::crc32_iso_hdlc(kCheck, sizeof kCheck));
}

TEST(Crc32, PublishedValues) {
  // zlib crc32(): "" -> 0, "a" -> 0xE8B7BE43, the quick brown fox -> 0x414FA339
  UNSIGNED_LONGS_EQUAL(0UL, zr::crc32_iso_hdlc(nullptr, 0));
  UNSIGNED_LONGS_EQUAL(0xE8B7BE43UL, zr::crc32_iso_hdlc(bytes("a"), 1));
  const char* fox = "The quick brown fox jumps over the lazy dog";
  UNSIGNED_LONGS_EQUAL(0x414FA339UL, zr::crc32_iso_hdlc(bytes(fox), std::strlen(fox)));
  const std::uint8_t zeros[32] = {};
  UNSIGNED_LONGS_EQUAL(0x190A55ADUL, zr::crc32_iso_hdlc(zeros, sizeof zeros));
}

TEST(Crc32, TableEqualsBitwiseOnEverySingleByteAndPairs) {
  for (unsigned a = 0; a < 256; ++a) {
    const std::uint8_t one[1] = {static_cast<std::uint8_t>(a)};
    UNSIGNED_LONGS_EQUAL(zr::crc32_iso_hdlc_bitwise(one, 1), zr::crc32_iso_hdlc(one, 1));
    for (unsigned b = 0; b < 256; b += 13) {
      const std::uint8_t two[2] = {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
      UNSIGNED_LONGS_EQUAL(zr::crc32_iso_hdlc_bitwise(two, 2), zr::crc32_iso_hdlc(two, 2));
    }
  }
}

TEST(Crc32, UpdateInPiecesEqualsOneShot) {
  for (std::size_t cut = 0; cut <= sizeof kCheck; ++cut) {
    std::uint32_t r = zr::crc32_update(zr::kCrc32Init, kCheck, cut);
    r = zr::crc32_update(r, kCheck + cut, sizeof kCheck - cut);
    UNSIGNED_LONGS_EQUAL(0xCBF43926UL, r ^ zr::kCrc32XorOut);
  }
}
