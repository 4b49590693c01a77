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

#include "ztrack/math/fixed_constants.hpp"
#include "ztrack/math/fixed_elementary.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {

/// Math primitives of the Q31.32 Scalar (all integer-only, see fixed_elementary.hpp).
template <>
struct ScalarTraits<fixed::Q32, void> {
  using S = fixed::Q32;
  static S sin(S x) { return fixed::sin(x); }
  static S cos(S x) { return fixed::cos(x); }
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
};

}  // namespace ztrack
