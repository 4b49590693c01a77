// The one seam through which the core does arithmetic on its Scalar type.
// Every function in core/ that needs sin, sqrt, atan2, ... calls ztrack::m::NAME,
// which forwards to ScalarTraits<S>. double and float are provided; a fixed-point
// type plugs in by specialising ScalarTraits (and Eigen::NumTraits) and nothing else.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "ztrack/math/float_trig.hpp"
#include "ztrack/status.hpp"

namespace ztrack {

/// Math primitives for one scalar type; the generic version covers IEEE float types.
template <class S, class Enable = void>
struct ScalarTraits;

/// The IEEE types' primitives from <cmath>.
template <class S>
struct IeeeScalarTraits {
  static S sin(S x) { return std::sin(x); }
  static S cos(S x) { return std::cos(x); }
  /// sin x and cos x of one angle (a type may compute them together; here two libm calls).
  static void sincos(S x, S& s, S& c) {
    s = std::sin(x);
    c = std::cos(x);
  }
  static S tan(S x) { return std::tan(x); }
  static S atan(S x) { return std::atan(x); }
  static S atan2(S y, S x) { return std::atan2(y, x); }
  static S sqrt(S x) { return std::sqrt(x); }
  static S abs(S x) { return std::fabs(x); }
  static S floor(S x) { return std::floor(x); }
  static S hypot(S x, S y) { return std::hypot(x, y); }
  static S exp(S x) { return std::exp(x); }
  static S log(S x) { return std::log(x); }
  static S acos(S x) { return std::acos(x); }
  static S asin(S x) { return std::asin(x); }
  static S fmod(S x, S y) { return std::fmod(x, y); }
  static bool isfinite(S x) { return std::isfinite(x); }
  static constexpr S pi() { return static_cast<S>(3.14159265358979323846264338327950288L); }
  static constexpr S epsilon() { return std::numeric_limits<S>::epsilon(); }
  static constexpr S max() { return std::numeric_limits<S>::max(); }
  /// Arithmetic errors since clear_arith_status(): IEEE types report them in the values
  /// (inf, NaN, which isfinite() sees), so always Ok; a fixed-point type reports its sticky
  /// overflow flags here (math/fixed.hpp).
  static Status arith_status() { return Status::Ok; }
  /// Resets what arith_status() reports (nothing to do for IEEE types).
  static void clear_arith_status() {}
  /// Seconds of an integer time in microseconds (the HAL clock): us * 1e-6 in S (two
  /// roundings; the expression the core has always used, so double/float results are unchanged).
  static S seconds_from_us(std::int64_t us) { return static_cast<S>(us) * c_(1e-6L); }
  /// Whole microseconds of a time in seconds, truncated toward zero, saturated to +-1e15 us
  /// (about 30 years; NaN gives +1e15), so the integer conversion is never UB.
  static std::int64_t us_from_seconds(S s) {
    const S v = s * c_(1e6L);
    if (v <= -c_(1e15L)) return -1000000000000000;
    if (!(v < c_(1e15L))) return 1000000000000000;
    return static_cast<std::int64_t>(v);
  }
  /// x truncated toward zero as the integer type I (the caller keeps x within I's range).
  template <class I> static I trunc_to(S x) { return static_cast<I>(x); }
  /// A DBC signal's physical value without offset, raw * factor (through int32 when fits_int32:
  /// the hardware conversion on the MCU).
  static S from_counts(std::int64_t raw, bool fits_int32, S factor) {
    const S raw_s = fits_int32 ? static_cast<S>(static_cast<std::int32_t>(raw)) : static_cast<S>(raw);
    return raw_s * factor;
  }
  /// The (unrounded) count of a physical value without offset, v / factor.
  static S counts_of(S v, S factor) { return v / factor; }

 private:
  static constexpr S c_(long double v) { return static_cast<S>(v); }
};

/// Conversion of a value between two Scalars (static_cast for the IEEE types); a Scalar
/// without conversion operator (Fixed) specialises it (math/fixed.hpp).
template <class To, class From, class Enable = void>
struct ScalarConvert {
  static To apply(From x) { return static_cast<To>(x); }
};

/// double and long double: libm throughout.
template <class S>
struct ScalarTraits<S, std::enable_if_t<std::is_floating_point<S>::value && !std::is_same<S, float>::value>>
    : IeeeScalarTraits<S> {};

/// float: sin, cos, sincos, tan and atan2 from math/float_trig.hpp (minimax polynomials, within
/// 1.5 / 1.5 / 1.5 / 4 / 2.1 ulp of the double result, 3 to 6 times fewer instructions than
/// newlib's on the Cortex-M4F), libm for the arguments they leave to it; the rest from libm.
template <>
struct ScalarTraits<float> : IeeeScalarTraits<float> {
  static float sin(float x) {
    float s = 0.0f;
    return ftrig::sin_reduced(x, s) ? s : std::sin(x);
  }
  static float cos(float x) {
    float c = 0.0f;
    return ftrig::cos_reduced(x, c) ? c : std::cos(x);
  }
  static void sincos(float x, float& s, float& c) {
    if (!ftrig::sincos_reduced(x, s, c)) {
      s = std::sin(x);
      c = std::cos(x);
    }
  }
  static float tan(float x) {
    float t = 0.0f;
    return ftrig::tan_reduced(x, t) ? t : std::tan(x);
  }
  static float atan2(float y, float x) {
    float a = 0.0f;
    return ftrig::atan2_reduced(y, x, a) ? a : std::atan2(y, x);
  }
};

/// A compile-time constant of type S written as a decimal literal: ztrack::c<S>(0.5).
template <class S>
constexpr S c(long double v) {
  return static_cast<S>(v);
}

/// Short, Scalar-generic names for the traits (ztrack::m::sin(x) etc.).
namespace m {
template <class S> S sin(S x) { return ScalarTraits<S>::sin(x); }
template <class S> S cos(S x) { return ScalarTraits<S>::cos(x); }
template <class S> S tan(S x) { return ScalarTraits<S>::tan(x); }

namespace detail {
template <class S, class = void>
struct HasSincos : std::false_type {};
template <class S>
struct HasSincos<S, decltype(ScalarTraits<S>::sincos(std::declval<S>(), std::declval<S&>(), std::declval<S&>()))>
    : std::true_type {};
}  // namespace detail

/// s = sin x and c = cos x of one angle: one call where the type computes both together (float),
/// else sin and cos (the same values as m::sin and m::cos).
template <class S> void sincos(S x, S& s, S& c) {
  if constexpr (detail::HasSincos<S>::value) {
    ScalarTraits<S>::sincos(x, s, c);
  } else {
    s = ScalarTraits<S>::sin(x);
    c = ScalarTraits<S>::cos(x);
  }
}
template <class S> S atan(S x) { return ScalarTraits<S>::atan(x); }
template <class S> S atan2(S y, S x) { return ScalarTraits<S>::atan2(y, x); }
template <class S> S sqrt(S x) { return ScalarTraits<S>::sqrt(x); }
template <class S> S abs(S x) { return ScalarTraits<S>::abs(x); }
template <class S> S floor(S x) { return ScalarTraits<S>::floor(x); }
template <class S> S hypot(S x, S y) { return ScalarTraits<S>::hypot(x, y); }
template <class S> S exp(S x) { return ScalarTraits<S>::exp(x); }
template <class S> S log(S x) { return ScalarTraits<S>::log(x); }
template <class S> S acos(S x) { return ScalarTraits<S>::acos(x); }
template <class S> S asin(S x) { return ScalarTraits<S>::asin(x); }
template <class S> S fmod(S x, S y) { return ScalarTraits<S>::fmod(x, y); }
template <class S> bool isfinite(S x) { return ScalarTraits<S>::isfinite(x); }
template <class S> constexpr S pi() { return ScalarTraits<S>::pi(); }
/// Overflow / division-by-zero / domain errors of S's arithmetic since the last clear (Ok for
/// float and double); the application checks it once per step.
template <class S> Status arith_status() { return ScalarTraits<S>::arith_status(); }
/// Clears the errors arith_status() reports (at the start of a step).
template <class S> void clear_arith_status() { ScalarTraits<S>::clear_arith_status(); }
/// Seconds of an integer time in microseconds, the one way the core converts the HAL clock
/// (exactly rounded for Fixed: fixed::from_microseconds; us * 1e-6 for float and double).
template <class S> S seconds_from_us(std::int64_t us) { return ScalarTraits<S>::seconds_from_us(us); }
/// x as the Scalar To (e.g. a plant's double state for a Fixed controller, or back); one rounding.
template <class To, class From> To convert(From x) { return ScalarConvert<To, From>::apply(x); }
/// x truncated toward zero as the integer type I (x must lie within I's range: the caller checks).
template <class I, class S> I trunc_to(S x) { return ScalarTraits<S>::template trunc_to<I>(x); }
/// raw * factor of a DBC signal (codec decode); exactly rounded for Fixed when factor is 1/n or n.
template <class S> S from_counts(std::int64_t raw, bool fits_int32, S factor) {
  return ScalarTraits<S>::from_counts(raw, fits_int32, factor);
}
/// v / factor of a DBC signal (codec encode, before rounding to the count); exact for Fixed when
/// factor is 1/n or n.
template <class S> S counts_of(S v, S factor) { return ScalarTraits<S>::counts_of(v, factor); }
/// Whole microseconds of a time in seconds, saturated to +-1e15 us (never UB; truncated for
/// float and double, rounded to nearest for Fixed).
template <class S> std::int64_t us_from_seconds(S s) { return ScalarTraits<S>::us_from_seconds(s); }
template <class S> constexpr S two_pi() { return c<S>(2) * ScalarTraits<S>::pi(); }
template <class S> constexpr S epsilon() { return ScalarTraits<S>::epsilon(); }
template <class S> constexpr S min(S a, S b) { return b < a ? b : a; }
template <class S> constexpr S max(S a, S b) { return a < b ? b : a; }
/// x limited to [lo, hi].
template <class S> constexpr S clamp(S x, S lo, S hi) { return x < lo ? lo : (hi < x ? hi : x); }
/// Angle wrapped to [-pi, pi).
template <class S> S wrap_pi(S a) {
  const S tp = two_pi<S>();
  S r = fmod(a + pi<S>(), tp);
  if (r < S(0)) r += tp;
  return r - pi<S>();
}
/// Angle wrapped to [0, 2 pi).
template <class S> S wrap_2pi(S a) {
  const S tp = two_pi<S>();
  S r = fmod(a, tp);
  if (r < S(0)) r += tp;
  return r;
}
}  // namespace m

}  // namespace ztrack
