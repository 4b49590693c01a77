// Portable wide-integer helpers of the fixed-point Scalar (fixed.hpp): 64x64 -> 128-bit
// products from four 32x32 -> 64 products (one UMULL each on a Cortex-M3), 128/64 division by
// shift-and-subtract, 128-bit integer square root, and rounding right shifts. Everything is
// unsigned or explicitly two's complement on uint64 words, so no operation is a signed
// overflow or a shift of a negative value (C++17), and the results are the same bits on every
// target: no compiler __int128 (32-bit Arm has none) and no library division is used.
#pragma once

#include <cstdint>
/// Forces inlining of the small helpers (a Q62 product: ~25 Cortex-M3 instructions, not a call
/// with a 128-bit value on the stack); the gated coverage build defines it `inline` (coverage.md).
#ifndef ZTRACK_FX_INLINE
#define ZTRACK_FX_INLINE [[gnu::always_inline]] inline
#endif
namespace ztrack {
namespace fixed {
namespace wide {

/// Unsigned 128-bit value (hi:lo); also the two's complement bits of a signed one (I128 ops).
struct U128 {
  std::uint64_t hi{0};
  std::uint64_t lo{0};
};

/// The low 32 bits of a 64-bit word.
constexpr std::uint64_t kLow32 = 0xFFFFFFFFULL;

/// Full product a*b (exact). Cost: 4 UMULL + ~8 adds on a Cortex-M3.
ZTRACK_FX_INLINE constexpr U128 mul_u64(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a0 = a & kLow32, a1 = a >> 32, b0 = b & kLow32, b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const std::uint64_t mid = (p00 >> 32) + (p01 & kLow32) + (p10 & kLow32);  // < 3 * 2^32
  U128 r;
  r.lo = (mid << 32) | (p00 & kLow32);
  r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  return r;
}

/// a + b modulo 2^128.
ZTRACK_FX_INLINE constexpr U128 add(U128 a, U128 b) {
  U128 r;
  r.lo = a.lo + b.lo;
  r.hi = a.hi + b.hi + (r.lo < a.lo ? 1u : 0u);
  return r;
}
/// a - b modulo 2^128.
ZTRACK_FX_INLINE constexpr U128 sub(U128 a, U128 b) {
  U128 r;
  r.lo = a.lo - b.lo;
  r.hi = a.hi - b.hi - (a.lo < b.lo ? 1u : 0u);
  return r;
}
/// -a modulo 2^128 (two's complement negation).
ZTRACK_FX_INLINE constexpr U128 neg(U128 a) { return sub(U128{}, a); }
/// a < b (unsigned).
ZTRACK_FX_INLINE constexpr bool less(U128 a, U128 b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }
/// a == 0.
ZTRACK_FX_INLINE constexpr bool is_zero(U128 a) { return a.hi == 0u && a.lo == 0u; }
/// a >> n (logical), 0 <= n < 128.
ZTRACK_FX_INLINE constexpr U128 shr(U128 a, int n) {
  U128 r;
  if (n == 0) return a;
  if (n >= 64) {
    r.lo = a.hi >> (n - 64);
    return r;
  }
  r.lo = (a.lo >> n) | (a.hi << (64 - n));
  r.hi = a.hi >> n;
  return r;
}
/// a << n modulo 2^128, 0 <= n < 128.
ZTRACK_FX_INLINE constexpr U128 shl(U128 a, int n) {
  U128 r;
  if (n == 0) return a;
  if (n >= 64) {
    r.hi = a.lo << (n - 64);
    return r;
  }
  r.hi = (a.hi << n) | (a.lo >> (64 - n));
  r.lo = a.lo << n;
  return r;
}

/// round(a / 2^n) half up, 1 <= n < 128 (exact: a carry out of the rounding add is kept).
ZTRACK_FX_INLINE constexpr U128 shr_round(U128 a, int n) {
  const U128 s = add(a, shl(U128{0u, 1u}, n - 1));
  U128 r = shr(s, n);
  if (less(s, a)) r = add(r, shl(U128{0u, 1u}, 128 - n));  // the sum carried out of 128 bits
  return r;
}

/// |v| as an unsigned value (defined for INT64_MIN: 2^63).
ZTRACK_FX_INLINE constexpr std::uint64_t mag(std::int64_t v) {
  return v < 0 ? ~static_cast<std::uint64_t>(v) + 1u : static_cast<std::uint64_t>(v);
}
/// The int64 with sign `negative` and magnitude m <= 2^63 - 1 (the caller checks the range).
ZTRACK_FX_INLINE constexpr std::int64_t with_sign(std::uint64_t m, bool negative) {
  const std::int64_t v = static_cast<std::int64_t>(m);
  return negative ? -v : v;
}

/// Number of significant bits of v (0 for 0).
ZTRACK_FX_INLINE constexpr int bit_length(std::uint64_t v) { return v == 0u ? 0 : 64 - __builtin_clzll(v); }

/// q = n / d, r = n % d for n.hi < d (then q fits 64 bits); false (q, r untouched) otherwise.
/// Restoring shift-and-subtract, one step per quotient bit: the leading quotient bits that must
/// be zero (bit_length(n) - bit_length(d) + 1 bits remain) are skipped by a pre-shift, so a
/// quotient of ~33 bits (operands of similar size) costs ~33 steps of ~20 Cortex-M3 instructions.
constexpr bool div_u128_u64(U128 n, std::uint64_t d, std::uint64_t& q, std::uint64_t& r) {
  if (d == 0u || n.hi >= d) return false;
  const int nbits = n.hi != 0u ? 64 + bit_length(n.hi) : bit_length(n.lo);
  int qbits = nbits - bit_length(d) + 1;
  if (qbits <= 0) {  // n < d
    q = 0u;
    r = n.lo;
    return true;
  }
  if (qbits > 64) qbits = 64;
  // Skip k = 64 - qbits steps: (rem:lo) <<= k keeps rem = floor(n / 2^(64-k)) < d (it has
  // fewer bits than d), and the skipped quotient bits are all zero.
  std::uint64_t rem = n.hi;
  std::uint64_t lo = n.lo;
  const int k = 64 - qbits;
  if (k > 0) {
    rem = (rem << k) | (lo >> (64 - k));
    lo <<= k;
  }
  std::uint64_t quo = 0u;
  for (int i = 0; i < qbits; ++i) {
    const bool carry = (rem >> 63) != 0u;
    rem = (rem << 1) | (lo >> 63);
    lo <<= 1;
    quo <<= 1;
    if (carry || rem >= d) {
      rem -= d;  // modulo 2^64: the true value 2 rem + bit < 2 d, so rem - d < d
      quo |= 1u;
    }
  }
  q = quo;
  r = rem;
  return true;
}

/// round(n / d), ties away from zero (on magnitudes), for n.hi < d; false if the quotient
/// (before rounding) does not fit 64 bits or d == 0. A quotient of 2^64 - 1 rounding up
/// returns false too.
constexpr bool div_round(U128 n, std::uint64_t d, std::uint64_t& q) {
  std::uint64_t qq = 0u, rr = 0u;
  if (!div_u128_u64(n, d, qq, rr)) return false;
  if (rr >= d - rr) {  // 2 r >= d without overflowing 2 r
    if (qq == ~std::uint64_t{0}) return false;
    ++qq;
  }
  q = qq;
  return true;
}

/// floor(sqrt(n)) and the remainder n - floor(sqrt(n))^2 (digit by digit, two bits per step,
/// bit_length(n) / 2 steps of 128-bit add/compare/shift, ~35 Cortex-M3 instructions each).
constexpr std::uint64_t isqrt_floor(U128 n, U128& rem) {
  U128 op = n;
  U128 res{};
  // Start at the highest power of 4 <= n (none for n = 0): bit_length(n) / 2 steps.
  const int nbits = n.hi != 0u ? 64 + bit_length(n.hi) : bit_length(n.lo);
  U128 one = nbits == 0 ? U128{} : shl(U128{0u, 1u}, ((nbits - 1) / 2) * 2);
  while (!is_zero(one)) {
    const U128 t = add(res, one);
    if (!less(op, t)) {
      op = sub(op, t);
      res = add(shr(res, 1), one);
    } else {
      res = shr(res, 1);
    }
    one = shr(one, 2);
  }
  rem = op;
  return res.lo;  // floor(sqrt(n)) < 2^64
}

/// sqrt(n) rounded to the nearest integer (no ties: (r + 1/2)^2 is never an integer); the
/// result can be 2^64 only for n >= (2^64 - 1/2)^2, reported by returning false.
constexpr bool isqrt_round(U128 n, std::uint64_t& out) {
  U128 rem{};
  const std::uint64_t r = isqrt_floor(n, rem);
  // round up iff n - r^2 > r, i.e. n > r^2 + r >= (r + 1/2)^2 - 1/4
  if (less(U128{0u, r}, rem)) {
    if (r == ~std::uint64_t{0}) return false;
    out = r + 1u;
    return true;
  }
  out = r;
  return true;
}

// ---- signed 128-bit values as two's complement U128 ---------------------------------------

/// Exact signed product a*b as two's complement 128-bit.
ZTRACK_FX_INLINE constexpr U128 mul_i64(std::int64_t a, std::int64_t b) {
  const U128 p = mul_u64(mag(a), mag(b));
  return ((a < 0) != (b < 0)) ? neg(p) : p;
}
/// Sign of a two's complement 128-bit value.
ZTRACK_FX_INLINE constexpr bool is_negative(U128 a) { return (a.hi >> 63) != 0u; }
/// Sign-extended int64 as 128-bit.
ZTRACK_FX_INLINE constexpr U128 from_i64(std::int64_t v) {
  U128 r;
  r.lo = static_cast<std::uint64_t>(v);
  r.hi = v < 0 ? ~std::uint64_t{0} : 0u;
  return r;
}

/// Unsigned 192-bit value (w2:w1:w0), only for the products of three 64-bit factors.
struct U192 {
  std::uint64_t w2{0};
  std::uint64_t w1{0};
  std::uint64_t w0{0};
};

/// Full product of a 128-bit and a 64-bit unsigned value.
constexpr U192 mul_u128_u64(U128 a, std::uint64_t b) {
  const U128 lo = mul_u64(a.lo, b);
  const U128 hi = mul_u64(a.hi, b);
  U192 r;
  r.w0 = lo.lo;
  r.w1 = lo.hi + hi.lo;
  r.w2 = hi.hi + (r.w1 < lo.hi ? 1u : 0u);
  return r;
}

/// round(|a| * b / 2^n) half up, with the sign of the two's complement a, as int64; false if
/// the magnitude exceeds 2^63 - 1. 1 <= n <= 127. Used for products of three factors
/// (curvature x arc length x arc length) that fit 64 bits only after the shift.
constexpr bool mul_shift_i128_u64(U128 a, std::uint64_t b, int n, std::int64_t& out) {
  const bool negative = is_negative(a);
  const U128 am = negative ? neg(a) : a;
  U192 p = mul_u128_u64(am, b);
  // add 2^(n-1)
  const int hb = n - 1;
  std::uint64_t add0 = 0u, add1 = 0u, add2 = 0u;
  if (hb < 64) add0 = std::uint64_t{1} << hb;
  else if (hb < 128) add1 = std::uint64_t{1} << (hb - 64);
  else add2 = std::uint64_t{1} << (hb - 128);
  const std::uint64_t s0 = p.w0 + add0;
  const std::uint64_t c0 = s0 < p.w0 ? 1u : 0u;
  const std::uint64_t t1 = p.w1 + add1;
  const std::uint64_t c1a = t1 < p.w1 ? 1u : 0u;
  const std::uint64_t s1 = t1 + c0;
  const std::uint64_t c1b = s1 < t1 ? 1u : 0u;
  const std::uint64_t s2 = p.w2 + add2 + c1a + c1b;
  p.w0 = s0;
  p.w1 = s1;
  p.w2 = s2;
  // shift right by n: the result must fit 63 bits
  std::uint64_t r = 0u;
  if (n < 64) {
    if (p.w2 != 0u || (p.w1 >> n) != 0u) return false;
    r = (p.w0 >> n) | (p.w1 << (64 - n));
  } else if (n == 64) {
    if (p.w2 != 0u) return false;
    r = p.w1;
  } else {
    const int m = n - 64;
    if ((p.w2 >> m) != 0u) return false;
    r = (p.w1 >> m) | (p.w2 << (64 - m));
  }
  if ((r >> 63) != 0u) return false;
  out = with_sign(r, negative);
  return true;
}

}  // namespace wide
}  // namespace fixed
}  // namespace ztrack
