// Pins the composed trackers' contract: configure() validation, the safe zero command with
// a clear Status on every bad input (stationary reference, NaN state, unconfigured), and
// the proven-region flag (thm:eps-path-tracking).
#include <cmath>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/unicycle.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;
using namespace ztrack::reference;

TEST_GROUP(Tracker){};

template <class S>
static bool all_finite(const TrackerOutput<S>& o) {
  return m::isfinite(o.a_m_s2) && m::isfinite(o.alpha_rad_s2) && o.u_eps.allFinite() &&
         o.q_eps_m.allFinite() && o.q_eps_r_m.allFinite() && o.x_r_m.allFinite() &&
         m::isfinite(o.psi_r_rad) && m::isfinite(o.psi_eps_r_rad) && m::isfinite(o.v_r_m_s) &&
         m::isfinite(o.omega_r_rad_s);
}

TEST(Tracker, ConfigureValidates) {
  ZeroErrorTracker<double> z;
  CHECK(z.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  CHECK(z.configured());
  ZeroErrorTracker<double> bad;
  CHECK(bad.configure({0.0, 4.0, 4.0, 0.1}) == Status::InvalidArgument);     // eps = 0
  CHECK(bad.configure({-1.0, 4.0, 4.0, 0.1}) == Status::InvalidArgument);    // eps < 0
  CHECK(bad.configure({5.0, 0.0, 4.0, 0.1}) == Status::InvalidArgument);     // k_p = 0
  CHECK(bad.configure({5.0, 4.0, -1.0, 0.1}) == Status::InvalidArgument);    // k_d < 0
  CHECK(bad.configure({5.0, 4.0, 4.0, -0.1}) == Status::InvalidArgument);    // v_min < 0
  CHECK(bad.configure({std::nan(""), 4.0, 4.0, 0.1}) == Status::InvalidArgument);
  CHECK_FALSE(bad.configured());
  PlainEpsTracker<float> p;
  CHECK(p.configure({1.f, 1.f, 2.f, 0.1f}) == Status::Ok);
  CHECK(p.configure({1.f, 1.f, 0.f, 0.1f}) == Status::InvalidArgument);
  CHECK(p.configured());  // a failed configure keeps the previous valid parameters
  DOUBLES_EQUAL(2.0, double(p.params().k_d), 0.0);
}

TEST(Tracker, UnconfiguredRefuses) {
  const ZeroErrorTracker<double> z;
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(1, 0));
  const TrackerOutput<double> o = z.step(line, 0.0, VehicleState<double>{});
  CHECK(o.status == Status::NotReady);
  DOUBLES_EQUAL(0.0, std::fabs(o.a_m_s2) + std::fabs(o.alpha_rad_s2), 0.0);
}

template <class S>
static void check_stationary_refused() {
  ZeroErrorTracker<S> z;
  CHECK(z.configure({S(5), S(4), S(4), S(0.1)}) == Status::Ok);
  const StationaryReference<S> stop(Vec2<S>(S(10), S(3)));
  const VehicleState<S> x{S(1), S(2), S(0.3), S(2), S(0.1), S(0)};
  const TrackerOutput<S> o = z.step(stop, S(4), x);
  CHECK(o.status == Status::ReferenceSpeedTooLow);
  CHECK(all_finite(o));
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(m::abs(o.a_m_s2) + m::abs(o.alpha_rad_s2)), 0.0);
  CHECK_FALSE(o.in_proven_region);
  DOUBLES_EQUAL(10.0, ztrack_test::to_double(o.x_r_m(0)), 0.0);  // the reference position is still reported
  // A reference slower than v_min_ref is refused the same way.
  const LineReference<S> crawl(Vec2<S>(S(0), S(0)), Vec2<S>(S(0.05), S(0)));
  CHECK(z.step(crawl, S(1), x).status == Status::ReferenceSpeedTooLow);
}

TEST(Tracker, StationaryReferenceIsRefusedWithZeroCommand) {
  check_stationary_refused<double>();
  check_stationary_refused<float>();
  check_stationary_refused<Fixed>();
}

TEST(Tracker, NonFiniteInputsAreRefused) {
  ZeroErrorTracker<double> z;
  PlainEpsTracker<double> p;
  CHECK(z.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  CHECK(p.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  const CircleReference<double> circle(Vec2<double>(0, 0), 20, 0.2, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VehicleState<double> x{20, 0, 1.57, 4, 0.2, 0};
  x.psi_rad = nan;
  TrackerOutput<double> o = z.step(circle, 1.0, x);
  CHECK(o.status == Status::NotFinite);
  DOUBLES_EQUAL(0.0, std::fabs(o.a_m_s2) + std::fabs(o.alpha_rad_s2), 0.0);
  o = p.step(circle, 1.0, x);
  CHECK(o.status == Status::NotFinite);
  CHECK(all_finite(o));
  x.psi_rad = 1.57;
  o = z.step(circle, nan, x);  // time
  CHECK(o.status == Status::NotFinite);
  const CircleReference<double> broken(Vec2<double>(0, 0), nan, 0.2, 0);
  o = z.step(broken, 1.0, x);  // the reference's own status is passed on
  CHECK(o.status == Status::NotFinite);
  DOUBLES_EQUAL(0.0, std::fabs(o.a_m_s2) + std::fabs(o.alpha_rad_s2), 0.0);
}

TEST(Tracker, OnTheReferenceTheCommandIsTheFeedForward) {
  // A unicycle exactly on a circle of radius 20 m at 4 m/s needs a = alpha = 0; the
  // zero-error tracker must output exactly that, with its eps-point on q_eps_r.
  ZeroErrorTracker<double> z;
  CHECK(z.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  const CircleReference<double> circle(Vec2<double>(0, 0), 20, 0.2, 0);
  const double pi = 3.14159265358979323846;
  const VehicleState<double> x{20, 0, pi / 2, 4.0, 0.2, 0};
  const TrackerOutput<double> o = z.step(circle, 0.0, x);
  CHECK(o.status == Status::Ok);
  DOUBLES_EQUAL(0.0, o.a_m_s2, 1e-12);
  DOUBLES_EQUAL(0.0, o.alpha_rad_s2, 1e-12);
  DOUBLES_EQUAL(0.0, (o.q_eps_m - o.q_eps_r_m).norm(), 1e-12);
  DOUBLES_EQUAL(pi / 2 + std::atan(5.0 * 0.2 / 4.0), o.psi_eps_r_rad, 1e-12);
  CHECK(o.in_proven_region);
  // The plain tracker from the same state puts its eps-point onto x_r instead.
  PlainEpsTracker<double> p;
  CHECK(p.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  const TrackerOutput<double> q = p.step(circle, 0.0, x);
  DOUBLES_EQUAL(0.0, (q.q_eps_r_m - q.x_r_m).norm(), 0.0);
  CHECK(q.u_eps.norm() > 1.0);  // 5 m of eps-point error to correct
}

TEST(Tracker, ProvenRegionFlag) {
  ZeroErrorTracker<double> z;
  CHECK(z.configure({1.0, 4.0, 4.0, 0.1}) == Status::Ok);
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(4, 0));
  VehicleState<double> x{0, 1, 1.4, 1, 0, 0};  // 80 degrees off
  CHECK(z.step(line, 0.0, x).in_proven_region);
  x.psi_rad = 1.7;  // 97 degrees off
  CHECK_FALSE(z.step(line, 0.0, x).in_proven_region);
  CHECK(z.step(line, 0.0, x).status == Status::Ok);  // still a valid command
}

TEST(Tracker, StationaryReferenceWithPlainTrackerParksTheEpsPoint) {
  // lem:converge_unicycle needs no v_r > 0: the eps-point converges onto a fixed point.
  PlainEpsTracker<double> p;
  CHECK(p.configure({1.0, 1.0, 2.0, 0.1}) == Status::Ok);
  const StationaryReference<double> stop(Vec2<double>(6, -2));
  VecN<double, 5> s;
  s << 0, 0, 0.5, 0, 0;
  for (int k = 0; k < 3000; ++k) {
    const VehicleState<double> x{s(0), s(1), s(2), s(3), s(4), 0};
    const TrackerOutput<double> o = p.step(stop, 0.01 * k, x);
    CHECK(o.status == Status::Ok);
    s = model::rk4_step<double, 5>(model::UnicycleModel<double>{o.a_m_s2, o.alpha_rad_s2}, s, 0.01);
  }
  const Vec2<double> q = eps_point<double>(s(0), s(1), s(2), 1.0);
  DOUBLES_EQUAL(0.0, (q - Vec2<double>(6, -2)).norm(), 1e-6);
}

TEST(Tracker, ReportsTheTrackedPointsRates) {
  // Zero-error: q_eps_r and its rates (eq:reference_trajectory); plain: x_r and its rates.
  const CosineReference<double> cosine(Vec2<double>(0, 0), 4, 5, 0.4);
  const VehicleState<double> x{1, 2, 0.3, 3, 0.1, 0};
  ReferenceDerivatives<double> d;
  CHECK(cosine.evaluate(2.5, d) == Status::Ok);
  FlatStates<double> f;
  EpsTrajectoryPoint<double> e;
  CHECK(eps_trajectory<double>(d, 5.0, 0.1, f, e) == Status::Ok);
  ZeroErrorTracker<double> z;
  PlainEpsTracker<double> p;
  CHECK(z.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  CHECK(p.configure({5.0, 4.0, 4.0, 0.1}) == Status::Ok);
  const TrackerOutput<double> oz = z.step(cosine, 2.5, x);
  CHECK(oz.status == Status::Ok);
  DOUBLES_EQUAL(0.0, (oz.qd_eps_r_m_s - e.qd_m_s).norm(), 0.0);
  DOUBLES_EQUAL(0.0, (oz.qdd_eps_r_m_s2 - e.qdd_m_s2).norm(), 0.0);
  const TrackerOutput<double> op = p.step(cosine, 2.5, x);
  CHECK(op.status == Status::Ok);
  DOUBLES_EQUAL(0.0, (op.qd_eps_r_m_s - d.v_m_s).norm(), 0.0);
  DOUBLES_EQUAL(0.0, (op.qdd_eps_r_m_s2 - d.a_m_s2).norm(), 0.0);
}
