// The planner's closed-form segment evaluation on the fixed-point Scalar: planner::pose_at<Fixed>
// calls clothoid_integral unqualified, so argument-dependent lookup picks the integer-only
// fixed::clothoid_integral (math/fixed_clothoid.hpp) over the floating-point template; the pose
// then agrees with pose_at<long double> on the same (quantised) segment within the roundings of
// start + R(psi0) J and psi0 + (k0 + sigma s/2) s.
#include <cmath>

#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/planner/segment_eval.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
namespace fx = ztrack::fixed;
namespace pl = ztrack::planner;
using ld = long double;

namespace {
ld val(Fixed x) { return static_cast<ld>(x.raw()) / 4294967296.0L; }
double ulps(Fixed x, ld exact) { return static_cast<double>(fabsl(static_cast<ld>(x.raw()) - exact * 4294967296.0L)); }
}  // namespace

TEST_GROUP(FixedSegment) {
  void setup() override { fx::clear_flags(); }
};

TEST(FixedSegment, PoseAtMatchesLongDoubleWithinRounding) {
  double worst_pos = 0.0, worst_psi = 0.0;
  const pl::SegmentType types[] = {pl::SegmentType::Line, pl::SegmentType::Arc, pl::SegmentType::Clothoid};
  int n = 0;
  for (pl::SegmentType type : types)
    for (double k0 : {-0.2, 0.0, 0.13})
      for (double sg : {-0.05, 0.01, 0.05})
        for (double psi0 : {-3.0, 0.7, 2.2})
          for (double s : {0.0, 0.37, 3.3, 17.0, 40.0}) {
            pl::Segment<Fixed> f{};
            f.type = type;
            f.start.x_m = Fixed(1234.5);
            f.start.y_m = Fixed(-321.25);
            f.start.psi_rad = Fixed(psi0);
            f.length_m = Fixed(40);
            f.kappa_start_per_m = Fixed(k0);
            f.sigma_per_m2 = Fixed(sg);
            pl::Segment<ld> d{};
            d.type = type;
            d.start.x_m = val(f.start.x_m);
            d.start.y_m = val(f.start.y_m);
            d.start.psi_rad = val(f.start.psi_rad);
            d.length_m = val(f.length_m);
            d.kappa_start_per_m = val(f.kappa_start_per_m);
            d.sigma_per_m2 = val(f.sigma_per_m2);
            const Fixed fs(s);
            const ztrack::Pose2<Fixed> p = pl::pose_at(f, fs);
            const ztrack::Pose2<ld> q = pl::pose_at(d, val(fs));
            // x = x0 + c0 jr - s0 ji: J within 0.5 ulp + c0, s0 within 0.5 ulp, two products
            // rounded: (|J| + 2) ulp bounds each coordinate (|J| <= s).
            const double pos_bound = static_cast<double>(val(fs)) + 2.0;
            // psi = psi0 + (k0 + (sigma s) 0.5) s: 0.5 + 0.5 + 0.5 s... <= 1 + 0.75 s ulp.
            const double psi_bound = 1.0 + 0.75 * static_cast<double>(val(fs));
            const double ex = ulps(p.x_m, q.x_m), ey = ulps(p.y_m, q.y_m), ep = ulps(p.psi_rad, q.psi_rad);
            worst_pos = std::fmax(worst_pos, std::fmax(ex, ey));
            worst_psi = std::fmax(worst_psi, ep);
            CHECK(ex <= pos_bound);
            CHECK(ey <= pos_bound);
            CHECK(ep <= psi_bound);
            ++n;
          }
  std::printf("\n  pose_at<Fixed> vs <long double>: worst position %.3f ulp, heading %.3f ulp (%d poses)",
              worst_pos, worst_psi, n);
  LONGS_EQUAL(0u, fx::flags());
}
