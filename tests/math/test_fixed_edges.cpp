// Edge cases of the fixed-point helpers (math/fixed_wide.hpp, fixed_q32.hpp, fixed_elementary.hpp,
// fixed_clothoid.hpp, fixed.hpp): 128-bit shifts by 0 and >= 64 bits, carries out of the low and
// middle words, the failure returns of the division / square-root / three-factor product helpers
// at their largest operands, and the saturation / sticky-flag paths of the Q31.32 operations on
// non-finite operands and out-of-range conversions. Oracles: the compiler's unsigned __int128 and
// long double (hand-derived where noted).
#include <cmath>
#include <cstdint>
#include <limits>

#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_elementary.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/fixed_wide.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
using ztrack::Status;
namespace fx = ztrack::fixed;
namespace wide = ztrack::fixed::wide;

namespace {

__extension__ typedef unsigned __int128 u128;

constexpr std::uint64_t kAll = ~std::uint64_t{0};
constexpr std::int64_t kOne = Fixed::kOneRaw;
constexpr std::int64_t kMax = Fixed::kMaxRaw;
constexpr std::int64_t kInf = Fixed::kInfRaw;

Fixed raw(std::int64_t r) { return Fixed::from_raw(r); }
u128 to_u128(wide::U128 v) { return (static_cast<u128>(v.hi) << 64) | v.lo; }
wide::U128 from_u128(u128 v) { return wide::U128{static_cast<std::uint64_t>(v >> 64), static_cast<std::uint64_t>(v)}; }

void check_u128(u128 expected, wide::U128 actual) {
  UNSIGNED_LONGLONGS_EQUAL(static_cast<std::uint64_t>(expected >> 64), actual.hi);
  UNSIGNED_LONGLONGS_EQUAL(static_cast<std::uint64_t>(expected), actual.lo);
}

// Oracle of wide::mul_shift_i128_u64: round(|a| b / 2^n) half up with the sign of a, if < 2^63.
// The 192-bit product is T:L (T = top 128 bits, L = low 64 bits) from two compiler products.
bool oracle_mul_shift(wide::U128 a, std::uint64_t b, int n, std::int64_t& out) {
  const u128 as = to_u128(a);
  const bool negative = (as >> 127) != 0u;
  const u128 am = negative ? (~as + 1u) : as;
  const u128 p0 = static_cast<u128>(static_cast<std::uint64_t>(am)) * b;
  const u128 p1 = static_cast<u128>(static_cast<std::uint64_t>(am >> 64)) * b;
  u128 T = p1 + (p0 >> 64);  // <= (2^64-1)^2 + 2^64 - 1: no overflow
  std::uint64_t L = static_cast<std::uint64_t>(p0);
  if (n - 1 < 64) {
    const std::uint64_t L2 = L + (std::uint64_t{1} << (n - 1));
    if (L2 < L) T += 1u;
    L = L2;
  } else {
    T += static_cast<u128>(1) << (n - 1 - 64);
  }
  u128 r = 0u;
  if (n >= 64) {
    r = T >> (n - 64);
  } else {
    if ((T >> n) != 0u) return false;
    r = (T << (64 - n)) | (L >> n);
  }
  if ((r >> 63) != 0u) return false;
  const std::int64_t v = static_cast<std::int64_t>(r);
  out = negative ? -v : v;
  return true;
}

void check_mul_shift(wide::U128 a, std::uint64_t b, int n, bool expect_ok) {
  std::int64_t want = 0;
  const bool ok_oracle = oracle_mul_shift(a, b, n, want);
  CHECK_EQUAL(expect_ok, ok_oracle);  // the hand-derived verdict agrees with the oracle
  std::int64_t got = 12345;
  const bool ok = wide::mul_shift_i128_u64(a, b, n, got);
  CHECK_EQUAL(expect_ok, ok);
  if (ok) LONGS_EQUAL(want, got);
}

}  // namespace

TEST_GROUP(FixedEdges) {
  void setup() override { fx::clear_flags(); }
  void teardown() override { fx::clear_flags(); }
};

// shr/shl by 0 return the operand; shifts by >= 64 move one word across (logical, zero fill).
TEST(FixedEdges, WideShiftsByZeroAndAtLeast64) {
  const u128 a = (static_cast<u128>(0xF123456789ABCDEFull) << 64) | 0x0FEDCBA987654321ull;
  const wide::U128 w = from_u128(a);
  check_u128(a, wide::shr(w, 0));
  check_u128(a, wide::shl(w, 0));
  for (int n : {1, 31, 63, 64, 65, 100, 127}) {
    check_u128(a >> n, wide::shr(w, n));
    check_u128(a << n, wide::shl(w, n));
  }
}

// shr_round keeps the carry out of 128 bits: round((2^128 - 1) / 2^n) = 2^(128-n) for every n.
TEST(FixedEdges, WideShrRoundCarryOutOf128Bits) {
  const u128 all = ~static_cast<u128>(0);
  for (int n : {1, 2, 32, 63, 64, 65, 127}) {
    check_u128(static_cast<u128>(1) << (128 - n), wide::shr_round(from_u128(all), n));
  }
  // Ties half up below the carry: round(3 / 2) = 2, round((2^64 + 2^63) / 2^64) = 2 (tie).
  check_u128(2u, wide::shr_round(wide::U128{0u, 3u}, 1));
  check_u128(2u, wide::shr_round(wide::U128{1u, std::uint64_t{1} << 63}, 64));
  // Just below the tie rounds down: (2^64 + 2^63 - 1) / 2^64 -> 1.
  check_u128(1u, wide::shr_round(wide::U128{1u, (std::uint64_t{1} << 63) - 1u}, 64));
}

// div_u128_u64 refuses d == 0 and n.hi >= d (q, r untouched); div_round refuses a quotient of
// 2^64 - 1 that rounds up, and accepts it when it rounds down.
TEST(FixedEdges, WideDivisionRefusals) {
  std::uint64_t q = 7u, r = 9u;
  CHECK_FALSE(wide::div_u128_u64(wide::U128{0u, 5u}, 0u, q, r));
  UNSIGNED_LONGLONGS_EQUAL(7u, q);
  UNSIGNED_LONGLONGS_EQUAL(9u, r);
  CHECK_FALSE(wide::div_u128_u64(wide::U128{5u, 0u}, 5u, q, r));
  UNSIGNED_LONGLONGS_EQUAL(7u, q);
  CHECK_FALSE(wide::div_round(wide::U128{0u, 5u}, 0u, q));
  UNSIGNED_LONGLONGS_EQUAL(7u, q);
  // (2^65 - 1) / 2 = 2^64 - 1 remainder 1: a tie, rounds up to 2^64 -> false.
  CHECK_FALSE(wide::div_round(wide::U128{1u, kAll}, 2u, q));
  UNSIGNED_LONGLONGS_EQUAL(7u, q);
  // (2^64 - 1) * 3 + 1 = (2, 2^64 - 2): quotient 2^64 - 1, remainder 1 < 3/2 -> kept.
  const u128 n3 = static_cast<u128>(kAll) * 3u + 1u;
  CHECK_TRUE(wide::div_u128_u64(from_u128(n3), 3u, q, r));
  UNSIGNED_LONGLONGS_EQUAL(kAll, q);
  UNSIGNED_LONGLONGS_EQUAL(1u, r);
  CHECK_TRUE(wide::div_round(from_u128(n3), 3u, q));
  UNSIGNED_LONGLONGS_EQUAL(kAll, q);
}

// isqrt_round at the top of the range: r^2 + r (r = 2^64 - 1) stays r, one more would round to
// 2^64 and is refused, and so is 2^128 - 1.
TEST(FixedEdges, WideIsqrtRoundTopOfRange) {
  const u128 r = kAll;
  std::uint64_t out = 3u;
  CHECK_TRUE(wide::isqrt_round(from_u128(r * r + r), out));
  UNSIGNED_LONGLONGS_EQUAL(kAll, out);
  out = 3u;
  CHECK_FALSE(wide::isqrt_round(from_u128(r * r + r + 1u), out));
  UNSIGNED_LONGLONGS_EQUAL(3u, out);
  CHECK_FALSE(wide::isqrt_round(wide::U128{kAll, kAll}, out));
  UNSIGNED_LONGLONGS_EQUAL(3u, out);
  wide::U128 rem{};
  UNSIGNED_LONGLONGS_EQUAL(kAll, wide::isqrt_floor(wide::U128{kAll, kAll}, rem));
  check_u128(~static_cast<u128>(0) - r * r, rem);  // 2^65 - 2
}

// mul_u128_u64 carries from the middle word into the top one (lo.hi + hi.lo >= 2^64).
TEST(FixedEdges, WideMul128x64MiddleCarry) {
  const wide::U128 a{3u, kAll};
  const wide::U192 p = wide::mul_u128_u64(a, kAll);
  const u128 p0 = static_cast<u128>(kAll) * kAll;
  const u128 p1 = static_cast<u128>(3u) * kAll;
  const u128 T = p1 + (p0 >> 64);
  UNSIGNED_LONGLONGS_EQUAL(static_cast<std::uint64_t>(T >> 64), p.w2);
  UNSIGNED_LONGLONGS_EQUAL(static_cast<std::uint64_t>(T), p.w1);
  UNSIGNED_LONGLONGS_EQUAL(static_cast<std::uint64_t>(p0), p.w0);
  // By hand: (2^66 - 1)(2^64 - 1) = 2^130 - 2^66 - 2^64 + 1: top word 3 although hi.hi = 2 (carry).
  UNSIGNED_LONGLONGS_EQUAL(3u, p.w2);
}

// mul_shift_i128_u64: each refusal (top word set, middle word too big for n < 64, top word set at
// n = 64, top word too big for n > 64, result 2^63) and the carries of the rounding add through
// the low and middle words, against the __int128 oracle.
TEST(FixedEdges, WideMulShiftRefusalsAndRoundingCarries) {
  // n < 64: product 2^128 (top word 1) -> false; product 2^104 >> 32 = 2^72 -> false.
  check_mul_shift(wide::U128{std::uint64_t{1} << 62, 0u}, 4u, 32, false);
  check_mul_shift(wide::U128{1u, 0u}, std::uint64_t{1} << 40, 32, false);
  // n = 64: (2^127 - 2^62) 2 = 2^128 - 2^63, + 2^63 carries through both low words: 2^64 -> false.
  check_mul_shift(wide::U128{(std::uint64_t{1} << 63) - 1u, 0xC000000000000000ull}, 2u, 64, false);
  // n = 65: 2^64 (2^64 - 1) + 2^64 = 2^128: the middle word carries, 2^128 / 2^65 = 2^63 -> false.
  check_mul_shift(wide::U128{1u, 0u}, kAll, 65, false);
  // n = 66: (2^128 - 2^64 + 2^65) / 2^66 = 2^62 + 1/4 -> 2^62 (middle-word carry, then fits).
  check_mul_shift(wide::U128{1u, 0u}, kAll, 66, true);
  std::int64_t out = 0;
  CHECK_TRUE(wide::mul_shift_i128_u64(wide::U128{1u, 0u}, kAll, 66, out));
  LONGS_EQUAL(std::int64_t{1} << 62, out);
  // n = 100: 2^154 / 2^100 = 2^54; 2^164 has top word 2^36, too big after >> 36 -> false.
  check_mul_shift(wide::U128{std::uint64_t{1} << 40, 0u}, std::uint64_t{1} << 50, 100, true);
  CHECK_TRUE(wide::mul_shift_i128_u64(wide::U128{std::uint64_t{1} << 40, 0u}, std::uint64_t{1} << 50, 100, out));
  LONGS_EQUAL(std::int64_t{1} << 54, out);
  check_mul_shift(wide::U128{std::uint64_t{1} << 50, 0u}, std::uint64_t{1} << 50, 100, false);
  // Negative a: the magnitude is rounded half up, then negated: -3 * 1 / 2 -> -2.
  const wide::U128 minus3 = wide::neg(wide::U128{0u, 3u});
  check_mul_shift(minus3, 1u, 1, true);
  CHECK_TRUE(wide::mul_shift_i128_u64(minus3, 1u, 1, out));
  LONGS_EQUAL(-2, out);
  // Negative at n = 64 and n = 127 (largest shift): -(2^127 - 2^62) 2 / 2^64 refused as above;
  // -(2^126) 3 / 2^127 = -1.5 -> -2.
  check_mul_shift(wide::neg(wide::U128{(std::uint64_t{1} << 63) - 1u, 0xC000000000000000ull}), 2u, 64, false);
  check_mul_shift(wide::neg(wide::U128{std::uint64_t{1} << 62, 0u}), 3u, 127, true);
  CHECK_TRUE(wide::mul_shift_i128_u64(wide::neg(wide::U128{std::uint64_t{1} << 62, 0u}), 3u, 127, out));
  LONGS_EQUAL(-2, out);
}

// Subtracting +-inf gives the opposite infinity and raises kOverflow only.
TEST(FixedEdges, SubtractInfinity) {
  const Fixed r1 = Fixed(5) - Fixed::inf();
  LONGS_EQUAL(-kInf, r1.raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  const Fixed r2 = Fixed(5) - (-Fixed::inf());
  LONGS_EQUAL(fx::kOverflow, fx::flags());  // the negation of +inf raised it too
  LONGS_EQUAL(kInf, r2.raw());
  fx::clear_flags();
  const Fixed r3 = Fixed(5) - raw(std::numeric_limits<std::int64_t>::min());  // INT64_MIN is -inf too
  LONGS_EQUAL(kInf, r3.raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(fx::status()));
}

// A non-finite dividend: +-inf with the sign rule of the quotient, kOverflow, never kDivByZero.
TEST(FixedEdges, DivideInfinity) {
  LONGS_EQUAL(kInf, (Fixed::inf() / Fixed(2)).raw());
  LONGS_EQUAL(-kInf, (Fixed::inf() / Fixed(-2)).raw());
  LONGS_EQUAL(-kInf, (raw(-kInf) / Fixed(2)).raw());
  LONGS_EQUAL(kInf, (raw(-kInf) / Fixed(-2)).raw());
  LONGS_EQUAL(kInf, (Fixed::inf() / Fixed(0)).raw());  // inf / 0: non-finite path first
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

// Conversion of a floating-point value at the bottom and top of the range: 2^63 - 2 raw is the
// largest finite value, 2^63 - 1.5 rounds (tie, away from zero) to 2^63 - 1 = inf.
TEST(FixedEdges, FloatConversionRangeLimits) {
  const Fixed a(-1e10);
  LONGS_EQUAL(-kInf, a.raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  const Fixed b(-2147483648.0);  // -2^31: scaled = -2^63 exactly
  LONGS_EQUAL(-kInf, b.raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  if (std::numeric_limits<long double>::digits < 64) return;  // the values below need 64-bit mantissas
  const long double two32 = 4294967296.0L;
  const long double two63 = 9223372036854775808.0L;
  LONGS_EQUAL(kMax, Fixed((two63 - 2.0L) / two32).raw());
  LONGS_EQUAL(-kMax, Fixed(-(two63 - 2.0L) / two32).raw());
  LONGS_EQUAL(kMax, Fixed((two63 - 2.5L) / two32).raw());  // tie rounds up to kMax: still finite
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(kInf, Fixed((two63 - 1.0L) / two32).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(kInf, Fixed((two63 - 1.5L) / two32).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(-kInf, Fixed(-(two63 - 1.5L) / two32).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

// from_microseconds saturates when the quotient fits 64 bits but exceeds the range (3e15 us =
// 3e9 s > 2^31 s), with the sign of the input; 2e15 us = 2e9 s is exact.
TEST(FixedEdges, MicrosecondsSaturation) {
  LONGS_EQUAL(2000000000LL * kOne, fx::from_microseconds(2000000000000000LL).raw());
  LONGS_EQUAL(-2000000000LL * kOne, fx::from_microseconds(-2000000000000000LL).raw());
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(kInf, fx::from_microseconds(3000000000000000LL).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(-kInf, fx::from_microseconds(-3000000000000000LL).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

// reciprocal_count: a factor above 2/3 has round(1/f) = 1 < 2, so no count; 1/2 gives 2.
TEST(FixedEdges, ReciprocalCountAboveTwoThirds) {
  LONGS_EQUAL(2, fx::reciprocal_count(raw(kOne / 2)));
  LONGS_EQUAL(0, fx::reciprocal_count(raw(kOne / 4 * 3)));
  LONGS_EQUAL(0, fx::reciprocal_count(raw(kOne - 1)));
}

// tan next to pi/2 where the Q62 division succeeds but the quotient exceeds 2^31 (raw of pi/2 - 1
// ulp: tan = 3.41e9; pi/2 + 2 ulp: tan = -2.47e9, from mpmath): +-inf and kOverflow.
TEST(FixedEdges, TanQuotientAboveRange) {
  const std::int64_t r0 = 6746518852;  // round(pi/2 * 2^32)
  const long double tan_m1 = std::tan(static_cast<long double>(r0 - 1) / 4294967296.0L);
  const long double tan_p2 = std::tan(static_cast<long double>(r0 + 2) / 4294967296.0L);
  CHECK_TRUE(tan_m1 > 3.0e9L);   // the oracle agrees that these are beyond +-2^31
  CHECK_TRUE(tan_p2 < -2.3e9L);
  LONGS_EQUAL(kInf, fx::tan(raw(r0 - 1)).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(-kInf, fx::tan(raw(r0 + 2)).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(-kInf, fx::tan(raw(-(r0 - 1))).raw());  // odd function
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  // pi/2 - 2 ulp: tan = 1.8996e9 < 2^31, finite; bound 2^-33 + 2^-59 (1 + tan^2) ~ 6.3.
  const long double tan_m2 = std::tan(static_cast<long double>(r0 - 2) / 4294967296.0L);
  const Fixed t = fx::tan(raw(r0 - 2));
  CHECK_TRUE(t.finite());
  DOUBLES_EQUAL(static_cast<double>(tan_m2), t.to_double(), 7.0);
  LONGS_EQUAL(0u, fx::flags());
}

// asin/acos below -1 clamp to -1 (asin = -pi/2, acos = pi) and raise kDomain only.
TEST(FixedEdges, AsinAcosBelowMinusOne) {
  const long double pi = 3.14159265358979323846264338327950288L;
  const std::int64_t half_pi = std::llround(pi / 2.0L * 4294967296.0L);
  const std::int64_t pi_raw = std::llround(pi * 4294967296.0L);
  const Fixed a = fx::asin(Fixed(-2));
  CHECK_TRUE(std::llabs(a.raw() + half_pi) <= 1);
  LONGS_EQUAL(fx::kDomain, fx::flags());
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(fx::status()));
  fx::clear_flags();
  const Fixed c = fx::acos(raw(-kOne - 1));  // one ulp below -1
  CHECK_TRUE(std::llabs(c.raw() - pi_raw) <= 1);
  LONGS_EQUAL(fx::kDomain, fx::flags());
}

// floor passes +-inf through unchanged and raises nothing; finite negatives go toward -inf.
TEST(FixedEdges, FloorOfInfinityAndNegatives) {
  LONGS_EQUAL(kInf, fx::floor(Fixed::inf()).raw());
  LONGS_EQUAL(-kInf, fx::floor(raw(-kInf)).raw());
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(-2 * kOne, fx::floor(raw(-kOne - 1)).raw());
  LONGS_EQUAL(-kOne, fx::floor(raw(-kOne)).raw());
  LONGS_EQUAL(std::int64_t{2147483647} * kOne, fx::floor(Fixed::max_finite()).raw());  // 2^63 - 2^32
}

// i128_to_i64 refuses a rounded magnitude with a high word or above kMaxRaw, keeps kMaxRaw, and
// rounds negative values on the magnitude.
TEST(FixedEdges, ClothoidI128ToI64Limits) {
  std::int64_t out = 77;
  const u128 max_q60 = static_cast<u128>(static_cast<std::uint64_t>(kMax)) << 60;
  CHECK_TRUE(fx::detail::i128_to_i64(from_u128(max_q60), 60, out));
  LONGS_EQUAL(kMax, out);
  CHECK_TRUE(fx::detail::i128_to_i64(wide::neg(from_u128(max_q60)), 60, out));
  LONGS_EQUAL(-kMax, out);
  out = 77;
  // (kMax + 1/2) 2^60 rounds up to 2^63 - 1 = kInfRaw: refused.
  CHECK_FALSE(fx::detail::i128_to_i64(from_u128(max_q60 + (static_cast<u128>(1) << 59)), 60, out));
  CHECK_FALSE(fx::detail::i128_to_i64(wide::neg(from_u128(max_q60 + (static_cast<u128>(1) << 59))), 60, out));
  // 2^124 / 2^60 = 2^64: high word set.
  CHECK_FALSE(fx::detail::i128_to_i64(from_u128(static_cast<u128>(1) << 124), 60, out));
  LONGS_EQUAL(77, out);
  // -(1.5 * 2^60) / 2^60 -> -2 (half away from zero).
  CHECK_TRUE(fx::detail::i128_to_i64(wide::neg(from_u128(static_cast<u128>(3) << 59)), 60, out));
  LONGS_EQUAL(-2, out);
}

// ceil_pieces: a non-finite length-curvature product counts as too many pieces; 4096 is the last
// accepted count.
TEST(FixedEdges, ClothoidCeilPiecesLimits) {
  LONGS_EQUAL(fx::kClothoidMaxPieces + 1, fx::detail::ceil_pieces(Fixed::inf()));
  LONGS_EQUAL(fx::kClothoidMaxPieces + 1, fx::detail::ceil_pieces(raw(-kInf)));
  LONGS_EQUAL(fx::kClothoidMaxPieces, fx::detail::ceil_pieces(raw(std::int64_t{fx::kClothoidMaxPieces} << 32)));
  LONGS_EQUAL(fx::kClothoidMaxPieces + 1, fx::detail::ceil_pieces(raw((std::int64_t{fx::kClothoidMaxPieces} << 32) + 1)));
  LONGS_EQUAL(1, fx::detail::ceil_pieces(raw(1)));
  LONGS_EQUAL(0, fx::detail::ceil_pieces(Fixed{}));
}

// clothoid_integral: each non-finite input alone gives NotFinite, kOverflow and J reset to 0.
TEST(FixedEdges, ClothoidNonFiniteEachInput) {
  const Fixed one(1);
  const Fixed args[3][3] = {{Fixed::inf(), one, one}, {one, raw(-kInf), one}, {one, one, Fixed::inf()}};
  for (const auto& a : args) {
    fx::clear_flags();
    Fixed jr = Fixed(3), ji = Fixed(4);
    LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(fx::clothoid_integral(a[0], a[1], a[2], jr, ji)));
    LONGS_EQUAL(0, jr.raw());
    LONGS_EQUAL(0, ji.raw());
    LONGS_EQUAL(fx::kOverflow, fx::flags());
  }
}

// clothoid_integral: a curvature-length product that overflows the range counts as too many
// pieces: OutOfRange with kDomain (and the product's own kOverflow), J = 0.
TEST(FixedEdges, ClothoidTurningOverflowIsOutOfRange) {
  Fixed jr = Fixed(3), ji = Fixed(4);
  // k0 s = 2^20 * 2^12 = 2^32 > 2^31: the product saturates to +inf.
  const Status st = fx::clothoid_integral(Fixed(1 << 20), Fixed(0), Fixed(1 << 12), jr, ji);
  LONGS_EQUAL(static_cast<int>(Status::OutOfRange), static_cast<int>(st));
  LONGS_EQUAL(0, jr.raw());
  LONGS_EQUAL(0, ji.raw());
  LONGS_EQUAL(fx::kOverflow | fx::kDomain, fx::flags());
}

// fresnel(+-inf) = +-1/2 for both C and S (the limits), no flag.
TEST(FixedEdges, FresnelOfInfinities) {
  Fixed C, S;
  fx::fresnel(raw(-kInf), C, S);
  LONGS_EQUAL(-kOne / 2, C.raw());
  LONGS_EQUAL(-kOne / 2, S.raw());
  fx::fresnel(Fixed::inf(), C, S);
  LONGS_EQUAL(kOne / 2, C.raw());
  LONGS_EQUAL(kOne / 2, S.raw());
  LONGS_EQUAL(0u, fx::flags());
}
