// Compiles every fixed-point header with -fno-exceptions -fno-rtti (the core's rule) and
// instantiates the Scalar through the seam, Eigen and the clothoid evaluation.
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_constants.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/math/fixed_elementary.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/fixed_wide.hpp"
#include "ztrack/math/vec.hpp"

ztrack::Fixed ztrack_fixed_freestanding_probe(ztrack::Fixed x);
ztrack::Fixed ztrack_fixed_freestanding_probe(ztrack::Fixed x) {
  const ztrack::Vec2<ztrack::Fixed> v(ztrack::m::cos(x), ztrack::m::sin(x));
  ztrack::Fixed jr, ji;
  ztrack::fixed::clothoid_integral(x, x, x, jr, ji);
  return v.norm() + ztrack::m::atan2(jr, ji) + ztrack::m::sqrt(ztrack::m::hypot(x, x));
}
