// Eigen::NumTraits of the Q31.32 Scalar, so that fixed-size Eigen matrices of ztrack::Fixed work
// (Vec2, Mat2, the 4x4 gain check, .norm(), .dot(), 2x2 inverse and LU solve). Eigen finds
// abs, sqrt, isfinite, isnan and isinf of Fixed by argument-dependent lookup in ztrack::fixed.
#pragma once

#include <Eigen/Core>

#include "ztrack/math/fixed.hpp"

namespace ztrack {
namespace fixed {
/// Never NaN (Eigen's numext::isnan): Q31.32 has no NaN; invalid results raise flags instead.
constexpr bool isnan(Q32) { return false; }
/// +-inf saturation values (Eigen's numext::isinf).
constexpr bool isinf(Q32 x) { return !x.finite(); }
}  // namespace fixed
}  // namespace ztrack

namespace Eigen {

/// Eigen's description of the Q31.32 Scalar: real, signed, not integer; costs relative to a
/// read, after the Cortex-M3 figures (an add ~18 instructions, a product ~80, a quotient ~700).
template <>
struct NumTraits<ztrack::fixed::Q32> : GenericNumTraits<ztrack::fixed::Q32> {
  using Q = ztrack::fixed::Q32;
  typedef Q Real;
  typedef Q NonInteger;
  typedef Q Nested;
  typedef Q Literal;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 2,
    MulCost = 9
  };
  /// One ulp, 2^-32.
  static inline Real epsilon() { return Q::epsilon(); }
  /// Tolerance of Eigen's isApprox and friends: 2^-20 (~1e-6), 4096 ulp.
  static inline Real dummy_precision() { return Q::from_raw(std::int64_t{1} << 12); }
  static inline Real highest() { return Q::max_finite(); }
  static inline Real lowest() { return -Q::max_finite(); }
  static inline Real infinity() { return Q::inf(); }
  static inline Real quiet_NaN() { return Q::inf(); }
  /// 63 significant bits at the top of the range, 32 fraction bits: 9 decimal digits after the point.
  static inline int digits10() { return 9; }
  static inline int max_digits10() { return 10; }
  static inline int digits() { return 63; }
  static inline int min_exponent() { return -31; }
  static inline int max_exponent() { return 31; }
};

}  // namespace Eigen
