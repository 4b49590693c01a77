// Worst error of every integer-only primitive of the Q31.32 Scalar over its full input range,
// measured against the exact value (x86-64 long double libm, and the core's own double
// algorithms planner::fresnel / planner::clothoid_integral instantiated in long double), in
// ulp = 2^-32. Each bound is the final rounding (0.5 ulp; 1 ulp for asin/acos, which round
// twice) plus the method's internal error derived in math/fixed_elementary.hpp and
// math/fixed_clothoid.hpp (docs/fixed-point.md lists the derivations and the measured values,
// which these tests print).
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/planner/fresnel.hpp"
#include "ztrack/planner/segment_eval.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
using ztrack::Status;
namespace fx = ztrack::fixed;
using ld = long double;

namespace {

constexpr ld kScale = 4294967296.0L;  // 2^32
Fixed raw(std::int64_t r) { return Fixed::from_raw(r); }
ld val(Fixed x) { return static_cast<ld>(x.raw()) / kScale; }
/// |x - exact| in ulp.
double ulp_err(Fixed x, ld exact) { return static_cast<double>(fabsl(static_cast<ld>(x.raw()) - exact * kScale)); }

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Random raw value with magnitude in the binade [2^b, 2^(b+1)), random sign.
  std::int64_t binade(int b) {
    const std::uint64_t top = std::uint64_t{1} << b;
    const std::uint64_t m = top | (b == 0 ? 0u : (next() & (top - 1u)));
    const std::int64_t v = static_cast<std::int64_t>(m);
    return (next() & 1u) ? -v : v;
  }
};

struct Worst {
  const char* name;
  double err = 0.0;
  double at = 0.0;
  long n = 0;
  void add(double e, double x) {
    ++n;
    if (e > err) {
      err = e;
      at = x;
    }
  }
  ~Worst() { std::printf("\n  %-22s worst %.7f ulp at %.9g (%ld points)", name, err, at, n); }
};

}  // namespace

TEST_GROUP(FixedPrimitives) {
  void setup() override { fx::clear_flags(); }
};

// sin, cos: reduction with 1/(2 pi) in Q0.128 (< 2^-64 turn), Taylor series in Q2.62 (truncation
// 4.6e-17, ~30 roundings 3.3e-18): internal < 5e-17 = 2.2e-7 ulp; bound 0.5 + 1e-6 ulp.
TEST(FixedPrimitives, SinCosWorstErrorFullRange) {
  const double bound = 0.5 + 1e-6;
  Worst ws{"sin"}, wc{"cos"};
  auto check = [&](Fixed x) {
    const ld xl = val(x);
    Fixed s, c;
    fx::sincos(x, s, c);
    CHECK(s == ztrack::m::sin(x));
    CHECK(c == ztrack::m::cos(x));
    const double es = ulp_err(s, sinl(xl)), ec = ulp_err(c, cosl(xl));
    ws.add(es, static_cast<double>(xl));
    wc.add(ec, static_cast<double>(xl));
    if (es > bound || ec > bound) {
      std::printf("\n  x=%.17Lg sin err %.9f cos err %.9f", xl, es, ec);
      FAIL("sin/cos error above bound");
    }
  };
  // Dense over [-8 pi, 8 pi] (odd raw step so every low-bit pattern occurs).
  const std::int64_t lim = static_cast<std::int64_t>(8.0L * 3.14159265358979323846L * kScale);
  for (std::int64_t r = -lim; r <= lim; r += 215983) check(raw(r));
  // Every binade of the range, 2000 random values each, both signs (up to |x| < 2^31).
  Rng rng{1};
  for (int b = 0; b < 63; ++b)
    for (int i = 0; i < 2000; ++i) check(raw(rng.binade(b)));
  check(Fixed::max_finite());
  check(-Fixed::max_finite());
  LONGS_EQUAL(0u, fx::flags());
}

// tan = sin/cos of the Q62 values, one rounded division: bound 0.5 ulp + 2.2e-7 (1/|cos| +
// |sin|/cos^2) ulp (the Q62 error of sin and cos, 5e-17, through the quotient).
TEST(FixedPrimitives, TanWorstError) {
  Worst wt{"tan (|x| <= 1.5)"};
  const std::int64_t lim = static_cast<std::int64_t>(1.5L * kScale);
  for (std::int64_t r = -lim; r <= lim; r += 21479) {
    const Fixed x = raw(r);
    const ld xl = val(x);
    const ld s = sinl(xl), c = cosl(xl);
    const double bound = 0.5 + 2.2e-7 * static_cast<double>(1.0L / fabsl(c) + fabsl(s) / (c * c));
    const double e = ulp_err(ztrack::m::tan(x), tanl(xl));
    wt.add(e, static_cast<double>(xl));
    if (e > bound) FAIL("tan error above bound");
  }
  LONGS_EQUAL(0u, fx::flags());
  // Next to pi/2 tan exceeds the range: saturated and reported.
  const Fixed half_pi = raw(6746518852LL);  // round(pi/2 2^32)
  CHECK_FALSE(ztrack::m::tan(half_pi).finite());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
}

// atan2: 48 CORDIC steps in Q3.61: residual atan(2^-47) = 7.1e-15, truncated shifts and table
// rounding < 6e-17: internal < 7.2e-15 = 3.1e-5 ulp; bound 0.5 + 3.2e-5 ulp.
TEST(FixedPrimitives, Atan2WorstErrorAllQuadrantsAllScales) {
  const double bound = 0.5 + 3.2e-5;
  Worst wa{"atan2"}, wt{"atan"};
  Rng rng{2};
  for (int i = 0; i < 400000; ++i) {
    // y, x from independent binades: every ratio and magnitude, both signs.
    const Fixed y = raw(rng.binade(static_cast<int>(rng.next() % 63u)));
    const Fixed x = raw(rng.binade(static_cast<int>(rng.next() % 63u)));
    const double e = ulp_err(ztrack::m::atan2(y, x), atan2l(val(y), val(x)));
    wa.add(e, static_cast<double>(val(y) / val(x)));
    if (e > bound) FAIL("atan2 error above bound");
  }
  // Dense angles on circles of radius 1 and 1000.
  for (int i = 0; i < 200000; ++i) {
    const ld th = -3.14159265358979323846L + 6.28318530717958647692L * (i + 0.5L) / 200000.0L;
    for (ld rad : {1.0L, 1000.0L}) {
      const Fixed y(rad * sinl(th)), x(rad * cosl(th));
      const double e = ulp_err(ztrack::m::atan2(y, x), atan2l(val(y), val(x)));
      wa.add(e, static_cast<double>(th));
      if (e > bound) FAIL("atan2 error above bound");
    }
  }
  for (int b = 0; b < 63; ++b)
    for (int i = 0; i < 500; ++i) {
      const Fixed x = raw(rng.binade(b));
      const double e = ulp_err(ztrack::m::atan(x), atanl(val(x)));
      wt.add(e, static_cast<double>(val(x)));
      if (e > bound) FAIL("atan error above bound");
    }
  // Axes and the origin (IEEE conventions; pi for y = 0, x < 0).
  LONGS_EQUAL(0, ztrack::m::atan2(Fixed{}, Fixed{}).raw());
  LONGS_EQUAL(0, ztrack::m::atan2(Fixed{}, Fixed(3)).raw());
  LONGS_EQUAL(13493037705LL, ztrack::m::atan2(Fixed{}, Fixed(-3)).raw());
  LONGS_EQUAL(6746518852LL, ztrack::m::atan2(Fixed(2), Fixed{}).raw());
  LONGS_EQUAL(-6746518852LL, ztrack::m::atan2(Fixed(-2), Fixed{}).raw());
  LONGS_EQUAL(0u, fx::flags());
}

// asin, acos = atan2 of (x, sqrt(1 - x^2)) with the square root correctly rounded from the exact
// product (1 - x)(1 + x): 0.5 ulp there moves the angle by at most 0.5 |x| ulp, then atan2's
// bound: 1.0 + 3.2e-5 ulp.
TEST(FixedPrimitives, AsinAcosWorstError) {
  const double bound = 1.0 + 3.2e-5;
  Worst ws{"asin"}, wc{"acos"};
  for (std::int64_t r = -Fixed::kOneRaw; r <= Fixed::kOneRaw; r += 10007) {
    const Fixed x = raw(r);
    const ld xl = val(x);
    const double es = ulp_err(ztrack::m::asin(x), asinl(xl)), ec = ulp_err(ztrack::m::acos(x), acosl(xl));
    ws.add(es, static_cast<double>(xl));
    wc.add(ec, static_cast<double>(xl));
    if (es > bound || ec > bound) FAIL("asin/acos error above bound");
  }
  for (std::int64_t r : {-Fixed::kOneRaw, -Fixed::kOneRaw + 1, Fixed::kOneRaw - 1, Fixed::kOneRaw}) {
    const Fixed x = raw(r);
    CHECK(ulp_err(ztrack::m::asin(x), asinl(val(x))) <= bound);
    CHECK(ulp_err(ztrack::m::acos(x), acosl(val(x))) <= bound);
  }
  LONGS_EQUAL(0u, fx::flags());
  // Outside [-1, 1]: reported, clamped.
  LONGS_EQUAL(6746518852LL, ztrack::m::asin(Fixed(1.5)).raw());
  LONGS_EQUAL(fx::kDomain, fx::flags());
  CHECK(Status::InvalidArgument == fx::status());
  fx::clear_flags();
}

// sqrt and hypot are correctly rounded (integer square root of 128 bits): error <= 0.5 ulp,
// checked exactly in integers: 4 n lies in [(2r - 1)^2, (2r + 1)^2).
TEST(FixedPrimitives, SqrtHypotCorrectlyRoundedFullRange) {
  __extension__ typedef unsigned __int128 u128;
  auto rounded_ok = [](u128 n, std::uint64_t r) {
    const u128 lo = (2 * static_cast<u128>(r) - 1) * (2 * static_cast<u128>(r) - 1);
    const u128 hi = (2 * static_cast<u128>(r) + 1) * (2 * static_cast<u128>(r) + 1);
    return (r == 0 || 4 * n >= lo) && 4 * n < hi;
  };
  Worst wq{"sqrt"}, wh{"hypot"};
  Rng rng{3};
  for (int b = 0; b < 63; ++b)
    for (int i = 0; i < 4000; ++i) {
      std::int64_t r = rng.binade(b);
      if (r < 0) r = -r;
      const Fixed x = raw(r);
      const Fixed q = ztrack::m::sqrt(x);
      CHECK_TRUE(rounded_ok(static_cast<u128>(r) << 32, static_cast<std::uint64_t>(q.raw())));
      wq.add(ulp_err(q, sqrtl(val(x))), static_cast<double>(val(x)));
      // hypot: both operands below 2^62 raw so the result stays in range.
      const Fixed a = raw(rng.binade(b % 62)), c = raw(rng.binade(static_cast<int>(rng.next() % 62u)));
      const Fixed h = ztrack::m::hypot(a, c);
      const u128 am = static_cast<u128>(a.raw() < 0 ? -a.raw() : a.raw());
      const u128 cm = static_cast<u128>(c.raw() < 0 ? -c.raw() : c.raw());
      const u128 sq = am * am + cm * cm;
      CHECK_TRUE(rounded_ok(sq, static_cast<std::uint64_t>(h.raw())));
      wh.add(ulp_err(h, hypotl(val(a), val(c))), static_cast<double>(val(a)));
    }
  CHECK(wq.err <= 0.5);
  CHECK(wh.err <= 0.5);
  LONGS_EQUAL(0u, fx::flags());
  LONGS_EQUAL(0, ztrack::m::sqrt(Fixed(-1)).raw());
  LONGS_EQUAL(fx::kDomain, fx::flags());
  fx::clear_flags();
  CHECK_FALSE(ztrack::m::hypot(Fixed::max_finite(), Fixed::max_finite()).finite());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
  LONGS_EQUAL(5 * Fixed::kOneRaw, ztrack::m::hypot(Fixed(3), Fixed(-4)).raw());
}

// Fresnel: |x| < 6 piecewise series (internal error < x (7.7e-17 + 2.6e-17 N), N <= 114: < 1.8e-14
// = 7.7e-5 ulp), |x| >= 6 asymptotic (truncation < 3e-16, Horner roundings < 2e-18): bound
// 0.5 + 1e-4 ulp, plus the reference's own error: planner::fresnel<long double> up to |x| = 2^24,
// whose rounded x*x moves the phase by (pi/2) x^2 2^-64 and the result by < |x| 2^-65, i.e.
// |x| 2^-33 ulp; beyond 2^24, the asymptotic series in long double with the phase from the exact
// integer square (error < 1e-6 ulp).
TEST(FixedPrimitives, FresnelWorstErrorFullRange) {
  const double bound = 0.5 + 1e-4;
  Worst wc{"fresnel C"}, ws{"fresnel S"};
  auto check = [&](Fixed x, ld c_ref, ld s_ref, double ref_err) {
    Fixed C, S;
    fx::fresnel(x, C, S);
    const double ec = ulp_err(C, c_ref), es = ulp_err(S, s_ref);
    wc.add(ec, static_cast<double>(val(x)));
    ws.add(es, static_cast<double>(val(x)));
    if (ec > bound + ref_err || es > bound + ref_err) {
      std::printf("\n  x=%.17Lg C err %.6f S err %.6f", val(x), ec, es);
      FAIL("Fresnel error above bound");
    }
  };
  auto check_planner = [&](Fixed x) {
    ld c = 0, s = 0;
    ztrack::planner::fresnel(val(x), c, s);
    check(x, c, s, static_cast<double>(fabsl(val(x))) / 8589934592.0);  // |x| 2^-33 ulp
  };
  const std::int64_t lim = 12 * Fixed::kOneRaw;
  for (std::int64_t r = -lim; r <= lim; r += 4294967 /* ~1e-3 */) check_planner(raw(r));
  for (std::int64_t r = 6 * Fixed::kOneRaw - 50; r <= 6 * Fixed::kOneRaw + 50; ++r) check_planner(raw(r));
  Rng rng{4};
  for (int b = 0; b < 32 + 24; ++b)
    for (int i = 0; i < 300; ++i) check_planner(raw(rng.binade(b)));
  // |x| in [2^24, 2^31): f, g asymptotic (two terms are below 1e-30 there), exact phase.
  __extension__ typedef unsigned __int128 u128;
  for (int b = 32 + 24; b < 63; ++b)
    for (int i = 0; i < 300; ++i) {
      const Fixed x = raw(rng.binade(b));
      const ld ax = fabsl(val(x));
      const std::uint64_t m = static_cast<std::uint64_t>(x.raw() < 0 ? -x.raw() : x.raw());
      const u128 sq = static_cast<u128>(m) * m;                       // x^2 in Q64
      const u128 red = sq & ((static_cast<u128>(1) << 66) - 1);      // x^2 mod 4
      const ld ph = 1.57079632679489661923L * static_cast<ld>(red) / 18446744073709551616.0L;
      const ld pi = 3.14159265358979323846L;
      const ld f = 1.0L / (pi * ax), g = 1.0L / (pi * pi * ax * ax * ax);
      ld c = 0.5L + f * sinl(ph) - g * cosl(ph), s = 0.5L - f * cosl(ph) - g * sinl(ph);
      if (x.raw() < 0) {
        c = -c;
        s = -s;
      }
      check(x, c, s, 1e-6);
    }
  Fixed C, S;
  fx::fresnel(Fixed::inf(), C, S);
  LONGS_EQUAL(Fixed::kOneRaw / 2, C.raw());
  LONGS_EQUAL(0u, fx::flags());
}

// Clothoid J(k0, sigma, s): internal error < s (7.7e-17 + 2.6e-17 N) (fixed_clothoid.hpp), i.e.
// s (3.3e-7 + 1.1e-7 N) ulp, plus 0.5 ulp rounding, plus the long double reference's own error,
// taken as s 2^-60 (64 x its epsilon on |J| <= s). Domain: any k0, sigma, s with N <= 4096
// pieces; beyond that OutOfRange is returned and kDomain raised.
TEST(FixedPrimitives, ClothoidWorstErrorOverDomain) {
  Worst wj{"clothoid J"};
  long out_of_range = 0;
  const ld k0s[] = {-1.0L, -0.5L, -0.2L, -0.05L, -1e-4L, 0.0L, 3e-7L, 0.013L, 0.1L, 0.2L, 0.7L, 1.0L};
  const ld sgs[] = {-1.0L, -0.3L, -0.05L, -0.01L, -1e-6L, 0.0L, 1e-9L, 2e-5L, 0.003L, 0.05L, 0.17L, 1.0L};
  const ld ss[] = {1e-6L, 0.01L, 0.3L, 1.0L, 2.5L, 7.0L, 15.7L, 31.0L, 60.0L, 100.0L};
  for (ld k0 : k0s)
    for (ld sg : sgs)
      for (ld s : ss) {
        const Fixed fk(k0), fsg(sg), fs(s);
        Fixed jr, ji;
        fx::clear_flags();
        const Status st = fx::clothoid_integral(fk, fsg, fs, jr, ji);
        const ld kmax = fmaxl(fabsl(val(fk)), fabsl(val(fk) + val(fsg) * val(fs)));
        const ld n_need = fmaxl(ceill(kmax * val(fs)), ceill(sqrtl(fabsl(val(fsg))) * val(fs)));
        if (st == Status::OutOfRange) {
          CHECK(n_need > 4096.0L - 1.0L);
          LONGS_EQUAL(fx::kDomain, fx::flags());
          ++out_of_range;
          continue;
        }
        CHECK(st == Status::Ok);
        LONGS_EQUAL(0u, fx::flags());
        ld rr = 0, ri = 0;
        ztrack::planner::clothoid_integral(val(fk), val(fsg), val(fs), rr, ri);
        const double N = static_cast<double>(fmaxl(n_need, 1.0L));
        const double sd = static_cast<double>(val(fs));
        const double bound = 0.5 + sd * (3.3e-7 + 1.1e-7 * N) + sd * 4294967296.0 * 8.7e-19;
        const double e = std::fmax(ulp_err(jr, rr), ulp_err(ji, ri));
        wj.add(e, sd);
        if (e > bound) {
          std::printf("\n  k0=%Lg sigma=%Lg s=%Lg N=%g err %.6f bound %.6f", k0, sg, s, N, e, bound);
          FAIL("clothoid error above bound");
        }
      }
  std::printf("\n  clothoid: %ld of %ld inputs beyond %d pieces (OutOfRange)", out_of_range,
              static_cast<long>(sizeof(k0s) / sizeof(k0s[0]) * (sizeof(sgs) / sizeof(sgs[0])) * (sizeof(ss) / sizeof(ss[0]))),
              fx::kClothoidMaxPieces);
  fx::clear_flags();
  // A line is exact: J = s.
  Fixed jr, ji;
  CHECK(Status::Ok == fx::clothoid_integral(Fixed{}, Fixed{}, Fixed(1234.5), jr, ji));
  LONGS_EQUAL(Fixed(1234.5).raw(), jr.raw());
  LONGS_EQUAL(0, ji.raw());
  CHECK(Status::Ok == fx::clothoid_integral(Fixed(0.1), Fixed{}, Fixed(-1), jr, ji));
  LONGS_EQUAL(0, jr.raw());
}

// reciprocal_count: the DBC factors 1/n of the codec, exact n below 2^16 and the decimal one of
// the n that share a Q31.32 rounding above it (1e-5 is also round(2^32/99999): 100000 wins;
// 1e-6 shares its rounding with 233 integers: 10^6 wins); non-reciprocals give 0. Found by an
// ECU decode test: STEER_ANGLE (factor 1e-5) read -1.0000100001 rad at raw -100000 in Fixed.
TEST(FixedPrimitives, ReciprocalCountOfDbcFactors) {
  const std::int64_t decimals[] = {2, 4, 8, 10, 16, 20, 50, 100, 250, 1000, 4000, 10000, 100000, 1000000, 10000000};
  for (std::int64_t n : decimals) {
    const ztrack::fixed::Q32 f = ztrack::fixed::Q32(1.0 / static_cast<double>(n));
    CHECK_EQUAL(n, ztrack::fixed::reciprocal_count(f));
  }
  // Below 2^16 every n is its own: 3, 7, 999, 65535.
  for (std::int64_t n : {std::int64_t{3}, std::int64_t{7}, std::int64_t{999}, std::int64_t{65535}}) {
    CHECK_EQUAL(n, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(1.0 / static_cast<double>(n))));
  }
  CHECK_EQUAL(ztrack::fixed::Q32(1.0 / 99999.0).raw(), ztrack::fixed::Q32(1e-5).raw());
  CHECK_EQUAL(std::int64_t{100000}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(1.0 / 99999.0)));
  CHECK_EQUAL(std::int64_t{0}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(1.0)));
  CHECK_EQUAL(std::int64_t{0}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(0.3)));
  CHECK_EQUAL(std::int64_t{0}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(-0.001)));
  CHECK_EQUAL(std::int64_t{0}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32(0.0)));
  // The smallest positive factor, raw 1 (2^-32), is also the rounding of 2.5e-10 = 1/(4 10^9):
  // the decimal one is taken.
  CHECK_EQUAL(std::int64_t{4000000000}, ztrack::fixed::reciprocal_count(ztrack::fixed::Q32::from_raw(1)));
  // The codec's round trip of the steering signals at full scale, exact.
  const ztrack::fixed::Q32 f = ztrack::fixed::Q32(1e-5);
  CHECK_EQUAL(ztrack::fixed::Q32(-1.0).raw(), ztrack::ScalarTraits<ztrack::fixed::Q32>::from_counts(-100000, true, f).raw());
  CHECK_EQUAL(ztrack::fixed::Q32(0.5).raw(), ztrack::ScalarTraits<ztrack::fixed::Q32>::from_counts(50000, true, f).raw());
  CHECK_EQUAL(ztrack::fixed::Q32(100000.0).raw(), ztrack::ScalarTraits<ztrack::fixed::Q32>::counts_of(ztrack::fixed::Q32(1.0), f).raw());
}
