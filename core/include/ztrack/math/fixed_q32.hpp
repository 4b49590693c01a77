// The fixed-point Scalar: Q31.32 in an int64 (value = raw / 2^32), range +-2^31 (+-2.1e9),
// resolution 2^-32 (2.3e-10), with saturating arithmetic and a sticky status word.
//
// Policy (docs/fixed-point.md):
// - Rounding: * and / round to nearest, ties away from zero (on the magnitude, so
//   (-a) * b == -(a * b)); + and - are exact; conversion from a floating-point value rounds to
//   nearest, ties away from zero; to_double() is exact for |raw| < 2^53.
// - Overflow: a result outside the finite range saturates to +-inf (raw +-(2^63 - 1)) and sets
//   the sticky flag kOverflow; division by zero gives +-inf (0/0: +inf) and sets kDivByZero; a
//   domain error (sqrt of a negative value, ...) sets kDomain. Any operation with a non-finite
//   operand returns a non-finite result (so ScalarTraits::isfinite sees it, like IEEE inf) and
//   sets kOverflow. Nothing wraps around and no operation is undefined behaviour.
// - The flags are sticky until clear_flags(); the application reads status() once per step
//   (ScalarTraits<Q32>::arith_status()). They are one word per program, not per thread: a
//   program that runs fixed-point code on several threads must not share the verdict.
// - Underflow (a product or quotient whose magnitude rounds to 0) is not an error.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "ztrack/math/fixed_wide.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace fixed {

/// Sticky status bits of the fixed-point arithmetic.
enum Flag : std::uint32_t {
  kOverflow = 1u << 0,   ///< a result left the range (saturated to +-inf), or a non-finite operand
  kDivByZero = 1u << 1,  ///< division (or fmod) by zero
  kDomain = 1u << 2,     ///< argument outside the function's domain (sqrt(-1), asin(2), too many pieces)
};

namespace detail {
/// The sticky flags (one word of static storage, constant-initialised).
inline std::uint32_t g_flags = 0u;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables): the sticky flags, docs/static-analysis-deviations.md
}  // namespace detail

/// Sets sticky flag bits (cost: one OR).
inline void raise(std::uint32_t f) { detail::g_flags |= f; }
/// The sticky flag bits raised since the last clear_flags().
inline std::uint32_t flags() { return detail::g_flags; }
/// Clears all sticky flags (the application does this at the start of a step).
inline void clear_flags() { detail::g_flags = 0u; }
/// Ok if no flag is raised; NotFinite for overflow or division by zero (the IEEE inf cases),
/// InvalidArgument for a domain error alone (the IEEE NaN cases).
inline Status status() {
  const std::uint32_t f = detail::g_flags;
  if ((f & (kOverflow | kDivByZero)) != 0u) return Status::NotFinite;
  if ((f & kDomain) != 0u) return Status::InvalidArgument;
  return Status::Ok;
}

/// Q31.32 fixed-point number: int64 raw, value raw / 2^32.
class Q32 {
 public:
  static constexpr int kFracBits = 32;
  static constexpr std::int64_t kOneRaw = std::int64_t{1} << kFracBits;
  /// +inf (saturation value); -inf is -kInfRaw; raw INT64_MIN is non-finite too.
  static constexpr std::int64_t kInfRaw = std::numeric_limits<std::int64_t>::max();
  /// Largest finite raw value.
  static constexpr std::int64_t kMaxRaw = kInfRaw - 1;

  /// Zero.
  constexpr Q32() = default;
  /// Exact conversion of an integer; |n| >= 2^31 saturates and raises kOverflow.
  template <class I, std::enable_if_t<std::is_integral<I>::value && !std::is_same<I, bool>::value, int> = 0>
  constexpr explicit Q32(I n) : raw_(from_int(static_cast<long long>(n))) {}
  /// Nearest Q31.32 value of a floating-point number (ties away from zero), for compile-time
  /// constants (c<Q32>(0.5)): at run time it needs floating point, which the firmware's nm check
  /// forbids. NaN gives 0 and raises kDomain; out of range saturates and raises kOverflow.
  template <class F, std::enable_if_t<std::is_floating_point<F>::value, int> = 0>
  constexpr explicit Q32(F v) : raw_(from_float(static_cast<long double>(v))) {}

  /// The value with raw bits r (no check: any int64 is a valid Q32, |r| >= 2^63 - 1 is +-inf).
  static constexpr Q32 from_raw(std::int64_t r) {
    Q32 q;
    q.raw_ = r;
    return q;
  }
  /// The raw bits: value * 2^32.
  constexpr std::int64_t raw() const { return raw_; }
  /// Not +-inf (|raw| <= 2^63 - 2).
  constexpr bool finite() const { return raw_ < kInfRaw && raw_ > -kInfRaw; }

  /// Value as double (exact for |raw| < 2^53, else rounded); host and test use only. There is
  /// deliberately no conversion operator: static_cast<std::int64_t>(x) or double(x) would then
  /// compile through floating point (soft-float on a Cortex-M3) without anyone noticing.
  constexpr double to_double() const { return static_cast<double>(raw_) / 4294967296.0; }
  /// Integer part, truncated toward zero.
  constexpr std::int64_t trunc_int() const {
    const std::uint64_t m = wide::mag(raw_) >> kFracBits;
    return raw_ < 0 ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
  }

  /// +inf, the saturation value of an overflow.
  static constexpr Q32 inf() { return from_raw(kInfRaw); }
  /// Largest finite value, (2^63 - 2) / 2^32 = 2.147e9.
  static constexpr Q32 max_finite() { return from_raw(kMaxRaw); }
  /// One ulp, 2^-32 = 2.3e-10.
  static constexpr Q32 epsilon() { return from_raw(1); }

  // ---- arithmetic ------------------------------------------------------------------------
  /// Exact sum; saturates (+-inf, kOverflow) outside the range.
  friend constexpr Q32 operator+(Q32 a, Q32 b) {
    // A non-finite operand: its sign (a's when both are; inf - inf has no meaningful value).
    if (!a.finite()) return nonfinite(a.raw_ < 0);
    if (!b.finite()) return nonfinite(b.raw_ < 0);
    // |a|, |b| <= 2^63 - 2: their sum cannot overflow int64 when the signs differ; when they
    // agree, compare against the headroom first.
    if (b.raw_ > 0 && a.raw_ > kMaxRaw - b.raw_) return overflow(false);
    if (b.raw_ < 0 && a.raw_ < -kMaxRaw - b.raw_) return overflow(true);
    return from_raw(a.raw_ + b.raw_);
  }
  /// Exact difference; saturates (+-inf, kOverflow) outside the range.
  friend constexpr Q32 operator-(Q32 a, Q32 b) {
    if (!b.finite()) return nonfinite(b.raw_ > 0);
    return a + from_raw(-b.raw_);
  }
  /// Negation (exact; -inf for +inf).
  friend constexpr Q32 operator-(Q32 a) {
    if (!a.finite()) return nonfinite(a.raw_ > 0);
    return from_raw(-a.raw_);
  }
  /// Unary plus (identity).
  friend constexpr Q32 operator+(Q32 a) { return a; }
  /// Product rounded to nearest, ties away from zero; saturates outside the range.
  /// Cost: 4 UMULL and ~25 other instructions on a Cortex-M3.
  friend constexpr Q32 operator*(Q32 a, Q32 b) {
    const bool negative = (a.raw_ < 0) != (b.raw_ < 0);
    if (!a.finite() || !b.finite()) return nonfinite(negative);
    const wide::U128 p = wide::shr_round(wide::mul_u64(wide::mag(a.raw_), wide::mag(b.raw_)), kFracBits);
    if (p.hi != 0u || p.lo > static_cast<std::uint64_t>(kMaxRaw)) return overflow(negative);
    return from_raw(wide::with_sign(p.lo, negative));
  }
  /// Quotient rounded to nearest, ties away from zero; b == 0 gives +-inf (0/0: +inf) and
  /// raises kDivByZero; saturates outside the range. Cost: shift-and-subtract over the quotient's
  /// significant bits, ~700 instructions on a Cortex-M3 for operands of similar size (no library call).
  friend constexpr Q32 operator/(Q32 a, Q32 b) {
    const bool negative = (a.raw_ < 0) != (b.raw_ < 0);
    if (!a.finite() || !b.finite()) return nonfinite(negative);
    if (b.raw_ == 0) {
      raise_div_by_zero();
      return from_raw(a.raw_ < 0 ? -kInfRaw : kInfRaw);
    }
    const std::uint64_t am = wide::mag(a.raw_);
    const wide::U128 n{am >> (64 - kFracBits), am << kFracBits};
    std::uint64_t q = 0u;
    if (!wide::div_round(n, wide::mag(b.raw_), q) || q > static_cast<std::uint64_t>(kMaxRaw))
      return overflow(negative);
    return from_raw(wide::with_sign(q, negative));
  }
  /// Compound assignments: the binary operators above, same rounding and saturation.
  constexpr Q32& operator+=(Q32 b) { return *this = *this + b; }
  constexpr Q32& operator-=(Q32 b) { return *this = *this - b; }
  constexpr Q32& operator*=(Q32 b) { return *this = *this * b; }
  constexpr Q32& operator/=(Q32 b) { return *this = *this / b; }

  /// Comparisons of the raw values (exact; -inf < every finite value < +inf; no NaN).
  friend constexpr bool operator==(Q32 a, Q32 b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Q32 a, Q32 b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Q32 a, Q32 b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Q32 a, Q32 b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Q32 a, Q32 b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Q32 a, Q32 b) { return a.raw_ >= b.raw_; }

 private:
  static void raise_overflow() { raise(kOverflow); }
  static void raise_div_by_zero() { raise(kDivByZero); }
  static void raise_domain() { raise(kDomain); }
  /// Saturated result of an overflowing operation (raises kOverflow).
  static Q32 overflow(bool negative) {
    raise_overflow();
    return from_raw(negative ? -kInfRaw : kInfRaw);
  }
  /// Result of an operation on a non-finite operand: +-inf, kOverflow raised again.
  static Q32 nonfinite(bool negative) { return overflow(negative); }

  /// n 2^32, or +-inf (kOverflow) for |n| >= 2^31.
  static constexpr std::int64_t from_int(long long n) {
    constexpr long long lim = 2147483648LL;  // 2^31
    if (n >= lim) return overflow(false).raw_;
    if (n <= -lim) return overflow(true).raw_;
    return static_cast<std::int64_t>(n) * kOneRaw;
  }
  /// round(v 2^32) ties away from zero, +-inf (kOverflow) out of range, 0 (kDomain) for NaN.
  static constexpr std::int64_t from_float(long double v) {
    if (v != v) {
      raise_domain();
      return 0;
    }
    const long double scaled = v * 4294967296.0L;
    if (scaled >= 9223372036854775808.0L) return overflow(false).raw_;  // 2^63, exact in any format
    if (scaled <= -9223372036854775808.0L) return overflow(true).raw_;
    const long double a = scaled < 0 ? -scaled : scaled;
    // Round half away from zero without adding 1/2 in floating point (which can round up a
    // value just below a half): truncate, then compare the exact remainder with 1/2.
    std::uint64_t m = static_cast<std::uint64_t>(a);
    if (a - static_cast<long double>(m) >= 0.5L) ++m;
    if (m > static_cast<std::uint64_t>(kMaxRaw)) return overflow(scaled < 0).raw_;
    return wide::with_sign(m, scaled < 0);
  }

  std::int64_t raw_{0};
};

/// Seconds of an integer time in microseconds (the HAL clock), round(us 2^32 / 10^6) exactly by a
/// 128/64 division (~1,000 M3 instructions); saturates beyond +-2^31 s. Not Fixed(us) * c(1e-6):
/// Fixed(us) overflows after 2^31 us (36 min) and c<Fixed>(1e-6) = 4295 ulp is 7.7e-6 too large.
inline Q32 from_microseconds(std::int64_t us) {
  const std::uint64_t m = wide::mag(us);
  std::uint64_t q = 0u;
  if (!wide::div_round(wide::U128{m >> 32, m << 32}, 1000000u, q) || q > static_cast<std::uint64_t>(Q32::kMaxRaw)) {
    raise(kOverflow);
    return us < 0 ? -Q32::inf() : Q32::inf();
  }
  return Q32::from_raw(wide::with_sign(q, us < 0));
}
/// Microseconds of a time in seconds, round(raw 10^6 / 2^32) (ties away from zero), exact;
/// +-inf gives +-INT64_MAX and raises kOverflow.
inline std::int64_t to_microseconds(Q32 s) {
  if (!s.finite()) {
    raise(kOverflow);
    return s.raw() < 0 ? -Q32::kInfRaw : Q32::kInfRaw;
  }
  const wide::U128 p = wide::shr_round(wide::mul_u64(wide::mag(s.raw()), 1000000u), 32);  // < 2^51
  return wide::with_sign(p.lo, s.raw() < 0);
}

}  // namespace fixed

/// The project's fixed-point Scalar (controller.scalar "fixed").
using Fixed = fixed::Q32;

}  // namespace ztrack
