// Pins the Q31.32 Scalar's arithmetic (math/fixed_q32.hpp, math/fixed_wide.hpp): exact add/sub,
// rounding of * and / (nearest, ties away from zero), saturation with the sticky overflow flag,
// division by zero, conversions, min/max, and the 128-bit helpers against the compiler's
// __int128 on random operands.
#include <cstdint>
#include <limits>

#include "ztrack/math/fixed.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
using ztrack::Status;
namespace fx = ztrack::fixed;
namespace wide = ztrack::fixed::wide;

namespace {

constexpr std::int64_t kOne = Fixed::kOneRaw;
Fixed raw(std::int64_t r) { return Fixed::from_raw(r); }

// SplitMix64: deterministic operands.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;
u128 to_u128(wide::U128 v) { return (static_cast<u128>(v.hi) << 64) | v.lo; }

}  // namespace

TEST_GROUP(FixedArith) {
  void setup() override { fx::clear_flags(); }
};

TEST(FixedArith, ConstantsAndLimits) {
  LONGS_EQUAL(kOne, Fixed(1).raw());
  LONGS_EQUAL(kOne / 2, ztrack::c<Fixed>(0.5).raw());
  LONGS_EQUAL(13493037705LL, ztrack::m::pi<Fixed>().raw());  // round(pi 2^32)
  LONGS_EQUAL(2 * 13493037705LL, ztrack::m::two_pi<Fixed>().raw());
  LONGS_EQUAL(1, ztrack::m::epsilon<Fixed>().raw());
  LONGS_EQUAL(std::numeric_limits<std::int64_t>::max() - 1, ztrack::ScalarTraits<Fixed>::max().raw());
  CHECK_TRUE(ztrack::m::isfinite(ztrack::ScalarTraits<Fixed>::max()));
  CHECK_TRUE(ztrack::m::isfinite(-ztrack::ScalarTraits<Fixed>::max()));
  CHECK_FALSE(ztrack::m::isfinite(Fixed::inf()));
  CHECK_FALSE(raw(std::numeric_limits<std::int64_t>::min()).finite());
  LONGS_EQUAL(0u, fx::flags());
  // Any operation on +-inf, even a negation, raises kOverflow again (the value is meaningless).
  CHECK_FALSE(ztrack::m::isfinite(-Fixed::inf()));
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

TEST(FixedArith, ExactAddSubAndNegation) {
  const Fixed a = raw(0x123456789ABCDEFLL), b = raw(-0x0FEDCBA987654321LL);
  LONGS_EQUAL(0x123456789ABCDEFLL - 0x0FEDCBA987654321LL, (a + b).raw());
  LONGS_EQUAL(0x123456789ABCDEFLL + 0x0FEDCBA987654321LL, (a - b).raw());
  LONGS_EQUAL(-0x123456789ABCDEFLL, (-a).raw());
  const Fixed mx = Fixed::max_finite();
  LONGS_EQUAL(mx.raw(), (mx + Fixed{}).raw());
  LONGS_EQUAL(0, (mx + (-mx)).raw());
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedArith, AddOverflowSaturatesAndIsReported) {
  const Fixed mx = Fixed::max_finite();
  const Fixed r = mx + Fixed::epsilon();
  LONGS_EQUAL(Fixed::kInfRaw, r.raw());
  CHECK_FALSE(r.finite());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  CHECK(Status::NotFinite == fx::status());
  CHECK(Status::NotFinite == ztrack::m::arith_status<Fixed>());
  ztrack::m::clear_arith_status<Fixed>();
  CHECK(Status::Ok == fx::status());
  LONGS_EQUAL(-Fixed::kInfRaw, ((-mx) - Fixed::epsilon()).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  // Sticky: a later valid operation does not clear it; non-finite operands propagate.
  const Fixed inf = mx + mx;
  const Fixed after = Fixed(1) + Fixed(2);
  LONGS_EQUAL(3 * kOne, after.raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  CHECK_FALSE((inf - Fixed(5)).finite());
  CHECK_FALSE((inf * Fixed(0.5)).finite());
  CHECK_FALSE((Fixed(3) / inf).finite());
  CHECK_FALSE((-inf).finite());
}

TEST(FixedArith, MulRoundsToNearestTiesAwayFromZero) {
  // 2^-32 * 0.5 = 2^-33: a tie, rounds away from zero to 2^-32 (and -2^-32 for the negative).
  LONGS_EQUAL(1, (raw(1) * Fixed(0.5)).raw());
  LONGS_EQUAL(-1, (raw(-1) * Fixed(0.5)).raw());
  LONGS_EQUAL(-1, (raw(1) * Fixed(-0.5)).raw());
  // Below the tie rounds to zero: 2^-32 * (0.5 - 2^-32).
  LONGS_EQUAL(0, (raw(1) * raw(kOne / 2 - 1)).raw());
  LONGS_EQUAL(0, (raw(-1) * raw(kOne / 2 - 1)).raw());
  // 3 ulp * 0.5 = 1.5 ulp -> 2 ulp; -> -2 ulp for the negative: (-a) b == -(a b).
  LONGS_EQUAL(2, (raw(3) * Fixed(0.5)).raw());
  LONGS_EQUAL(-2, (raw(-3) * Fixed(0.5)).raw());
  LONGS_EQUAL(-6 * kOne, (Fixed(2) * Fixed(-3)).raw());
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedArith, MulOverflowSaturatesAndIsReported) {
  const Fixed big = Fixed(65536);  // 2^16: its square is 2^32, outside +-2^31
  LONGS_EQUAL(Fixed::kInfRaw, (big * big).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(-Fixed::kInfRaw, (big * -big).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  // The largest product that fits: 46340.95^2 < 2^31.
  const Fixed r = Fixed(46340) * Fixed(46340);
  LONGS_EQUAL(46340LL * 46340LL * kOne, r.raw());
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedArith, DivRoundsToNearestTiesAwayFromZero) {
  LONGS_EQUAL(kOne / 3 + 0, (Fixed(1) / Fixed(3)).raw());  // 1431655765.33 -> ...65
  LONGS_EQUAL(2 * kOne / 3 + 1, (Fixed(2) / Fixed(3)).raw());  // 2863311530.67 -> ...31
  LONGS_EQUAL(-(2 * kOne / 3 + 1), (Fixed(-2) / Fixed(3)).raw());
  // raw 1 / 2 = 2^-33: a tie, away from zero.
  LONGS_EQUAL(1, (raw(1) / Fixed(2)).raw());
  LONGS_EQUAL(-1, (raw(-1) / Fixed(2)).raw());
  LONGS_EQUAL(-1, (raw(1) / Fixed(-2)).raw());
  LONGS_EQUAL(0, (raw(1) / Fixed(3)).raw());
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedArith, DivByZeroAndDivOverflowAreReported) {
  LONGS_EQUAL(Fixed::kInfRaw, (Fixed(1) / Fixed{}).raw());
  LONGS_EQUAL(fx::kDivByZero, fx::flags());
  CHECK(Status::NotFinite == fx::status());
  fx::clear_flags();
  LONGS_EQUAL(-Fixed::kInfRaw, (Fixed(-1) / Fixed{}).raw());
  LONGS_EQUAL(Fixed::kInfRaw, (Fixed{} / Fixed{}).raw());
  LONGS_EQUAL(fx::kDivByZero, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(Fixed::kInfRaw, (Fixed(1000000) / raw(1)).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

TEST(FixedArith, ConversionsRoundAndSaturate) {
  // Ties (k + 1/2 ulp) round away from zero, not to even.
  LONGS_EQUAL(1, Fixed(0.5 / 4294967296.0).raw());
  LONGS_EQUAL(-1, Fixed(-0.5 / 4294967296.0).raw());
  LONGS_EQUAL(2, Fixed(1.5 / 4294967296.0).raw());
  LONGS_EQUAL(3, Fixed(2.5 / 4294967296.0).raw());
  LONGS_EQUAL(-3, Fixed(-2.5 / 4294967296.0).raw());
  LONGS_EQUAL(0, Fixed(0.49 / 4294967296.0).raw());
  LONGS_EQUAL(2, Fixed(2.49 / 4294967296.0).raw());
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(Fixed::kInfRaw, Fixed(1e15).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(Fixed::kInfRaw, Fixed(2147483648).raw());  // 2^31
  LONGS_EQUAL(-Fixed::kInfRaw, Fixed(-2147483648LL).raw());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(2147483647LL * kOne, Fixed(2147483647).raw());
  LONGS_EQUAL(0, Fixed(std::numeric_limits<double>::quiet_NaN()).raw());
  LONGS_EQUAL(fx::kDomain, fx::flags());
  CHECK(Status::InvalidArgument == fx::status());
  DOUBLES_EQUAL(-1234.5678, Fixed(-1234.5678).to_double(), 1.2e-10);
  LONGS_EQUAL(-7, Fixed(-7.9).trunc_int());
}

TEST(FixedArith, FloorFmodAbsAreExact) {
  LONGS_EQUAL(-2 * kOne, ztrack::m::floor(Fixed(-1.25)).raw());
  LONGS_EQUAL(1 * kOne, ztrack::m::floor(Fixed(1.75)).raw());
  LONGS_EQUAL(-1 * kOne, ztrack::m::floor(raw(-1)).raw());
  // fmod: exact, sign of x.
  LONGS_EQUAL(Fixed(7.5).raw() % Fixed(2).raw(), ztrack::m::fmod(Fixed(7.5), Fixed(2)).raw());
  LONGS_EQUAL(-Fixed(1.5).raw(), ztrack::m::fmod(Fixed(-7.5), Fixed(2)).raw());
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(0, ztrack::m::fmod(Fixed(1), Fixed{}).raw());
  LONGS_EQUAL(fx::kDivByZero, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(Fixed::kInfRaw, ztrack::m::abs(-Fixed::inf()).raw());
  LONGS_EQUAL(Fixed::max_finite().raw(), ztrack::m::abs(-Fixed::max_finite()).raw());
  // wrap_pi through the seam: [-pi, pi).
  const Fixed w = ztrack::m::wrap_pi(Fixed(7));
  LONGS_EQUAL(Fixed(7).raw() - ztrack::m::two_pi<Fixed>().raw(), w.raw());
}

TEST(FixedArith, MinMaxClampAndComparisons) {
  CHECK(ztrack::m::min(Fixed(-2), Fixed(3)) == Fixed(-2));
  CHECK(ztrack::m::max(Fixed(-2), Fixed(3)) == Fixed(3));
  CHECK(ztrack::m::clamp(Fixed(5), Fixed(-1), Fixed(1)) == Fixed(1));
  CHECK(-Fixed::max_finite() < Fixed::max_finite());
  CHECK(raw(-1) < Fixed{});
  CHECK(raw(1) > Fixed{});
}

TEST(FixedArith, MicrosecondsConvertExactly) {
  // One hour: 3.6e9 us (beyond Fixed(int) range) is exactly 3600 s.
  LONGS_EQUAL(3600LL * kOne, fx::from_microseconds(3600000000LL).raw());
  LONGS_EQUAL(-3600LL * kOne, fx::from_microseconds(-3600000000LL).raw());
  // 10 ms: round(0.01 2^32) = round(42949672.96) = 42949673.
  LONGS_EQUAL(42949673LL, fx::from_microseconds(10000).raw());
  LONGS_EQUAL(4295LL, fx::from_microseconds(1).raw());  // 4294.967296 -> 4295
  LONGS_EQUAL(10000, fx::to_microseconds(fx::from_microseconds(10000)));
  LONGS_EQUAL(3600000000LL, fx::to_microseconds(Fixed(3600)));
  LONGS_EQUAL(-1, fx::to_microseconds(raw(-4295)));  // -1.0000076 us
  LONGS_EQUAL(0u, fx::flags());
  CHECK_FALSE(fx::from_microseconds(std::numeric_limits<std::int64_t>::max()).finite());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}

TEST(FixedArith, IeeeTraitsReportOk) {
  CHECK(Status::Ok == ztrack::m::arith_status<double>());
  CHECK(Status::Ok == ztrack::m::arith_status<float>());
  ztrack::m::clear_arith_status<double>();
}

TEST(FixedArith, WideMulDivSqrtMatchInt128) {
  Rng rng{42};
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t a = rng.next() >> (rng.next() & 63u), b = rng.next() >> (rng.next() & 63u);
    CHECK(to_u128(wide::mul_u64(a, b)) == static_cast<u128>(a) * b);
    const std::uint64_t d = b | 1u;
    const wide::U128 n{rng.next() % d, rng.next()};
    std::uint64_t q = 0, r = 0;
    CHECK_TRUE(wide::div_u128_u64(n, d, q, r));
    const u128 nn = to_u128(n);
    CHECK(q == static_cast<std::uint64_t>(nn / d));
    CHECK(r == static_cast<std::uint64_t>(nn % d));
    // Short quotients (the pre-shift path): n.hi = 0 or small, any size relation to d.
    const wide::U128 n2{(rng.next() & 1u) ? 0u : (rng.next() % d) >> (rng.next() & 63u),
                        rng.next() >> (rng.next() & 63u)};
    CHECK_TRUE(wide::div_u128_u64(n2, d, q, r));
    CHECK(q == static_cast<std::uint64_t>(to_u128(n2) / d));
    CHECK(r == static_cast<std::uint64_t>(to_u128(n2) % d));
    std::uint64_t s = 0;
    const wide::U128 m{rng.next() >> 1, rng.next()};
    CHECK_TRUE(wide::isqrt_round(m, s));
    // round-to-nearest: (s - 1/2)^2 <= m < (s + 1/2)^2, i.e. 4m in [(2s-1)^2, (2s+1)^2).
    const u128 mm = to_u128(m);
    const u128 lo2 = static_cast<u128>(2 * static_cast<u128>(s) - 1) * (2 * static_cast<u128>(s) - 1);
    const u128 hi2 = static_cast<u128>(2 * static_cast<u128>(s) + 1) * (2 * static_cast<u128>(s) + 1);
    CHECK(s == 0 || (mm >> 126) != 0 || (4 * mm >= lo2));
    CHECK((mm >> 126) != 0 || 4 * mm < hi2);
  }
}

TEST(FixedArith, MulDivMatchExactRoundingOnRandomOperands) {
  Rng rng{7};
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t a = static_cast<std::int64_t>(rng.next()) >> (rng.next() % 40u);
    const std::int64_t b = static_cast<std::int64_t>(rng.next()) >> (20u + rng.next() % 40u);
    fx::clear_flags();
    const Fixed p = raw(a) * raw(b);
    // Exact: round(a b / 2^32) ties away, or saturation with the flag.
    const i128 e = static_cast<i128>(a) * b;
    const u128 em = static_cast<u128>(e < 0 ? -e : e);
    const u128 rm = (em + (static_cast<u128>(1) << 31)) >> 32;
    if (rm <= static_cast<u128>(Fixed::kMaxRaw) && a != std::numeric_limits<std::int64_t>::min()) {
      const std::int64_t expect = e < 0 ? -static_cast<std::int64_t>(rm) : static_cast<std::int64_t>(rm);
      if (raw(a).finite()) {
        LONGS_EQUAL(expect, p.raw());
        LONGS_EQUAL(0u, fx::flags());
      }
    } else if (raw(a).finite()) {
      CHECK_FALSE(p.finite());
      LONGS_EQUAL(fx::kOverflow, fx::flags());
    }
    if (b != 0 && raw(a).finite()) {
      fx::clear_flags();
      const Fixed q = raw(a) / raw(b);
      const u128 num = static_cast<u128>(a < 0 ? -static_cast<i128>(a) : a) << 32;
      const u128 den = static_cast<u128>(b < 0 ? -static_cast<i128>(b) : b);
      const u128 qq = num / den, rr = num % den;
      const u128 qr = qq + (2 * rr >= den ? 1 : 0);
      if (qr <= static_cast<u128>(Fixed::kMaxRaw)) {
        const bool neg = (a < 0) != (b < 0);
        LONGS_EQUAL(neg ? -static_cast<std::int64_t>(qr) : static_cast<std::int64_t>(qr), q.raw());
        LONGS_EQUAL(0u, fx::flags());
      } else {
        CHECK_FALSE(q.finite());
        LONGS_EQUAL(fx::kOverflow, fx::flags());
      }
    }
  }
}

// A saturated (non-finite) operand never yields a number that looks valid: sin, cos, sincos, tan
// and fmod give 0 with kDomain, sqrt and hypot +inf with kOverflow (sqrt of a negative value: 0,
// kDomain), a time of +-inf s +-INT64_MAX us with kOverflow; fixed::status() maps the flags.
TEST(FixedArith, ElementaryFunctionsOfANonFiniteOperand) {
  const Fixed inf = Fixed::inf();
  const Fixed ninf = -inf;  // negating a saturated value raises kOverflow itself: done before clearing
  const Fixed one(1);
  for (const Fixed x : {inf, ninf}) {
    fx::clear_flags();
    LONGS_EQUAL(0, fx::sin(x).raw());
    LONGS_EQUAL(0, fx::cos(x).raw());
    LONGS_EQUAL(0, fx::tan(x).raw());
    Fixed s = one, c = one;
    fx::sincos(x, s, c);
    LONGS_EQUAL(0, s.raw());
    LONGS_EQUAL(0, c.raw());
    LONGS_EQUAL(0, fx::fmod(x, one).raw());
    LONGS_EQUAL(0, fx::fmod(one, x).raw());
    LONGS_EQUAL(fx::kDomain, fx::flags());
    CHECK(fx::status() == Status::InvalidArgument);
    fx::clear_flags();
    CHECK_FALSE(fx::hypot(x, one).finite());
    CHECK_FALSE(fx::hypot(one, x).finite());
    CHECK(fx::hypot(one, x).raw() > 0);
    LONGS_EQUAL(fx::kOverflow, fx::flags());
    CHECK(fx::status() == Status::NotFinite);
  }
  fx::clear_flags();
  CHECK_FALSE(fx::sqrt(inf).finite());
  CHECK(fx::sqrt(inf).raw() > 0);
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(0, fx::sqrt(ninf).raw());
  LONGS_EQUAL(0, fx::sqrt(raw(-1)).raw());
  LONGS_EQUAL(fx::kDomain, fx::flags());
  fx::clear_flags();
  CHECK(fx::to_microseconds(inf) == std::numeric_limits<std::int64_t>::max());
  CHECK(fx::to_microseconds(ninf) == -std::numeric_limits<std::int64_t>::max());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
}
