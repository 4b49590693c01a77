// The fixed-point Scalar plugged into the core's arithmetic seam: ScalarTraits<Fixed>
// (math/scalar.hpp) over the integer-only Q31.32 type (fixed_q32.hpp) and its elementary
// functions (fixed_elementary.hpp). Include this header (and math/fixed_eigen.hpp for Eigen
// matrices of it); docs/fixed-point.md describes formats, rounding, overflow and errors.
//
// What the seam does not provide for Fixed: exp and log (no core code on the control step
// uses them; ScalarTraits<Fixed>::exp does not exist, so a use is a compile error, not a
// silent float call). Constants c<Fixed>(v) convert a long double at compile time when v is
// a constant expression; at run time that conversion would need floating point, which the
// Cortex-M3 nm check (platform/cortex-m/m3) rejects.
#pragma once

#include <cstdint>
#include <type_traits>

#include "ztrack/math/fixed_constants.hpp"
#include "ztrack/math/fixed_elementary.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {

namespace fixed {
namespace detail {
/// True if round(2^32 / k), ties away from zero like Fixed(1.0 / k), is the raw value fr.
inline bool reciprocal_rounds_to(std::uint64_t k, std::uint64_t fr) {
  constexpr std::uint64_t kOne = static_cast<std::uint64_t>(Q32::kOneRaw);
  return (kOne + k / 2u) / k == fr;
}
}  // namespace detail

/// n if f is the Q31.32 rounding of 1/n for an integer n in [2, 2^32] (a DBC factor such as
/// 0.001), else 0. Above 2^16 several n round to the same f (1e-5: 99,999 and 100,000); DBC
/// factors are written in decimal, so of those the one whose 1/n is a finite decimal
/// (n = 2^a 5^b) with the most factors of ten is taken (else round(1/f)). Cost: two 64/64
/// integer divisions; above 2^16 about 14 x 33 shifts and one division per candidate in range.
inline std::int64_t reciprocal_count(Q32 f) {
  if (f.raw() <= 0 || f.raw() >= Q32::kOneRaw) return 0;
  const std::uint64_t one = static_cast<std::uint64_t>(Q32::kOneRaw);
  const std::uint64_t fr = static_cast<std::uint64_t>(f.raw());
  const std::uint64_t n = (one + fr / 2u) / fr;  // round(2^32 / f)
  if (n < 2u) return 0;
  if (!detail::reciprocal_rounds_to(n, fr)) return 0;
  if (n <= 65536u) return static_cast<std::int64_t>(n);  // below 2^16 1/n and 1/(n+1) differ by > 2^-32
  const std::uint64_t w = (n / 65536u) * (n / 65536u) + 2u;  // >= n^2 / 2^32: the spread of the k with f
  const std::uint64_t lo = n > w ? n - w : 2u;
  const std::uint64_t hi = n + w;
  std::uint64_t best = n;
  int best_tens = -1;
  int fives = 0;
  for (std::uint64_t p5 = 1u; p5 <= hi; p5 *= 5u, ++fives) {
    std::uint64_t k = p5;
    int twos = 0;
    while (k < lo) {
      k <<= 1u;
      ++twos;
    }
    for (; k <= hi; k <<= 1u, ++twos) {
      const int tens = twos < fives ? twos : fives;
      if (tens > best_tens && detail::reciprocal_rounds_to(k, fr)) {
        best = k;
        best_tens = tens;
      }
    }
  }
  return static_cast<std::int64_t>(best);
}
}  // namespace fixed

/// Math primitives of the Q31.32 Scalar (all integer-only, see fixed_elementary.hpp).
template <>
struct ScalarTraits<fixed::Q32, void> {
  using S = fixed::Q32;
  static S sin(S x) { return fixed::sin(x); }
  static S cos(S x) { return fixed::cos(x); }
  /// sin x and cos x from one reduction and one octant series (fixed::sincos): the same bits as
  /// sin(x) and cos(x), at half their cost (m::sincos uses it for every heading of the step).
  static void sincos(S x, S& s, S& c) { fixed::sincos(x, s, c); }
  static S tan(S x) { return fixed::tan(x); }
  static S atan(S x) { return fixed::atan(x); }
  static S atan2(S y, S x) { return fixed::atan2(y, x); }
  static S sqrt(S x) { return fixed::sqrt(x); }
  static S abs(S x) { return fixed::abs(x); }
  static S floor(S x) { return fixed::floor(x); }
  static S hypot(S x, S y) { return fixed::hypot(x, y); }
  static S acos(S x) { return fixed::acos(x); }
  static S asin(S x) { return fixed::asin(x); }
  static S fmod(S x, S y) { return fixed::fmod(x, y); }
  /// False only for the saturation values +-inf (an overflow happened on the way).
  static bool isfinite(S x) { return x.finite(); }
  /// round(pi 2^32) / 2^32 (error 2.3e-11 < 0.1 ulp).
  static constexpr S pi() { return S::from_raw(fixed::k::kPiQ32); }
  /// One ulp, 2^-32.
  static constexpr S epsilon() { return S::epsilon(); }
  /// Largest finite value, (2^63 - 2) / 2^32.
  static constexpr S max() { return S::max_finite(); }
  /// Ok, or the Status of the sticky flags raised since clear_arith_status() (fixed::status()).
  static Status arith_status() { return fixed::status(); }
  /// Clears the sticky flags (once per step, before the step's arithmetic).
  static void clear_arith_status() { fixed::clear_flags(); }
  /// Seconds of integer microseconds, round(us 2^32 / 10^6) exactly (fixed::from_microseconds,
  /// a 128/64 division); saturates with kOverflow beyond +-2^31 s.
  static S seconds_from_us(std::int64_t us) { return fixed::from_microseconds(us); }
  /// x truncated toward zero as the integer type I (exact; the caller keeps x within I's range).
  template <class I> static I trunc_to(S x) { return static_cast<I>(x.trunc_int()); }
  /// raw * factor for the codec: for a DBC factor 1/n (0.001, 1e-4, 0.01 ...: Q31.32 cannot hold it
  /// exactly, and raw * round(factor) would be up to 0.98 counts off at 2^23 counts) the exactly
  /// rounded quotient Fixed(raw) / n (<= 0.5 ulp, one 128/64 division); an integer factor is an
  /// exact product; any other factor the rounded product. Fixed(raw) saturates beyond 2^31 counts.
  static S from_counts(std::int64_t raw, bool, S factor) {
    const std::int64_t n = fixed::reciprocal_count(factor);
    return n != 0 ? S(raw) / S(n) : S(raw) * factor;
  }
  /// v / factor for the codec: exactly v * n (no rounding) for a factor 1/n, else the rounded quotient.
  static S counts_of(S v, S factor) {
    const std::int64_t n = fixed::reciprocal_count(factor);
    return n != 0 ? v * S(n) : v / factor;
  }
  /// Microseconds of s rounded to nearest (fixed::to_microseconds), saturated to +-1e15 us like
  /// the IEEE version; +-inf raises kOverflow.
  static std::int64_t us_from_seconds(S s) {
    const std::int64_t us = fixed::to_microseconds(s);
    constexpr std::int64_t kLim = 1000000000000000;
    return us > kLim ? kLim : (us < -kLim ? -kLim : us);
  }
};

/// Fixed to an IEEE type: the exact value rounded once (host and plant side; on a Cortex-M3 a
/// soft-float conversion, which the control step's nm check rejects).
template <class To>
struct ScalarConvert<To, fixed::Q32, std::enable_if_t<std::is_floating_point<To>::value>> {
  static To apply(fixed::Q32 x) { return static_cast<To>(x.to_double()); }
};
/// Fixed to Fixed: the identity.
template <>
struct ScalarConvert<fixed::Q32, fixed::Q32, void> {
  static fixed::Q32 apply(fixed::Q32 x) { return x; }
};

}  // namespace ztrack
