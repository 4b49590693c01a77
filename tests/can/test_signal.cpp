// Pins the table-driven signal codec: little-endian bit placement, sign extension,
// round trips over the whole raw range, saturation, NaN -> safe raw value, for double
// and float, on the generated DBC tables and on hand-written specs.
#include "scalar_testing.hpp"
#include "CppUTest/TestHarness.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"

namespace zc = ztrack::can;
using ztrack::Status;

TEST_GROUP(Signal){};

TEST(Signal, LittleEndianPlacementAcrossBytes) {
  // 18-bit signed at bit 12 (VEHICLE_SPEED): raw -1 sets bits 12..29 only.
  const auto& s = zc::gen::VehicleState<double>::kVehicleSpeed;
  std::array<std::uint8_t, 8> d{};
  zc::put_raw(s, -1, d);
  CHECK_EQUAL(0x00, d[0]);
  CHECK_EQUAL(0xF0, d[1]);
  CHECK_EQUAL(0xFF, d[2]);
  CHECK_EQUAL(0x3F, d[3]);
  CHECK_EQUAL(0x00, d[4]);
  LONGS_EQUAL(-1, zc::get_raw(s, d));
  // raw 0x12345 -> bits 12.. : 0x12345 << 12 = 0x12345000
  std::array<std::uint8_t, 8> e{};
  e[1] = 0x0A;  // neighbouring bits (counter nibble) are preserved
  zc::put_raw(s, 0x12345, e);
  CHECK_EQUAL(0x0A, e[1] & 0x0F);
  CHECK_EQUAL(0x5A, e[1]);
  CHECK_EQUAL(0x34, e[2]);
  CHECK_EQUAL(0x12, e[3]);
  LONGS_EQUAL(0x12345, zc::get_raw(s, e));
}

template <class S>
static void round_trip_all_tables(double rel) {
  for (const auto& msg : zc::gen::all_messages<S>()) {
    for (std::size_t i = 0; i < msg.n_signals; ++i) {
      const zc::SignalSpec<S>& s = msg.signals[i];
      CHECK_TRUE(zc::spec_valid(s));
      const std::int64_t span = s.raw_max - s.raw_min;
      const std::int64_t step = span > 4000 ? span / 4000 : 1;
      for (std::int64_t r = s.raw_min; r <= s.raw_max; r += step) {
        const S phys = ztrack::m::from_counts<S>(r, zc::raw_fits_int32(s), s.factor) + s.offset;
        std::array<std::uint8_t, 8> d{};
        d.fill(0xA5);
        LONGS_EQUAL(static_cast<long>(Status::Ok), static_cast<long>(zc::encode(s, phys, d)));
        // Exact, unless the Scalar's own spacing at phys exceeds a quarter count (float beyond
        // ~4 km at 1 mm): then one count of rounding is the representation limit, not the codec.
        const S ulp = ztrack_test::spacing_above(phys);
        const std::int64_t allowed = (ulp > s.factor * static_cast<S>(0.25)) ? 1 : 0;
        const std::int64_t got = zc::get_raw(s, d);
        CHECK((got - r) <= allowed && (r - got) <= allowed);
        const auto back = zc::decode(s, d);
        CHECK_TRUE(back.ok());
        const double p = ztrack_test::to_double(phys);
        DOUBLES_EQUAL(p, ztrack_test::to_double(back.value),
                      rel * std::fabs(p) + static_cast<double>(allowed) * ztrack_test::to_double(s.factor) + 1e-12);
      }
    }
  }
}

TEST(Signal, RoundTripEveryGeneratedSignalDouble) { round_trip_all_tables<double>(1e-15); }
TEST(Signal, RoundTripEveryGeneratedSignalFloat) { round_trip_all_tables<float>(2e-7); }
// Fixed: raw -> phys -> raw exact on every signal (allowed stays 0: a count is >= 1e-5 >> 2^-32)
// and decode(encode(phys)) == phys bit for bit (rel 0).
TEST(Signal, RoundTripEveryGeneratedSignalFixed) { round_trip_all_tables<ztrack::Fixed>(0.0); }

// Fixed decode of a 1/n factor is the exactly rounded raw / n: within 0.5 ulp of the decimal
// value (reference: long double r / 1000, itself within 1e-19 relative), where raw * round(0.001)
// would be off by up to 0.98 mm at the 24-bit ends; encode of that value gives raw back.
TEST(Signal, FixedDecodeOfDecimalFactorIsExactlyRounded) {
  using ztrack::Fixed;
  const auto& x = zc::gen::PoseXy<Fixed>::kPoseX;  // 24-bit signed, 0.001 m
  std::int64_t worst_ulp2 = 0;                      // in half ulps
  for (std::int64_t r = x.raw_min; r <= x.raw_max; r += 997) {
    std::array<std::uint8_t, 8> d{};
    zc::put_raw(x, r, d);
    const auto v = zc::decode(x, d);
    CHECK_TRUE(v.ok());
    const long double exact = static_cast<long double>(r) / 1000.0L * 4294967296.0L;
    const long double err2 = 2.0L * (static_cast<long double>(v.value.raw()) - exact);
    const std::int64_t e2 = static_cast<std::int64_t>(err2 < 0 ? -err2 : err2);
    worst_ulp2 = e2 > worst_ulp2 ? e2 : worst_ulp2;
    std::array<std::uint8_t, 8> e{};
    CHECK(zc::encode(x, v.value, e) == Status::Ok);
    LONGS_EQUAL(r, zc::get_raw(x, e));
  }
  CHECK(worst_ulp2 <= 1);  // <= 0.5 ulp (+ the reference's own rounding, far below 0.5 ulp)
  CHECK(ztrack::m::arith_status<Fixed>() == Status::Ok);
}

template <class S>
static void limits_and_saturation() {
  const auto& x = zc::gen::PoseXy<S>::kPoseX;  // 24-bit signed, 1 mm
  std::array<std::uint8_t, 8> d{};
  CHECK(zc::encode(x, S(-8388.608), d) == Status::Ok);
  LONGS_EQUAL(-8388608, zc::get_raw(x, d));
  CHECK(zc::encode(x, S(8388.607), d) == Status::Ok);
  LONGS_EQUAL(8388607, zc::get_raw(x, d));
  CHECK(zc::encode(x, S(9000), d) == Status::OutOfRange);
  LONGS_EQUAL(8388607, zc::get_raw(x, d));
  // -1e30 (float/double) or the most negative finite value (Fixed: -2^31, its range).
  CHECK(zc::encode(x, ztrack_test::is_fixed<S>() ? -ztrack::ScalarTraits<S>::max() : S(-1e30), d) == Status::OutOfRange);
  LONGS_EQUAL(-8388608, zc::get_raw(x, d));
  CHECK(zc::encode(x, ztrack_test::not_finite<S>(), d) == Status::NotFinite);
  LONGS_EQUAL(0, zc::get_raw(x, d));
  // Negative values and rounding to the nearest count (1 mm): -1234.5674 -> -1234567.
  CHECK(zc::encode(x, S(-1234.5674), d) == Status::Ok);
  LONGS_EQUAL(-1234567, zc::get_raw(x, d));
  DOUBLES_EQUAL(-1234.567, ztrack_test::to_double(zc::decode(x, d).value), 1e-4);
  // Heading limited to [-3.1416, 3.1416]; pi encodes inside the range.
  const auto& h = zc::gen::PoseHeading<S>::kPoseHeading;
  CHECK(zc::encode(h, ztrack::m::pi<S>(), d) == Status::Ok);
  LONGS_EQUAL(31416, zc::get_raw(h, d));
  CHECK(zc::encode(h, S(4), d) == Status::OutOfRange);
  LONGS_EQUAL(31416, zc::get_raw(h, d));
  // Asymmetric range of ACCEL_REQ: [-10, 5].
  const auto& a = zc::gen::AccelCmd<S>::kAccelReq;
  CHECK(zc::encode(a, S(7), d) == Status::OutOfRange);
  DOUBLES_EQUAL(5.0, ztrack_test::to_double(zc::decode(a, d).value), 1e-6);
  CHECK(zc::encode(a, S(-12), d) == Status::OutOfRange);
  DOUBLES_EQUAL(-10.0, ztrack_test::to_double(zc::decode(a, d).value), 1e-6);
}

TEST(Signal, LimitsSaturationNegativeDouble) { limits_and_saturation<double>(); }
TEST(Signal, LimitsSaturationNegativeFloat) { limits_and_saturation<float>(); }
// Fixed: the same counts (1 mm, 1e-4 rad, 0.001 m/s^2 are exactly rounded 1/n factors) and the
// same decodes within 1e-4 / 1e-6 (the decode of a 1/n factor is <= 0.5 ulp = 1.2e-10 off).
TEST(Signal, LimitsSaturationNegativeFixed) {
  limits_and_saturation<ztrack::Fixed>();
  ztrack::m::clear_arith_status<ztrack::Fixed>();  // the deliberately non-finite input raised kOverflow
}

template <class S>
static void nan_writes_safe_value() {
  std::array<std::uint8_t, 8> d{};
  d.fill(0xFF);
  const S nan = ztrack_test::not_finite<S>();  // +inf for Fixed (it has no NaN)
  const auto& st = zc::gen::SteeringCmd<S>::kSteerAngleCmd;
  CHECK(zc::encode(st, nan, d) == Status::NotFinite);
  LONGS_EQUAL(0, zc::get_raw(st, d));
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(zc::decode(st, d).value), 0.0);
  // GenSigStartValue is the safe value: SUPERVISOR_STATE -> FAULT (4), STANDSTILL_REQ -> HOLD (1).
  const auto& sv = zc::gen::ControllerStatus<S>::kSupervisorState;
  CHECK(zc::encode(sv, nan, d) == Status::NotFinite);
  LONGS_EQUAL(4, zc::get_raw(sv, d));
  const auto& ss = zc::gen::AccelCmd<S>::kStandstillReq;
  CHECK(zc::encode(ss, nan, d) == Status::NotFinite);
  LONGS_EQUAL(1, zc::get_raw(ss, d));
}

TEST(Signal, NanWritesSafeRawDouble) { nan_writes_safe_value<double>(); }
TEST(Signal, NanWritesSafeRawFloat) { nan_writes_safe_value<float>(); }
TEST(Signal, NanWritesSafeRawFixed) {
  nan_writes_safe_value<ztrack::Fixed>();
  ztrack::m::clear_arith_status<ztrack::Fixed>();
}

TEST(Signal, DecodeFlagsRawOutsideDbcRange) {
  const auto& h = zc::gen::PoseHeading<double>::kPoseHeading;  // raw range +-31416 of int16
  std::array<std::uint8_t, 8> d{};
  zc::put_raw(h, 32000, d);
  const auto r = zc::decode(h, d);
  CHECK(r.status == Status::OutOfRange);
  DOUBLES_EQUAL(3.2, r.value, 1e-12);
  const auto& sv = zc::gen::ControllerStatus<double>::kSupervisorState;  // 3 bits, max 4
  zc::put_raw(sv, 7, d);
  CHECK(zc::decode_raw(sv, d).status == Status::OutOfRange);
  CHECK(zc::encode_raw(sv, 9, d) == Status::OutOfRange);
  LONGS_EQUAL(4, zc::get_raw(sv, d));
}

TEST(Signal, InvalidSpecIsRefusedWithoutWriting) {
  const zc::SignalSpec<double> bad{"BAD", 60, 8, false, 1.0, 0.0, 0.0, 255.0, 0, 255, 0};  // past bit 63
  std::array<std::uint8_t, 8> d{};
  d.fill(0x5A);
  CHECK(zc::encode(bad, 3.0, d) == Status::InvalidArgument);
  CHECK(zc::encode_raw(bad, 3, d) == Status::InvalidArgument);
  for (std::uint8_t b : d) CHECK_EQUAL(0x5A, b);
  CHECK(zc::decode(bad, d).status == Status::InvalidArgument);
  const zc::SignalSpec<double> zero_factor{"Z", 0, 8, false, 0.0, 0.0, 0.0, 255.0, 0, 255, 0};
  CHECK_FALSE(zc::spec_valid(zero_factor));
}

template <class S>
static void full_width_raw_max_saturates() {
  // 63-bit unsigned, raw_max = INT64_MAX: S(raw_max) is 2^63, one past the largest raw value.
  const zc::SignalSpec<S> w{"W", 0, 63, false, S(1), S(0), S(0), static_cast<S>(INT64_MAX), 0, INT64_MAX, 0};
  CHECK_TRUE(zc::spec_valid(w));
  std::array<std::uint8_t, 8> d{};
  volatile S two63 = static_cast<S>(INT64_MAX);  // volatile: not folded at compile time
  CHECK(zc::encode(w, S(two63), d) == Status::Ok);  // within half a count of max in S arithmetic
  CHECK(zc::get_raw(w, d) == INT64_MAX);
  CHECK(zc::encode(w, S(-0.25), d) == Status::Ok);
  CHECK(zc::get_raw(w, d) == 0);
}

TEST(Signal, FullWidthRawMaxSaturatesDouble) { full_width_raw_max_saturates<double>(); }
TEST(Signal, FullWidthRawMaxSaturatesFloat) { full_width_raw_max_saturates<float>(); }

TEST(Signal, OffsetScalingLikeADbc) {
  // A temperature-style signal: 8 bit unsigned, factor 0.5, offset -40, [-40, 87.5].
  const zc::SignalSpec<double> t{"T", 20, 8, false, 0.5, -40.0, -40.0, 87.5, 0, 255, 80};
  std::array<std::uint8_t, 8> d{};
  CHECK(zc::encode(t, 21.3, d) == Status::Ok);
  LONGS_EQUAL(123, zc::get_raw(t, d));  // (21.3 + 40) / 0.5 = 122.6 -> 123
  DOUBLES_EQUAL(21.5, zc::decode(t, d).value, 1e-12);
  CHECK(zc::encode(t, std::nan(""), d) == Status::NotFinite);
  LONGS_EQUAL(80, zc::get_raw(t, d));
  DOUBLES_EQUAL(0.0, zc::decode(t, d).value, 1e-12);
}

// A signal whose bits do not fit one 32-bit window (40-bit signed at bit 4: bits 4..43) takes the
// 64-bit path of get_raw/put_raw: placement, sign extension and the neighbouring bits kept.
TEST(Signal, WideSignedSignalBeyondA32BitWindow) {
  constexpr std::int64_t kMax = (std::int64_t{1} << 39) - 1;
  const zc::SignalSpec<double> w{"W40", 4, 40, true, 1.0, 0.0, -static_cast<double>(kMax) - 1.0,
                                 static_cast<double>(kMax), -kMax - 1, kMax, 0};
  CHECK_TRUE(zc::spec_valid(w));
  CHECK_FALSE(zc::raw_fits_int32(w));
  std::array<std::uint8_t, 8> d{};
  d[0] = 0x05;  // bits 0..3 belong to another signal
  d[5] = 0xA0;  // bits 44..47 too
  d[7] = 0x77;
  zc::put_raw(w, -1, d);
  CHECK_EQUAL(0xF5, d[0]);
  for (int i = 1; i <= 4; ++i) CHECK_EQUAL(0xFF, d[static_cast<std::size_t>(i)]);
  CHECK_EQUAL(0xAF, d[5]);
  CHECK_EQUAL(0x00, d[6]);
  CHECK_EQUAL(0x77, d[7]);
  LONGS_EQUAL(-1, zc::get_raw(w, d));
  const std::int64_t values[] = {-kMax - 1, -123456789012LL, -2, 0, 1, 0x12345678ABLL, kMax};
  for (std::int64_t v : values) {
    zc::put_raw(w, v, d);
    CHECK(zc::get_raw(w, d) == v);
    CHECK_EQUAL(0x05, d[0] & 0x0F);
    CHECK_EQUAL(0xA0, d[5] & 0xF0);
    CHECK_EQUAL(0x77, d[7]);
    CHECK(zc::encode(w, static_cast<double>(v), d) == Status::Ok);
    const auto r = zc::decode(w, d);
    CHECK(r.ok());
    DOUBLES_EQUAL(static_cast<double>(v), r.value, 0.0);
  }
}

// Mutation survivors (docs/mutation-testing.md): a 32-bit signal on a byte boundary takes the
// 32-bit path with the full mask (length >= 32), signed and unsigned, both ways.
TEST(Signal, ThirtyTwoBitSignalRoundTripsThroughTheFullMask) {
  const zc::SignalSpec<double> u{"U32", 8, 32, false, 1.0, 0.0, 0.0, 4294967295.0, 0, 4294967295LL, 0};
  const zc::SignalSpec<double> s{"S32", 16, 32, true, 1.0, 0.0, -2147483648.0, 2147483647.0, -2147483648LL,
                                 2147483647LL, 0};
  std::array<std::uint8_t, 8> d{};
  d.fill(0xA5);
  zc::put_raw(u, 0xDEADBEEFLL, d);
  CHECK_EQUAL(0xA5, d[0]);  // neighbours untouched
  CHECK_EQUAL(0xEF, d[1]);
  CHECK_EQUAL(0xDE, d[4]);
  CHECK_EQUAL(0xA5, d[5]);
  CHECK(zc::get_raw(u, d) == 0xDEADBEEFLL);
  d.fill(0x00);
  zc::put_raw(s, -123456789LL, d);
  CHECK(zc::get_raw(s, d) == -123456789LL);
  CHECK_EQUAL(0x00, d[1]);
  CHECK_EQUAL(0x00, d[6]);
}
