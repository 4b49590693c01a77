// Edge cases of the CAN codec (can/signal.hpp), the receive checks (can/rx_check.hpp), the receive
// table's (re)configuration (can/rx_table.hpp) and the vehicle node's refusals
// (vehicle/vehicle_node.hpp): every field that makes a spec invalid,
// saturation of encode_raw/encode on both sides, the floor(x + 1/2) rounding at a tie on the
// range ends, non-finite counts of a finite input, the 64-bit paths (63-bit signals, ranges
// beyond int32), the length bounds and extended ids of the checker, the saturated counter of
// wrong counters, the counter-continuity window at exactly the timeout, and the vehicle node's
// configuration and decode refusals, the saturation at a raw_min that S rounds beyond, a float
// maximum of 2^31 kept off the int32 path. Expected values are derived by hand in the comments.
#include "scalar_testing.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_check.hpp"
#include "ztrack/can/rx_table.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"

#include "CppUTest/TestHarness.h"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
namespace zv = ztrack::vehicle;
using ztrack::Fixed;
using ztrack::Status;
using Bytes = std::array<std::uint8_t, 8>;

namespace {

/// Encodes phys with spec s into a payload pre-filled with 0xA5 and checks the status and raw.
template <class S>
void expect_encode(const zc::SignalSpec<S>& s, S phys, std::int64_t raw, Status st) {
  Bytes d{};
  d.fill(0xA5);
  CHECK(zc::encode(s, phys, d) == st);
  CHECK(zc::get_raw(s, d) == raw);
}

/// Payload-preserving check: d unchanged from the 0x5A fill.
void check_untouched(const Bytes& d) {
  for (std::uint8_t b : d) CHECK_EQUAL(0x5A, b);
}

constexpr std::int64_t kP2_62 = std::int64_t{1} << 62;

}  // namespace

// ------------------------------------------------------------------------------------------
// Signal codec
// ------------------------------------------------------------------------------------------

TEST_GROUP(SignalEdges){};

// Each condition of spec_valid alone makes the spec invalid, and every codec entry point then
// refuses it (InvalidArgument, value 0, payload untouched); the boundary cases stay valid.
TEST(SignalEdges, EachInvalidSpecFieldIsRefusedByEveryEntryPoint) {
  using Sp = zc::SignalSpec<double>;
  const Sp base{"B", 8, 8, false, 1.0, 0.0, 0.0, 255.0, 0, 255, 0};
  CHECK_TRUE(zc::spec_valid(base));
  Sp bad[9] = {base, base, base, base, base, base, base, base, base};
  bad[0].length = 0;                       // no bits
  bad[1].start_bit = 0;
  bad[1].length = 64;                      // fits the word but beyond the 63-bit limit
  bad[2].start_bit = 57;                   // bits 57..64: one past the word
  bad[3].raw_min = 10;
  bad[3].raw_max = 9;                      // empty range
  bad[4].raw_min = 1;                      // safe_raw 0 below raw_min
  bad[5].safe_raw = 256;                   // safe_raw above raw_max
  bad[6].factor = 0.0;
  bad[7].factor = -1.0;
  bad[8].factor = std::nan("");            // NaN factor: not > 0
  for (const Sp& s : bad) {
    CHECK_FALSE(zc::spec_valid(s));
    Bytes d{};
    d.fill(0x5A);
    CHECK(zc::encode(s, 3.0, d) == Status::InvalidArgument);
    CHECK(zc::encode(s, std::nan(""), d) == Status::InvalidArgument);
    CHECK(zc::encode_raw(s, 3, d) == Status::InvalidArgument);
    check_untouched(d);
    const auto r = zc::decode_raw(s, d);
    CHECK(r.status == Status::InvalidArgument);
    CHECK(r.value == 0);
    const auto p = zc::decode(s, d);
    CHECK(p.status == Status::InvalidArgument);
    DOUBLES_EQUAL(0.0, p.value, 0.0);
  }
  // Boundaries that stay valid: 1 bit, 63 bits, a signal ending exactly at bit 63, a one-value
  // range with safe_raw on it.
  Sp ok = base;
  ok.length = 1;
  ok.raw_max = 1;
  CHECK_TRUE(zc::spec_valid(ok));
  ok = base;
  ok.start_bit = 56;  // bits 56..63
  CHECK_TRUE(zc::spec_valid(ok));
  ok = base;
  ok.start_bit = 1;
  ok.length = 63;  // bits 1..63
  CHECK_TRUE(zc::spec_valid(ok));
  ok = base;
  ok.raw_min = 7;
  ok.raw_max = 7;
  ok.safe_raw = 7;
  CHECK_TRUE(zc::spec_valid(ok));
}

// bit_mask: 0 -> no bits, 1 -> 1, 63 -> 2^63 - 1, 64 (and beyond) -> all 64 bits.
TEST(SignalEdges, BitMaskAtTheWordEnds) {
  volatile std::uint8_t n0 = 0, n1 = 1, n63 = 63, n64 = 64, n70 = 70;  // not folded
  CHECK(zc::bit_mask(n0) == 0U);
  CHECK(zc::bit_mask(n1) == 1U);
  CHECK(zc::bit_mask(n63) == 0x7FFFFFFFFFFFFFFFULL);
  CHECK(zc::bit_mask(n64) == 0xFFFFFFFFFFFFFFFFULL);
  CHECK(zc::bit_mask(n70) == 0xFFFFFFFFFFFFFFFFULL);
}

// encode_raw saturates below raw_min and above raw_max (OutOfRange), writes in-range ends as they
// are (Ok), and touches only the signal's 4 bits (bits 4..7 of byte 2).
TEST(SignalEdges, EncodeRawSaturatesOnBothSides) {
  const zc::SignalSpec<double> s{"S4", 20, 4, true, 1.0, 0.0, -5.0, 5.0, -5, 5, 0};
  const struct {
    std::int64_t in, raw;
    Status st;
  } cases[] = {{-6, -5, Status::OutOfRange}, {std::numeric_limits<std::int64_t>::min(), -5, Status::OutOfRange},
               {-5, -5, Status::Ok},         {0, 0, Status::Ok},
               {5, 5, Status::Ok},           {6, 5, Status::OutOfRange},
               {std::numeric_limits<std::int64_t>::max(), 5, Status::OutOfRange}};
  for (const auto& c : cases) {
    Bytes d{};
    d.fill(0x5A);
    CHECK(zc::encode_raw(s, c.in, d) == c.st);
    CHECK(zc::get_raw(s, d) == c.raw);
    CHECK_EQUAL(0x0A, d[2] & 0x0F);  // low nibble of byte 2 kept
    CHECK_EQUAL(0x5A, d[1]);
    CHECK_EQUAL(0x5A, d[3]);
  }
}

// decode_raw/decode flag raw values below raw_min and above raw_max of a 4-bit signed signal
// whose bit patterns reach -8..7, and still return the unclamped raw / physical value.
TEST(SignalEdges, DecodeFlagsRawBelowAndAboveRange) {
  const zc::SignalSpec<double> s{"S4", 20, 4, true, 0.5, 1.0, -1.5, 3.5, -5, 5, 0};
  const struct {
    std::int64_t raw;
    Status st;
  } cases[] = {{-8, Status::OutOfRange}, {-6, Status::OutOfRange}, {-5, Status::Ok},
               {5, Status::Ok},          {6, Status::OutOfRange},  {7, Status::OutOfRange}};
  for (const auto& c : cases) {
    Bytes d{};
    zc::put_raw(s, c.raw, d);
    const auto r = zc::decode_raw(s, d);
    CHECK(r.value == c.raw);
    CHECK(r.status == c.st);
    const auto p = zc::decode(s, d);
    CHECK(p.status == c.st);
    DOUBLES_EQUAL(static_cast<double>(c.raw) * 0.5 + 1.0, p.value, 0.0);
  }
}

// Rounding is floor(x + 1/2): ties go up (2.5 -> 3, -2.5 -> -2), a negative non-integer rounds
// to nearest (-2.7 -> -3, -2.2 -> -2); a tie exactly half a count beyond max/min is still Ok
// (saturated to the end), anything beyond it is OutOfRange.
template <class S>
static void rounding_ties_at_the_ends() {
  const zc::SignalSpec<S> s{"R", 8, 8, true, S(1), S(0), S(-100), S(100), -100, 100, 0};
  expect_encode(s, S(2.5), 3, Status::Ok);
  expect_encode(s, S(-2.5), -2, Status::Ok);
  expect_encode(s, S(-2.7), -3, Status::Ok);
  expect_encode(s, S(-2.2), -2, Status::Ok);
  expect_encode(s, S(100.5), 100, Status::Ok);     // floor(101) = 101 > raw_max: clamped
  expect_encode(s, S(100.75), 100, Status::OutOfRange);
  expect_encode(s, S(-100.5), -100, Status::Ok);   // floor(-100) = raw_min
  expect_encode(s, S(-100.75), -100, Status::OutOfRange);
  // Unsigned 8 bits [0, 255]: the same at 255.5 (floor 256 > 255) and -0.5 (floor 0).
  const zc::SignalSpec<S> u{"U", 0, 8, false, S(1), S(0), S(0), S(255), 0, 255, 0};
  expect_encode(u, S(255.5), 255, Status::Ok);
  expect_encode(u, S(255.625), 255, Status::OutOfRange);
  expect_encode(u, S(-0.5), 0, Status::Ok);
  expect_encode(u, S(-0.625), 0, Status::OutOfRange);
  expect_encode(u, S(254.5), 255, Status::Ok);
  expect_encode(u, S(0.4375), 0, Status::Ok);
}
TEST(SignalEdges, RoundingTiesAtTheEndsDouble) { rounding_ties_at_the_ends<double>(); }
TEST(SignalEdges, RoundingTiesAtTheEndsFloat) { rounding_ties_at_the_ends<float>(); }
TEST(SignalEdges, RoundingTiesAtTheEndsFixed) {
  rounding_ties_at_the_ends<Fixed>();
  CHECK(ztrack::m::arith_status<Fixed>() == Status::Ok);  // every value representable
}

// A finite input whose count (phys - offset) / factor is not finite (overflow) saturates by
// its sign: +inf -> raw_max, -inf -> raw_min, both OutOfRange (not the safe raw value).
TEST(SignalEdges, OverflowingCountSaturatesBySignDouble) {
  // factor 1e-10: 1e300 / 1e-10 = 1e310 > DBL_MAX.
  const zc::SignalSpec<double> s{"O", 0, 16, true, 1e-10, 0.0, -3.2768e-6, 3.2767e-6, -32768, 32767, 7};
  expect_encode(s, 1e300, 32767, Status::OutOfRange);
  expect_encode(s, -1e300, -32768, Status::OutOfRange);
  // The offset subtraction overflows: 1.5e308 - (-1.5e308) = +inf.
  const zc::SignalSpec<double> o{"O2", 0, 16, true, 1.0, -1.5e308, -1.5e308, -1.5e308 + 1.0, 0, 100, 7};
  expect_encode(o, 1.5e308, 100, Status::OutOfRange);
  // A genuinely non-finite input is the safe raw value instead.
  expect_encode(s, std::numeric_limits<double>::infinity(), 7, Status::NotFinite);
  expect_encode(s, -std::numeric_limits<double>::infinity(), 7, Status::NotFinite);
  expect_encode(s, std::nan(""), 7, Status::NotFinite);
}
// Float: 1e30 / 1e-10 = 1e40 > FLT_MAX.
TEST(SignalEdges, OverflowingCountSaturatesBySignFloat) {
  const zc::SignalSpec<float> s{"O", 4, 16, true, 1e-10f, 0.0f, -3.2768e-6f, 3.2767e-6f, -32768, 32767, -3};
  expect_encode(s, 1e30f, 32767, Status::OutOfRange);
  expect_encode(s, -1e30f, -32768, Status::OutOfRange);
  expect_encode(s, std::numeric_limits<float>::infinity(), -3, Status::NotFinite);
  expect_encode(s, -std::numeric_limits<float>::infinity(), -3, Status::NotFinite);
  expect_encode(s, std::numeric_limits<float>::quiet_NaN(), -3, Status::NotFinite);
}
// Fixed (factor 0.001 = 1/1000: counts = v * 1000): 3e6 * 1000 saturates to +inf (kOverflow),
// -3e6 to -inf; +-inf inputs are NotFinite and write the safe raw value.
TEST(SignalEdges, OverflowingCountSaturatesBySignFixed) {
  const zc::SignalSpec<Fixed> s{"O", 8, 16, true, Fixed(0.001), Fixed(0), Fixed(-32.768), Fixed(32.767),
                                -32768, 32767, 5};
  ztrack::m::clear_arith_status<Fixed>();
  expect_encode(s, Fixed(3000000), 32767, Status::OutOfRange);
  CHECK(ztrack::m::arith_status<Fixed>() != Status::Ok);  // the saturation was reported
  ztrack::m::clear_arith_status<Fixed>();
  expect_encode(s, Fixed(-3000000), -32768, Status::OutOfRange);
  expect_encode(s, Fixed::inf(), 5, Status::NotFinite);
  expect_encode(s, -Fixed::inf(), 5, Status::NotFinite);
  ztrack::m::clear_arith_status<Fixed>();
}

// Ranges beyond int32 take the 64-bit rounding path: r >= S(raw_max) -> raw_max, r <= S(raw_min)
// -> raw_min, otherwise trunc(r); a 32-bit unsigned signal [0, 2^32 - 1] (double).
TEST(SignalEdges, WideRangeEncodeClampsInScalarDouble) {
  const zc::SignalSpec<double> u{"U32", 16, 32, false, 1.0, 0.0, 0.0, 4294967295.0, 0, 4294967295LL, 9};
  CHECK_FALSE(zc::raw_fits_int32(u));
  expect_encode(u, 4294967295.0, 4294967295LL, Status::Ok);
  expect_encode(u, 4294967295.5, 4294967295LL, Status::Ok);       // tie beyond max: clamped
  expect_encode(u, 4294967296.0, 4294967295LL, Status::OutOfRange);
  expect_encode(u, 4294967294.4, 4294967294LL, Status::Ok);
  expect_encode(u, 3000000000.5, 3000000001LL, Status::Ok);       // tie up, beyond int32
  expect_encode(u, 0.0, 0, Status::Ok);
  expect_encode(u, -0.5, 0, Status::Ok);
  expect_encode(u, 1.0, 1, Status::Ok);
  expect_encode(u, -0.75, 0, Status::OutOfRange);
  expect_encode(u, std::nan(""), 9, Status::NotFinite);
}
// Float on a 40-bit signed signal: S(raw_max) = 2^39 (rounded up from 2^39 - 1), and 2^39 is
// within half a count of it in float, so it clamps to raw_max; -2^39 is raw_min; 3 * 2^30 exact.
TEST(SignalEdges, WideRangeEncodeClampsInScalarFloat) {
  constexpr std::int64_t kMax = (std::int64_t{1} << 39) - 1;
  const zc::SignalSpec<float> w{"W40", 4, 40, true, 1.0f, 0.0f, -549755813888.0f, 549755813888.0f,
                                -kMax - 1, kMax, 0};
  expect_encode(w, 549755813888.0f, kMax, Status::Ok);
  expect_encode(w, 1.1e12f, kMax, Status::OutOfRange);
  expect_encode(w, -549755813888.0f, -kMax - 1, Status::Ok);
  expect_encode(w, -1.1e12f, -kMax - 1, Status::OutOfRange);
  expect_encode(w, 3221225472.0f, 3221225472LL, Status::Ok);
  expect_encode(w, -3221225472.0f, -3221225472LL, Status::Ok);
}
// Fixed (range about +-2^31): raw_min = -2147483647 leaves the int32 path; -2147483647 and
// -2147483647.4 clamp to raw_min, 1000.4 to raw_max 1000, -5.4 truncates to -5.
TEST(SignalEdges, WideRangeEncodeClampsInScalarFixed) {
  const zc::SignalSpec<Fixed> w{"WF", 0, 32, true, Fixed(1), Fixed(0), Fixed(-2147483647), Fixed(1000),
                                -2147483647LL, 1000, 0};
  CHECK_FALSE(zc::raw_fits_int32(w));
  ztrack::m::clear_arith_status<Fixed>();
  expect_encode(w, Fixed(-2147483647), -2147483647LL, Status::Ok);
  expect_encode(w, Fixed(-2147483647.4), -2147483647LL, Status::Ok);
  expect_encode(w, Fixed(-2147483646.6), -2147483647LL, Status::Ok);
  expect_encode(w, Fixed(-5.4), -5, Status::Ok);
  expect_encode(w, Fixed(999.6), 1000, Status::Ok);
  expect_encode(w, Fixed(1000.4), 1000, Status::Ok);
  expect_encode(w, Fixed(1000.75), 1000, Status::OutOfRange);
  CHECK(ztrack::m::arith_status<Fixed>() == Status::Ok);
}

// decode of a signal whose range fits int32 but whose bits hold a raw value beyond +-2147483647
// converts through int64 (same value): -2^31 and 2^32 - 1, OutOfRange, raw * 0.5 + 1 exact.
TEST(SignalEdges, DecodeRawBeyondInt32OfAnInt32Range) {
  const zc::SignalSpec<double> s{"S32", 8, 32, true, 0.5, 1.0, -1073741822.0, 1073741823.5,
                                 -2147483646LL, 2147483645LL, 0};
  CHECK_TRUE(zc::raw_fits_int32(s));
  const std::int64_t raws[] = {-2147483648LL, -2147483647LL, 2147483647LL};
  for (std::int64_t r : raws) {
    Bytes d{};
    zc::put_raw(s, r, d);
    const auto p = zc::decode(s, d);
    CHECK(p.status == Status::OutOfRange);
    DOUBLES_EQUAL(static_cast<double>(r) * 0.5 + 1.0, p.value, 0.0);
  }
  const zc::SignalSpec<double> u{"U32", 0, 32, false, 0.5, 1.0, 1.0, 1073741823.5, 0, 2147483645LL, 0};
  Bytes d{};
  d.fill(0xFF);
  const auto p = zc::decode(u, d);
  CHECK(p.status == Status::OutOfRange);
  DOUBLES_EQUAL(4294967295.0 * 0.5 + 1.0, p.value, 0.0);
  CHECK(zc::decode_raw(u, d).value == 4294967295LL);
}

// A float signal whose raw_max is 2147483646 leaves the int32 rounding path (raw_fits_int32:
// raw_max < 2147483646 is false; survivor signal.hpp:102:48 `<` -> `<=` keeps it there), and it
// must: floats in [2^30, 2^31) are 128 apart, so S(raw_max) = float(2147483646) = 2^31 (2 away,
// 2^31 - 128 is 126 away). The DBC max as float, 2^31, gives x = 2^31, not above S(raw_max) + 1/2
// = 2^31 (the 0.5 is lost): in range, and y = x + 1/2 = 2^31, which int32 cannot hold (on the
// int32 path trunc_to<int32_t>(2^31) is undefined; x86 gives INT32_MIN, clamped to raw_min 0).
// The 64-bit path: r = floor(2^31) = 2^31 >= S(raw_max) -> raw_max, Ok. The next float down,
// 2^31 - 128 = 2147483520, is exact on either path; the next float up, 2^31 + 256, is above
// S(raw_max) + 1/2: raw_max, OutOfRange.
TEST(SignalEdges, FloatMaxAtTwoToThe31EncodesRawMaxOnThe64BitPath) {
  const zc::SignalSpec<float> u{"U32F", 0, 32, false, 1.0f, 0.0f, 0.0f, 2147483648.0f, 0, 2147483646LL, 0};
  CHECK_TRUE(zc::spec_valid(u));
  CHECK_FALSE(zc::raw_fits_int32(u));
  CHECK(static_cast<float>(u.raw_max) == 2147483648.0f);  // S(raw_max) = 2^31
  expect_encode(u, 2147483648.0f, 2147483646LL, Status::Ok);
  expect_encode(u, 2147483520.0f, 2147483520LL, Status::Ok);
  expect_encode(u, 2147483904.0f, 2147483646LL, Status::OutOfRange);
}

// raw_max = 2147483600 fits int32 (raw_fits_int32 is true), but float(2147483600) = 2^31 (floats
// in [2^30, 2^31) are 128 apart: 2^31 - 128 = 2147483520 is 80 away, 2^31 is 48 away). The DBC
// max as float, 2^31, is then in range, and y = 2^31 + 1/2 = 2^31 would be converted to int32:
// undefined (UBSan: float-cast-overflow; x86 gives INT32_MIN, clamped to raw_min 0, status Ok).
// encode() takes the 64-bit path when y is not below 2^31: raw_max, Ok. 2147483520 stays on the
// int32 path and is exact. A bug found through mutation survivor signal.hpp:102:48 (2026-12-17), fixed in signal.hpp.
TEST(SignalEdges, FloatMaxRoundedToTwoToThe31IsNotConvertedThroughInt32) {
  const zc::SignalSpec<float> u{"U32F", 0, 32, false, 1.0f, 0.0f, 0.0f, 2147483648.0f, 0, 2147483600LL, 0};
  CHECK_TRUE(zc::spec_valid(u));
  CHECK_TRUE(zc::raw_fits_int32(u));
  CHECK(static_cast<float>(u.raw_max) == 2147483648.0f);
  expect_encode(u, 2147483648.0f, 2147483600LL, Status::Ok);
  expect_encode(u, 2147483520.0f, 2147483520LL, Status::Ok);
  expect_encode(u, 2147483904.0f, 2147483600LL, Status::OutOfRange);
  expect_encode(u, 0.0f, 0, Status::Ok);
}

// 63-bit signals: signed at bit 0 (raw -2^62 .. 2^62 - 1) and unsigned at bit 1 (0 .. 2^63 - 1,
// bit 0 belongs to another signal): placement, sign extension, the ends, NaN -> safe raw.
TEST(SignalEdges, SixtyThreeBitSignalsAtTheirExtremes) {
  const zc::SignalSpec<double> s{"S63", 0, 63, true, 1.0, 0.0, -4.611686018427387904e18, 4.611686018427387904e18,
                                 -kP2_62, kP2_62 - 1, -7};
  CHECK_TRUE(zc::spec_valid(s));
  Bytes d{};
  d[7] = 0x80;  // bit 63: outside the signal
  zc::put_raw(s, -kP2_62, d);
  // -2^62 in 63 bits: bit 62 set, bits 0..61 clear.
  for (int i = 0; i < 7; ++i) CHECK_EQUAL(0x00, d[static_cast<std::size_t>(i)]);
  CHECK_EQUAL(0xC0, d[7]);
  CHECK(zc::get_raw(s, d) == -kP2_62);
  CHECK(zc::decode_raw(s, d).ok());
  const auto p = zc::decode(s, d);  // through int64: -2^62 exactly as double
  CHECK(p.ok());
  DOUBLES_EQUAL(-4.611686018427387904e18, p.value, 0.0);
  zc::put_raw(s, -1, d);
  CHECK(zc::get_raw(s, d) == -1);
  CHECK_EQUAL(0xFF, d[7]);
  zc::put_raw(s, kP2_62 - 1, d);
  CHECK(zc::get_raw(s, d) == kP2_62 - 1);
  CHECK_EQUAL(0xBF, d[7]);
  // encode at the ends (double: S(raw_max) = 2^62, r = 2^62 >= it -> raw_max).
  expect_encode(s, 4.611686018427387904e18, kP2_62 - 1, Status::Ok);
  expect_encode(s, 9.3e18, kP2_62 - 1, Status::OutOfRange);
  expect_encode(s, -4.611686018427387904e18, -kP2_62, Status::Ok);
  expect_encode(s, -9.3e18, -kP2_62, Status::OutOfRange);
  expect_encode(s, -1.0e18, -1000000000000000000LL, Status::Ok);
  expect_encode(s, std::nan(""), -7, Status::NotFinite);

  const zc::SignalSpec<double> u{"U63", 1, 63, false, 1.0, 0.0, 0.0, 9.223372036854775807e18, 0,
                                 std::numeric_limits<std::int64_t>::max(), 0};
  CHECK_TRUE(zc::spec_valid(u));
  Bytes e{};
  e[0] = 0x01;  // bit 0 kept
  zc::put_raw(u, std::numeric_limits<std::int64_t>::max(), e);
  CHECK_EQUAL(0xFF, e[0]);
  for (int i = 1; i < 8; ++i) CHECK_EQUAL(0xFF, e[static_cast<std::size_t>(i)]);
  CHECK(zc::get_raw(u, e) == std::numeric_limits<std::int64_t>::max());
  const auto r = zc::decode_raw(u, e);
  CHECK(r.ok());
  e.fill(0x00);
  e[0] = 0x01;
  CHECK(zc::get_raw(u, e) == 0);
  zc::put_raw(u, 1, e);
  CHECK_EQUAL(0x03, e[0]);
}

// ------------------------------------------------------------------------------------------
// Receive checks
// ------------------------------------------------------------------------------------------

namespace {
using VS = g::VehicleState<double>;
zc::Frame vs_frame(std::uint8_t counter) {
  zc::Frame f = zc::blank_frame(VS::kMsg);
  zc::encode(VS::kVehicleSpeed, 1.0, f.data);
  zc::seal(f, counter);
  return f;
}
constexpr std::int64_t kT = 10000;
constexpr std::int64_t kTimeout = 50000;
}  // namespace

TEST_GROUP(RxCheckEdges) {
  zc::RxChecker chk{zc::rx_config_for(VS::kMsg, 3, 2)};
};

// config_valid: len in [2, 8] and timeout > 0; anything else is Unconfigured and counts nothing.
TEST(RxCheckEdges, ConfigLengthAndTimeoutBounds) {
  const struct {
    std::uint8_t len;
    std::int64_t timeout;
    bool valid;
  } cases[] = {{1, 1000, false}, {2, 1000, true},  {8, 1000, true},  {9, 1000, false},
               {0, 1000, false}, {8, 1, true},     {8, 0, false},    {8, -5, false}};
  for (const auto& c : cases) {
    zc::RxCheckConfig cfg;
    cfg.id = VS::kMsg.id;
    cfg.len = c.len;
    cfg.timeout_us = c.timeout;
    zc::RxChecker k(cfg);
    CHECK_EQUAL(c.valid, k.config_valid());
    if (!c.valid) {
      zc::Frame f = vs_frame(0);
      f.len = c.len;
      CHECK(k.check(f, 0) == zc::RxVerdict::Unconfigured);
      LONGS_EQUAL(0, k.length_errors());
      CHECK_FALSE(k.fresh(0));
    }
  }
}

// An extended frame with the checker's id is another message: WrongId, nothing counted or refreshed.
TEST(RxCheckEdges, ExtendedFrameWithTheSameIdIsWrongId) {
  zc::Frame f = vs_frame(0);
  f.extended = true;
  CHECK(chk.check(f, 0) == zc::RxVerdict::WrongId);
  CHECK_FALSE(chk.fresh(0));
  LONGS_EQUAL(0, chk.length_errors());
  LONGS_EQUAL(0, chk.crc_errors());
  // The standard frame right after is the first of its stream (any counter accepted).
  CHECK(chk.check(vs_frame(9), 0) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.counter_errors());
}

// The counter wraps 15 -> 0 without an error; a skip across the wrap (14 -> 0) is one error.
TEST(RxCheckEdges, CounterWrapAndSkipAcrossTheWrap) {
  std::int64_t t = 0;
  for (int c = 12; c <= 15; ++c, t += kT) CHECK(chk.check(vs_frame(static_cast<std::uint8_t>(c)), t) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(0), t) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.counter_errors());
  t += kT;
  CHECK(chk.check(vs_frame(1), t) == zc::RxVerdict::Accepted);
  t += kT;
  CHECK(chk.check(vs_frame(14), t) == zc::RxVerdict::Accepted);  // 1 -> 14: wrong
  t += kT;
  CHECK(chk.check(vs_frame(0), t) == zc::RxVerdict::Accepted);   // 14 -> 0 skips 15: wrong
  LONGS_EQUAL(2, chk.counter_errors());
  LONGS_EQUAL(2, chk.consecutive_counter_errors());
  t += kT;
  CHECK(chk.check(vs_frame(1), t) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
}

// The wrong-counter run saturates at 255 (no uint8 wrap): with N = 255 the stream is never
// invalidated, 300 frozen counters count 300 in total and 255 in a row.
TEST(RxCheckEdges, ConsecutiveCounterErrorsSaturateAt255) {
  zc::RxChecker k{zc::rx_config_for(VS::kMsg, 255, 2)};
  CHECK(k.check(vs_frame(4), 0) == zc::RxVerdict::Accepted);
  for (int i = 1; i <= 300; ++i) {
    CHECK(k.check(vs_frame(4), i * 100) == zc::RxVerdict::Accepted);  // repeated counter: wrong
  }
  LONGS_EQUAL(300, k.counter_errors());
  LONGS_EQUAL(255, k.consecutive_counter_errors());
  CHECK_TRUE(k.stream_valid());
  CHECK(k.check(vs_frame(5), 30100) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, k.consecutive_counter_errors());
  // With N = 3 the same run invalidates the stream (4th wrong) and stays saturated, not wrapped.
  for (int i = 1; i <= 260; ++i) chk.check(vs_frame(2), i * 100);
  CHECK_FALSE(chk.stream_valid());
  LONGS_EQUAL(255, chk.consecutive_counter_errors());
  CHECK(chk.status(26000) == Status::CorruptInput);
}

// Counter continuity holds up to exactly the timeout after the last frame: a wrong counter at
// +timeout is counted, at +timeout + 1 us (or a frame stamped before the last) it restarts the reference.
TEST(RxCheckEdges, CounterReferenceExpiresOneMicrosecondAfterTheTimeout) {
  CHECK(chk.check(vs_frame(0), 1000) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(7), 1000 + kTimeout) == zc::RxVerdict::Accepted);  // within: wrong counter
  LONGS_EQUAL(1, chk.counter_errors());
  CHECK(chk.check(vs_frame(3), 1000 + 2 * kTimeout + 1) == zc::RxVerdict::Accepted);  // beyond: restart
  LONGS_EQUAL(1, chk.counter_errors());
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
  CHECK(chk.last_accept_us() == 1000 + 2 * kTimeout + 1);
  // Time going backwards is not within the timeout either: a new reference, no error.
  CHECK(chk.check(vs_frame(11), 500) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(1, chk.counter_errors());
  CHECK(chk.check(vs_frame(12), 500 + kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(1, chk.counter_errors());
}

// A CRC mismatch (the CRC byte itself, or a payload bit) is rejected without touching the
// counter reference: good 0, bad 1, good 1 is error-free; the stale status is judged from the
// last accepted frame (exactly at the timeout Ok, 1 us later StaleInput).
TEST(RxCheckEdges, CrcMismatchLeavesCounterAndAgeUntouched) {
  CHECK(chk.check(vs_frame(0), 0) == zc::RxVerdict::Accepted);
  zc::Frame bad = vs_frame(1);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0x80);
  CHECK(chk.check(bad, kT) == zc::RxVerdict::BadCrc);
  zc::Frame bad2 = vs_frame(1);
  bad2.data[7] = static_cast<std::uint8_t>(bad2.data[7] ^ 0x01);
  CHECK(chk.check(bad2, kT) == zc::RxVerdict::BadCrc);
  LONGS_EQUAL(2, chk.crc_errors());
  CHECK(chk.status(kTimeout) == Status::Ok);
  CHECK(chk.status(kTimeout + 1) == Status::StaleInput);
  CHECK(chk.check(vs_frame(1), 2 * kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.counter_errors());
  CHECK(chk.status(2 * kT + kTimeout) == Status::Ok);
  CHECK_TRUE(chk.fresh(2 * kT + kTimeout));
  CHECK_FALSE(chk.fresh(2 * kT + kTimeout + 1));
}

// ------------------------------------------------------------------------------------------
// Vehicle node
// ------------------------------------------------------------------------------------------

namespace {
using VNode = zv::VehicleNode<double>;
using VCfg = zv::VehicleNodeConfig<double>;
using St = g::SteeringCmd<double>;
using Ac = g::AccelCmd<double>;
using Cs = g::ControllerStatus<double>;
constexpr std::size_t kNone = zc::RxTable<zv::VehicleRxSpec<double>>::kNone;

zc::Frame steering_frame(std::uint8_t ctr, std::int64_t active, std::int64_t angle_raw, std::int64_t rate_raw) {
  zc::Frame f = zc::blank_frame(St::kMsg);
  zc::put_raw(St::kSteerReqActive, active, f.data);
  zc::put_raw(St::kSteerAngleCmd, angle_raw, f.data);
  zc::put_raw(St::kSteerRateCmd, rate_raw, f.data);
  zc::seal(f, ctr);
  return f;
}
zc::Frame accel_frame(std::uint8_t ctr, std::int64_t accel_raw) {
  zc::Frame f = zc::blank_frame(Ac::kMsg);
  zc::put_raw(Ac::kAccelReqActive, 1, f.data);
  zc::put_raw(Ac::kStandstillReq, 0, f.data);
  zc::put_raw(Ac::kGearReq, 0, f.data);
  zc::put_raw(Ac::kAccelReq, accel_raw, f.data);
  zc::seal(f, ctr);
  return f;
}
zc::Frame status_frame(std::uint8_t ctr, std::int64_t state, std::int64_t fault) {
  zc::Frame f = zc::blank_frame(Cs::kMsg);
  zc::put_raw(Cs::kSupervisorState, state, f.data);
  zc::put_raw(Cs::kFaultCode, fault, f.data);
  zc::seal(f, ctr);
  return f;
}
}  // namespace

TEST_GROUP(VehicleNodeEdges){};

// configure refuses each bad field alone (non-positive timeout, fallback or standstill speed
// <= 0, NaN or inf, engage_every_n 0, resync_frames 0) and keeps the previous configuration:
// its fallback braking (3.0) still applies afterwards.
TEST(VehicleNodeEdges, ConfigureRefusesEachBadFieldAndKeepsThePrevious) {
  VNode v;
  VCfg good;
  good.fallback_brake_m_s2 = 3.0;
  CHECK(v.configure(good) == Status::Ok);
  const double inf = std::numeric_limits<double>::infinity();
  VCfg bad[12] = {good, good, good, good, good, good, good, good, good, good, good, good};
  bad[0].cmd_timeout_us = -1;
  bad[1].fallback_brake_m_s2 = 0.0;
  bad[2].fallback_brake_m_s2 = std::nan("");
  bad[3].fallback_brake_m_s2 = inf;
  bad[4].standstill_speed_m_s = 0.0;
  bad[5].standstill_speed_m_s = -0.1;
  bad[6].standstill_speed_m_s = std::nan("");
  bad[7].standstill_speed_m_s = inf;
  bad[8].engage_every_n = 0;
  bad[9].resync_frames = 0;
  bad[10].cmd_timeout_us = 0;
  bad[11].fallback_brake_m_s2 = -inf;
  for (VCfg& b : bad) {
    if (b.fallback_brake_m_s2 == 3.0) b.fallback_brake_m_s2 = 5.0;  // would change the braking
    CHECK(v.configure(b) == Status::InvalidArgument);
  }
  const auto c = v.command(0, 1.0);
  CHECK_TRUE(c.fallback_braking);
  DOUBLES_EQUAL(-3.0, c.accel_m_s2, 0.0);
  // The smallest accepted values.
  VCfg edge = good;
  edge.cmd_timeout_us = 1;
  edge.standstill_speed_m_s = 1e-9;
  edge.engage_every_n = 1;
  edge.resync_frames = 1;
  CHECK(v.configure(edge) == Status::Ok);
}

// STEERING_CMD with its angle or its rate one count outside the DBC range passes the checks but
// is refused by the decoder: counted as a decode error, the previous values kept, and it does
// not refresh the row (the command goes stale 50 ms after the last good frame).
TEST(VehicleNodeEdges, SteeringOutsideItsRangeIsRefused) {
  VNode v;
  CHECK(v.configure(VCfg{}) == Status::Ok);
  CHECK(v.receive(steering_frame(0, 1, 50000, 1000), 0) == zv::kRxSteeringCmd);  // 0.5 rad, 0.1 rad/s
  CHECK(v.receive(steering_frame(1, 1, 100001, 1000), kT) == kNone);             // angle beyond 1 rad
  CHECK(v.receive(steering_frame(2, 1, -100001, 1000), 2 * kT) == kNone);
  CHECK(v.receive(steering_frame(3, 1, 50000, 20001), 3 * kT) == kNone);          // rate beyond 2 rad/s
  CHECK(v.receive(steering_frame(4, 1, 50000, -20001), 4 * kT) == kNone);
  LONGS_EQUAL(4, v.rx_counters().decode_errors);
  LONGS_EQUAL(0, v.rx_counters().rejected);
  DOUBLES_EQUAL(0.5, v.received().steering.angle_rad, 1e-12);
  DOUBLES_EQUAL(0.1, v.received().steering.rate_rad_s, 1e-12);
  auto c = v.command(50000, 1.0);  // exactly the timeout after the good frame: still applied
  CHECK_TRUE(c.steer_active);
  DOUBLES_EQUAL(0.5, c.steer_rad, 1e-12);
  c = v.command(50001, 1.0);
  CHECK_FALSE(c.steer_active);
  DOUBLES_EQUAL(0.0, c.steer_rad, 0.0);
  DOUBLES_EQUAL(0.0, c.steer_rate_rad_s, 0.0);
  // The range ends themselves decode.
  CHECK(v.receive(steering_frame(5, 1, -100000, 20000), 5 * kT) == zv::kRxSteeringCmd);
  DOUBLES_EQUAL(-1.0, v.received().steering.angle_rad, 1e-12);
  DOUBLES_EQUAL(2.0, v.received().steering.rate_rad_s, 1e-12);
}

// ACCEL_CMD with ACCEL_REQ one count outside [-10, 5] m/s^2 is refused (values kept, not
// refreshed: fallback braking once the good frame is older than 50 ms); the ends decode.
TEST(VehicleNodeEdges, AccelOutsideItsRangeIsRefused) {
  VNode v;
  CHECK(v.configure(VCfg{}) == Status::Ok);
  CHECK(v.receive(accel_frame(0, -1500), 0) == zv::kRxAccelCmd);
  CHECK(v.receive(accel_frame(1, -10001), kT) == kNone);
  CHECK(v.receive(accel_frame(2, 5001), 2 * kT) == kNone);
  LONGS_EQUAL(2, v.rx_counters().decode_errors);
  DOUBLES_EQUAL(-1.5, v.received().accel.accel_m_s2, 1e-12);
  DOUBLES_EQUAL(-1.5, v.command(50000, 2.0).accel_m_s2, 1e-12);
  CHECK_TRUE(v.command(50001, 2.0).fallback_braking);
  CHECK(v.receive(accel_frame(3, -10000), 3 * kT) == zv::kRxAccelCmd);
  DOUBLES_EQUAL(-10.0, v.command(3 * kT, 2.0).accel_m_s2, 1e-12);
  CHECK(v.receive(accel_frame(4, 5000), 4 * kT) == zv::kRxAccelCmd);
  DOUBLES_EQUAL(5.0, v.command(4 * kT, 2.0).accel_m_s2, 1e-12);
}

// CONTROLLER_STATUS with SUPERVISOR_STATE beyond FAULT (raw 5..7 of its 3 bits) is refused and
// the last decoded status kept; FAULT (4) and fault code 255 decode.
TEST(VehicleNodeEdges, ControllerStatusOutsideItsRangeIsRefused) {
  VNode v;
  CHECK(v.configure(VCfg{}) == Status::Ok);
  CHECK(v.receive(status_frame(0, 2, 7), 0) == zv::kRxControllerStatus);
  CHECK(v.receive(status_frame(1, 5, 1), kT) == kNone);
  CHECK(v.receive(status_frame(2, 7, 1), 2 * kT) == kNone);
  LONGS_EQUAL(2, v.rx_counters().decode_errors);
  LONGS_EQUAL(2, v.received().status.state);
  LONGS_EQUAL(7, v.received().status.fault);
  CHECK(v.receive(status_frame(3, 4, 255), 3 * kT) == zv::kRxControllerStatus);
  LONGS_EQUAL(4, v.received().status.state);
  LONGS_EQUAL(255, v.received().status.fault);
}

// ------------------------------------------------------------------------------------------
// Loopback bus state transitions (hal/loopback_bus.hpp)
// ------------------------------------------------------------------------------------------

TEST_GROUP(LoopbackStateEdges){};

// set_state() counts only transitions: re-entering BusOff or Down (or staying Ok/ErrorPassive)
// adds no event, a later Ok -> BusOff counts again, and the peer's counters never move.
TEST(LoopbackStateEdges, RepeatedSetStateIsNotATransition) {
  using ztrack::hal::BusState;
  ztrack::hal::LoopbackLink<4> link;
  auto& a = link.a();
  a.set_state(BusState::Ok);  // Ok -> Ok: nothing
  a.set_state(BusState::ErrorPassive);
  a.set_state(BusState::ErrorPassive);
  LONGS_EQUAL(0, a.statistics().bus_off_events);
  LONGS_EQUAL(0, a.statistics().down_events);
  a.set_state(BusState::BusOff);
  a.set_state(BusState::BusOff);  // already bus-off: not a new event
  CHECK(a.state() == BusState::BusOff);
  LONGS_EQUAL(1, a.statistics().bus_off_events);
  LONGS_EQUAL(0, a.statistics().down_events);
  zc::Frame f{};
  f.id = 0x123;
  f.len = 1;
  CHECK(a.send(f) == Status::NotReady);
  LONGS_EQUAL(1, a.statistics().tx_failed);
  a.set_state(BusState::Down);
  a.set_state(BusState::Down);  // already down: not a new event
  CHECK(a.state() == BusState::Down);
  LONGS_EQUAL(1, a.statistics().bus_off_events);
  LONGS_EQUAL(1, a.statistics().down_events);
  a.set_state(BusState::Ok);
  a.set_state(BusState::Ok);
  CHECK(a.send(f) == Status::Ok);
  LONGS_EQUAL(1, a.statistics().tx_frames);
  a.set_state(BusState::BusOff);  // a fresh Ok -> BusOff transition counts
  LONGS_EQUAL(2, a.statistics().bus_off_events);
  LONGS_EQUAL(1, a.statistics().down_events);
  LONGS_EQUAL(0, link.b().statistics().bus_off_events);
  LONGS_EQUAL(0, link.b().statistics().down_events);
  LONGS_EQUAL(1, link.b().pending());
}

// ------------------------------------------------------------------------------------------
// Receive time of a frame (can/rx_check.hpp)
// ------------------------------------------------------------------------------------------

TEST_GROUP(ReceiveTimeEdges){};

// receive_time_us: a stamp in [0, now] is the receive time, its bounds included (a stamp of 0,
// the clock's first microsecond, is a stamp); no stamp, a negative one or one after now give now
// (killed mutant rx_check.hpp:28 `timestamp_us >= 0` -> `> 0`).
TEST(ReceiveTimeEdges, StampBoundsAreInclusive) {
  zc::Frame f{};
  f.timestamp_us = 0;
  LONGS_EQUAL(0, zc::receive_time_us(f, 5000));
  f.timestamp_us = 5000;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
  f.timestamp_us = 5001;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
  f.timestamp_us = -1;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
  f.timestamp_us = zc::kNoTimestamp;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
}

// A default Frame is the empty frame: id 0, length 0, standard id, zero payload, not received
// (kNoTimestamp), so a frame a producer forgot to fill is never taken for a received one of a DBC
// id (mutant frame.hpp:16 id{0} -> id{1}).
TEST(ReceiveTimeEdges, DefaultFrameIsEmptyAndNotReceived) {
  const zc::Frame f{};
  LONGS_EQUAL(0, f.id);
  LONGS_EQUAL(0, f.len);
  CHECK_FALSE(f.extended);
  for (const std::uint8_t b : f.data) LONGS_EQUAL(0, b);
  LONGS_EQUAL(zc::kNoTimestamp, f.timestamp_us);
  LONGS_EQUAL(7000, zc::receive_time_us(f, 7000));
}

TEST_GROUP(PutRawMaskEdges){};

// put_raw of a 31-bit unsigned signal at bit 0 writes bits 0..30 only: over a payload of ones, raw
// 0 clears them and bit 31 (byte 3, bit 7) keeps its 1; raw 2^31 - 1 reads back (killed mutant
// signal.hpp:80 `length >= 32U` -> `>= 31U`, whose all-ones mask cleared bit 31 too).
TEST(PutRawMaskEdges, ThirtyOneBitSignalLeavesBit31) {
  const zc::SignalSpec<double> s{"U31", 0, 31, false, 1.0, 0.0, 0.0, 2147483647.0, 0, 2147483647, 0};
  Bytes d{};
  d.fill(0xFF);
  zc::put_raw(s, 0, d);
  LONGS_EQUAL(0x00, d[0]);
  LONGS_EQUAL(0x00, d[1]);
  LONGS_EQUAL(0x00, d[2]);
  LONGS_EQUAL(0x80, d[3]);
  for (std::size_t i = 4; i < 8; ++i) LONGS_EQUAL(0xFF, d[i]);
  zc::put_raw(s, 2147483647, d);
  LONGS_EQUAL(0xFF, d[3]);
  CHECK_EQUAL(2147483647LL, static_cast<long long>(zc::get_raw(s, d)));
}

// ------------------------------------------------------------------------------------------
// The 32-bit window of get_raw/put_raw
// ------------------------------------------------------------------------------------------

namespace {
// start bit % 8 + length = 33: the bits span five bytes, one bit more than the 32-bit window of
// get_raw/put_raw holds, so both must take their 64-bit paths. Unsigned 32 bits at bit 1 (bits
// 1..32) and signed 26 bits at bit 7 (bits 7..32): the top bit of both is bit 0 of byte 4.
constexpr zc::SignalSpec<double> kU32At1{"U32AT1", 1, 32, false, 1.0, 0.0, 0.0, 4294967295.0, 0, 4294967295LL, 0};
constexpr zc::SignalSpec<double> kS26At7{"S26AT7", 7, 26, true, 1.0, 0.0, -33554432.0, 33554431.0, -33554432,
                                         33554431, 0};
// Unsigned 63 bits at bit 1 (bits 1..63): the 64-bit path, ending in the last payload byte.
constexpr zc::SignalSpec<double> kU63At1{"U63AT1", 1, 63, false, 1.0, 0.0, 0.0, 9.223372036854775807e18, 0,
                                         std::numeric_limits<std::int64_t>::max(), 0};

/// put_raw of raw into a payload filled with `fill`: the payload becomes `want` and reads back raw.
void expect_put_raw(const zc::SignalSpec<double>& s, std::uint8_t fill, std::int64_t raw, const Bytes& want) {
  Bytes d{};
  d.fill(fill);
  zc::put_raw(s, raw, d);
  CHECK(d == want);
  CHECK(zc::get_raw(s, d) == raw);
}

/// put_raw of raw into an all-zero payload (usable in constant expressions).
constexpr Bytes put_raw_into_zeros(const zc::SignalSpec<double>& s, std::int64_t raw) {
  Bytes d{};
  zc::put_raw(s, raw, d);
  return d;
}
}  // namespace

// Compile-time pins: in a constant expression the compiler rejects a read past the 8-byte payload
// and a shift by the full width of a 32-bit word, so these fail to build if get_raw reads a byte
// beyond the signal's last (here beyond byte 7) or put_raw handles a 33-bit window in 32 bits.
// U63AT1 over ones: bits 1..63 all set -> 2^63 - 1.
static_assert(zc::get_raw(kU63At1, Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}) ==
                  std::numeric_limits<std::int64_t>::max(),
              "get_raw of a signal ending in byte 7 reads bytes 0..7 only");
// U32AT1, raw 2^32 - 1: bits 1..32 set -> byte 0 = 0xFE, bytes 1..3 = 0xFF, byte 4 = 0x01.
static_assert(put_raw_into_zeros(kU32At1, 4294967295LL)[0] == 0xFE &&
                  put_raw_into_zeros(kU32At1, 4294967295LL)[3] == 0xFF &&
                  put_raw_into_zeros(kU32At1, 4294967295LL)[4] == 0x01 &&
                  put_raw_into_zeros(kU32At1, 4294967295LL)[5] == 0x00,
              "put_raw of a 33-bit window writes bit 32");
// U32AT1 reads bit 32 back: only bit 0 of byte 4 set -> raw 2^31.
static_assert(zc::get_raw(kU32At1, Bytes{0, 0, 0, 0, 0x01, 0, 0, 0}) == 2147483648LL,
              "get_raw of a 33-bit window reads bit 32");

TEST_GROUP(SignalWindowEdges){};

// get_raw of the two 33-bit-window signals (survivor signal.hpp:53 `<= 32U` -> `<= 33U`, which
// read them in 32 bits and dropped byte 4, i.e. the signal's top bit):
// U32AT1: bytes FF FF FF FF FF -> bits 1..32 all set = 2^32 - 1 (bit 0 and bits 33.. are not the
// signal's); 00 00 00 00 01 -> only bit 32 = 2^31; 01 00 00 00 FE -> only foreign bits = 0.
// S26AT7: 00 00 00 00 01 -> only bit 32, the sign bit = -2^25; 80 FF FF FF 00 -> bits 7..31 set,
// the sign clear = 2^25 - 1; all ones -> -1.
TEST(SignalWindowEdges, ThirtyThreeWindowBitsAreReadOnTheWidePath) {
  Bytes d{};
  d.fill(0xFF);
  CHECK(zc::get_raw(kU32At1, d) == 4294967295LL);
  CHECK(zc::decode_raw(kU32At1, d).ok());
  CHECK(zc::get_raw(kS26At7, d) == -1);
  d = Bytes{0, 0, 0, 0, 0x01, 0, 0, 0};
  CHECK(zc::get_raw(kU32At1, d) == 2147483648LL);
  CHECK(zc::get_raw(kS26At7, d) == -33554432LL);
  CHECK(zc::decode_raw(kS26At7, d).ok());
  d = Bytes{0x01, 0, 0, 0, 0xFE, 0xFF, 0xFF, 0xFF};
  CHECK(zc::get_raw(kU32At1, d) == 0);
  d = Bytes{0x80, 0xFF, 0xFF, 0xFF, 0x00, 0, 0, 0};
  CHECK(zc::get_raw(kS26At7, d) == 33554431LL);
}

// put_raw of the two 33-bit-window signals (survivor signal.hpp:79 `<= 32U` -> `<= 33U`, which
// built their masks in 32 bits, without bit 32, and shifted a 32-bit word by 32 for byte 4):
// U32AT1 into zeros: 2^32 - 1 -> FE FF FF FF 01 00 00 00; 2^31 -> 00 00 00 00 01 00 00 00.
// U32AT1 raw 0 into ones: bits 1..32 cleared -> 01 00 00 00 FE FF FF FF.
// S26AT7 into zeros: -2^25 (only the sign bit, bit 32) -> 00 00 00 00 01 00 00 00;
// -1 (bits 7..32) -> 80 FF FF FF 01 00 00 00. Each reads back.
TEST(SignalWindowEdges, ThirtyThreeWindowBitsAreWrittenOnTheWidePath) {
  Bytes d{};
  CHECK(zc::encode_raw(kU32At1, 4294967295LL, d) == Status::Ok);
  CHECK(d == (Bytes{0xFE, 0xFF, 0xFF, 0xFF, 0x01, 0, 0, 0}));
  CHECK(zc::get_raw(kU32At1, d) == 4294967295LL);
  expect_put_raw(kU32At1, 0x00, 2147483648LL, Bytes{0, 0, 0, 0, 0x01, 0, 0, 0});
  expect_put_raw(kU32At1, 0xFF, 0, Bytes{0x01, 0, 0, 0, 0xFE, 0xFF, 0xFF, 0xFF});
  d.fill(0x00);
  CHECK(zc::encode_raw(kS26At7, -33554432LL, d) == Status::Ok);
  CHECK(d == (Bytes{0, 0, 0, 0, 0x01, 0, 0, 0}));
  CHECK(zc::get_raw(kS26At7, d) == -33554432LL);
  expect_put_raw(kS26At7, 0x00, -1, Bytes{0x80, 0xFF, 0xFF, 0xFF, 0x01, 0, 0, 0});
}

// ------------------------------------------------------------------------------------------
// Saturation at raw_min when S(raw_min) is not raw_min exactly
// ------------------------------------------------------------------------------------------

TEST_GROUP(RawMinRoundingEdges){};

// The 64-bit rounding path clamps r = floor(x + 1/2) with r <= S(raw_min) -> raw_min (survivor
// signal.hpp:152 `<=` -> `<`, which truncates r when r == S(raw_min)). A tie r == S(raw_min)
// only differs from trunc(r) if S(raw_min) is not raw_min exactly. Double, 63-bit signed signal
// at bit 0 with the symmetric range [-(2^62 - 1), 2^62 - 1]: doubles in [2^61, 2^62) are 512
// apart, so S(raw_min) = -(2^62 - 1) rounds to -2^62 (1 away, the next double is 511 away).
// x = -2^62 (the DBC min as double): x < S(raw_min) - 1/2 = -2^62 (0.5 is lost) is false,
// r = floor(-2^62 + 0.5) = -2^62 = S(raw_min) -> raw_min = -2^62 + 1, in range (the mutant writes
// trunc(r) = -2^62, one count below raw_min: decode_raw would report OutOfRange). The next double
// up, -2^62 + 512, is above S(raw_min): r = x, truncated exactly; +2^62 clamps to raw_max.
TEST(RawMinRoundingEdges, MinRoundedBeyondRawMinEncodesRawMinDouble) {
  const zc::SignalSpec<double> s{"S63SYM", 0, 63, true, 1.0, 0.0, -4.611686018427387904e18, 4.611686018427387904e18,
                                 -kP2_62 + 1, kP2_62 - 1, 0};
  CHECK_TRUE(zc::spec_valid(s));
  CHECK_FALSE(zc::raw_fits_int32(s));
  CHECK(static_cast<double>(s.raw_min) == -4.611686018427387904e18);  // S(raw_min) = -2^62
  Bytes d{};
  CHECK(zc::encode(s, -4.611686018427387904e18, d) == Status::Ok);
  CHECK(zc::get_raw(s, d) == -kP2_62 + 1);
  CHECK(zc::decode_raw(s, d).ok());
  expect_encode(s, -4.611686018427387904e18, -kP2_62 + 1, Status::Ok);
  expect_encode(s, -4.611686018427387392e18, -kP2_62 + 512, Status::Ok);
  expect_encode(s, 4.611686018427387904e18, kP2_62 - 1, Status::Ok);
}
// Float, 32-bit signed signal at bit 0 with [-2147483647, 1000] (the 64-bit path: raw_min is
// not > -2147483647): floats in [2^30, 2^31) are 128 apart, so S(raw_min) = -2147483647 rounds to
// -2^31. x = -2^31: x < S(raw_min) - 1/2 = -2^31 (0.5 lost) is false, r = floor(-2^31 + 0.5) =
// -2^31 = S(raw_min) -> raw_min -2147483647 (the mutant writes trunc(r) = -2^31, which the 32 bits
// hold, one count below raw_min). The next float up, -2^31 + 128 = -2147483520, truncates exactly;
// the next float down, -2^31 - 256, is below S(raw_min) - 1/2: raw_min, OutOfRange.
// (Fixed cannot tie there: Q31.32 holds every raw_min in (-2^31, 2^31) exactly, and a raw_min
// <= -2^31 converts to -inf, raw -(2^63 - 1), which no floor() result equals.)
TEST(RawMinRoundingEdges, MinRoundedBeyondRawMinEncodesRawMinFloat) {
  const zc::SignalSpec<float> w{"S32F", 0, 32, true, 1.0f, 0.0f, -2147483648.0f, 1000.0f, -2147483647LL, 1000, 0};
  CHECK_TRUE(zc::spec_valid(w));
  CHECK_FALSE(zc::raw_fits_int32(w));
  CHECK(static_cast<float>(w.raw_min) == -2147483648.0f);  // S(raw_min) = -2^31
  Bytes d{};
  CHECK(zc::encode(w, -2147483648.0f, d) == Status::Ok);
  CHECK(zc::get_raw(w, d) == -2147483647LL);
  CHECK(zc::decode_raw(w, d).ok());
  expect_encode(w, -2147483648.0f, -2147483647LL, Status::Ok);
  expect_encode(w, -2147483520.0f, -2147483520LL, Status::Ok);
  expect_encode(w, -2147483904.0f, -2147483647LL, Status::OutOfRange);
}

// ------------------------------------------------------------------------------------------
// Receive table (can/rx_table.hpp)
// ------------------------------------------------------------------------------------------

TEST_GROUP(RxTableEdges){};

// configure() (re)arms every row: no row has been received (received false, received_us 0, the
// documented "0 before any"), none is fresh; the decoded values are kept (values() is the last
// value that passed, configure does not decode). Vehicle table (3 rows), timeout 50 ms: a
// STEERING_CMD at 10 ms (active, raw 50000 = 0.5 rad, raw 1000 = 0.1 rad/s), ACCEL_CMD at 20 ms
// (raw -1500 = -1.5 m/s^2), CONTROLLER_STATUS at 30 ms (state 2, fault 7), each the first of its
// stream; a second configure at 30 ms clears the reception of all three rows (survivor
// rx_table.hpp:59 `t_us_[i] = 0` -> `= 1`: received_us 1 after configure; survivor
// rx_table.hpp:54 `i < kRows` -> `<=`: the extra iteration writes a checker, false and 0 past the
// rows' arrays, over the receive times and the first values). The re-armed checkers accept a new
// first frame with any counter (5) at 40 ms.
TEST(RxTableEdges, ConfigureClearsTheReceptionOfEveryRowAndKeepsTheValues) {
  using Table = zc::RxTable<zv::VehicleRxSpec<double>>;
  Table t;
  t.configure(3, 2, kTimeout);
  for (std::size_t i = 0; i < Table::kRows; ++i) {
    CHECK_FALSE(t.received(i));
    LONGS_EQUAL(0, t.received_us(i));
    CHECK_FALSE(t.fresh(i, 0));
    LONGS_EQUAL(kTimeout, t.checker(i).config().timeout_us);
  }
  CHECK(t.consume(steering_frame(0, 1, 50000, 1000), kT) == zv::kRxSteeringCmd);
  CHECK(t.consume(accel_frame(0, -1500), 2 * kT) == zv::kRxAccelCmd);
  CHECK(t.consume(status_frame(0, 2, 7), 3 * kT) == zv::kRxControllerStatus);
  for (std::size_t i = 0; i < Table::kRows; ++i) {
    CHECK_TRUE(t.received(i));
    LONGS_EQUAL(static_cast<long>(i + 1) * kT, t.received_us(i));
    CHECK_TRUE(t.fresh(i, 3 * kT));
  }
  t.configure(3, 2, kTimeout);
  for (std::size_t i = 0; i < Table::kRows; ++i) {
    CHECK_FALSE(t.received(i));
    LONGS_EQUAL(0, t.received_us(i));
    CHECK_FALSE(t.fresh(i, 3 * kT));
    CHECK_TRUE(t.checker(i).stream_valid());
    LONGS_EQUAL(kTimeout, t.checker(i).config().timeout_us);
  }
  const auto& v = t.values();
  CHECK_TRUE(v.steering.active);
  DOUBLES_EQUAL(0.5, v.steering.angle_rad, 1e-12);
  DOUBLES_EQUAL(0.1, v.steering.rate_rad_s, 1e-12);
  CHECK_TRUE(v.accel.active);
  CHECK_FALSE(v.accel.standstill);
  DOUBLES_EQUAL(-1.5, v.accel.accel_m_s2, 1e-12);
  LONGS_EQUAL(1, v.accel.gear);
  LONGS_EQUAL(2, v.status.state);
  LONGS_EQUAL(7, v.status.fault);
  const auto& n = t.counters();
  LONGS_EQUAL(3, n.frames);
  LONGS_EQUAL(0, n.rejected);
  CHECK(t.consume(steering_frame(5, 0, -20000, 0), 4 * kT) == zv::kRxSteeringCmd);
  CHECK_TRUE(t.received(zv::kRxSteeringCmd));
  LONGS_EQUAL(4 * kT, t.received_us(zv::kRxSteeringCmd));
  CHECK_FALSE(t.values().steering.active);
  DOUBLES_EQUAL(-0.2, t.values().steering.angle_rad, 1e-12);
  CHECK_FALSE(t.received(zv::kRxAccelCmd));
}

// kNoTimestamp, the receive time of a frame that was not received, is -1 (frame.hpp:11): a default
// Frame carries -1, and that is the stamp a platform writes for such a frame (ecu_candump.cpp
// records a received frame's timestamp_us as it is). To the core only its sign matters:
// receive_time_us replaces it, like any negative stamp, by the step time (mutant frame.hpp:11
// `kNoTimestamp = -1` -> `-2`).
TEST(ReceiveTimeEdges, NoTimestampIsMinusOne) {
  LONGS_EQUAL(-1, zc::kNoTimestamp);
  const zc::Frame f{};
  LONGS_EQUAL(-1, f.timestamp_us);
  LONGS_EQUAL(3000, zc::receive_time_us(f, 3000));
}

// Before any frame a checker has seen no wrong counter in a row: consecutive_counter_errors() is
// 0 for a default checker and for a configured one, and stays 0 after frames refused before the
// counter check (a 7-byte frame: BadLength; a flipped payload bit: BadCrc), which leave the
// counter state alone; the first accepted frame (counter 5) only sets the reference: still 0, no
// counter error (mutant rx_check.hpp:134 `consecutive_counter_errors_{0}` -> `{1}`).
TEST(RxCheckEdges, NoConsecutiveCounterErrorsBeforeTheFirstFrame) {
  const zc::RxChecker unconfigured;
  LONGS_EQUAL(0, unconfigured.consecutive_counter_errors());
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
  zc::Frame short_frame = vs_frame(0);
  short_frame.len = 7;
  CHECK(chk.check(short_frame, 0) == zc::RxVerdict::BadLength);
  zc::Frame bad = vs_frame(0);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0x80);
  CHECK(chk.check(bad, 0) == zc::RxVerdict::BadCrc);
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
  LONGS_EQUAL(1, chk.length_errors());
  LONGS_EQUAL(1, chk.crc_errors());
  CHECK(chk.check(vs_frame(5), kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
  LONGS_EQUAL(0, chk.counter_errors());
}

// Before any accepted frame last_accept_us() is 0, for a default checker and for a configured
// one, and stays 0 after frames refused before the counter check (WrongId: an extended frame;
// BadLength: a 7-byte frame; BadCrc: a flipped payload bit), none of which is accepted; the first
// accepted frame, at kT, sets it to kT (mutant rx_check.hpp:139 `last_accept_us_{0}` -> `{1}`).
TEST(RxCheckEdges, NoAcceptTimeBeforeTheFirstAcceptedFrame) {
  const zc::RxChecker unconfigured;
  LONGS_EQUAL(0, unconfigured.last_accept_us());
  LONGS_EQUAL(0, chk.last_accept_us());
  zc::Frame ext = vs_frame(0);
  ext.extended = true;
  CHECK(chk.check(ext, kT / 2) == zc::RxVerdict::WrongId);
  zc::Frame short_frame = vs_frame(0);
  short_frame.len = 7;
  CHECK(chk.check(short_frame, kT / 2) == zc::RxVerdict::BadLength);
  zc::Frame bad = vs_frame(0);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0x80);
  CHECK(chk.check(bad, kT / 2) == zc::RxVerdict::BadCrc);
  LONGS_EQUAL(0, chk.last_accept_us());
  CHECK(chk.status(kT / 2) == Status::StaleInput);
  CHECK(chk.check(vs_frame(5), kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(kT, chk.last_accept_us());
}

// ------------------------------------------------------------------------------------------
// The 32-bit window of get_raw ending in the last payload byte (mutation survivor signal.hpp:55:29)
// ------------------------------------------------------------------------------------------

namespace {
// Signals on the 32-bit path of get_raw (start bit % 8 + length <= 32) whose last byte is byte 7:
// unsigned 32 bits at bit 32 (bytes 4..7, start bit % 8 = 0) and signed 7 bits at bit 57 (bits
// 57..63, byte 7 only, start bit % 8 = 1).
constexpr zc::SignalSpec<double> kU32At32{"U32AT32", 32, 32, false, 1.0, 0.0, 0.0, 4294967295.0, 0, 4294967295LL, 0};
constexpr zc::SignalSpec<double> kS7At57{"S7AT57", 57, 7, true, 1.0, 0.0, -64.0, 63.0, -64, 63, 0};
}  // namespace

// Compile-time pins of the 32-bit read loop's bounds: in a constant expression a read of data[8]
// (one byte past the payload) is rejected, so these fail to build if get_raw's 32-bit path reads
// beyond the signal's last byte (mutant signal.hpp:55 `last + 1U` -> `last + 2U`; at run time the
// extra byte is masked off, and past the payload only a sanitizer sees it).
// U32AT32 over FF FF FF FF 78 56 34 12: bytes 4..7 little-endian = 0x12345678.
static_assert(zc::get_raw(kU32At32, Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0x78, 0x56, 0x34, 0x12}) == 0x12345678LL,
              "get_raw of a 32-bit window ending in byte 7 reads bytes 4..7 only");
// S7AT57: byte 7 = 0xFE -> bits 57..63 all set = -1; byte 7 = 0x81 -> 0x81 >> 1 = 0x40, only the
// sign bit = -64 (bit 56, byte 7's bit 0, is not the signal's).
static_assert(zc::get_raw(kS7At57, Bytes{0, 0, 0, 0, 0, 0, 0, 0xFE}) == -1 &&
                  zc::get_raw(kS7At57, Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x81}) == -64,
              "get_raw of a signal in byte 7 on the 32-bit path reads byte 7 only");

// The same reads at run time (a read past the payload is a stack-buffer-overflow in the host-asan
// build), with decode_raw's range check: both in range.
TEST(SignalWindowEdges, ThirtyTwoBitWindowEndingInByteSevenReadsOnlyItsBytes) {
  Bytes d{0xFF, 0xFF, 0xFF, 0xFF, 0x78, 0x56, 0x34, 0x12};
  CHECK(zc::get_raw(kU32At32, d) == 0x12345678LL);
  CHECK(zc::decode_raw(kU32At32, d).ok());
  d = Bytes{0, 0, 0, 0, 0, 0, 0, 0xFE};
  CHECK(zc::get_raw(kS7At57, d) == -1);
  d = Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x81};
  CHECK(zc::get_raw(kS7At57, d) == -64);
  CHECK(zc::decode_raw(kS7At57, d).ok());
}

// ------------------------------------------------------------------------------------------
// mutation survivors: the 64-bit path of put_raw from a byte other than byte 0
// ------------------------------------------------------------------------------------------

namespace {
// Unsigned 33 bits at bit 8 (bits 8..40, bytes 1..5): start % 8 + length = 33 > 32, so put_raw
// takes its 64-bit path with first = 1 (every other 64-bit test signal starts in byte 0).
constexpr zc::SignalSpec<double> kU33At8{"U33AT8", 8, 33, false, 1.0, 0.0, 0.0, 8589934591.0, 0, 8589934591LL, 0};
}  // namespace

// put_raw's byte loop shifts the mask and value by 8 (i - first) for byte i (signal.hpp:92): byte
// first gets bits 0..7 of the raw value. raw 0x1_0403_0201 into 5A bytes: bytes 1..4 = 01 02 03 04,
// bit 0 of byte 5 set (5A -> 5B, its bits 1..7 are not the signal's), bytes 0, 6, 7 untouched
// (5A); raw 0 into ones clears bits 8..40: FF 00 00 00 00 FE FF FF.
// Both read back. (Mutant `i - first` -> `i + first` shifts by 8 (i + 1): byte 1 gets bits 16..23,
// 03, byte 3 bit 32 only, bytes 4 and 5 nothing.)
TEST(SignalWindowEdges, WidePathWritesFromTheSignalsFirstByte) {
  Bytes d{};
  d.fill(0x5A);
  CHECK(zc::encode_raw(kU33At8, 0x104030201LL, d) == Status::Ok);
  CHECK(d == (Bytes{0x5A, 0x01, 0x02, 0x03, 0x04, 0x5B, 0x5A, 0x5A}));
  CHECK(zc::get_raw(kU33At8, d) == 0x104030201LL);
  expect_put_raw(kU33At8, 0xFF, 0, Bytes{0xFF, 0x00, 0x00, 0x00, 0x00, 0xFE, 0xFF, 0xFF});
}

// ------------------------------------------------------------------------------------------
// mutation survivors: decode of raw 2^31 of an int32 range
// ------------------------------------------------------------------------------------------

// An unsigned 32-bit signal whose range fits int32 (raw_max 2147483645 < 2147483646) can still
// carry raw 2^31 = 2147483648 in its bits (80 00 00 00 little-endian in bytes 0..3): decode takes
// the int32 conversion only for raws up to 2147483647 (signal.hpp:167), so 2^31 converts through
// int64 and decodes to 2^31 * 0.5 + 1 = 1073741825 (exact in double), OutOfRange, unclamped; raw
// 2147483647 just below it takes the int32 path: 1073741824.5. (Mutant `raw <= 2147483647LL` ->
// `<= 2147483648LL` sends 2^31 through static_cast<int32_t>, which wraps to -2^31: -1073741823.)
TEST(SignalEdges, DecodeRawTwoToThe31OfAnInt32RangeIsPositive) {
  const zc::SignalSpec<double> u{"U32", 0, 32, false, 0.5, 1.0, 1.0, 1073741823.5, 0, 2147483645LL, 0};
  CHECK_TRUE(zc::raw_fits_int32(u));
  Bytes d{};
  d[3] = 0x80;
  CHECK(zc::decode_raw(u, d).value == 2147483648LL);
  auto p = zc::decode(u, d);
  CHECK(p.status == Status::OutOfRange);
  DOUBLES_EQUAL(1073741825.0, p.value, 0.0);
  zc::put_raw(u, 2147483647LL, d);
  p = zc::decode(u, d);
  CHECK(p.status == Status::OutOfRange);
  DOUBLES_EQUAL(1073741824.5, p.value, 0.0);
}
