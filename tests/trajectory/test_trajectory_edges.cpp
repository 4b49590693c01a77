// Pins the refusals and rare branches of trajectory/speed_profile.hpp and cc_trajectory.hpp:
// every bad profile limit (non-finite, out of range) for double, float and Fixed; bad paths
// given straight to SpeedProfile (empty, bad segment, overflowing length, nothing of positive
// length); a start too fast for the first curve; the exact phase capacity; closed-form profiles
// on a straight line (from rest, from v_start, too short for cruise, cruising on); zero-length
// segments; unbuilt accessors; the constant-speed build of a profile-capable trajectory; the
// profiled trajectory before the start of a reverse path; a float cusp.
#include <cmath>
#include <cstddef>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack/trajectory/speed_profile.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

using ztrack::Fixed;
using ztrack::Pose2;
using ztrack::Status;
using ztrack::planner::CcPath;
using ztrack::planner::Segment;
using ztrack::planner::SegmentType;
using ztrack::trajectory::CcTrajectory;
using ztrack::trajectory::ProfileLimits;
using ztrack::trajectory::ProfileState;
using ztrack::trajectory::SpeedProfile;
using ztrack::trajectory::TrajectoryPhase;
using ztrack::trajectory::TrajectorySample;
using ztrack_test::to_double;

namespace {

constexpr std::size_t kN = 8;
constexpr std::size_t kP = ztrack::trajectory::profile_capacity(kN);
template <class S>
using Prof = SpeedProfile<S, kP>;
template <class S>
using Trj = CcTrajectory<S, kN, kP>;

/// The limits: cruise V = 5, A = 1.5, D = 2, J = 2, lat 2, from rest, stop at the end.
template <class S>
ProfileLimits<S> limits(S speed = S(5)) {
  ProfileLimits<S> l;
  l.speed_m_s = speed;
  l.v_start_m_s = S(0);
  l.accel_max_m_s2 = S(1.5);
  l.decel_max_m_s2 = S(2);
  l.jerk_max_m_s3 = S(2);
  l.lat_accel_max_m_s2 = S(2);
  l.stop_at_end = true;
  l.cusp_dwell_s = S(0.5);
  return l;
}

template <class S>
Segment<S> segment(SegmentType type, Pose2<S> start, S length, S kappa = S(0), S sigma = S(0),
                   std::int8_t dir = 1) {
  Segment<S> g;
  g.type = type;
  g.start = start;
  g.length_m = length;
  g.kappa_start_per_m = kappa;
  g.sigma_per_m2 = sigma;
  g.direction = dir;
  return g;
}

/// One straight line of length L from (0, 0) heading 0.
template <class S>
CcPath<S, kN> line_path(S length) {
  CcPath<S, kN> p;
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<S>(SegmentType::Line, Pose2<S>{S(0), S(0), S(0)}, length))));
  return p;
}

/// Duration and distance of an S-curve by dv under A, J, derived independently in long double:
/// dv >= A^2/J: T = dv/A + A/J, else T = 2 sqrt(dv/J); distance = mean speed x T.
struct Curve {
  long double T, d;
};
Curve curve(long double v0, long double v1, long double A, long double J) {
  const long double dv = std::fabs(v1 - v0);
  const long double T = dv >= A * A / J ? dv / A + A / J : 2.0L * std::sqrt(dv / J);
  return Curve{T, 0.5L * (v0 + v1) * T};
}

template <class S>
double tol_of(double dbl, double flt, double fix) {
  return ztrack_test::is_fixed<S>() ? fix : (std::is_same<S, float>::value ? flt : dbl);
}

template <class S>
void check_unbuilt_profile(const Prof<S>& p) {
  CHECK(!p.ready());
  CHECK_EQUAL(0u, p.size());
  CHECK_EQUAL(0u, p.runs());
  DOUBLES_EQUAL(0.0, to_double(p.duration_s()), 0.0);
  DOUBLES_EQUAL(0.0, to_double(p.length_m()), 0.0);
  DOUBLES_EQUAL(0.0, to_double(p.v_end_m_s()), 0.0);
  const ProfileState<S> st = p.at(S(1));
  DOUBLES_EQUAL(0.0, to_double(st.s_m) + to_double(st.v_m_s) + to_double(st.a_m_s2) + to_double(st.j_m_s3), 0.0);
}

/// Every bad field of the limits, one at a time: validate() and SpeedProfile::build refuse it.
template <class S>
void check_bad_limits() {
  const S bad = ztrack_test::not_finite<S>();  // NaN (float, double) or +inf (Fixed)
  const CcPath<S, kN> path = line_path<S>(S(30));
  using L = ProfileLimits<S>;
  // Each modifier breaks exactly one field; the unmodified limits are valid.
  void (*const mods[])(L&, S) = {
      [](L& l, S b) { l.speed_m_s = b; },          [](L& l, S b) { l.v_start_m_s = b; },
      [](L& l, S b) { l.accel_max_m_s2 = b; },     [](L& l, S b) { l.decel_max_m_s2 = b; },
      [](L& l, S b) { l.jerk_max_m_s3 = b; },      [](L& l, S b) { l.lat_accel_max_m_s2 = b; },
      [](L& l, S b) { l.cusp_dwell_s = b; },       [](L& l, S) { l.speed_m_s = S(0); },
      [](L& l, S) { l.speed_m_s = S(-1); },        [](L& l, S) { l.v_start_m_s = S(-1) / S(10); },
      [](L& l, S) { l.v_start_m_s = S(6); },       [](L& l, S) { l.accel_max_m_s2 = S(0); },
      [](L& l, S) { l.decel_max_m_s2 = S(0); },    [](L& l, S) { l.decel_max_m_s2 = S(-2); },
      [](L& l, S) { l.jerk_max_m_s3 = S(0); },     [](L& l, S) { l.lat_accel_max_m_s2 = S(0); },
      [](L& l, S) { l.cusp_dwell_s = S(-1) / S(100); },
  };
  CHECK_EQUAL(int(Status::Ok), int(ztrack::trajectory::validate<S>(limits<S>())));
  Prof<S> prof;
  for (std::size_t i = 0; i < sizeof(mods) / sizeof(mods[0]); ++i) {
    L l = limits<S>();
    mods[i](l, bad);
    CHECK_EQUAL_TEXT(int(Status::InvalidArgument), int(ztrack::trajectory::validate<S>(l)), "validate");
    // A good build first, so the refusal visibly unbuilds it.
    CHECK_EQUAL(int(Status::Ok), int(prof.build(path, limits<S>())));
    CHECK(prof.ready());
    CHECK_EQUAL_TEXT(int(Status::InvalidArgument), int(prof.build(path, l)), "build");
    check_unbuilt_profile<S>(prof);
  }
  // The boundary values are allowed: v_start = speed, dwell = 0.
  L l = limits<S>();
  l.v_start_m_s = l.speed_m_s;
  l.cusp_dwell_s = S(0);
  CHECK_EQUAL(int(Status::Ok), int(ztrack::trajectory::validate<S>(l)));
}

/// Closed-form profile on a 30 m line from v_start (below cruise 5), stopping at its end:
/// accel S-curve, plateau at 5, decel S-curve; duration, phase count and states at given times.
template <class S>
void check_line_profile(double v_start) {
  const double L = 30.0;
  ProfileLimits<S> l = limits<S>();
  l.v_start_m_s = S(v_start);
  Prof<S> prof;
  // Direct build, no run outputs wanted (nullptr).
  CHECK_EQUAL(int(Status::Ok), int(prof.build(line_path<S>(S(L)), l)));
  CHECK_EQUAL(1u, prof.runs());
  const Curve up = curve(v_start, 5.0L, 1.5L, 2.0L);
  const Curve down = curve(5.0L, 0.0L, 2.0L, 2.0L);
  const long double T = up.T + down.T + (L - up.d - down.d) / 5.0L;
  const double tol = tol_of<S>(1e-9, 2e-5, 1e-6);
  DOUBLES_EQUAL(double(T), to_double(prof.duration_s()), tol * 10);
  DOUBLES_EQUAL(L, to_double(prof.length_m()), 0.0);
  DOUBLES_EQUAL(0.0, to_double(prof.v_end_m_s()), 0.0);
  // Up: tj, ta, tj (both have ta > 0 here); plateau; down: tj, ta, tj; the final rest.
  CHECK_EQUAL(8u, prof.size());
  // First jerk phase end, t = A/J = 0.75: v = v0 + J tj^2/2, a = A, s = v0 tj + J tj^3/6.
  const ProfileState<S> p1 = prof.at(S(0.75));
  DOUBLES_EQUAL(v_start + 0.5625, to_double(p1.v_m_s), tol);
  DOUBLES_EQUAL(1.5, to_double(p1.a_m_s2), tol);
  DOUBLES_EQUAL(0.75 * v_start + 2.0 * 0.421875 / 6.0, to_double(p1.s_m), tol);
  // Mid-plateau: v = 5, a = j = 0, s = d_up + 5 (t - T_up).
  const double tm = double(up.T) + 1.0;
  const ProfileState<S> pm = prof.at(S(tm));
  DOUBLES_EQUAL(5.0, to_double(pm.v_m_s), tol);
  DOUBLES_EQUAL(0.0, to_double(pm.a_m_s2), tol);
  DOUBLES_EQUAL(0.0, to_double(pm.j_m_s3), 0.0);
  DOUBLES_EQUAL(double(up.d) + 5.0, to_double(pm.s_m), tol * 10);
  // Last jerk phase of the stop: j = +J, a rising from -D to 0.
  const ProfileState<S> pe = prof.at(S(double(T) - 0.5));
  DOUBLES_EQUAL(2.0, to_double(pe.j_m_s3), 0.0);
  DOUBLES_EQUAL(-1.0, to_double(pe.a_m_s2), tol * 10);
  DOUBLES_EQUAL(0.25, to_double(pe.v_m_s), tol * 10);  // J tau^2 / 2 with 0.5 s to go
  // After the end: at rest on L.
  const ProfileState<S> pa = prof.at(S(double(T) + 5.0));
  DOUBLES_EQUAL(L, to_double(pa.s_m), tol * 10);
  DOUBLES_EQUAL(0.0, to_double(pa.v_m_s), 0.0);
  DOUBLES_EQUAL(0.0, to_double(pa.a_m_s2), 0.0);
  // Before t = 0: the line s = v_start t at v_start.
  const ProfileState<S> pb = prof.at(S(-2));
  DOUBLES_EQUAL(-2.0 * v_start, to_double(pb.s_m), tol);
  DOUBLES_EQUAL(v_start, to_double(pb.v_m_s), tol);
  DOUBLES_EQUAL(0.0, to_double(pb.a_m_s2), 0.0);
}

/// Closed form of a 1 m line, too short for cruise: the peak w solves 2 w sqrt(w/J) = L (both
/// S-curves without constant-acceleration phase as w < A^2/J, D^2/J), so w = (L sqrt(J)/2)^(2/3)
/// and the duration is 4 sqrt(w/J).
template <class S>
void check_short_line() {
  Prof<S> prof;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(line_path<S>(S(1)), limits<S>())));
  const long double w = std::pow(std::sqrt(2.0L) / 2.0L, 2.0L / 3.0L);
  const long double T = 4.0L * std::sqrt(w / 2.0L);
  const double tol = tol_of<S>(1e-9, 2e-5, 1e-6);
  DOUBLES_EQUAL(double(T), to_double(prof.duration_s()), tol);
  // At the middle the speed peaks at w (a = 0 there).
  const ProfileState<S> pm = prof.at(S(double(T) / 2));
  DOUBLES_EQUAL(double(w), to_double(pm.v_m_s), tol);
  DOUBLES_EQUAL(0.5, to_double(pm.s_m), tol);
  DOUBLES_EQUAL(1.0, to_double(prof.at(S(double(T) + 1)).s_m), tol);
}

/// Cruising on (stop_at_end = false) on a 30 m line from rest: duration T_up + (L - d_up)/V,
/// v_end = V and the run-out s = L + V (t - T).
template <class S>
void check_cruise_on() {
  ProfileLimits<S> l = limits<S>();
  l.stop_at_end = false;
  Prof<S> prof;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(line_path<S>(S(30)), l)));
  const Curve up = curve(0.0L, 5.0L, 1.5L, 2.0L);
  const long double T = up.T + (30.0L - up.d) / 5.0L;
  const double tol = tol_of<S>(1e-9, 2e-5, 1e-6);
  DOUBLES_EQUAL(double(T), to_double(prof.duration_s()), tol * 10);
  DOUBLES_EQUAL(5.0, to_double(prof.v_end_m_s()), tol);
  CHECK_EQUAL(5u, prof.size());  // up: 3, plateau, final cruise
  const ProfileState<S> pa = prof.at(prof.duration_s() + S(2));
  DOUBLES_EQUAL(40.0, to_double(pa.s_m), tol * 10);
  DOUBLES_EQUAL(5.0, to_double(pa.v_m_s), tol);
  DOUBLES_EQUAL(0.0, to_double(pa.a_m_s2), 0.0);
  // The trajectory over it runs out on the line at 5 m/s, not at the goal.
  Trj<S> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(line_path<S>(S(30)), l)));
  TrajectorySample<S> s;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.duration_s() + S(2), s)));
  CHECK(s.phase == TrajectoryPhase::RunOut);
  CHECK(!s.d.at_goal);
  DOUBLES_EQUAL(40.0, to_double(s.d.p_m.x()), tol * 10);
  DOUBLES_EQUAL(0.0, to_double(s.d.p_m.y()), tol);
  DOUBLES_EQUAL(40.0, to_double(s.s_m), tol * 10);
  DOUBLES_EQUAL(5.0, to_double(s.d.v_m_s.x()), tol);
  DOUBLES_EQUAL(5.0, to_double(s.d.speed_m_s), tol);
}

/// Builds the 30 m line profile into capacity P: CapacityExceeded (unbuilt) below the 8 phases
/// it needs, Ok with the same phases as a roomy profile at exactly 8.
template <std::size_t P>
void check_capacity(const Prof<double>& roomy) {
  SpeedProfile<double, P> prof;
  const Status st = prof.build(line_path<double>(30.0), limits<double>());
  if (P < 8) {
    CHECK_EQUAL_TEXT(int(Status::CapacityExceeded), int(st), "too small");
    CHECK(!prof.ready());
    CHECK_EQUAL(0u, prof.size());
    CHECK_EQUAL(0u, prof.runs());
  } else {
    CHECK_EQUAL(int(Status::Ok), int(st));
    CHECK_EQUAL(roomy.size(), prof.size());
    for (std::size_t i = 0; i < prof.size(); ++i) {
      DOUBLES_EQUAL(roomy.phase(i).t0_s, prof.phase(i).t0_s, 0.0);
      DOUBLES_EQUAL(roomy.phase(i).v0_m_s, prof.phase(i).v0_m_s, 0.0);
      DOUBLES_EQUAL(roomy.phase(i).j_m_s3, prof.phase(i).j_m_s3, 0.0);
    }
  }
}

template <class S>
void check_unbuilt_trajectory(const S*) {
  Trj<S> a;
  CcTrajectory<S, kN> b;
  TrajectorySample<S> s;
  ztrack::ReferenceDerivatives<S> d;
  CHECK_EQUAL(int(Status::NotReady), int(a.sample(S(0), s)));
  CHECK_EQUAL(int(Status::NotReady), int(b.sample(S(0), s)));
  CHECK_EQUAL(int(Status::NotReady), int(a.evaluate(S(1), d)));
  CHECK_EQUAL(int(Status::NotReady), int(b.evaluate(S(1), d)));
  CHECK(!a.ready() && !b.ready() && !a.profiled() && !b.profiled());
  DOUBLES_EQUAL(0.0, to_double(a.duration_s()) + to_double(b.duration_s()), 0.0);
  DOUBLES_EQUAL(0.0, to_double(a.length_m()) + to_double(b.length_m()), 0.0);
  DOUBLES_EQUAL(0.0, to_double(a.speed_m_s()) + to_double(b.speed_m_s()), 0.0);
  CHECK_EQUAL(0u, a.size() + b.size());
  DOUBLES_EQUAL(0.0, to_double(a.segment_start_s(0)) + to_double(b.segment_start_s(0)), 0.0);
  CHECK_EQUAL(0u, a.cusps() + b.cusps());
  DOUBLES_EQUAL(0.0, to_double(a.cusp_time_s(1)), 0.0);
  const Pose2<S> c = a.cusp_pose(1);
  DOUBLES_EQUAL(0.0, to_double(c.x_m) + to_double(c.y_m) + to_double(c.psi_rad), 0.0);
  check_unbuilt_profile<S>(a.profile());
}

/// Forward line 10 m then reverse line 10 m back over it (one cusp at x = 10), in S.
template <class S>
CcPath<S, kN> there_and_back() {
  CcPath<S, kN> p;
  const Pose2<S> o{S(0), S(0), S(0)};
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<S>(SegmentType::Line, o, S(10)))));
  const Pose2<S> e = ztrack::planner::end_pose(p[0]);
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<S>(SegmentType::Line, e, S(10), S(0), S(0), -1))));
  return p;
}

}  // namespace

TEST_GROUP(SpeedProfileEdges){};

// Every non-finite or out-of-range limit is refused by validate() and build(), double.
TEST(SpeedProfileEdges, BadLimitsRefusedDouble) { check_bad_limits<double>(); }
// Same for float.
TEST(SpeedProfileEdges, BadLimitsRefusedFloat) { check_bad_limits<float>(); }
// Same for Fixed (non-finite = the saturated +inf).
TEST(SpeedProfileEdges, BadLimitsRefusedFixed) { check_bad_limits<Fixed>(); }

// Paths SpeedProfile itself refuses: empty, a bad segment, a sum of lengths overflowing to inf,
// and a path with no segment of positive length.
TEST(SpeedProfileEdges, BadPathsRefused) {
  Prof<double> prof;
  const ProfileLimits<double> l = limits<double>();
  CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(CcPath<double, kN>{}, l)));
  check_unbuilt_profile<double>(prof);
  const Pose2<double> o{0, 0, 0};
  {
    CcPath<double, kN> p = line_path<double>(10.0);
    p[0].length_m = -1.0;
    CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
    p[0].length_m = 10.0;
    p[0].direction = 0;
    CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
    p[0].direction = 1;
    p[0].kappa_start_per_m = std::numeric_limits<double>::quiet_NaN();
    CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
  }
  {  // 1e308 + 1e308 = inf: every field finite, the total not
    CcPath<double, kN> p;
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, o, 1e308))));
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, o, 1e308))));
    CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
  }
  {  // only zero-length segments (both directions): nothing to profile
    CcPath<double, kN> p;
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, o, 0.0))));
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Arc, o, 0.0, 0.2, 0.0, -1))));
    CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
  }
  check_unbuilt_profile<double>(prof);
}

// v_start above the lateral cap of the first segment (arc kappa 0.2, lat 2: sqrt(10) = 3.162 m/s)
// is refused; just below it the profile starts at v_start.
template <class S>
static void check_start_above_first_cap() {
  CcPath<S, kN> p;
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<S>(SegmentType::Arc, Pose2<S>{S(0), S(0), S(0)}, S(20), S(0.2)))));
  ProfileLimits<S> l = limits<S>();
  l.v_start_m_s = S(3.3);
  Prof<S> prof;
  CHECK_EQUAL(int(Status::InvalidArgument), int(prof.build(p, l)));
  check_unbuilt_profile<S>(prof);
  l.v_start_m_s = S(3.1);
  CHECK_EQUAL(int(Status::Ok), int(prof.build(p, l)));
  const double tol = tol_of<S>(1e-12, 1e-6, 1e-8);
  DOUBLES_EQUAL(3.1, to_double(prof.at(S(0)).v_m_s), tol);
  DOUBLES_EQUAL(-3.1, to_double(prof.at(S(-1)).s_m), tol);
}
TEST(SpeedProfileEdges, StartAboveFirstCurveCapDouble) { check_start_above_first_cap<double>(); }
// Same for float.
TEST(SpeedProfileEdges, StartAboveFirstCurveCapFloat) { check_start_above_first_cap<float>(); }

// Closed-form profile of a 30 m line from rest (duration, phases, states), double / float / Fixed.
TEST(SpeedProfileEdges, LineFromRestClosedFormDouble) { check_line_profile<double>(0.0); }
TEST(SpeedProfileEdges, LineFromRestClosedFormFloat) { check_line_profile<float>(0.0); }
TEST(SpeedProfileEdges, LineFromRestClosedFormFixed) { check_line_profile<Fixed>(0.0); }
// Same from v_start = 2 m/s: before t = 0 the profile is the line s = 2 t.
TEST(SpeedProfileEdges, LineFromMovingStartClosedFormDouble) { check_line_profile<double>(2.0); }
TEST(SpeedProfileEdges, LineFromMovingStartClosedFormFloat) { check_line_profile<float>(2.0); }

// A 1 m line is too short for cruise: the peak and duration of the closed form.
TEST(SpeedProfileEdges, TooShortForCruiseClosedFormDouble) { check_short_line<double>(); }
TEST(SpeedProfileEdges, TooShortForCruiseClosedFormFloat) { check_short_line<float>(); }

// stop_at_end = false: duration, v_end and the run-out of profile and trajectory, double / float.
TEST(SpeedProfileEdges, CruiseOnDouble) { check_cruise_on<double>(); }
TEST(SpeedProfileEdges, CruiseOnFloat) { check_cruise_on<float>(); }

// The 30 m line needs exactly 8 phases: every capacity 1..7 (failing on the up curve, the
// plateau, the down curve, the final phase) is CapacityExceeded, 8 builds the same phases.
TEST(SpeedProfileEdges, PhaseCapacityIsExact) {
  Prof<double> roomy;
  CHECK_EQUAL(int(Status::Ok), int(roomy.build(line_path<double>(30.0), limits<double>())));
  CHECK_EQUAL(8u, roomy.size());
  check_capacity<1>(roomy);
  check_capacity<2>(roomy);
  check_capacity<3>(roomy);
  check_capacity<4>(roomy);
  check_capacity<5>(roomy);
  check_capacity<6>(roomy);
  check_capacity<7>(roomy);
  check_capacity<8>(roomy);
  // Through the trajectory: too small a profile memory is reported and leaves it unbuilt.
  CcTrajectory<double, kN, 5> small;
  CHECK_EQUAL(int(Status::CapacityExceeded), int(small.build(line_path<double>(30.0), limits<double>())));
  CHECK(!small.ready());
}

// Zero-length segments (leading, and a reverse one in the middle) are skipped: the profile is that
// of the plain 15 m line, one run, and the trajectory has no cusp and drives forward.
TEST(SpeedProfileEdges, ZeroLengthSegmentsAreSkipped) {
  CcPath<double, kN> p;
  const Pose2<double> o{0, 0, 0};
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Arc, o, 0.0, 0.1, 0.0, -1))));
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, o, 10.0))));
  const Pose2<double> m{10, 0, 0};
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, m, 0.0, 0.0, 0.0, -1))));
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, m, 5.0))));
  Prof<double> prof, plain;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(p, limits<double>())));
  CHECK_EQUAL(int(Status::Ok), int(plain.build(line_path<double>(15.0), limits<double>())));
  CHECK_EQUAL(1u, prof.runs());
  CHECK_EQUAL(plain.size(), prof.size());
  DOUBLES_EQUAL(plain.duration_s(), prof.duration_s(), 1e-12);
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, limits<double>())));
  CHECK_EQUAL(0u, trj.cusps());
  TrajectorySample<double> s;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(0.5 * trj.duration_s(), s)));
  CHECK_EQUAL(1, int(s.d.direction));
  DOUBLES_EQUAL(plain.at(0.5 * plain.duration_s()).s_m, s.d.p_m.x(), 1e-9);
  DOUBLES_EQUAL(plain.at(0.5 * plain.duration_s()).v_m_s, s.d.v_m_s.x(), 1e-9);
}

// Starting at the cruise speed on a 30 m line there is no up curve: plateau, the stop's three
// phases and the rest; duration (L - d_down)/V + T_down.
TEST(SpeedProfileEdges, StartAtCruiseHasNoUpCurve) {
  ProfileLimits<double> l = limits<double>();
  l.v_start_m_s = 5.0;
  Prof<double> prof;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(line_path<double>(30.0), l)));
  const Curve down = curve(5.0L, 0.0L, 2.0L, 2.0L);
  DOUBLES_EQUAL(double((30.0L - down.d) / 5.0L + down.T), prof.duration_s(), 1e-12);
  CHECK_EQUAL(5u, prof.size());
  DOUBLES_EQUAL(0.0, prof.phase(0).j_m_s3, 0.0);
  DOUBLES_EQUAL(5.0, prof.phase(0).v0_m_s, 0.0);
  DOUBLES_EQUAL(5.0, prof.at(1.0).v_m_s, 0.0);
  DOUBLES_EQUAL(5.0, prof.at(1.0).s_m, 1e-12);
}

// A level too short to hold any stop (a 1e-30 m arc after a 10 m line) gets plateau 0: the
// profile stops at the end of the line. Both S-curves have a constant-acceleration phase, so
// the peak w solves w/2 (w/A + A/J + w/D + D/J) = 10 and the duration is 2 L / w.
TEST(SpeedProfileEdges, LevelTooShortForAnyStopIsEnteredAtRest) {
  CcPath<double, kN> p = line_path<double>(10.0);
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Arc, Pose2<double>{10, 0, 0}, 1e-30, 0.2))));
  Prof<double> prof;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(p, limits<double>())));
  // 7/12 w^2 + 7/8 w - 10 = 0.
  const long double a = 7.0L / 12.0L, b = 0.875L;
  const long double w = (-b + std::sqrt(b * b + 40.0L * a)) / (2.0L * a);
  CHECK(w > 2.0L);  // above A^2/J and D^2/J: the regime of the closed form
  DOUBLES_EQUAL(double(20.0L / w), prof.duration_s(), 1e-9);
  DOUBLES_EQUAL(0.0, prof.v_end_m_s(), 0.0);
  const ProfileState<double> pk = prof.at(double(w / 1.5L + 0.75L));  // the end of the up curve
  DOUBLES_EQUAL(double(w), pk.v_m_s, 1e-9);
  DOUBLES_EQUAL(10.0, prof.at(prof.duration_s() + 1.0).s_m, 1e-12);
  DOUBLES_EQUAL(0.0, prof.at(prof.duration_s() - 1e-9).v_m_s, 1e-9);
}

// Float, 3 m line: on a dense grid through the stop the speed never reads negative (float
// rounding of the last jerk phase is clamped), s steps back by float rounding only, ends on 3 m.
TEST(SpeedProfileEdges, FloatStopNeverReadsNegativeSpeed) {
  Prof<float> prof;
  CHECK_EQUAL(int(Status::Ok), int(prof.build(line_path<float>(3.0f), limits<float>())));
  const std::size_t n = prof.size();
  CHECK(n >= 3);
  if (n < 3) return;
  const float t0 = prof.phase(n - 2).t0_s;  // the last jerk phase of the stop
  const float T = prof.duration_s();
  float s_prev = prof.at(t0).s_m, v_min = 1.0f;
  float max_back = 0.0f;
  for (int k = 0; k <= 100000; ++k) {
    const ProfileState<float> st = prof.at(t0 + (T - t0) * float(k) / 100000.0f);
    v_min = std::fmin(v_min, st.v_m_s);
    max_back = std::fmax(max_back, s_prev - st.s_m);
    s_prev = st.s_m;
  }
  CHECK(v_min >= 0.0f);
  // The rest phase starts exactly on L = 3 while the integrated jerk phases reach it within
  // float rounding (measured 6e-6 m, 25 ulp of 3 m): the only step back allowed, 1e-5 m.
  DOUBLES_EQUAL(0.0, double(max_back), 1e-5);
  DOUBLES_EQUAL(3.0, double(prof.at(T + 1.0f).s_m), 1e-6);
}

// A float line at every cruise speed from 1.0 to 8.0 m/s (0.1 apart) builds, never exceeds
// its cruise speed beyond float rounding, reaches it where the S-curves fit, and stops on the goal. Found by this test: 1.1, 1.6, 3.2,
// 3.3 and 6.4 m/s were Infeasible (region_ok's bound speed * (1 + 1e-9) is speed in float, and
// the up curve's last sample lands 2 ulp above it).
TEST(SpeedProfileEdges, FloatLineBuildsAtEveryCruiseSpeed) {
  for (int k = 10; k <= 80; ++k) {
    const float v = static_cast<float>(k) / 10.0f;
    Trj<float> trj;
    CHECK_EQUAL_TEXT(int(Status::Ok), int(trj.build(line_path<float>(30.0f), limits<float>(v))), "speed");
    CHECK(trj.profiled());
    const float T = trj.duration_s();
    float v_max = 0.0f;
    TrajectorySample<float> smp;
    for (int i = 0; i <= 2000; ++i) {
      CHECK_EQUAL(int(Status::Ok), int(trj.sample(T * static_cast<float>(i) / 2000.0f, smp)));
      v_max = std::fmax(v_max, std::hypot(smp.d.v_m_s.x(), smp.d.v_m_s.y()));
    }
    // Up and down S-curves (A 1.5, D 2, J 2) fit in 30 m up to 6.4 m/s (29.5 m there): cruise reached.
    if (k <= 64) CHECK(v_max >= v * (1.0f - 1e-5f));
    CHECK(v_max <= v * (1.0f + 1e-5f));
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(T + 1.0f, smp)));
    DOUBLES_EQUAL(30.0, double(smp.s_m), 1e-4);
  }
}

// A line followed by an arc without a clothoid between (curvature jumps at 20 m): the profile
// builds, enters the arc at no more than its cap sqrt(lat / kappa) and stops on the goal. Found
// by this test: Infeasible, the curve ending on the joint had its larger end speed checked
// against the arc.
TEST(SpeedProfileEdges, LineThenArcWithoutClothoidBuilds) {
  CcPath<double, kN> p;
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, Pose2<double>{0.0, 0.0, 0.0}, 20.0))));
  CHECK_EQUAL(int(Status::Ok),
              int(p.push(segment<double>(SegmentType::Arc, Pose2<double>{20.0, 0.0, 0.0}, 10.0, 0.2))));
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, limits<double>())));
  const double cap = std::sqrt(2.0 / 0.2);
  const double T = trj.duration_s();
  TrajectorySample<double> smp;
  double v_arc_max = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(T * i / 4000.0, smp)));
    if (smp.s_m >= 20.0) v_arc_max = std::fmax(v_arc_max, std::hypot(smp.d.v_m_s.x(), smp.d.v_m_s.y()));
  }
  CHECK(v_arc_max > 0.5 * cap);
  CHECK(v_arc_max <= cap * (1.0 + 1e-9));
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(T + 1.0, smp)));
  DOUBLES_EQUAL(30.0, smp.s_m, 1e-9);
}

TEST_GROUP(CcTrajectoryEdges){};

// Unbuilt trajectories (with and without profile memory) report NotReady and zero accessors, double.
TEST(CcTrajectoryEdges, UnbuiltAccessorsDouble) { check_unbuilt_trajectory<double>(nullptr); }
// Same for float.
TEST(CcTrajectoryEdges, UnbuiltAccessorsFloat) { check_unbuilt_trajectory<float>(nullptr); }

// The profiled build refuses a bad path / cruise speed before the profile, and unbuilds a built one.
TEST(CcTrajectoryEdges, ProfiledBuildRefusesBadPathFirst) {
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(line_path<double>(30.0), limits<double>())));
  CHECK(trj.profiled());
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(CcPath<double, kN>{}, limits<double>())));
  CHECK(!trj.ready());
  CHECK(!trj.profiled());
  ProfileLimits<double> l = limits<double>();
  l.speed_m_s = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<double>(30.0), l)));
  l.speed_m_s = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<double>(30.0), l)));
  CHECK(!trj.ready());
}

// Without profile memory (P = 0) bad limits are named InvalidArgument, good ones CapacityExceeded.
TEST(CcTrajectoryEdges, NoProfileMemoryNamesBadLimitsFirst) {
  CcTrajectory<double, kN> trj;
  ProfileLimits<double> l = limits<double>();
  l.jerk_max_m_s3 = -1.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<double>(30.0), l)));
  CHECK(!trj.ready());
  CHECK_EQUAL(int(Status::CapacityExceeded), int(trj.build(line_path<double>(30.0), limits<double>())));
  CHECK(!trj.ready());
}

// Constant-speed refusals in float: bad speeds, a total length or duration overflowing, joint gaps.
TEST(CcTrajectoryEdges, ConstantSpeedRefusalsFloat) {
  CcTrajectory<float, kN> trj;
  for (float v : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<float>(10.0f), v)));
  }
  const Pose2<float> o{0, 0, 0};
  {  // 2e38 + 2e38 = inf in float
    CcPath<float, kN> p;
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<float>(SegmentType::Line, o, 2e38f))));
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<float>(SegmentType::Line, Pose2<float>{2e38f, 0, 0}, 2e38f))));
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, 1.0f)));
  }
  // 1e38 m is finite, 1e38 m / 1e-3 m/s = 1e41 s is not.
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<float>(1e38f), 1e-3f)));
  {  // a 1 m gap, then a 0.1 rad kink at the joint
    CcPath<float, kN> p = line_path<float>(10.0f);
    CHECK_EQUAL(int(Status::Ok), int(p.push(segment<float>(SegmentType::Line, Pose2<float>{10, 1, 0}, 5.0f))));
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, 1.0f)));
    p[1].start = Pose2<float>{10, 0, 0.1f};
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, 1.0f)));
    p[1].start = Pose2<float>{10, 0, 0};
    CHECK_EQUAL(int(Status::Ok), int(trj.build(p, 1.0f)));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(CcPath<float, kN>{}, 1.0f)));
  CHECK(!trj.ready());
}

// Double: 1e300 m at 1e-10 m/s overflows the duration; an end pose overflowing in x (heading 0)
// or in y (heading pi/2) with finite fields is refused.
TEST(CcTrajectoryEdges, OverflowingDurationAndEndPoseDouble) {
  CcTrajectory<double, kN> trj;
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<double>(1e300), 1e-10)));
  CHECK_EQUAL(int(Status::Ok), int(trj.build(line_path<double>(1e300), 1.0)));
  CcPath<double, kN> px;
  CHECK_EQUAL(int(Status::Ok), int(px.push(segment<double>(SegmentType::Line, Pose2<double>{1.5e308, 0, 0}, 1.5e308))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(px, 1.0)));
  CHECK(!trj.ready());
  CcPath<double, kN> py;
  const double half_pi = 1.5707963267948966;
  CHECK_EQUAL(int(Status::Ok),
              int(py.push(segment<double>(SegmentType::Line, Pose2<double>{0, 1.5e308, half_pi}, 1.5e308))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(py, 1.0)));
  CHECK(!trj.ready());
}

// A profile-capable trajectory built at constant speed samples exactly as one without memory;
// its cusps and out-of-range accessors are zero.
TEST(CcTrajectoryEdges, ConstantSpeedBuildOfProfileCapableTrajectory) {
  CcPath<double, kN> p = line_path<double>(10.0);
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Arc, Pose2<double>{10, 0, 0}, 5.0, 0.1))));
  Trj<double> a;
  CcTrajectory<double, kN> b;
  CHECK_EQUAL(int(Status::Ok), int(a.build(p, 2.0)));
  CHECK_EQUAL(int(Status::Ok), int(b.build(p, 2.0)));
  CHECK(a.ready());
  CHECK(!a.profiled());
  CHECK_EQUAL(0u, a.cusps());
  DOUBLES_EQUAL(7.5, a.duration_s(), 1e-12);
  DOUBLES_EQUAL(0.0, a.segment_start_s(2), 0.0);  // i >= size()
  DOUBLES_EQUAL(5.0, a.segment_start_s(1), 1e-12);
  for (double t : {-1.0, 0.0, 3.0, 6.0, 7.5, 9.0}) {
    TrajectorySample<double> sa, sb;
    CHECK_EQUAL(int(Status::Ok), int(a.sample(t, sa)));
    CHECK_EQUAL(int(Status::Ok), int(b.sample(t, sb)));
    DOUBLES_EQUAL(sb.d.p_m.x(), sa.d.p_m.x(), 0.0);
    DOUBLES_EQUAL(sb.d.p_m.y(), sa.d.p_m.y(), 0.0);
    DOUBLES_EQUAL(sb.d.a_m_s2.y(), sa.d.a_m_s2.y(), 0.0);
    CHECK(sa.phase == sb.phase);
    CHECK(!sa.d.has_path);
  }
}

// Profiled, a reverse line from v_start = 1: before t = 0 the vehicle backs in from ahead of the
// start (p = start + |t| heading), moving against its heading; out-of-range cusp queries are zero.
TEST(CcTrajectoryEdges, ReverseStartRunsInFromAhead) {
  CcPath<double, kN> p;
  const Pose2<double> st{2, 3, 0.5};
  CHECK_EQUAL(int(Status::Ok), int(p.push(segment<double>(SegmentType::Line, st, 20.0, 0.0, 0.0, -1))));
  ProfileLimits<double> l = limits<double>(3.0);
  l.v_start_m_s = 1.0;
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, l)));
  CHECK_EQUAL(0u, trj.cusps());
  DOUBLES_EQUAL(0.0, trj.cusp_time_s(0), 0.0);
  DOUBLES_EQUAL(0.0, trj.cusp_time_s(1), 0.0);
  DOUBLES_EQUAL(0.0, trj.cusp_pose(1).x_m, 0.0);
  TrajectorySample<double> s;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(-1.0, s)));
  CHECK(s.phase == TrajectoryPhase::BeforeStart);
  CHECK_EQUAL(-1, int(s.d.direction));
  DOUBLES_EQUAL(2.0 + std::cos(0.5), s.d.p_m.x(), 1e-12);
  DOUBLES_EQUAL(3.0 + std::sin(0.5), s.d.p_m.y(), 1e-12);
  DOUBLES_EQUAL(-std::cos(0.5), s.d.v_m_s.x(), 1e-12);
  DOUBLES_EQUAL(-std::sin(0.5), s.d.v_m_s.y(), 1e-12);
  DOUBLES_EQUAL(1.0, s.d.speed_m_s, 1e-12);
  DOUBLES_EQUAL(0.5 + 3.141592653589793, s.d.psi_rad, 1e-12);
}

// Float: one cusp at x = 10 m of a 10 m forward / 10 m reverse line (cruise 2). Each run has the
// closed form T_up + T_down + (10 - d_up - d_down)/2; the dwell rests on the cusp in the reverse
// direction; before the start it rests at the origin; after the end at the goal.
TEST(CcTrajectoryEdges, FloatCuspClosedForm) {
  const CcPath<float, kN> p = there_and_back<float>();
  ProfileLimits<float> l = limits<float>(2.0f);
  Trj<float> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, l)));
  CHECK_EQUAL(1u, trj.cusps());
  const Curve up = curve(0.0L, 2.0L, 1.5L, 2.0L);
  const Curve down = curve(2.0L, 0.0L, 2.0L, 2.0L);
  const double run = double(up.T + down.T + (10.0L - up.d - down.d) / 2.0L);
  DOUBLES_EQUAL(run, double(trj.cusp_time_s(1)), 2e-5);
  DOUBLES_EQUAL(2.0 * run + 0.5, double(trj.duration_s()), 4e-5);
  DOUBLES_EQUAL(10.0, double(trj.cusp_pose(1).x_m), 1e-5);
  TrajectorySample<float> s;
  // Mid forward run, on the plateau at 2 m/s: direction +1, x = d_up + 2 (run/2 - T_up).
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(float(0.5 * run), s)));
  CHECK(!s.d.at_cusp);
  CHECK_EQUAL(1, int(s.d.direction));
  DOUBLES_EQUAL(2.0, double(s.d.v_m_s.x()), 1e-4);
  DOUBLES_EQUAL(double(up.d + 2.0L * (0.5L * run - up.T)), double(s.d.p_m.x()), 1e-3);
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.cusp_time_s(1) + 0.25f, s)));
  CHECK(s.d.at_cusp);
  CHECK_EQUAL(-1, int(s.d.direction));
  DOUBLES_EQUAL(0.0, double(s.d.speed_m_s), 0.0);
  DOUBLES_EQUAL(10.0, double(s.d.p_m.x()), 1e-4);
  // Mid reverse run, on the plateau at 2 m/s backwards: velocity (-2, 0), heading of travel pi.
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(float(1.5 * run + 0.5), s)));
  CHECK(!s.d.at_cusp);
  CHECK_EQUAL(-1, int(s.d.direction));
  DOUBLES_EQUAL(-2.0, double(s.d.v_m_s.x()), 1e-4);
  DOUBLES_EQUAL(0.0, double(s.d.v_m_s.y()), 1e-6);
  DOUBLES_EQUAL(3.14159265, double(s.d.psi_rad), 1e-5);
  // Travelled u = d_up + 2 (run/2 - T_up) on the plateau, backwards from x = 10.
  DOUBLES_EQUAL(10.0 - double(up.d + 2.0L * (0.5L * run - up.T)), double(s.d.p_m.x()), 1e-3);
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(-1.0f, s)));
  CHECK(s.phase == TrajectoryPhase::BeforeStart);
  DOUBLES_EQUAL(0.0, double(s.d.p_m.norm()) + double(s.d.speed_m_s), 0.0);
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.duration_s() + 1.0f, s)));
  CHECK(s.d.at_goal);
  CHECK_EQUAL(-1, int(s.d.direction));
  DOUBLES_EQUAL(0.0, double(s.d.p_m.x()), 1e-4);
  DOUBLES_EQUAL(0.0, double(s.d.speed_m_s), 0.0);
}

// Double constant-speed build refuses every speed that is not finite and > 0 (NaN, +-inf, 0,
// -0, negative) and leaves the trajectory unbuilt; the smallest positive speed is accepted.
TEST(CcTrajectoryEdges, ConstantSpeedRefusesBadSpeedsDouble) {
  CcTrajectory<double, kN> trj;
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {std::numeric_limits<double>::quiet_NaN(), inf, -inf, 0.0, -0.0, -2.0}) {
    CHECK_EQUAL(int(Status::Ok), int(trj.build(line_path<double>(10.0), 2.0)));
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(line_path<double>(10.0), v)));
    CHECK(!trj.ready());
    DOUBLES_EQUAL(0.0, trj.duration_s(), 0.0);
  }
  CHECK_EQUAL(int(Status::Ok), int(trj.build(line_path<double>(10.0), 0.5)));
  DOUBLES_EQUAL(20.0, trj.duration_s(), 0.0);  // 10 m / 0.5 m/s, exact in binary
}

namespace {

/// A 10 m line from the origin followed by `last` (an arc or a clothoid) starting at (10, 0, 0).
CcPath<double, kN> line_then(const Segment<double>& last) {
  CcPath<double, kN> p = line_path<double>(10.0);
  CHECK_EQUAL(int(Status::Ok), int(p.push(last)));
  return p;
}

/// After the stop at the end of p (stop_at_end): at rest on the end pose e, at_goal, curvature
/// of the last segment's end k_end (the steering held), segment index = size, s = L.
void check_rest_at_end(const CcPath<double, kN>& p, const Pose2<double>& e, double k_end, double L) {
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(p, limits<double>(3.0))));
  TrajectorySample<double> s;
  CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.duration_s() + 2.0, s)));
  CHECK(s.phase == TrajectoryPhase::RunOut);
  CHECK(s.d.at_goal);
  CHECK_EQUAL(2u, s.segment_index);
  DOUBLES_EQUAL(L, s.s_m, 1e-12);
  DOUBLES_EQUAL(e.x_m, s.d.p_m.x(), 1e-9);
  DOUBLES_EQUAL(e.y_m, s.d.p_m.y(), 1e-9);
  DOUBLES_EQUAL(e.psi_rad, s.psi_rad, 1e-12);
  DOUBLES_EQUAL(k_end, s.kappa_per_m, 1e-12);
  DOUBLES_EQUAL(k_end, s.d.kappa_per_m, 1e-12);
  DOUBLES_EQUAL(0.0, s.d.speed_m_s, 0.0);
  DOUBLES_EQUAL(0.0, s.d.v_m_s.norm() + s.d.a_m_s2.norm() + s.d.j_m_s3.norm(), 0.0);
}

}  // namespace

// Profiled path ending on an arc (kappa 0.1, 5 m, 0.5 rad): the rest after the stop sits on the
// arc's end (10 + 10 sin 0.5, 10 - 10 cos 0.5, 0.5) holding kappa 0.1.
TEST(CcTrajectoryEdges, RestAfterStopOnArcKeepsItsCurvature) {
  const CcPath<double, kN> p = line_then(segment<double>(SegmentType::Arc, Pose2<double>{10, 0, 0}, 5.0, 0.1));
  check_rest_at_end(p, Pose2<double>{10.0 + 10.0 * std::sin(0.5), 10.0 - 10.0 * std::cos(0.5), 0.5}, 0.1, 15.0);
}

// Profiled path ending on a clothoid (kappa 0 -> 0.1 over 5 m, sigma 0.02): the rest holds the
// clothoid's end curvature 0.1 and heading 0.02 * 25 / 2 = 0.25 rad (end pose from segment_eval).
TEST(CcTrajectoryEdges, RestAfterStopOnClothoidKeepsItsEndCurvature) {
  const Segment<double> cl = segment<double>(SegmentType::Clothoid, Pose2<double>{10, 0, 0}, 5.0, 0.0, 0.02);
  const Pose2<double> e = ztrack::planner::end_pose(cl);
  DOUBLES_EQUAL(0.25, e.psi_rad, 1e-12);
  check_rest_at_end(line_then(cl), e, 0.1, 15.0);
}

// Cusp queries of a profiled trajectory with one cusp: k = 0 (the start is no cusp) and k = 2
// give zeros, k = 1 the cusp at x = 10 with its stop time > 0 (double).
TEST(CcTrajectoryEdges, CuspZeroIsNoCuspDouble) {
  Trj<double> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(there_and_back<double>(), limits<double>(2.0))));
  CHECK_EQUAL(1u, trj.cusps());
  const Pose2<double> p0 = trj.cusp_pose(0);
  DOUBLES_EQUAL(0.0, std::fabs(p0.x_m) + std::fabs(p0.y_m) + std::fabs(p0.psi_rad), 0.0);
  DOUBLES_EQUAL(0.0, trj.cusp_time_s(0), 0.0);
  DOUBLES_EQUAL(0.0, trj.cusp_pose(2).x_m, 0.0);
  DOUBLES_EQUAL(10.0, trj.cusp_pose(1).x_m, 1e-12);
  CHECK(trj.cusp_time_s(1) > 0.0);
}

namespace {

/// segment_status: a valid clothoid is Ok; each of the six fields alone non-finite, a negative
/// length, direction 0 or 2 is InvalidArgument (and a constant-speed build of it too); -1 is Ok.
template <class S>
void check_segment_status_fields() {
  const Segment<S> good = segment<S>(SegmentType::Clothoid, Pose2<S>{S(1), S(2), S(0.5)}, S(3), S(0.1), S(0.02));
  CHECK_EQUAL(int(Status::Ok), int(ztrack::planner::segment_status(good)));
  const S bad = ztrack_test::not_finite<S>();
  for (int field = 0; field < 6; ++field) {
    Segment<S> g = good;
    S* f[6] = {&g.start.x_m, &g.start.y_m, &g.start.psi_rad, &g.length_m, &g.kappa_start_per_m, &g.sigma_per_m2};
    *f[field] = bad;
    CHECK_EQUAL(int(Status::InvalidArgument), int(ztrack::planner::segment_status(g)));
    CcPath<S, kN> p;
    CHECK_EQUAL(int(Status::Ok), int(p.push(g)));
    CcTrajectory<S, kN> trj;
    CHECK_EQUAL(int(Status::InvalidArgument), int(trj.build(p, S(1))));
  }
  Segment<S> g = good;
  g.length_m = S(-1);
  CHECK_EQUAL(int(Status::InvalidArgument), int(ztrack::planner::segment_status(g)));
  g = good;
  for (std::int8_t d : {std::int8_t(0), std::int8_t(2)}) {
    g.direction = d;
    CHECK_EQUAL(int(Status::InvalidArgument), int(ztrack::planner::segment_status(g)));
  }
  g.direction = -1;
  CHECK_EQUAL(int(Status::Ok), int(ztrack::planner::segment_status(g)));
}

}  // namespace

// segment_status field by field, double.
TEST(CcTrajectoryEdges, SegmentStatusEachFieldDouble) { check_segment_status_fields<double>(); }
// Same, float.
TEST(CcTrajectoryEdges, SegmentStatusEachFieldFloat) { check_segment_status_fields<float>(); }
// Same, Q32 fixed point (+inf as the non-finite value).
TEST(CcTrajectoryEdges, SegmentStatusEachFieldFixed) { check_segment_status_fields<Fixed>(); }
