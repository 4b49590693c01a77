// Test helpers over the three Scalars (double, float, Fixed): the value as double for
// assertions and printing (Fixed has no conversion operator), and each Scalar's resolution
// from which the tests derive their tolerances.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "ztrack/math/fixed.hpp"

namespace ztrack_test {

/// x as double (exact for float; for Fixed exact below 2^21 in magnitude).
template <class S, std::enable_if_t<std::is_floating_point<S>::value, int> = 0>
constexpr double to_double(S x) {
  return static_cast<double>(x);
}
inline constexpr double to_double(ztrack::Fixed x) { return x.to_double(); }
/// An integer as double (loop counters in tolerance expressions).
template <class I, std::enable_if_t<std::is_integral<I>::value, int> = 0>
constexpr double to_double(I n) {
  return static_cast<double>(n);
}

/// |v| of a 2-vector in double. Not v.norm(): for Fixed, Eigen's norm() squares in Q31.32 and
/// the squares of components below 1.5e-5 underflow, so it reads 0 for small errors.
template <class V>
double norm2(const V& v) {
  return std::hypot(to_double(v(0)), to_double(v(1)));
}

/// "double", "float" or "fixed", for test output.
template <class S>
constexpr const char* scalar_name() {
  return std::is_same<S, ztrack::Fixed>::value ? "fixed" : (std::is_same<S, float>::value ? "float" : "double");
}

/// The Scalar's unit of resolution as double: machine epsilon (relative) for float/double,
/// one ulp 2^-32 (absolute) for Fixed.
template <class S>
constexpr double resolution() {
  return to_double(ztrack::m::epsilon<S>());
}

/// A non-finite value of S: quiet NaN for float/double, +inf (the saturation value) for Fixed.
template <class S, std::enable_if_t<std::is_floating_point<S>::value, int> = 0>
S not_finite() {
  return std::numeric_limits<S>::quiet_NaN();
}
template <class S, std::enable_if_t<std::is_same<S, ztrack::Fixed>::value, int> = 0>
S not_finite() {
  return ztrack::Fixed::inf();
}

/// Spacing of S above x: nextafter(x, inf) - x for float/double, one ulp (2^-32) for Fixed.
template <class S, std::enable_if_t<std::is_floating_point<S>::value, int> = 0>
S spacing_above(S x) {
  return std::nextafter(x, std::numeric_limits<S>::infinity()) - x;
}
inline ztrack::Fixed spacing_above(ztrack::Fixed) { return ztrack::Fixed::epsilon(); }

/// True for the fixed-point Scalar.
template <class S>
constexpr bool is_fixed() {
  return std::is_same<S, ztrack::Fixed>::value;
}

}  // namespace ztrack_test
