// Integer-only elementary functions of the Q31.32 Scalar (fixed_q32.hpp): sin, cos, tan, atan2,
// atan, asin, acos, sqrt, hypot, abs, floor, fmod. Methods and measured worst errors:
// docs/fixed-point.md; the sweeps that measure them: tests/math/test_fixed_primitives.cpp.
//
// Internals run in Q2.62 / Q3.61 (int64, value raw / 2^62 or 2^61) and round once to Q31.32
// at the end, so every primitive is within 0.5 ulp (2^-33) of the exact value plus an internal
// error many orders of magnitude below that (the bounds are derived in each comment).
#pragma once

#include <cstdint>

#include "ztrack/math/fixed_constants.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/fixed_wide.hpp"

namespace ztrack {
namespace fixed {
namespace detail {

constexpr std::int64_t kOneQ62 = std::int64_t{1} << 62;

/// round(a * b / 2^f), ties away from zero; the caller guarantees |result| < 2^63.
ZTRACK_FX_INLINE constexpr std::int64_t mulq(std::int64_t a, std::int64_t b, int f) {
  const wide::U128 p = wide::shr_round(wide::mul_u64(wide::mag(a), wide::mag(b)), f);
  return wide::with_sign(p.lo, (a < 0) != (b < 0));
}
/// round(v / 2^n), ties away from zero, 1 <= n <= 62.
ZTRACK_FX_INLINE constexpr std::int64_t shr_round_i64(std::int64_t v, int n) {
  const std::uint64_t m = wide::mag(v);
  const std::uint64_t r = (m >> n) + ((m >> (n - 1)) & 1u);
  return wide::with_sign(r, v < 0);
}
/// floor(v / 2^n) without shifting a negative value (~v = -v - 1 >= 0), 0 <= n <= 63.
ZTRACK_FX_INLINE constexpr std::int64_t asr(std::int64_t v, int n) { return v >= 0 ? (v >> n) : ~((~v) >> n); }
/// round(2^62 / d) for the series' reciprocal tables (evaluated at compile time).
constexpr std::int64_t recip_q62(std::int64_t d) { return (kOneQ62 + d / 2) / d; }

/// 1/((2k)(2k+1)), k = 1..7 (Horner factors of the sine series), Q2.62.
constexpr std::int64_t kSinRecip[7] = {recip_q62(6),   recip_q62(20),  recip_q62(42), recip_q62(72),
                                       recip_q62(110), recip_q62(156), recip_q62(210)};
/// 1/((2k-1)(2k)), k = 1..8 (Horner factors of the cosine series), Q2.62.
constexpr std::int64_t kCosRecip[8] = {recip_q62(2),  recip_q62(12),  recip_q62(30),  recip_q62(56),
                                       recip_q62(90), recip_q62(132), recip_q62(182), recip_q62(240)};

/// sin and cos of r in [0, pi/4] (Q2.62) by their Taylor series to r^15/15! and r^16/16!
/// (truncation < 0.785^17/17! = 4.6e-17), nested Horner form; ~30 rounded Q62 products add
/// < 8e-18. Cost ~30 products of 64x64 bits.
constexpr void sincos_octant(std::int64_t r, std::int64_t& s, std::int64_t& c) {
  const std::int64_t r2 = mulq(r, r, 62);
  std::int64_t u = kOneQ62;
  for (int k = 6; k >= 0; --k) u = kOneQ62 - mulq(mulq(r2, kSinRecip[k], 62), u, 62);
  s = mulq(r, u, 62);
  std::int64_t v = kOneQ62;
  for (int k = 7; k >= 0; --k) v = kOneQ62 - mulq(mulq(r2, kCosRecip[k], 62), v, 62);
  c = v;
}

/// sin and cos (Q2.62) of the angle t / 2^64 turns: quadrant from the top two bits, the
/// remaining quarter reflected into [0, pi/8 turn] = [0, pi/4] rad.
constexpr void sincos_turn(std::uint64_t t, std::int64_t& s, std::int64_t& c) {
  constexpr std::uint64_t kQuarterMask = (std::uint64_t{1} << 62) - 1u;
  constexpr std::uint64_t kEighth = std::uint64_t{1} << 61;
  const unsigned q = static_cast<unsigned>(t >> 62);
  std::uint64_t f = t & kQuarterMask;  // fraction of the quarter turn, Q0.62
  const bool reflect = f > kEighth;
  if (reflect) f = (std::uint64_t{1} << 62) - f;
  const wide::U128 rr = wide::shr_round(wide::mul_u64(f, k::kHalfPiQ62), 62);
  std::int64_t so = 0, co = 0;
  sincos_octant(static_cast<std::int64_t>(rr.lo), so, co);
  if (reflect) {
    const std::int64_t tmp = so;
    so = co;
    co = tmp;
  }
  switch (q) {
    case 0: s = so; c = co; break;
    case 1: s = co; c = -so; break;
    case 2: s = -so; c = -co; break;
    default: s = -co; c = so; break;
  }
}

/// Turns (Q0.64, modulo one turn) of x radians (Q31.32): |x| times 1/(2 pi) in Q0.128, bits 96..159
/// of the 192-bit product. Reduction error < 2^-64 turn for every |x| < 2^31.
constexpr std::uint64_t turns_of(Q32 x) {
  const std::uint64_t m = wide::mag(x.raw());
  const wide::U128 p1 = wide::mul_u64(m, k::kInv2PiQ128Lo);
  const wide::U128 p2 = wide::mul_u64(m, k::kInv2PiQ128Hi);
  const std::uint64_t w1 = p1.hi + p2.lo;
  const std::uint64_t w2 = p2.hi + (w1 < p1.hi ? 1u : 0u);
  const std::uint64_t t = (w2 << 32) | (w1 >> 32);
  return x.raw() < 0 ? ~t + 1u : t;
}

/// Turns (Q0.64) of an angle in Q2.62 radians, |a| < 2 (internal phases of the clothoid).
constexpr std::uint64_t turns_of_q62(std::int64_t a) {
  const wide::U128 p = wide::shr_round(wide::mul_u64(wide::mag(a), k::kInv2PiQ64), 62);
  return a < 0 ? ~p.lo + 1u : p.lo;
}

/// atan(v / u) in Q3.61 for 0 <= v <= u, u > 0, by 48 CORDIC vectoring steps: residual angle
/// < atan(2^-47) = 7e-15 ... and the truncated shifts add < 48 * 2^-60 rad. Cost ~48 x (two
/// 64-bit shifts, three 64-bit adds).
constexpr std::int64_t atan_octant(std::uint64_t u, std::uint64_t v) {
  const int lz = __builtin_clzll(u);
  const int sh = lz - 3;  // top bit of u to bit 60: the CORDIC gain 1.65 x sqrt(2) stays < 2^63
  if (sh >= 0) {
    u <<= sh;
    v <<= sh;
  } else {
    u >>= -sh;
    v >>= -sh;
  }
  std::int64_t x = static_cast<std::int64_t>(u);
  std::int64_t y = static_cast<std::int64_t>(v);
  std::int64_t z = 0;
  for (int i = 0; i < 48; ++i) {
    const std::int64_t dx = asr(y, i);
    const std::int64_t dy = asr(x, i);
    if (y >= 0) {
      x += dx;
      y -= dy;
      z += k::kAtanPow2Q61[i];
    } else {
      x -= dx;
      y += dy;
      z -= k::kAtanPow2Q61[i];
    }
  }
  return z;
}

/// atan2(y, x) in Q3.61, (-pi, pi]; atan2(0, 0) = 0.
constexpr std::int64_t atan2_q61(std::int64_t y, std::int64_t x) {
  if (x == 0 && y == 0) return 0;
  std::uint64_t ux = wide::mag(x), uy = wide::mag(y);
  const bool swap = uy > ux;
  std::int64_t a = swap ? k::kHalfPiQ61 - atan_octant(uy, ux) : atan_octant(ux, uy);
  if (x < 0) a = k::kPiQ61 - a;
  return y < 0 ? -a : a;
}

/// Q2.62 -> Q31.32, rounded.
constexpr Q32 from_q62(std::int64_t v) { return Q32::from_raw(shr_round_i64(v, 30)); }

}  // namespace detail

/// |x| (exact; -inf gives +inf).
constexpr Q32 abs(Q32 x) { return x.raw() < 0 ? -x : x; }

/// sin x: exact reduction modulo 2 pi (Q0.128 constant), Taylor series on [0, pi/4] in Q2.62,
/// one rounding to Q31.32: |error| <= 2^-33 + 2.2e-16 for every finite x. Non-finite x: 0, kDomain.
constexpr Q32 sin(Q32 x) {
  if (!x.finite()) {
    raise(kDomain);
    return Q32{};
  }
  std::int64_t s = 0, c = 0;
  detail::sincos_turn(detail::turns_of(x), s, c);
  return detail::from_q62(s);
}
/// cos x, same method and bound as sin.
constexpr Q32 cos(Q32 x) {
  if (!x.finite()) {
    raise(kDomain);
    return Q32{};
  }
  std::int64_t s = 0, c = 0;
  detail::sincos_turn(detail::turns_of(x), s, c);
  return detail::from_q62(c);
}
/// sin x and cos x in one reduction (half the cost of both calls).
constexpr void sincos(Q32 x, Q32& s_out, Q32& c_out) {
  if (!x.finite()) {
    raise(kDomain);
    s_out = Q32{};
    c_out = Q32{};
    return;
  }
  std::int64_t s = 0, c = 0;
  detail::sincos_turn(detail::turns_of(x), s, c);
  s_out = detail::from_q62(s);
  c_out = detail::from_q62(c);
}
/// tan x = sin/cos of the Q2.62 values, one rounded division: |error| <= 2^-33 + 2^-59 (1 + tan^2 x)
/// (the last term is the Q62 error of sin and cos amplified by 1/cos^2). Overflow near pi/2 saturates.
constexpr Q32 tan(Q32 x) {
  if (!x.finite()) {
    raise(kDomain);
    return Q32{};
  }
  std::int64_t s = 0, c = 0;
  detail::sincos_turn(detail::turns_of(x), s, c);
  const bool negative = (s < 0) != (c < 0);
  if (c == 0) {
    raise(kDivByZero);
    return negative ? -Q32::inf() : Q32::inf();
  }
  const std::uint64_t sm = wide::mag(s);
  std::uint64_t q = 0u;
  if (!wide::div_round(wide::U128{sm >> 32, sm << 32}, wide::mag(c), q) ||
      q > static_cast<std::uint64_t>(Q32::kMaxRaw)) {
    raise(kOverflow);
    return negative ? -Q32::inf() : Q32::inf();
  }
  return Q32::from_raw(wide::with_sign(q, negative));
}

/// atan2(y, x) in (-pi, pi] by CORDIC in Q3.61: |error| <= 2^-33 + 1e-14 (atan2(0, 0) = 0).
constexpr Q32 atan2(Q32 y, Q32 x) { return Q32::from_raw(detail::shr_round_i64(detail::atan2_q61(y.raw(), x.raw()), 29)); }
/// atan x = atan2(x, 1), same bound.
constexpr Q32 atan(Q32 x) { return atan2(x, Q32(1)); }

/// sqrt(1 - x^2) of |x| <= 1 from the exact 128-bit product (1 - x)(1 + x), correctly rounded.
constexpr Q32 sqrt_one_minus_sq(Q32 x) {
  const std::uint64_t a = static_cast<std::uint64_t>(Q32::kOneRaw - x.raw());
  const std::uint64_t b = static_cast<std::uint64_t>(Q32::kOneRaw + x.raw());
  std::uint64_t r = 0u;
  wide::isqrt_round(wide::mul_u64(a, b), r);  // < 2^33: cannot fail
  return Q32::from_raw(static_cast<std::int64_t>(r));
}
/// asin x = atan2(x, sqrt(1 - x^2)); |x| > 1 raises kDomain and is clamped to +-1.
constexpr Q32 asin(Q32 x) {
  if (x > Q32(1) || x < Q32(-1)) {
    raise(kDomain);
    x = x > Q32(0) ? Q32(1) : Q32(-1);
  }
  return atan2(x, sqrt_one_minus_sq(x));
}
/// acos x = atan2(sqrt(1 - x^2), x); |x| > 1 raises kDomain and is clamped to +-1.
constexpr Q32 acos(Q32 x) {
  if (x > Q32(1) || x < Q32(-1)) {
    raise(kDomain);
    x = x > Q32(0) ? Q32(1) : Q32(-1);
  }
  return atan2(sqrt_one_minus_sq(x), x);
}

/// sqrt x, correctly rounded (integer square root of raw * 2^32, 128 bits): |error| <= 2^-33.
/// x < 0: 0 and kDomain; +inf: +inf and kOverflow. Cost ~1,700 instructions on a Cortex-M3.
constexpr Q32 sqrt(Q32 x) {
  if (x.raw() < 0) {
    raise(kDomain);
    return Q32{};
  }
  if (!x.finite()) {
    raise(kOverflow);
    return Q32::inf();
  }
  const std::uint64_t m = static_cast<std::uint64_t>(x.raw());
  std::uint64_t r = 0u;
  wide::isqrt_round(wide::U128{m >> 32, m << 32}, r);  // < 2^48: cannot fail
  return Q32::from_raw(static_cast<std::int64_t>(r));
}
/// hypot(x, y) = sqrt(x^2 + y^2) from the exact 128-bit sum of squares, correctly rounded
/// (|error| <= 2^-33, no intermediate overflow); saturates if the result exceeds the range.
constexpr Q32 hypot(Q32 x, Q32 y) {
  if (!x.finite() || !y.finite()) {
    raise(kOverflow);
    return Q32::inf();
  }
  const std::uint64_t mx = wide::mag(x.raw()), my = wide::mag(y.raw());
  const wide::U128 sum = wide::add(wide::mul_u64(mx, mx), wide::mul_u64(my, my));  // < 2^127
  std::uint64_t r = 0u;
  if (!wide::isqrt_round(sum, r) || r > static_cast<std::uint64_t>(Q32::kMaxRaw)) {
    raise(kOverflow);
    return Q32::inf();
  }
  return Q32::from_raw(static_cast<std::int64_t>(r));
}

/// Largest integer <= x (exact; clears the 32 fraction bits toward -inf).
constexpr Q32 floor(Q32 x) {
  if (!x.finite()) return x;
  return Q32::from_raw(x.raw() - (x.raw() & (Q32::kOneRaw - 1)));
}
/// x - n y with n = trunc(x / y): exact (integer remainder of the raw values), sign of x.
/// y == 0: 0 and kDivByZero; a non-finite operand: 0 and kDomain.
constexpr Q32 fmod(Q32 x, Q32 y) {
  if (!x.finite() || !y.finite()) {
    raise(kDomain);
    return Q32{};
  }
  if (y.raw() == 0) {
    raise(kDivByZero);
    return Q32{};
  }
  return Q32::from_raw(x.raw() % y.raw());
}
/// True if x is not +-inf (the saturation values).
constexpr bool isfinite(Q32 x) { return x.finite(); }

}  // namespace fixed
}  // namespace ztrack
