// Pins CcTrajectory (sec:CCPath-Tracking): closed-form derivatives against central
// finite differences, |dp| = v, right-continuity at joints, O(log n) lookup agreeing
// with a linear scan, run-out and run-in lines, and rejection of bad inputs.
#include <cmath>
#include <cstdio>
#include <limits>

#include "scalar_testing.hpp"
#include "test_path_fixture.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

using ztrack::Fixed;
using ztrack::ReferenceDerivatives;
using ztrack_test::to_double;
using ztrack::Status;
using ztrack::planner::CcPath;
using ztrack::planner::Segment;
using ztrack::planner::SegmentType;
using ztrack::trajectory::CcTrajectory;
using ztrack::trajectory::TrajectoryPhase;
using ztrack::trajectory::TrajectorySample;

namespace {

constexpr std::size_t kN = 16;

template <class S>
CcTrajectory<S, kN> built(S v) {
  CcTrajectory<S, kN> trj;
  const Status st = trj.build(ztrack_test::make_test_path<S, kN>(), v);
  CHECK_EQUAL(int(Status::Ok), int(st));
  return trj;
}

template <class S>
ReferenceDerivatives<S> at(const CcTrajectory<S, kN>& trj, S t) {
  ReferenceDerivatives<S> d;
  CHECK_EQUAL(int(Status::Ok), int(trj.evaluate(t, d)));
  return d;
}

/// Central differences of p, v, a (each against the next closed-form derivative), at
/// times at least h away from every joint; returns the largest errors seen.
template <class S>
void check_finite_differences(S v, S h, double tol_v, double tol_a, double tol_j) {
  const CcTrajectory<S, kN> trj = built<S>(v);
  double err_v = 0, err_a = 0, err_j = 0;
  int checked = 0;
  const int n = 997;
  for (int k = 0; k < n; ++k) {
    const S t = trj.duration_s() * S(k + 1) / S(n + 1);
    bool near_joint = false;
    for (std::size_t i = 0; i < trj.size(); ++i) {
      if (std::fabs(to_double(t - trj.segment_start_s(i))) < 2.0 * to_double(h)) near_joint = true;
    }
    if (std::fabs(to_double(t - trj.duration_s())) < 2.0 * to_double(h)) near_joint = true;
    if (near_joint) continue;
    const ReferenceDerivatives<S> d0 = at<S>(trj, t);
    const ReferenceDerivatives<S> dp = at<S>(trj, t + h);
    const ReferenceDerivatives<S> dm = at<S>(trj, t - h);
    const S inv2h = S(1) / (S(2) * h);
    err_v = std::fmax(err_v, ztrack_test::norm2((dp.p_m - dm.p_m) * inv2h - d0.v_m_s));
    err_a = std::fmax(err_a, ztrack_test::norm2((dp.v_m_s - dm.v_m_s) * inv2h - d0.a_m_s2));
    err_j = std::fmax(err_j, ztrack_test::norm2((dp.a_m_s2 - dm.a_m_s2) * inv2h - d0.j_m_s3));
    ++checked;
  }
  std::printf("\n[trajectory FD] %s v=%g h=%g: %d points, max |dp - FD(p)| %.3g, |ddp - FD(dp)| %.3g, "
              "|dddp - FD(ddp)| %.3g\n",
              ztrack_test::scalar_name<S>(), to_double(v), to_double(h), checked, err_v, err_a, err_j);
  CHECK(checked > 800);
  DOUBLES_EQUAL(0.0, err_v, tol_v);
  DOUBLES_EQUAL(0.0, err_a, tol_a);
  DOUBLES_EQUAL(0.0, err_j, tol_j);
}

}  // namespace

TEST_GROUP(CcTrajectory){};

// The truncation error of a central difference of f is h^2/6 |f'''|; at v = 5 m/s the
// fifth time derivative of p reaches ~3 v^5 kappa sigma ~ 1e2 m/s^5, so h = 1e-4 s leaves
// up to ~2e-7 (measured 7e-8) and rounding ~1e-11. A wrong formula errs by O(1).
TEST(CcTrajectory, DerivativesMatchCentralDifferencesDouble) {
  check_finite_differences<double>(5.0, 1e-4, 5e-7, 5e-7, 5e-7);
}

// float: h = 4e-3 s; rounding of a ~50 m position over 2h dominates (measured 1.1e-3 m/s).
TEST(CcTrajectory, DerivativesMatchCentralDifferencesFloat) {
  check_finite_differences<float>(5.0f, 4e-3f, 3e-3, 3e-3, 3e-3);
}

// Fixed: truncation h^2/6 x 1e2 m/s^5 = 1.7e-5 at h = 1e-3 s, plus rounding: p, dp, ddp are
// evaluated within ~50 ulp (the clothoid's |J| + 2 position bound, 18 ulp measured, times the
// products by v), and a central difference turns 2 x 50 ulp into 50 ulp / h = 1.2e-5: 3e-5.
TEST(CcTrajectory, DerivativesMatchCentralDifferencesFixed) {
  check_finite_differences<Fixed>(Fixed(5), Fixed(1) / Fixed(1000), 3e-5, 3e-5, 3e-5);
}

TEST(CcTrajectory, SlowSpeedDerivativesDouble) { check_finite_differences<double>(0.3, 1e-3, 1e-8, 1e-8, 1e-8); }

template <class S>
static void check_speed_equals_v(double tol) {
  const S v = S(3.5);
  const CcTrajectory<S, kN> trj = built<S>(v);
  double worst = 0;
  for (int k = -50; k <= 1050; ++k) {
    const S t = trj.duration_s() * S(k) / S(1000);
    worst = std::fmax(worst, std::fabs(to_double(at<S>(trj, t).v_m_s.norm()) - to_double(v)));
    // acceleration is normal to the velocity at constant speed
    const ReferenceDerivatives<S> d = at<S>(trj, t);
    worst = std::fmax(worst, std::fabs(to_double(d.v_m_s.dot(d.a_m_s2))) / to_double(v * v * v));
  }
  DOUBLES_EQUAL(0.0, worst, tol);
}

TEST(CcTrajectory, SpeedIsConstantDouble) { check_speed_equals_v<double>(1e-13); }
TEST(CcTrajectory, SpeedIsConstantFloat) { check_speed_equals_v<float>(1e-5); }
// Fixed: v cos, v sin within 1 ulp each (0.5 the primitive, 0.5 the product), the norm's
// square root and sum a few more: 16 ulp.
TEST(CcTrajectory, SpeedIsConstantFixed) { check_speed_equals_v<Fixed>(16 * ztrack_test::resolution<Fixed>()); }

template <class S>
static void check_duration_and_states(double tol) {
  const S v = S(5);
  const CcTrajectory<S, kN> trj = built<S>(v);
  DOUBLES_EQUAL(62.0, to_double(trj.length_m()), tol * 62);
  DOUBLES_EQUAL(62.0 / 5.0, to_double(trj.duration_s()), tol * 62);
  DOUBLES_EQUAL(5.0, to_double(trj.speed_m_s()), 0.0);
  CHECK_EQUAL(8u, trj.size());
  // Middle of the arc (segment 2 spans s in [14, 20]): kappa = 0.2, sigma = 0,
  // |ddp| = v^2 kappa = 5, |dddp| = v^3 kappa^2 = 5.
  TrajectorySample<S> smp;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(S(17) / v, smp)));
  CHECK_EQUAL(2u, smp.segment_index);
  CHECK(smp.phase == TrajectoryPhase::OnPath);
  DOUBLES_EQUAL(0.2, to_double(smp.kappa_per_m), tol);
  DOUBLES_EQUAL(0.0, to_double(smp.sigma_per_m2), 0.0);
  DOUBLES_EQUAL(17.0, to_double(smp.s_m), tol * 20);
  DOUBLES_EQUAL(5.0, to_double(smp.d.a_m_s2.norm()), tol * 10);
  DOUBLES_EQUAL(5.0, to_double(smp.d.j_m_s3.norm()), tol * 10);
  // Middle of the first clothoid (s = 12, local 2): kappa = 0.1, sigma_s = 0.05, so the
  // angular acceleration is v^2 sigma_s = 1.25 rad/s^2 (NOTES erratum 4): check it
  // through the flat-state formula alpha = (vx jy - vy jx) / v^2 - 2 a omega / v, a = 0.
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(S(12) / v, smp)));
  CHECK_EQUAL(1u, smp.segment_index);
  DOUBLES_EQUAL(0.1, to_double(smp.kappa_per_m), tol);
  DOUBLES_EQUAL(0.05, to_double(smp.sigma_per_m2), tol);
  const ReferenceDerivatives<S>& d = smp.d;
  const double alpha = to_double(d.v_m_s.x() * d.j_m_s3.y() - d.v_m_s.y() * d.j_m_s3.x()) / to_double(v * v);
  DOUBLES_EQUAL(1.25, alpha, tol * 10);
  const double omega = to_double(d.v_m_s.x() * d.a_m_s2.y() - d.v_m_s.y() * d.a_m_s2.x()) / to_double(v * v);
  DOUBLES_EQUAL(0.5, omega, tol * 10);  // v kappa
  DOUBLES_EQUAL(to_double(smp.psi_rad), std::atan2(to_double(d.v_m_s.y()), to_double(d.v_m_s.x())), tol * 10);
}

TEST(CcTrajectory, DurationLengthAndStatesDouble) { check_duration_and_states<double>(1e-12); }
TEST(CcTrajectory, DurationLengthAndStatesFloat) { check_duration_and_states<float>(2e-6); }
// Fixed: the clothoid heading bound 1 + 0.75 s ulp reaches 14 ulp at s = 17 m; times the
// factors v = 5 of the products, rounded up: 43 ulp = 1e-8 (absolute, like Fixed's resolution).
TEST(CcTrajectory, DurationLengthAndStatesFixed) { check_duration_and_states<Fixed>(1e-8); }

// At a joint t_i the segment that starts there is used (right-continuous); from the left
// the position, velocity and acceleration are continuous, the jerk may jump.
template <class S>
static void check_joints(S h, double tol_p, double tol_va) {
  const S v = S(5);
  const CcTrajectory<S, kN> trj = built<S>(v);
  const CcPath<S, kN>& path = trj.path();
  for (std::size_t i = 1; i < trj.size(); ++i) {
    const S ti = trj.segment_start_s(i);
    TrajectorySample<S> on, right, left;
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(ti, on)));
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(ti + h, right)));
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(ti - h, left)));
    CHECK_EQUAL(i, on.segment_index);
    CHECK_EQUAL(i, right.segment_index);
    CHECK_EQUAL(i - 1, left.segment_index);
    DOUBLES_EQUAL(to_double(path[i].kappa_start_per_m), to_double(on.kappa_per_m), tol_va);
    DOUBLES_EQUAL(to_double(path[i].sigma_per_m2), to_double(on.sigma_per_m2), 0.0);
    DOUBLES_EQUAL(to_double(path[i].start.x_m), to_double(on.d.p_m.x()), tol_p);
    DOUBLES_EQUAL(to_double(path[i].start.y_m), to_double(on.d.p_m.y()), tol_p);
    // jerk at the joint is the right-hand one, exactly as just after it
    DOUBLES_EQUAL(0.0, ztrack_test::norm2(on.d.j_m_s3 - right.d.j_m_s3), 1e3 * tol_va + 20.0 * to_double(h));
    // p, dp, ddp continuous across the joint (C^2)
    DOUBLES_EQUAL(0.0, ztrack_test::norm2(right.d.p_m - left.d.p_m), 2.0 * to_double(v * h) + tol_p);
    DOUBLES_EQUAL(0.0, ztrack_test::norm2(right.d.v_m_s - left.d.v_m_s), 10.0 * to_double(h) + tol_va);
    DOUBLES_EQUAL(0.0, ztrack_test::norm2(right.d.a_m_s2 - left.d.a_m_s2), 40.0 * to_double(h) + tol_va);
  }
}

TEST(CcTrajectory, RightContinuousAtJointsDouble) { check_joints<double>(1e-7, 1e-9, 1e-9); }
TEST(CcTrajectory, RightContinuousAtJointsFloat) { check_joints<float>(1e-3f, 1e-4, 1e-4); }
// Fixed: at a joint the segment is evaluated at local s = t v - s_i, a few ulp from 0: 1e-8.
TEST(CcTrajectory, RightContinuousAtJointsFixed) { check_joints<Fixed>(Fixed(1) / Fixed(1000), 1e-8, 1e-8); }

template <class S>
static void check_run_out(double tol) {
  const S v = S(2);
  const CcTrajectory<S, kN> trj = built<S>(v);
  const CcPath<S, kN>& path = trj.path();
  const ztrack::Pose2<S> e = ztrack::planner::end_pose(path[path.size() - 1]);
  const S T = trj.duration_s();
  for (S dt : {S(0), S(0.5), S(3), S(100)}) {
    TrajectorySample<S> smp;
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(T + dt, smp)));
    CHECK(smp.phase == TrajectoryPhase::RunOut);
    CHECK_EQUAL(trj.size(), smp.segment_index);
    const double ds = to_double(v * dt);
    DOUBLES_EQUAL(to_double(e.x_m) + ds * std::cos(to_double(e.psi_rad)), to_double(smp.d.p_m.x()), tol * (1 + ds));
    DOUBLES_EQUAL(to_double(e.y_m) + ds * std::sin(to_double(e.psi_rad)), to_double(smp.d.p_m.y()), tol * (1 + ds));
    DOUBLES_EQUAL(to_double(v) * std::cos(to_double(e.psi_rad)), to_double(smp.d.v_m_s.x()), tol);
    DOUBLES_EQUAL(0.0, to_double(smp.d.a_m_s2.norm()), 0.0);
    DOUBLES_EQUAL(0.0, to_double(smp.d.j_m_s3.norm()), 0.0);
    DOUBLES_EQUAL(to_double(trj.length_m()) + ds, to_double(smp.s_m), tol * (1 + ds) * 10);
  }
  // Continuous into the run-out: just before T the position is within v*h.
  ReferenceDerivatives<S> before = at<S>(trj, T - S(1e-3));
  ReferenceDerivatives<S> after = at<S>(trj, T);
  DOUBLES_EQUAL(0.0, ztrack_test::norm2(after.p_m - before.p_m), 2.0 * 1e-3 + tol * 100);
  // Before the start: straight line backwards along the start heading.
  const ztrack::Pose2<S> s0 = path[0].start;
  TrajectorySample<S> smp;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(S(-2), smp)));
  CHECK(smp.phase == TrajectoryPhase::BeforeStart);
  CHECK_EQUAL(0u, smp.segment_index);
  DOUBLES_EQUAL(to_double(s0.x_m) - 4.0 * std::cos(to_double(s0.psi_rad)), to_double(smp.d.p_m.x()), tol * 10);
  DOUBLES_EQUAL(to_double(s0.y_m) - 4.0 * std::sin(to_double(s0.psi_rad)), to_double(smp.d.p_m.y()), tol * 10);
  DOUBLES_EQUAL(to_double(v), to_double(smp.d.v_m_s.norm()), tol);
  DOUBLES_EQUAL(-4.0, to_double(smp.s_m), tol * 10);
  DOUBLES_EQUAL(to_double(s0.psi_rad), to_double(smp.psi_rad), 0.0);
}

TEST(CcTrajectory, RunOutAndRunInDouble) { check_run_out<double>(1e-12); }
TEST(CcTrajectory, RunOutAndRunInFloat) { check_run_out<float>(1e-5); }
// Fixed: the run-out line is p_end + ds (cos, sin) with 0.5 ulp trigonometry, tol (1 + ds)
// scales with ds as the product's error does; 1e-8 as above.
TEST(CcTrajectory, RunOutAndRunInFixed) { check_run_out<Fixed>(1e-8); }

// Binary search agrees with a linear scan over a 64-segment path, including zero-length
// segments (which are skipped: the later segment starting at the same time wins).
TEST(CcTrajectory, BinarySearchMatchesLinearScan) {
  constexpr std::size_t kBig = 64;
  CcPath<double, kBig> p;
  for (std::size_t i = 0; i < kBig; ++i) {
    const double len = (i % 7 == 3) ? 0.0 : 0.5 + 0.25 * to_double(i % 5);
    const double k0 = 0.1 * to_double(int(i % 3) - 1);
    ztrack_test::append_segment<double, kBig>(p, k0 == 0.0 ? SegmentType::Line : SegmentType::Arc, len, k0, 0.0);
  }
  CHECK_EQUAL(kBig, p.size());
  CcTrajectory<double, kBig> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, 1.5)));
  int mismatches = 0;
  for (int k = 0; k < 5000; ++k) {
    const double t = trj.duration_s() * to_double(k) / 5000.0;
    std::size_t expect = 0;
    for (std::size_t i = 0; i < trj.size(); ++i) {
      if (trj.segment_start_s(i) <= t) expect = i;
    }
    TrajectorySample<double> smp;
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(t, smp)));
    if (smp.segment_index != expect) ++mismatches;
    if (p[smp.segment_index].length_m == 0.0) ++mismatches;
  }
  CHECK_EQUAL(0, mismatches);
}

template <class S>
static void check_bad_inputs() {
  const CcPath<S, kN> good = ztrack_test::make_test_path<S, kN>();
  CcTrajectory<S, kN> trj;
  ReferenceDerivatives<S> d;
  CHECK_EQUAL(int(Status::NotReady), int(trj.evaluate(S(0), d)));
  CHECK(!trj.ready());
  DOUBLES_EQUAL(0.0, to_double(trj.duration_s()), 0.0);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  for (S v : {S(0), S(-1), nan, inf, -inf}) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(good, v)));
    CHECK(!trj.ready());
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(CcPath<S, kN>{}, S(1))));
  {
    CcPath<S, kN> p = good;
    p[3].length_m = S(-1);
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  {
    CcPath<S, kN> p = good;
    p[2].sigma_per_m2 = nan;
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  {
    CcPath<S, kN> p = good;
    p[0].start.x_m = inf;
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  {  // a 0.5 m gap between segments 4 and 5
    CcPath<S, kN> p = good;
    p[5].start.y_m += S(0.5);
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  {  // a 0.1 rad heading kink
    CcPath<S, kN> p = good;
    p[4].start.psi_rad += S(0.1);
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  {  // finite fields whose closed-form end pose overflows to NaN (absurd sharpness)
    const S huge = std::numeric_limits<S>::max() / S(10);
    CcPath<S, kN> p = good;
    p[1].sigma_per_m2 = huge;  // a joint
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
    p = good;
    p[p.size() - 1].type = SegmentType::Clothoid;  // the last segment
    p[p.size() - 1].sigma_per_m2 = huge;
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  CHECK(!trj.ready());
  CHECK_EQUAL(int(Status::NotReady), int(trj.evaluate(S(1), d)));
  // Built, then asked at a non-finite time: NotFinite and a finite output.
  CHECK_EQUAL(int(Status::Ok), int(trj.build(good, S(1))));
  for (S t : {nan, inf, -inf}) {
    CHECK_EQUAL(int(Status::NotFinite), int(trj.evaluate(t, d)));
    CHECK(std::isfinite(to_double(d.p_m.x())) && std::isfinite(to_double(d.p_m.y())));
    DOUBLES_EQUAL(to_double(good[0].start.x_m), to_double(d.p_m.x()), 0.0);
    DOUBLES_EQUAL(0.0, to_double(d.v_m_s.norm()), 0.0);
  }
  // A failed rebuild leaves the trajectory unbuilt (not half-updated).
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(good, S(0))));
  CHECK_EQUAL(int(Status::NotReady), int(trj.evaluate(S(1), d)));
}

TEST(CcTrajectory, BadInputsDouble) { check_bad_inputs<double>(); }
TEST(CcTrajectory, BadInputsFloat) { check_bad_inputs<float>(); }
