// Pins the printf-free formatter the firmware reports with (ztrack_fw/fmt.hpp).
#include <cstdint>
#include <limits>

#include "ztrack_fw/fmt.hpp"

#include "CppUTest/TestHarness.h"

TEST_GROUP(FwFormat){};

TEST(FwFormat, FixedRoundsHalfAwayAndCarries) {
  ztrack_fw::TextBuffer<32> t;
  STRCMP_EQUAL("0.001235", t.fixed(0.0012345, 6).c_str());
  t.clear();
  STRCMP_EQUAL("-2.50", t.fixed(-2.4999999, 2).c_str());
  t.clear();
  STRCMP_EQUAL("10.000", t.fixed(9.99951f, 3).c_str());
  t.clear();
  STRCMP_EQUAL("7", t.fixed(7.4, 0).c_str());
}

TEST(FwFormat, FixedNegativeZeroAndNonFinite) {
  ztrack_fw::TextBuffer<32> t;
  STRCMP_EQUAL("0.000", t.fixed(-0.0001, 3).c_str());
  t.clear();
  STRCMP_EQUAL("nan", t.fixed(std::numeric_limits<float>::quiet_NaN(), 3).c_str());
  t.clear();
  STRCMP_EQUAL("-inf", t.fixed(-std::numeric_limits<double>::infinity(), 3).c_str());
  t.clear();
  STRCMP_EQUAL("inf", t.fixed(std::numeric_limits<float>::infinity(), 1).c_str());
  t.clear();
  STRCMP_EQUAL("-ovf", t.fixed(-5e9, 1).c_str());
  t.clear();
  STRCMP_EQUAL("3999999.5", t.fixed(3999999.5, 1).c_str());
}

TEST(FwFormat, IntegersAndHex) {
  ztrack_fw::TextBuffer<48> t;
  STRCMP_EQUAL("-9223372036854775808", t.i64(std::numeric_limits<std::int64_t>::min()).c_str());
  t.clear();
  STRCMP_EQUAL("18446744073709551615", t.u64(std::numeric_limits<std::uint64_t>::max()).c_str());
  t.clear();
  STRCMP_EQUAL("0x00c0ffee", t.hex32(0xC0FFEEu).c_str());
  t.clear();
  STRCMP_EQUAL("0xee", t.hex32(0xC0FFEEu, 2).c_str());
  t.clear();
  STRCMP_EQUAL("0x00c0ffee", t.hex32(0xC0FFEEu, 12).c_str());  // clamped to 8 digits
  t.clear();
  STRCMP_EQUAL("0xe", t.hex32(0xC0FFEEu, 0).c_str());  // at least one digit
}

TEST(FwFormat, TruncatesAtCapacityAndSaysSo) {
  ztrack_fw::TextBuffer<6> t;
  t.str("abcdefgh");
  STRCMP_EQUAL("abcde", t.c_str());
  CHECK_EQUAL(5u, t.size());
  CHECK(t.truncated());
  t.clear();
  CHECK(!t.truncated());
  CHECK_EQUAL(0u, t.size());
}
