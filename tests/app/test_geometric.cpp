// Pins pure pursuit and Stanley against closed-form cases, for double, float and Fixed (Q31.32).
#include "analytic_refs.hpp"
#include "scalar_testing.hpp"
#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/reference_projection.hpp"
#include "ztrack/control/stanley.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using zt_test::CircleRef;
using zt_test::LineRef;
using ztrack_test::to_double;

TEST_GROUP(Geometric){};

// On a circle of radius R, with the rear axle on it and heading tangent, the goal point at
// chord l has bearing alpha with sin(alpha) = l / (2R), so delta = atan(L / R).
template <class S>
static void pp_on_circle(double tol) {
  CircleRef<S> ref;
  control::PurePursuit<S> pp;
  control::PurePursuitParams<S> p;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p, S(2.5), S(0.6))));
  const S t = S(1.3);
  ReferenceDerivatives<S> d;
  ref.evaluate(t, d);
  const S psi = m::atan2(d.v_m_s.y(), d.v_m_s.x());
  const control::GeometricSteer<S> g = pp.step(ref, t, S(0), d.p_m, psi, S(5));
  CHECK_EQUAL(int(Status::Ok), int(g.status));
  DOUBLES_EQUAL(std::atan(2.5 / 10.0), to_double(g.steer_rad), tol);
  DOUBLES_EQUAL(to_double(p.k_lookahead_s) * 5.0 + to_double(p.l_min_m), to_double(g.lookahead_m), 1e3 * tol);
  DOUBLES_EQUAL(to_double(t), to_double(g.nearest.t_s), 1e3 * tol);
}
TEST(Geometric, PurePursuitOnCircleIsAtanLOverRDouble) { pp_on_circle<double>(1e-7); }
TEST(Geometric, PurePursuitOnCircleIsAtanLOverRFloat) { pp_on_circle<float>(2e-4); }
// Fixed: 2^12 ulp of Q31.32 (9.5e-7). The steering angle is a few ulp off (atan2, sin, atan <= 2
// ulp each; measured 0.35 ulp); the nearest point's t (checked at 1e3 tol = 9.5e-4 s) is the
// golden-section bracket after 24 refinements (measured 2.7e-6 s), and the lookahead 6.5e-9 m.
TEST(Geometric, PurePursuitOnCircleIsAtanLOverRFixed) { pp_on_circle<Fixed>(4096.0 * ztrack_test::resolution<Fixed>()); }

// Straight line along +x; vehicle parallel, front axle 1 m to the right of it:
// psi_e = 0, e = +1 (path to the left), delta = atan(k e / (k_soft + v)).
template <class S>
static void stanley_offset(double tol) {
  LineRef<S> ref;
  control::Stanley<S> st;
  control::StanleyParams<S> p;
  p.k_gain = S(2);
  p.k_soft_m_s = S(1);
  CHECK_EQUAL(int(Status::Ok), int(st.configure(p, S(2.5), S(0.6))));
  const control::GeometricSteer<S> g = st.step(ref, S(2), S(0), Vec2<S>(S(7.5), S(-1)), S(0), S(5));
  CHECK_EQUAL(int(Status::Ok), int(g.status));
  DOUBLES_EQUAL(1.0, to_double(g.cross_track_m), tol);
  DOUBLES_EQUAL(0.0, to_double(g.heading_error_rad), tol);
  DOUBLES_EQUAL(std::atan(2.0 * 1.0 / 6.0), to_double(g.steer_rad), tol);
  DOUBLES_EQUAL(10.0, to_double(g.nearest.p_m.x()), 1e2 * tol);  // front axle at x = 10
  // Mirror: to the left of the path, steer right.
  const control::GeometricSteer<S> h = st.step(ref, S(2), S(0), Vec2<S>(S(7.5), S(1)), S(0), S(5));
  DOUBLES_EQUAL(-std::atan(2.0 / 6.0), to_double(h.steer_rad), tol);
}
TEST(Geometric, StanleyCrossTrackDouble) { stanley_offset<double>(1e-7); }
TEST(Geometric, StanleyCrossTrackFloat) { stanley_offset<float>(2e-4); }
// Fixed: 2^12 ulp (9.5e-7). The nearest point minimises the distance d(t), which is flat at the
// foot: d = sqrt(e^2 + (v dt)^2) ~ e + (v dt)^2 / (2 e), so a distance resolved to 1 ulp places
// the foot only within sqrt(2 e ulp) = 2.2e-5 m at e = 1 m (double: 2e-8). That is checked at
// 1e2 tol = 9.5e-5 m (measured 1.8e-5); the cross-track error, heading error and steering are
// exact to a few ulp (measured 0, 0 and 1 ulp).
TEST(Geometric, StanleyCrossTrackFixed) { stanley_offset<Fixed>(4096.0 * ztrack_test::resolution<Fixed>()); }

// Heading error alone: on the path, turned 0.2 rad left of it -> delta = -0.2.
TEST(Geometric, StanleyHeadingError) {
  LineRef<double> ref;
  control::Stanley<double> st;
  CHECK_EQUAL(int(Status::Ok), int(st.configure(control::StanleyParams<double>{}, 2.5, 0.6)));
  const Vec2<double> rear = Vec2<double>(10, 0) - 2.5 * Vec2<double>(std::cos(0.2), std::sin(0.2));
  const control::GeometricSteer<double> g = st.step(ref, 2.0, 0.0, rear, 0.2, 5.0);
  DOUBLES_EQUAL(-0.2, g.steer_rad, 1e-7);
  DOUBLES_EQUAL(0.0, g.cross_track_m, 1e-7);
}

TEST(Geometric, SteeringIsClampedAndFlagged) {
  LineRef<double> ref;
  control::PurePursuit<double> pp;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(control::PurePursuitParams<double>{}, 2.5, 0.5)));
  const control::GeometricSteer<double> g = pp.step(ref, 0.0, 0.0, Vec2<double>(0, -2), 0.0, 1.0);
  CHECK_EQUAL(int(Status::Ok), int(g.status));
  DOUBLES_EQUAL(0.5, g.steer_rad, 1e-12);
  CHECK(g.saturated);
}

TEST(Geometric, BadInputIsRefused) {
  LineRef<double> ref;
  control::PurePursuit<double> pp;
  control::PurePursuitParams<double> bad;
  bad.l_min_m = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(bad, 2.5, 0.5)));
  CHECK_EQUAL(int(Status::NotReady), int(pp.step(ref, 0.0, 0.0, Vec2<double>(0, 0), 0.0, 1.0).status));
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(control::PurePursuitParams<double>{}, 2.5, 0.5)));
  const double nan = std::nan("");
  CHECK_EQUAL(int(Status::NotFinite), int(pp.step(ref, 0.0, 0.0, Vec2<double>(nan, 0), 0.0, 1.0).status));
  control::Stanley<double> st;
  control::StanleyParams<double> sb;
  sb.k_soft_m_s = -1.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(sb, 2.5, 0.5)));
}

// Nearest point on a circle from a point at radius 13 is the radial projection.
TEST(Geometric, NearestOnCircle) {
  CircleRef<double> ref;
  control::PathPoint<double> pp;
  const double ang = 0.7;
  const Vec2<double> q(13 * std::cos(ang), 13 * std::sin(ang));
  CHECK_EQUAL(int(Status::Ok), int(control::nearest_on_reference(ref, q, 0.0, 3.0, pp)));
  DOUBLES_EQUAL(3.0, pp.dist_m, 1e-9);
  DOUBLES_EQUAL(ang / 0.5, pp.t_s, 1e-6);
}

// A reference defined only for t <= 2 s (OutOfRange beyond): the foot point of a query past
// its end is the end point, although the refinement interval reaches past it.
TEST(Geometric, NearestStopsAtTheEndOfAFiniteReference) {
  struct EndingLine {
    Status evaluate(double t, ReferenceDerivatives<double>& d) const {
      if (t > 2.0) return Status::OutOfRange;
      d.p_m = Vec2<double>(5.0 * t, 0.0);
      d.v_m_s = Vec2<double>(5.0, 0.0);
      d.a_m_s2.setZero();
      d.j_m_s3.setZero();
      return Status::Ok;
    }
  } ref;
  control::PathPoint<double> pp;
  CHECK_EQUAL(int(Status::Ok), int(control::nearest_on_reference(ref, Vec2<double>(10.5, 1.0), 0.0, 3.0, pp)));
  CHECK_EQUAL(int(Status::Ok), int(pp.status));
  DOUBLES_EQUAL(2.0, pp.t_s, 1e-6);
  DOUBLES_EQUAL(std::hypot(0.5, 1.0), pp.dist_m, 1e-5);
}

namespace {
// Line along +x at 5 m/s defined for t in [0, t_end_s] (OutOfRange outside); at t_nan_s and later
// its position is NaN (a broken reference, not a crash); `rest` makes it a reference standing
// still at the origin without path fields (its heading is undefined).
struct ProbeRef {
  double t_end_s{10.0};
  double t_nan_s{1e9};
  bool rest{false};
  Status evaluate(double t, ReferenceDerivatives<double>& d) const {
    if (t < 0.0 || t > t_end_s) return Status::OutOfRange;
    d.p_m = rest ? Vec2<double>(0.0, 0.0) : Vec2<double>(5.0 * t, 0.0);
    d.v_m_s = rest ? Vec2<double>(0.0, 0.0) : Vec2<double>(5.0, 0.0);
    if (t >= t_nan_s) d.p_m.x() = std::nan("");
    d.a_m_s2.setZero();
    d.j_m_s3.setZero();
    return Status::Ok;
  }
};
}  // namespace

// A reference whose position is not finite gives NotFinite, never a NaN path point; one at rest
// without path fields keeps its position and distance but has no tangent (ReferenceSpeedTooLow).
TEST(Geometric, PathPointOfABrokenOrRestingReference) {
  control::PathPoint<double> pp;
  ProbeRef nan_ref;
  nan_ref.t_nan_s = 0.0;
  CHECK_EQUAL(int(Status::NotFinite), int(control::path_point_at(nan_ref, 1.0, Vec2<double>(0, 0), pp)));
  CHECK_EQUAL(int(Status::NotFinite), int(pp.status));
  ProbeRef rest;
  rest.rest = true;
  CHECK_EQUAL(int(Status::ReferenceSpeedTooLow), int(control::path_point_at(rest, 1.0, Vec2<double>(3, 4), pp)));
  DOUBLES_EQUAL(5.0, pp.dist_m, 1e-12);
  DOUBLES_EQUAL(0.0, pp.v_m_s, 0.0);
  CHECK_FALSE(control::searchable(Status::NotFinite));
  CHECK_TRUE(control::searchable(Status::ReferenceSpeedTooLow));
  CHECK_EQUAL(int(Status::OutOfRange), int(control::path_point_at(ProbeRef{}, 11.0, Vec2<double>(0, 0), pp)));
  CHECK_EQUAL(int(Status::OutOfRange), int(pp.status));
}

// The nearest-point search refuses a non-finite query or window and an empty window, and says
// OutOfRange when the reference is defined nowhere in the window.
TEST(Geometric, NearestRefusesBadWindowsAndAnUndefinedReference) {
  ProbeRef ref;
  control::PathPoint<double> pp;
  const double nan = std::nan("");
  CHECK_EQUAL(int(Status::NotFinite), int(control::nearest_on_reference(ref, Vec2<double>(nan, 0), 0.0, 1.0, pp)));
  CHECK_EQUAL(int(Status::NotFinite), int(control::nearest_on_reference(ref, Vec2<double>(0, nan), 0.0, 1.0, pp)));
  CHECK_EQUAL(int(Status::NotFinite), int(control::nearest_on_reference(ref, Vec2<double>(0, 0), nan, 1.0, pp)));
  CHECK_EQUAL(int(Status::NotFinite), int(control::nearest_on_reference(ref, Vec2<double>(0, 0), 0.0, nan, pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::nearest_on_reference(ref, Vec2<double>(0, 0), 1.0, 1.0, pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::nearest_on_reference(ref, Vec2<double>(0, 0), 2.0, 1.0, pp)));
  CHECK_EQUAL(int(Status::OutOfRange), int(control::nearest_on_reference(ref, Vec2<double>(0, 0), 20.0, 30.0, pp)));
  CHECK_EQUAL(int(Status::OutOfRange), int(pp.status));
  // A reference that is NaN from t = 1 s on: the foot point is found among the finite samples.
  ProbeRef half;
  half.t_nan_s = 1.0;
  CHECK_EQUAL(int(Status::Ok), int(control::nearest_on_reference(half, Vec2<double>(20, 1), 0.0, 2.0, pp)));
  CHECK(pp.t_s < 1.0);
  DOUBLES_EQUAL(5.0 * pp.t_s, pp.p_m.x(), 1e-12);
}

// The goal-point search: bad distance or step refused; a start point that cannot be evaluated
// returns its status; a start already far enough is the goal; a reference that ends (or breaks)
// before the distance is reached returns that status with the last good point; and a reference
// that never gets far enough within the bounded march is OutOfRange.
TEST(Geometric, PointAheadEdgeCases) {
  ProbeRef ref;
  control::PathPoint<double> pp;
  const Vec2<double> q(0, 0);
  const double nan = std::nan("");
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::point_at_distance_ahead(ref, q, 0.0, 0.0, 0.1, pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::point_at_distance_ahead(ref, q, 0.0, 1.0, 0.0, pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::point_at_distance_ahead(ref, q, 0.0, nan, 0.1, pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::point_at_distance_ahead(ref, q, 0.0, 1.0, nan, pp)));
  CHECK_EQUAL(int(Status::OutOfRange), int(control::point_at_distance_ahead(ref, q, 12.0, 1.0, 0.1, pp)));
  CHECK_EQUAL(int(Status::OutOfRange), int(pp.status));
  // Start at t = 2 s, 10 m from the query: already beyond 3 m, it is the goal itself.
  CHECK_EQUAL(int(Status::Ok), int(control::point_at_distance_ahead(ref, q, 2.0, 3.0, 0.1, pp)));
  DOUBLES_EQUAL(2.0, pp.t_s, 0.0);
  DOUBLES_EQUAL(10.0, pp.dist_m, 1e-12);
  // The reference ends at 10 s (50 m): 60 m is never reached, the last point before the end is kept.
  CHECK_EQUAL(int(Status::OutOfRange), int(control::point_at_distance_ahead(ref, q, 9.0, 60.0, 0.25, pp)));
  DOUBLES_EQUAL(10.0, pp.t_s, 1e-12);
  CHECK_EQUAL(int(Status::Ok), int(pp.status));
  ProbeRef breaks;
  breaks.t_nan_s = 1.0;
  CHECK_EQUAL(int(Status::NotFinite), int(control::point_at_distance_ahead(breaks, q, 0.0, 8.0, 0.3, pp)));
  DOUBLES_EQUAL(0.9, pp.t_s, 1e-12);
  // 256 steps of 1 ms cover 1.28 m < 2 m: OutOfRange after the bounded march, at its last point.
  CHECK_EQUAL(int(Status::OutOfRange), int(control::point_at_distance_ahead(ref, q, 0.0, 2.0, 0.001, pp)));
  DOUBLES_EQUAL(0.256, pp.t_s, 1e-12);
}

// A look-ahead below the Scalar's resolution (l_min tiny, at rest on the path's start, where the
// march resolves 1e-20 m) is refused (InvalidArgument) instead of dividing by a distance of ~0.
TEST(Geometric, PurePursuitRefusesAVanishingLookahead) {
  LineRef<double> ref;
  control::PurePursuit<double> pp;
  control::PurePursuitParams<double> p;
  p.k_lookahead_s = 0.0;
  p.l_min_m = 1e-20;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p, 2.5, 0.6)));
  const control::GeometricSteer<double> g = pp.step(ref, 0.0, 0.0, Vec2<double>(0.0, 0.0), 0.0, 0.0);
  CHECK_EQUAL(int(Status::InvalidArgument), int(g.status));
}
