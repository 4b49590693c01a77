// Pins the profiled CcTrajectory on paths with both directions of travel (CC-Reeds-Shepp,
// docs/reverse-and-cusps.md): a stop (v = 0, a = 0) at every cusp, the direction switching at
// the stop, the dwell at rest, the restart from rest; the chain-rule derivatives in the frame of
// travel against central differences on reverse segments; the frame itself (the flat states from
// the path equal those from the derivatives, and the vehicle's heading turns at d kappa v); the
// limits on a 1 ms grid; float; the constant-speed build refusing reverse segments.
#include <cmath>
#include <cstdio>
#include <vector>

#include "pose_helpers.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

using ztrack::Pose2;
using ztrack::ReferenceDerivatives;
using ztrack::Status;
using ztrack::planner::CcPath;
using ztrack::trajectory::CcTrajectory;
using ztrack::trajectory::ProfileLimits;
using ztrack::trajectory::TrajectorySample;

namespace {

constexpr std::size_t kCap = 64;
template <class S>
using Trj = CcTrajectory<S, kCap, ztrack::trajectory::profile_capacity(kCap)>;

template <class S>
ProfileLimits<S> limits(S dwell_s = S(0.5)) {
  ProfileLimits<S> l;
  l.speed_m_s = S(3);
  l.v_start_m_s = S(0);
  l.stop_at_end = true;
  l.accel_max_m_s2 = S(1.5);
  l.decel_max_m_s2 = S(2.0);
  l.jerk_max_m_s3 = S(2.0);
  l.lat_accel_max_m_s2 = S(2.0);
  l.cusp_dwell_s = dwell_s;
  return l;
}

template <class S>
CcPath<S, kCap> rs_path(const Pose2<S>* wp, std::size_t n, S kappa_max = S(0.2), S sigma_max = S(0.05)) {
  ztrack::planner::CcRsPlanner<S> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure({kappa_max, sigma_max})));
  CcPath<S, kCap> path;
  CHECK_EQUAL(int(Status::Ok), int(pl.plan_waypoints(wp, n, path)));
  return path;
}

/// Direction changes between segments of positive length.
template <class S>
std::size_t count_cusps(const CcPath<S, kCap>& p) {
  std::size_t n = 0;
  int dir = 0;
  for (const auto& g : p) {
    if (!(g.length_m > S(0))) continue;
    if (dir != 0 && g.direction != dir) ++n;
    dir = g.direction;
  }
  return n;
}

/// Sideways shift of 2 m (TcTTcT, two cusps) and a goal just behind (a cusp with the wheels turned).
CcPath<double, kCap> shift_path() {
  const Pose2<double> wp[2] = {{0, 0, 0}, {0, 2, 0}};
  return rs_path<double>(wp, 2);
}

TrajectorySample<double> at(const Trj<double>& trj, double t) {
  TrajectorySample<double> s;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(t, s)));
  return s;
}

}  // namespace

TEST_GROUP(Cusps){};

TEST(Cusps, StopAtEveryCuspThenRestartInTheOtherDirection) {
  const CcPath<double, kCap> path = shift_path();
  const std::size_t n_cusps = count_cusps(path);
  CHECK(n_cusps >= 2);
  Trj<double> trj;
  const ProfileLimits<double> lim = limits<double>();
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, lim)));
  CHECK_EQUAL(n_cusps, trj.cusps());
  double t_prev = 0.0;
  for (std::size_t k = 1; k <= trj.cusps(); ++k) {
    const double tc = trj.cusp_time_s(k);
    CHECK(tc > t_prev);
    const Pose2<double> c = trj.cusp_pose(k);
    // Just before: the old direction, slowing to rest on the cusp.
    const TrajectorySample<double> b = at(trj, tc - 1e-6);
    const TrajectorySample<double> s = at(trj, tc);
    const TrajectorySample<double> mid = at(trj, tc + 0.5 * lim.cusp_dwell_s);
    const TrajectorySample<double> go = at(trj, tc + lim.cusp_dwell_s + 1e-3);
    CHECK(b.d.direction == -s.d.direction);
    CHECK(s.d.direction == go.d.direction);
    CHECK(b.d.speed_m_s < 1e-9);
    CHECK(!b.d.at_cusp);
    DOUBLES_EQUAL(0.0, s.d.speed_m_s, 0.0);
    DOUBLES_EQUAL(0.0, s.d.accel_m_s2, 1e-12);
    DOUBLES_EQUAL(0.0, std::fabs(b.d.accel_m_s2), 1e-5);  // jerk-limited: a -> 0 at the stop
    CHECK(s.d.at_cusp);
    CHECK(mid.d.at_cusp);
    CHECK(!go.d.at_cusp);
    DOUBLES_EQUAL(0.0, mid.d.speed_m_s, 0.0);
    DOUBLES_EQUAL(0.0, mid.d.v_m_s.norm(), 0.0);
    // At rest on the cusp pose, the same pose in both directions' samples.
    DOUBLES_EQUAL(0.0, std::hypot(s.d.p_m.x() - c.x_m, s.d.p_m.y() - c.y_m), 1e-9);
    DOUBLES_EQUAL(0.0, std::hypot(b.d.p_m.x() - c.x_m, b.d.p_m.y() - c.y_m), 1e-9);
    DOUBLES_EQUAL(0.0, ztrack_test::heading_diff_rad(s.psi_rad, c.psi_rad), 1e-9);
    DOUBLES_EQUAL(0.0, ztrack_test::heading_diff_rad(b.psi_rad, c.psi_rad), 1e-9);
    // The frame of travel flips by pi, the vehicle's heading and steering curvature do not.
    DOUBLES_EQUAL(M_PI, ztrack_test::heading_diff_rad(s.d.psi_rad, b.d.psi_rad), 1e-9);
    DOUBLES_EQUAL(b.kappa_per_m, s.kappa_per_m, 1e-9);
    DOUBLES_EQUAL(-b.d.kappa_per_m, s.d.kappa_per_m, 1e-9);
    // Restart from rest, moving along the new direction: dp . heading has the sign of it.
    CHECK(go.d.speed_m_s > 0.0);
    const double along = go.d.v_m_s.x() * std::cos(go.psi_rad) + go.d.v_m_s.y() * std::sin(go.psi_rad);
    CHECK(along * go.d.direction > 0.0);
    t_prev = tc;
  }
  // The goal: at rest, at_goal, in the last run's direction.
  const TrajectorySample<double> e = at(trj, trj.duration_s() + 1.0);
  CHECK(e.d.at_goal);
  CHECK(!e.d.at_cusp);
  const Pose2<double> g = ztrack::planner::end_pose(path[path.size() - 1]);
  DOUBLES_EQUAL(0.0, std::hypot(e.d.p_m.x() - g.x_m, e.d.p_m.y() - g.y_m), 1e-9);
  DOUBLES_EQUAL(0.0, std::hypot(e.d.p_m.x() - 0.0, e.d.p_m.y() - 2.0), 1e-9);
  std::printf("\n[cusps] shift 2 m: %zu segments, %zu cusps at", path.size(), trj.cusps());
  for (std::size_t k = 1; k <= trj.cusps(); ++k) std::printf(" %.3f s", trj.cusp_time_s(k));
  std::printf(", duration %.3f s, length %.3f m\n", trj.duration_s(), trj.length_m());
}

TEST(Cusps, DerivativesAgainstCentralDifferencesBothDirections) {
  // Three-point-turn-like route: several cusps, reverse clothoids, arcs and lines.
  const Pose2<double> wp[3] = {{0, 0, 0}, {-2, 1, M_PI}, {6, 8, 0.5 * M_PI}};
  const CcPath<double, kCap> path = rs_path<double>(wp, 3);
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, limits<double>(0.3))));
  CHECK(trj.cusps() >= 1);
  const double h = 1e-4;
  double e1 = 0, e2 = 0, e3 = 0, e_psi = 0;
  std::size_t n_rev = 0, n = 0;
  const double T = trj.duration_s();
  for (int k = 1; k < 3000; ++k) {
    const double t = T * k / 3000.0;
    const TrajectorySample<double> s0 = at(trj, t);
    const TrajectorySample<double> sm = at(trj, t - h);
    const TrajectorySample<double> sp = at(trj, t + h);
    // Away from segment, phase and run joints (the third derivative jumps there).
    if (sm.segment_index != sp.segment_index || sm.d.direction != sp.d.direction) continue;
    if (std::fabs(sp.d.jerk_m_s3 - sm.d.jerk_m_s3) > 1e-12) continue;
    if (!(s0.d.speed_m_s > 1e-3)) continue;
    ++n;
    if (s0.d.direction < 0) ++n_rev;
    const auto fd = [&](const ztrack::Vec2<double>& a, const ztrack::Vec2<double>& b) { return (b - a) / (2 * h); };
    e1 = std::fmax(e1, (fd(sm.d.p_m, sp.d.p_m) - s0.d.v_m_s).norm());
    e2 = std::fmax(e2, (fd(sm.d.v_m_s, sp.d.v_m_s) - s0.d.a_m_s2).norm());
    e3 = std::fmax(e3, (fd(sm.d.a_m_s2, sp.d.a_m_s2) - s0.d.j_m_s3).norm());
    // The vehicle's heading turns at d kappa v (dpsi/du = d kappa).
    const double psi_dot = (sp.psi_rad - sm.psi_rad) / (2 * h);
    e_psi = std::fmax(e_psi, std::fabs(psi_dot - s0.d.direction * s0.kappa_per_m * s0.d.speed_m_s));
    // dp points along the heading forward, against it in reverse.
    const double along = s0.d.v_m_s.x() * std::cos(s0.psi_rad) + s0.d.v_m_s.y() * std::sin(s0.psi_rad);
    DOUBLES_EQUAL(s0.d.direction * s0.d.speed_m_s, along, 1e-12);
  }
  std::printf("\n[cusps] central differences (h %.0e s) at %zu times, %zu reverse: dp %.1e, ddp %.1e, dddp %.1e, "
              "psi_dot %.1e\n", h, n, n_rev, e1, e2, e3, e_psi);
  CHECK(n > 2000);
  CHECK(n_rev > 300);
  CHECK(e1 < 1e-7);
  CHECK(e2 < 1e-7);
  CHECK(e3 < 1e-6);
  CHECK(e_psi < 1e-7);
}

TEST(Cusps, FlatStatesFromThePathEqualThoseFromTheDerivatives) {
  // The frame of travel: flat states from the path geometry (defined at rest) and from
  // eq:reference_trajectory_flat_states on the derivatives (atan2 of the velocity) agree.
  const CcPath<double, kCap> path = shift_path();
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, limits<double>())));
  double e_psi = 0, e_v = 0, e_a = 0, e_w = 0, e_al = 0;
  std::size_t n_rev = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = trj.duration_s() * k / 4000.0;
    TrajectorySample<double> s = at(trj, t);
    if (!(s.d.speed_m_s > 0.2)) continue;
    ztrack::control::FlatStates<double> fp, fd;
    CHECK_EQUAL(int(Status::Ok), int(ztrack::control::flat_states_from_path<double>(s.d, fp)));
    ReferenceDerivatives<double> dd = s.d;
    dd.has_path = false;
    CHECK_EQUAL(int(Status::Ok), int(ztrack::control::flat_states<double>(dd, 0.0, fd)));
    if (s.d.direction < 0) ++n_rev;
    e_psi = std::fmax(e_psi, ztrack_test::heading_diff_rad(fp.psi_r_rad, fd.psi_r_rad));
    e_v = std::fmax(e_v, std::fabs(fp.v_r_m_s - fd.v_r_m_s));
    e_a = std::fmax(e_a, std::fabs(fp.a_r_m_s2 - fd.a_r_m_s2));
    e_w = std::fmax(e_w, std::fabs(fp.omega_r_rad_s - fd.omega_r_rad_s));
    e_al = std::fmax(e_al, std::fabs(fp.alpha_r_rad_s2 - fd.alpha_r_rad_s2));
    // The mirrored vehicle's yaw rate is the vehicle's: omega = d kappa v.
    DOUBLES_EQUAL(s.d.direction * s.kappa_per_m * s.d.speed_m_s, fp.omega_r_rad_s, 1e-12);
  }
  CHECK(n_rev > 500);
  DOUBLES_EQUAL(0.0, e_psi, 1e-12);
  DOUBLES_EQUAL(0.0, e_v, 1e-12);
  DOUBLES_EQUAL(0.0, e_a, 1e-12);
  DOUBLES_EQUAL(0.0, e_w, 1e-12);
  DOUBLES_EQUAL(0.0, e_al, 1e-11);
}

TEST(Cusps, LimitsHoldOnAOneMillisecondGrid) {
  const Pose2<double> wp[3] = {{0, 0, 0}, {-2, 1, M_PI}, {6, 8, 0.5 * M_PI}};
  const CcPath<double, kCap> path = rs_path<double>(wp, 3);
  const ProfileLimits<double> l = limits<double>();
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, l)));
  double over = 0, min_v = 0, prev_a = 0;
  double max_da = 0;
  const int n = int(trj.duration_s() / 1e-3) + 200;
  for (int k = 0; k <= n; ++k) {
    const TrajectorySample<double> s = at(trj, 1e-3 * k);
    const ReferenceDerivatives<double>& d = s.d;
    over = std::fmax(over, d.speed_m_s - l.speed_m_s);
    over = std::fmax(over, d.accel_m_s2 - l.accel_max_m_s2);
    over = std::fmax(over, -d.accel_m_s2 - l.decel_max_m_s2);
    over = std::fmax(over, std::fabs(d.jerk_m_s3) - l.jerk_max_m_s3);
    over = std::fmax(over, d.speed_m_s * d.speed_m_s * std::fabs(d.kappa_per_m) - l.lat_accel_max_m_s2 - 1e-6);
    min_v = std::fmin(min_v, d.speed_m_s);
    if (k > 0) max_da = std::fmax(max_da, std::fabs(d.accel_m_s2 - prev_a));
    prev_a = d.accel_m_s2;
  }
  DOUBLES_EQUAL(0.0, std::fmax(0.0, over), 1e-9);
  DOUBLES_EQUAL(0.0, min_v, 0.0);
  // The acceleration is continuous through the cusps: |da| <= J dt on the grid.
  CHECK(max_da <= l.jerk_max_m_s3 * 1e-3 * (1 + 1e-9));
}

TEST(Cusps, ZeroDwellStopsForAnInstant) {
  const CcPath<double, kCap> path = shift_path();
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, limits<double>(0.0))));
  Trj<double> dwell;
  CHECK_EQUAL(int(Status::Ok), int(dwell.build(path, limits<double>(0.5))));
  DOUBLES_EQUAL(dwell.duration_s() - 0.5 * double(dwell.cusps()), trj.duration_s(), 1e-9);
  for (std::size_t k = 1; k <= trj.cusps(); ++k) {
    const TrajectorySample<double> s = at(trj, trj.cusp_time_s(k));
    CHECK(!s.d.at_cusp);
    DOUBLES_EQUAL(0.0, s.d.speed_m_s, 1e-12);
  }
}

TEST(Cusps, ReverseOnlyPathAndRefusals) {
  // A goal straight behind: one reverse line, no cusp, driven backwards from rest to rest.
  const Pose2<double> wp[2] = {{0, 0, 0.3}, {-8 * std::cos(0.3), -8 * std::sin(0.3), 0.3}};
  const CcPath<double, kCap> path = rs_path<double>(wp, 2);
  CHECK_EQUAL(-1, int(path[0].direction));
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, limits<double>())));
  CHECK_EQUAL(0u, trj.cusps());
  const TrajectorySample<double> s = at(trj, 0.5 * trj.duration_s());
  CHECK_EQUAL(-1, int(s.d.direction));
  DOUBLES_EQUAL(0.0, ztrack_test::heading_diff_rad(s.psi_rad, 0.3), 1e-12);
  DOUBLES_EQUAL(0.0, ztrack_test::heading_diff_rad(s.d.psi_rad, 0.3 + M_PI), 1e-12);
  DOUBLES_EQUAL(-s.d.speed_m_s * std::cos(0.3), s.d.v_m_s.x(), 1e-12);
  // Constant speed cannot stop at a cusp or drive backwards: refused.
  Trj<double> cs;
  CHECK_EQUAL(int(Status::InvalidArgument), int(cs.build(path, 3.0)));
  CHECK(!cs.ready());
  CHECK_EQUAL(int(Status::InvalidArgument), int(cs.build(shift_path(), 3.0)));
  // A negative or non-finite dwell is refused.
  Trj<double> bad;
  CHECK_EQUAL(int(Status::InvalidArgument), int(bad.build(shift_path(), limits<double>(-0.1))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(bad.build(shift_path(), limits<double>(NAN))));
}

TEST(Cusps, FloatAgreesWithDouble) {
  const Pose2<float> wpf[2] = {{0, 0, 0}, {0, 2, 0}};
  const CcPath<float, kCap> pf = rs_path<float>(wpf, 2);
  const CcPath<double, kCap> pd = shift_path();
  Trj<float> tf;
  Trj<double> td;
  CHECK_EQUAL(int(Status::Ok), int(tf.build(pf, limits<float>())));
  CHECK_EQUAL(int(Status::Ok), int(td.build(pd, limits<double>())));
  CHECK_EQUAL(td.cusps(), tf.cusps());
  double e = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = td.duration_s() * k / 2000.0;
    TrajectorySample<float> a;
    CHECK_EQUAL(int(Status::Ok), int(tf.sample(float(t), a)));
    const TrajectorySample<double> b = at(td, t);
    e = std::fmax(e, std::hypot(double(a.d.p_m.x()) - b.d.p_m.x(), double(a.d.p_m.y()) - b.d.p_m.y()));
    if (b.d.speed_m_s > 0.05 && a.d.speed_m_s > 0.05f) CHECK_EQUAL(int(b.d.direction), int(a.d.direction));
  }
  std::printf("\n[cusps] float vs double position: %.1e m\n", e);
  CHECK(e < 2e-3);
}
