// Edge cases of the control laws: refusals of bad parameters and non-finite inputs, references
// at rest, overflow to inf inside a step, and the rare fallbacks of the reference projection
// (point_control.hpp, flat_states.hpp, eps_tracker.hpp, reference_projection.hpp).
#include <cmath>
#include <limits>

#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/control/point_control.hpp"
#include "ztrack/control/reference_projection.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;
using ztrack::reference::LineReference;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// The non-finite values every refusal below is checked against.
const double kBad[] = {kNan, kInf, -kInf};

// All flat states zero and not from a path (the documented "out zeroed on error").
bool flat_zero(const FlatStates<double>& f) {
  return f.psi_r_rad == 0.0 && f.v_r_m_s == 0.0 && f.a_r_m_s2 == 0.0 && f.omega_r_rad_s == 0.0 &&
         f.alpha_r_rad_s2 == 0.0 && !f.from_path && f.kappa_r_per_m == 0.0;
}

// The safe command of a refused step: a = alpha = 0, u_eps = 0, not in the proven region.
bool zero_command(const TrackerOutput<double>& o) {
  return o.a_m_s2 == 0.0 && o.alpha_rad_s2 == 0.0 && o.u_eps(0) == 0.0 && o.u_eps(1) == 0.0 &&
         !o.in_proven_region;
}

// Derivatives of a moving reference (speed 5, turning) with every component finite.
ReferenceDerivatives<double> moving() {
  ReferenceDerivatives<double> d;
  d.p_m << 1.0, 2.0;
  d.v_m_s << 3.0, 4.0;
  d.a_m_s2 << 0.5, -0.25;
  d.j_m_s3 << 0.125, 0.0625;
  return d;
}

// A path reference (has_path) with v = 2, kappa = 0.5, sigma = 0.1, a = 0.3, j = 0.
ReferenceDerivatives<double> on_path() {
  ReferenceDerivatives<double> d = moving();
  d.has_path = true;
  d.psi_rad = 0.7;
  d.kappa_per_m = 0.5;
  d.sigma_per_m2 = 0.1;
  d.speed_m_s = 2.0;
  d.accel_m_s2 = 0.3;
  d.jerk_m_s3 = 0.0;
  return d;
}

// The component k (0..7: p, v, a, j; x then y) of the position derivatives.
double& component(ReferenceDerivatives<double>& d, int k) {
  Vec2<double>* v[] = {&d.p_m, &d.v_m_s, &d.a_m_s2, &d.j_m_s3};
  return (*v[k / 2])(k % 2);
}

// A reference that returns a fixed status and fixed derivatives (to inject NaN or errors).
struct FixedRef {
  ReferenceDerivatives<double> d;
  Status st{Status::Ok};
  Status evaluate(double, ReferenceDerivatives<double>& out) const {
    out = d;
    return st;
  }
};

// A line along +x at 1 m/s (x_r(t) = (t, 0)) defined only at whole seconds (OutOfRange between).
struct WholeSecondsLine {
  Status evaluate(double t, ReferenceDerivatives<double>& out) const {
    out = ReferenceDerivatives<double>{};
    if (t != std::floor(t)) return Status::OutOfRange;
    out.p_m << t, 0.0;
    out.v_m_s << 1.0, 0.0;
    return Status::Ok;
  }
};

// A reference whose position (x or y) or velocity is a given value at every t.
struct PokedLine {
  int which{0};  // 0: p.x, 1: p.y, 2: v.x
  double value{0.0};
  Status evaluate(double t, ReferenceDerivatives<double>& out) const {
    out = ReferenceDerivatives<double>{};
    out.p_m << 2.0 * t, 1.0;
    out.v_m_s << 2.0, 0.0;
    if (which == 0) out.p_m.x() = value;
    if (which == 1) out.p_m.y() = value;
    if (which == 2) out.v_m_s.x() = value;
    return Status::Ok;
  }
};

}  // namespace

TEST_GROUP(ControlEdges){};

// ---------------------------------------------------------------- point_control.hpp

// The Routh-Hurwitz test rejects non-finite coefficients, each one in turn.
TEST(ControlEdges, QuarticRejectsNonFiniteCoefficients) {
  for (int k = 0; k < 4; ++k) {
    for (double bad : kBad) {
      Vec4<double> c(4.0, 6.0, 4.0, 1.0);  // (s + 1)^4
      c(k) = bad;
      CHECK_FALSE(quartic_is_hurwitz<double>(c));
    }
  }
  CHECK_TRUE(quartic_is_hurwitz<double>(Vec4<double>(4.0, 6.0, 4.0, 1.0)));
}

// A non-positive coefficient (each of c3, c2, c1, c0) is never Hurwitz.
TEST(ControlEdges, QuarticRejectsNonPositiveCoefficients) {
  for (int k = 0; k < 4; ++k) {
    Vec4<double> c(4.0, 6.0, 4.0, 1.0);
    c(k) = 0.0;
    CHECK_FALSE(quartic_is_hurwitz<double>(c));
    c(k) = -1.0;
    CHECK_FALSE(quartic_is_hurwitz<double>(c));
  }
}

// The Routh array's second entry b1 = c3 c2 - c1 <= 0 means a root in the right half plane
// (s^4 + s^3 + s^2 + 2s + 0.1: b1 = -1; s^4 + s^3 + 2s^2 + 2s + 0.1: b1 = 0, a root pair on the
// imaginary axis in the limit), and b1 c1 - c3^2 c0 <= 0 as well (s^4 + s^3 + 3s^2 + 2s + 3: 2 - 3 < 0).
TEST(ControlEdges, QuarticRouthColumnSignChanges) {
  CHECK_FALSE(quartic_is_hurwitz<double>(Vec4<double>(1.0, 1.0, 2.0, 0.1)));
  CHECK_FALSE(quartic_is_hurwitz<double>(Vec4<double>(1.0, 2.0, 2.0, 0.1)));
  CHECK_FALSE(quartic_is_hurwitz<double>(Vec4<double>(1.0, 3.0, 2.0, 3.0)));
  CHECK_TRUE(quartic_is_hurwitz<double>(Vec4<double>(1.0, 3.0, 2.0, 0.5)));  // 2 - 0.5 > 0
}

// validate_gains refuses a non-finite k_p or k_d (either one), and accepts k_p, k_d > 0.
TEST(ControlEdges, ValidateGainsRefusesNonFiniteGains) {
  for (double bad : kBad) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate_gains<double>({bad, 2.0})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate_gains<double>({1.0, bad})));
  }
  CHECK_EQUAL(int(Status::Ok), int(validate_gains<double>({1e-300, 1e300})));
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate_gains<double>({1.0, 0.0})));
}

// gains_from_real_poles: k_p = p1 p2, k_d = -(p1 + p2) for p1, p2 < 0; any non-finite or
// non-negative pole (first or second) is refused with zero gains; an overflowing product too.
TEST(ControlEdges, GainsFromRealPolesRefusals) {
  Result<PointControlGains<double>> r = gains_from_real_poles<double>(-2.0, -3.0);
  CHECK_EQUAL(int(Status::Ok), int(r.status));
  DOUBLES_EQUAL(6.0, r.value.k_p, 0.0);
  DOUBLES_EQUAL(5.0, r.value.k_d, 0.0);
  const double bad_poles[] = {kNan, kInf, -kInf, 0.0, 1.0};
  for (double bad : bad_poles) {
    r = gains_from_real_poles<double>(bad, -3.0);
    CHECK_EQUAL(int(Status::InvalidArgument), int(r.status));
    DOUBLES_EQUAL(0.0, r.value.k_p, 0.0);
    DOUBLES_EQUAL(0.0, r.value.k_d, 0.0);
    r = gains_from_real_poles<double>(-3.0, bad);
    CHECK_EQUAL(int(Status::InvalidArgument), int(r.status));
    DOUBLES_EQUAL(0.0, r.value.k_p, 0.0);
    DOUBLES_EQUAL(0.0, r.value.k_d, 0.0);
  }
  // (-1e200)(-1e200) = 1e400 overflows to inf: the poles are valid, the gains are not.
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<double>(-1e200, -1e200).status));
}

// gains_from_wn_zeta: k_p = wn^2, k_d = 2 zeta wn; a non-finite or non-positive wn or zeta is
// refused, and so is a wn whose square overflows.
TEST(ControlEdges, GainsFromWnZetaRefusals) {
  Result<PointControlGains<double>> r = gains_from_wn_zeta<double>(2.0, 0.75);
  CHECK_EQUAL(int(Status::Ok), int(r.status));
  DOUBLES_EQUAL(4.0, r.value.k_p, 0.0);
  DOUBLES_EQUAL(3.0, r.value.k_d, 0.0);
  const double bad_values[] = {kNan, kInf, -kInf, 0.0, -1.0};
  for (double bad : bad_values) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<double>(bad, 0.7).status));
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<double>(2.0, bad).status));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<double>(1e200, 1.0).status));
}

// ---------------------------------------------------------------- flat_states.hpp

// Each of the eight position-derivative components, NaN or +-inf, makes flat_states NotFinite
// with all-zero output (and is_finite false), for a plain and for a path reference.
TEST(ControlEdges, FlatStatesRefuseEachNonFiniteComponent) {
  for (int k = 0; k < 8; ++k) {
    for (double bad : kBad) {
      ReferenceDerivatives<double> d = moving();
      component(d, k) = bad;
      CHECK_FALSE(is_finite<double>(d));
      FlatStates<double> f;
      f.v_r_m_s = 99.0;
      CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(d, 0.1, f)));
      CHECK_TRUE(flat_zero(f));
      ReferenceDerivatives<double> dp = on_path();
      component(dp, k) = bad;
      f.v_r_m_s = 99.0;
      CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(dp, 0.1, f)));
      CHECK_TRUE(flat_zero(f));
    }
  }
  CHECK_TRUE(is_finite<double>(moving()));
}

// A non-finite v_min_ref is NotFinite; v_min_ref < 0 with a reference at rest is still
// ReferenceSpeedTooLow (v_r > 0 is needed for the heading), out zero in both cases.
TEST(ControlEdges, FlatStatesVminAndRest) {
  FlatStates<double> f;
  for (double bad : kBad) {
    CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(moving(), bad, f)));
    CHECK_TRUE(flat_zero(f));
  }
  ReferenceDerivatives<double> rest = moving();
  rest.v_m_s.setZero();
  CHECK_EQUAL(int(Status::ReferenceSpeedTooLow), int(flat_states<double>(rest, -1.0, f)));
  CHECK_TRUE(flat_zero(f));
  // v_r = 5 exactly at v_min_ref = 5: refused (v_r <= v_min_ref), just above: Ok.
  CHECK_EQUAL(int(Status::ReferenceSpeedTooLow), int(flat_states<double>(moving(), 5.0, f)));
  CHECK_EQUAL(int(Status::Ok), int(flat_states<double>(moving(), 4.999, f)));
  DOUBLES_EQUAL(5.0, f.v_r_m_s, 0.0);
}

// Finite derivatives whose flat states overflow: a_r = (xd xdd + yd ydd)/v with xd xdd = inf;
// omega_r with 1/v^2 = inf (v = 1e-160); alpha_r with xd y3 / v^2 = 1e400 (v = 1e-100,
// omega_r = 0, a_r = 1): each gives NotFinite and all-zero flat states, never inf or NaN.
TEST(ControlEdges, FlatStatesOverflowIsNotFinite) {
  FlatStates<double> f;
  ReferenceDerivatives<double> d;
  d.v_m_s << 1e200, 0.0;
  d.a_m_s2 << 1e200, 0.0;
  CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(d, 0.0, f)));
  CHECK_TRUE(flat_zero(f));

  d = ReferenceDerivatives<double>{};
  d.v_m_s << 1e-160, 0.0;
  d.a_m_s2 << 1.0, 1.0;
  CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(d, 0.0, f)));
  CHECK_TRUE(flat_zero(f));

  d = ReferenceDerivatives<double>{};
  d.v_m_s << 1e-100, 0.0;
  d.a_m_s2 << 1.0, 0.0;
  d.j_m_s3 << 0.0, 1e300;
  CHECK_EQUAL(int(Status::NotFinite), int(flat_states<double>(d, 0.0, f)));
  CHECK_TRUE(flat_zero(f));
  // Same with y3 = 1: alpha_r = 1e-100 * 1 / 1e-200 = 1e100, finite, a_r = 1, omega_r = 0.
  d.j_m_s3 << 0.0, 1.0;
  CHECK_EQUAL(int(Status::Ok), int(flat_states<double>(d, 0.0, f)));
  DOUBLES_EQUAL(1.0, f.a_r_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, f.omega_r_rad_s, 0.0);
  DOUBLES_EQUAL(1e100, f.alpha_r_rad_s2, 1e86);
}

// A path reference: each non-finite path field (psi, kappa, sigma, v, a, j) is NotFinite; a
// negative speed is ReferenceSpeedTooLow; both with zero output.
TEST(ControlEdges, FlatStatesFromPathRefusals) {
  for (int k = 0; k < 6; ++k) {
    for (double bad : kBad) {
      ReferenceDerivatives<double> d = on_path();
      double* field[] = {&d.psi_rad, &d.kappa_per_m, &d.sigma_per_m2, &d.speed_m_s, &d.accel_m_s2, &d.jerk_m_s3};
      *field[k] = bad;
      FlatStates<double> f;
      f.kappa_r_per_m = 9.0;
      CHECK_EQUAL(int(Status::NotFinite), int(flat_states_from_path<double>(d, f)));
      CHECK_TRUE(flat_zero(f));
    }
  }
  ReferenceDerivatives<double> back = on_path();
  back.speed_m_s = -0.5;
  FlatStates<double> f;
  CHECK_EQUAL(int(Status::ReferenceSpeedTooLow), int(flat_states<double>(back, 0.0, f)));
  CHECK_TRUE(flat_zero(f));
}

// From a path: omega_r = kappa v = 1, alpha_r = sigma v^2 + kappa a = 0.4 + 0.15 = 0.55, the
// heading the path's (not atan2 of dx_r/dt), and v_min_ref is not applied (NaN, or above v).
TEST(ControlEdges, FlatStatesFromPathClosedForm) {
  FlatStates<double> f;
  CHECK_EQUAL(int(Status::Ok), int(flat_states<double>(on_path(), kNan, f)));
  CHECK_TRUE(f.from_path);
  DOUBLES_EQUAL(0.7, f.psi_r_rad, 0.0);
  DOUBLES_EQUAL(2.0, f.v_r_m_s, 0.0);
  DOUBLES_EQUAL(0.3, f.a_r_m_s2, 0.0);
  DOUBLES_EQUAL(1.0, f.omega_r_rad_s, 1e-15);
  DOUBLES_EQUAL(0.55, f.alpha_r_rad_s2, 1e-15);
  DOUBLES_EQUAL(0.5, f.kappa_r_per_m, 0.0);
  // At rest on the path (v = 0): defined, omega_r = 0, alpha_r = kappa a = 0.15.
  ReferenceDerivatives<double> rest = on_path();
  rest.speed_m_s = 0.0;
  CHECK_EQUAL(int(Status::Ok), int(flat_states<double>(rest, 10.0, f)));
  DOUBLES_EQUAL(0.0, f.omega_r_rad_s, 0.0);
  DOUBLES_EQUAL(0.15, f.alpha_r_rad_s2, 1e-16);
}

// ---------------------------------------------------------------- eps_tracker.hpp

// validate(): eps non-finite or <= 0, v_min_ref non-finite or < 0, gains non-finite: all
// InvalidArgument; eps tiny and v_min_ref = 0 are valid.
TEST(ControlEdges, TrackerParamsRefusals) {
  for (double bad : kBad) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{bad, 4.0, 4.0, 0.1})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{1.0, 4.0, 4.0, bad})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{1.0, bad, 4.0, 0.1})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{1.0, 4.0, bad, 0.1})));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{0.0, 4.0, 4.0, 0.1})));
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{-1e-300, 4.0, 4.0, 0.1})));
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<double>(EpsTrackerParams<double>{1.0, 4.0, 4.0, -1e-300})));
  CHECK_EQUAL(int(Status::Ok), int(validate<double>(EpsTrackerParams<double>{1e-300, 4.0, 4.0, 0.0})));
  ZeroErrorTracker<double> z;
  CHECK_EQUAL(int(Status::InvalidArgument), int(z.configure({kInf, 4.0, 4.0, 0.1})));
  CHECK_FALSE(z.configured());
}

// step() refuses a non-finite time and each non-finite state field with NotFinite and the
// zero command, before the reference is evaluated.
TEST(ControlEdges, TrackerStepRefusesNonFiniteTimeAndState) {
  PlainEpsTracker<double> p;
  CHECK_EQUAL(int(Status::Ok), int(p.configure({1.0, 4.0, 4.0, 0.1})));
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(1, 0));
  const VehicleState<double> x0{0.5, -0.5, 0.1, 1.0, 0.0, 0.0};
  CHECK_EQUAL(int(Status::Ok), int(p.step(line, 1.0, x0).status));
  for (double bad : kBad) {
    TrackerOutput<double> o = p.step(line, bad, x0);
    CHECK_EQUAL(int(Status::NotFinite), int(o.status));
    CHECK_TRUE(zero_command(o));
    for (int k = 0; k < 6; ++k) {
      VehicleState<double> x = x0;
      double* field[] = {&x.x_m, &x.y_m, &x.psi_rad, &x.v_m_s, &x.omega_rad_s, &x.phi_rad};
      *field[k] = bad;
      o = p.step(line, 1.0, x);
      CHECK_EQUAL(int(Status::NotFinite), int(o.status));
      CHECK_TRUE(zero_command(o));
    }
  }
}

// A reference that says Ok but gives a non-finite derivative is NotFinite (zero command); a
// reference error is passed through as the step's status.
TEST(ControlEdges, TrackerStepRefusesBrokenReference) {
  ZeroErrorTracker<double> z;
  CHECK_EQUAL(int(Status::Ok), int(z.configure({1.0, 4.0, 4.0, 0.1})));
  const VehicleState<double> x{0.0, 0.0, 0.0, 1.0, 0.0, 0.0};
  for (int k = 0; k < 8; ++k) {
    FixedRef ref;
    ref.d = moving();
    component(ref.d, k) = kNan;
    const TrackerOutput<double> o = z.step(ref, 0.0, x);
    CHECK_EQUAL(int(Status::NotFinite), int(o.status));
    CHECK_TRUE(zero_command(o));
  }
  FixedRef ends;
  ends.d = moving();
  ends.st = Status::OutOfRange;
  const TrackerOutput<double> o = z.step(ends, 0.0, x);
  CHECK_EQUAL(int(Status::OutOfRange), int(o.status));
  CHECK_TRUE(zero_command(o));
}

// A command that overflows inside eps_command is refused as NotFinite with the zero command:
// k_p = 1e308 against an 11 m error gives u_eps(0) = -1.1e309 = -inf, so a = -inf; and
// eps = 1e-300 with k_p = 1e10 and a 1 m lateral error gives a finite u_eps = (-1e-290, 1e10) and
// a = -1e-290, but alpha = u_eps(1) cos(psi) / eps = 1e310 = inf.
TEST(ControlEdges, TrackerCommandOverflowIsNotFinite) {
  const VehicleState<double> x{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  PlainEpsTracker<double> p;
  CHECK_EQUAL(int(Status::Ok), int(p.configure({1.0, 1e308, 1.0, 0.0})));
  const LineReference<double> behind(Vec2<double>(-10, 0), Vec2<double>(1, 0));
  TrackerOutput<double> o = p.step(behind, 0.0, x);
  CHECK_EQUAL(int(Status::NotFinite), int(o.status));
  CHECK_TRUE(zero_command(o));

  PlainEpsTracker<double> tiny;
  CHECK_EQUAL(int(Status::Ok), int(tiny.configure({1e-300, 1e10, 1.0, 0.0})));
  // The reference stands still at (0, 1): qd_r = 0, qdd_r = 0, q_eps - q_r = (1e-300, -1).
  FixedRef left;
  left.d.p_m << 0.0, 1.0;
  o = tiny.step(left, 0.0, x);
  CHECK_EQUAL(int(Status::NotFinite), int(o.status));
  CHECK_TRUE(zero_command(o));
  // With k_p = 1e-300 instead the same step is Ok: u_eps(1) = 1e-300, alpha = 1 exactly.
  CHECK_EQUAL(int(Status::Ok), int(tiny.configure({1e-300, 1e-300, 1.0, 0.0})));
  o = tiny.step(left, 0.0, x);
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(1.0, o.alpha_rad_s2, 1e-12);
  CHECK_TRUE(o.in_proven_region);  // the plain tracker's region is global
}

// ---------------------------------------------------------------- reference_projection.hpp

// path_point_at: a non-finite x or y position (with a finite speed) or a non-finite speed is
// NotFinite; a finite point is Ok with its distance to the query.
TEST(ControlEdges, PathPointRefusesNonFinitePositionOrSpeed) {
  PathPoint<double> pp;
  for (int which = 0; which < 3; ++which) {
    for (double bad : kBad) {
      PokedLine ref;
      ref.which = which;
      ref.value = bad;
      CHECK_EQUAL(int(Status::NotFinite), int(path_point_at(ref, 1.0, Vec2<double>(0, 0), pp)));
      CHECK_EQUAL(int(Status::NotFinite), int(pp.status));
      DOUBLES_EQUAL(1.0, pp.t_s, 0.0);
    }
  }
  CHECK_EQUAL(int(Status::Ok), int(path_point_at(PokedLine{3, 0.0}, 1.5, Vec2<double>(0, 5), pp)));
  DOUBLES_EQUAL(5.0, pp.dist_m, 1e-15);  // (3, 1) to (0, 5)
  DOUBLES_EQUAL(2.0, pp.v_m_s, 0.0);
  DOUBLES_EQUAL(0.0, pp.psi_rad, 0.0);
}

// A path reference at rest keeps the path's tangent and heading (Ok, not ReferenceSpeedTooLow).
TEST(ControlEdges, PathPointOfPathReferenceAtRest) {
  FixedRef ref;
  ref.d = on_path();
  ref.d.v_m_s.setZero();
  ref.d.speed_m_s = 0.0;
  PathPoint<double> pp;
  CHECK_EQUAL(int(Status::Ok), int(path_point_at(ref, 0.0, Vec2<double>(1, 0), pp)));
  DOUBLES_EQUAL(0.7, pp.psi_rad, 0.0);
  DOUBLES_EQUAL(std::cos(0.7), pp.tangent.x(), 1e-15);
  DOUBLES_EQUAL(std::sin(0.7), pp.tangent.y(), 1e-15);
  DOUBLES_EQUAL(0.3, pp.a_m_s2, 0.0);
  DOUBLES_EQUAL(2.0, pp.dist_m, 1e-15);  // (1, 2) to (1, 0)
}

// nearest_on_reference refuses +-inf in the query or the window (NaN is pinned elsewhere).
TEST(ControlEdges, NearestRefusesInfiniteQueryOrWindow) {
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(1, 0));
  PathPoint<double> pp;
  for (double bad : kBad) {
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<double>(bad, 0), 0.0, 1.0, pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<double>(0, bad), 0.0, 1.0, pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<double>(0, 0), bad, 1.0, pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<double>(0, 0), 0.0, bad, pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(pp.status));
  }
}

// A reference defined only at the sample times (whole seconds, window [0, 47] s: h = 1 s):
// every refinement point is OutOfRange, so the result falls back to the best sample, t = 10 s
// for the query (10.3, 5), at distance hypot(0.3, 5).
TEST(ControlEdges, NearestFallsBackToBestSampleWhenRefinementFails) {
  const WholeSecondsLine ref;
  PathPoint<double> pp;
  CHECK_EQUAL(int(Status::Ok), int(nearest_on_reference(ref, Vec2<double>(10.3, 5.0), 0.0, 47.0, pp)));
  CHECK_EQUAL(int(Status::Ok), int(pp.status));
  DOUBLES_EQUAL(10.0, pp.t_s, 0.0);
  DOUBLES_EQUAL(std::hypot(0.3, 5.0), pp.dist_m, 1e-14);
  DOUBLES_EQUAL(10.0, pp.p_m.x(), 0.0);
}

// point_at_distance_ahead refuses +-inf and negative distances and steps.
TEST(ControlEdges, PointAheadRefusesInfiniteOrNegativeArguments) {
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(1, 0));
  PathPoint<double> pp;
  const Vec2<double> q(0, 0);
  const double bad_args[] = {kInf, -kInf, -1.0};
  for (double bad : bad_args) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, 0.0, bad, 0.1, pp)));
    CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, 0.0, 1.0, bad, pp)));
    CHECK_EQUAL(int(Status::InvalidArgument), int(pp.status));
  }
  // Valid: 1 m ahead on the 1 m/s line from t = 0 is t = 1 s (bisected to 0.1 s / 2^24).
  CHECK_EQUAL(int(Status::Ok), int(point_at_distance_ahead(line, q, 0.0, 1.0, 0.1, pp)));
  DOUBLES_EQUAL(1.0, pp.t_s, 1e-7);
  CHECK(pp.dist_m >= 1.0);
}

// valid_steer_geometry: each argument non-finite, and each out of its range (wheelbase <= 0,
// steering limit <= 0, search_back < 0, search_ahead <= 0) is invalid; search_back = 0 is valid.
TEST(ControlEdges, SteerGeometryValidation) {
  CHECK_TRUE(valid_steer_geometry(2.5, 0.6, 0.0, 1.0));
  CHECK_TRUE(valid_steer_geometry(2.5, 0.6, 0.5, 1.0));
  for (double bad : kBad) {
    CHECK_FALSE(valid_steer_geometry(bad, 0.6, 0.5, 1.0));
    CHECK_FALSE(valid_steer_geometry(2.5, bad, 0.5, 1.0));
    CHECK_FALSE(valid_steer_geometry(2.5, 0.6, bad, 1.0));
    CHECK_FALSE(valid_steer_geometry(2.5, 0.6, 0.5, bad));
  }
  CHECK_FALSE(valid_steer_geometry(0.0, 0.6, 0.5, 1.0));
  CHECK_FALSE(valid_steer_geometry(-2.5, 0.6, 0.5, 1.0));
  CHECK_FALSE(valid_steer_geometry(2.5, 0.0, 0.5, 1.0));
  CHECK_FALSE(valid_steer_geometry(2.5, 0.6, -0.1, 1.0));
  CHECK_FALSE(valid_steer_geometry(2.5, 0.6, 0.5, 0.0));
  CHECK_FALSE(valid_steer_geometry(2.5, 0.6, 0.5, -1.0));
}

// foot_point_near_hint: a non-finite rear x, rear y, heading, speed or hint is NotFinite with
// out untouched; otherwise the window is [max(t_min, hint - back), hint + ahead].
TEST(ControlEdges, FootPointNearHintRefusesNonFiniteInputs) {
  const LineReference<double> line(Vec2<double>(0, 0), Vec2<double>(1, 0));
  const Vec2<double> q(3.0, 1.0), rear(3.0, 1.0);
  for (int k = 0; k < 5; ++k) {
    for (double bad : kBad) {
      double v[] = {rear.x(), rear.y(), 0.0, 1.0, 3.0};
      v[k] = bad;
      PathPoint<double> pp;
      pp.t_s = 42.0;
      pp.status = Status::Ok;
      CHECK_EQUAL(int(Status::NotFinite),
                  int(foot_point_near_hint(line, q, Vec2<double>(v[0], v[1]), v[2], v[3], v[4], 0.0, 1.0, 2.0, pp)));
      DOUBLES_EQUAL(42.0, pp.t_s, 0.0);
      CHECK_EQUAL(int(Status::Ok), int(pp.status));
    }
  }
  PathPoint<double> pp;
  // Hint 3 s, back 1 s, ahead 2 s: window [2, 5]; the foot point of (3, 1) is t = 3 s.
  CHECK_EQUAL(int(Status::Ok), int(foot_point_near_hint(line, q, rear, 0.0, 1.0, 3.0, 0.0, 1.0, 2.0, pp)));
  DOUBLES_EQUAL(3.0, pp.t_s, 1e-6);
  DOUBLES_EQUAL(1.0, pp.dist_m, 1e-9);
  // t_min = 4.5 s clips the window to [4.5, 5]: the nearest is its start.
  CHECK_EQUAL(int(Status::Ok), int(foot_point_near_hint(line, q, rear, 0.0, 1.0, 3.0, 4.5, 1.0, 2.0, pp)));
  DOUBLES_EQUAL(4.5, pp.t_s, 1e-6);
}

// ---------------------------------------------------------------- float and Fixed
// The same refusals in the other Scalars, whose instantiations compile each decision apart.

namespace {

// Three non-finite values of S: NaN, +inf, -inf for float; for Fixed (no NaN) +inf, -inf and
// raw INT64_MIN, the three raw values finite() rejects.
template <class S>
S bad_value(int i) {
  const S v[] = {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                 -std::numeric_limits<S>::infinity()};
  return v[i];
}
template <>
Fixed bad_value<Fixed>(int i) {
  const Fixed v[] = {Fixed::inf(), Fixed::from_raw(-Fixed::kInfRaw),
                     Fixed::from_raw(std::numeric_limits<std::int64_t>::min())};
  return v[i];
}

template <class S>
ReferenceDerivatives<S> moving_s() {
  ReferenceDerivatives<S> d;
  d.p_m << S(1), S(2);
  d.v_m_s << S(3), S(4);
  d.a_m_s2 << S(0.5), S(-0.25);
  d.j_m_s3 << S(0.125), S(0.0625);
  return d;
}

template <class S>
ReferenceDerivatives<S> on_path_s() {
  ReferenceDerivatives<S> d = moving_s<S>();
  d.has_path = true;
  d.psi_rad = S(0.5);
  d.kappa_per_m = S(0.5);
  d.sigma_per_m2 = S(0.25);
  d.speed_m_s = S(2);
  d.accel_m_s2 = S(0.5);
  d.jerk_m_s3 = S(0);
  return d;
}

template <class S>
S& component_s(ReferenceDerivatives<S>& d, int k) {
  Vec2<S>* v[] = {&d.p_m, &d.v_m_s, &d.a_m_s2, &d.j_m_s3};
  return (*v[k / 2])(k % 2);
}

template <class S>
bool flat_zero_s(const FlatStates<S>& f) {
  const S z(0);
  return f.psi_r_rad == z && f.v_r_m_s == z && f.a_r_m_s2 == z && f.omega_r_rad_s == z &&
         f.alpha_r_rad_s2 == z && !f.from_path && f.kappa_r_per_m == z;
}

// x_r(t) = (2t, 1), speed 2, with p.x (which 0), p.y (1) or v.x (2) replaced by `value`.
template <class S>
struct PokedLineS {
  int which{0};
  S value{};
  Status evaluate(S t, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    out.p_m << S(2) * t, S(1);
    out.v_m_s << S(2), S(0);
    if (which == 0) out.p_m.x() = value;
    if (which == 1) out.p_m.y() = value;
    if (which == 2) out.v_m_s.x() = value;
    return Status::Ok;
  }
};

template <class S>
void point_control_refusals() {
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) {
      Vec4<S> c(S(4), S(6), S(4), S(1));
      c(k) = bad_value<S>(i);
      CHECK_FALSE(quartic_is_hurwitz<S>(c));
    }
    Vec4<S> c(S(4), S(6), S(4), S(1));
    c(k) = S(0);
    CHECK_FALSE(quartic_is_hurwitz<S>(c));
  }
  CHECK_TRUE(quartic_is_hurwitz<S>(Vec4<S>(S(4), S(6), S(4), S(1))));
  CHECK_FALSE(quartic_is_hurwitz<S>(Vec4<S>(S(1), S(1), S(2), S(0.125))));  // b1 = -1
  CHECK_FALSE(quartic_is_hurwitz<S>(Vec4<S>(S(1), S(3), S(2), S(3))));      // b1 c1 - c3^2 c0 = -1
  for (int i = 0; i < 3; ++i) {
    const S bad = bad_value<S>(i);
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate_gains<S>({bad, S(2)})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate_gains<S>({S(1), bad})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<S>(bad, S(-3)).status));
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<S>(S(-3), bad).status));
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<S>(bad, S(0.75)).status));
    CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<S>(S(2), bad).status));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<S>(S(0), S(-3)).status));
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<S>(S(-3), S(0)).status));
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_real_poles<S>(S(-3), S(1)).status));
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<S>(S(0), S(0.75)).status));
  CHECK_EQUAL(int(Status::InvalidArgument), int(gains_from_wn_zeta<S>(S(2), S(0)).status));
  const Result<PointControlGains<S>> r = gains_from_real_poles<S>(S(-2), S(-3));
  CHECK_EQUAL(int(Status::Ok), int(r.status));
  CHECK_TRUE(r.value.k_p == S(6) && r.value.k_d == S(5));
  const Result<PointControlGains<S>> w = gains_from_wn_zeta<S>(S(2), S(0.75));
  CHECK_EQUAL(int(Status::Ok), int(w.status));
  CHECK_TRUE(w.value.k_p == S(4) && w.value.k_d == S(3));
  m::clear_arith_status<S>();
}

// Only is_finite and flat_states_from_path here: flat_states<S> and foot_point_near_hint<S> are
// instantiated for double alone in this file, because gcov 12 prints no per-instantiation
// branch blocks for the last function of a header when it has several instantiations in one
// translation unit (its branches are then lost to gcovr), and both are last in their headers.
// (The trackers call flat_states<S>, so they are stepped in double only, too.)
template <class S>
void flat_states_refusals() {
  FlatStates<S> f;
  for (int i = 0; i < 3; ++i) {
    const S bad = bad_value<S>(i);
    for (int k = 0; k < 8; ++k) {
      ReferenceDerivatives<S> d = moving_s<S>();
      component_s<S>(d, k) = bad;
      CHECK_FALSE(is_finite<S>(d));
      ReferenceDerivatives<S> dp = on_path_s<S>();
      component_s<S>(dp, k) = bad;
      f.v_r_m_s = S(9);
      CHECK_EQUAL(int(Status::NotFinite), int(flat_states_from_path<S>(dp, f)));
      CHECK_TRUE(flat_zero_s(f));
    }
    for (int k = 0; k < 6; ++k) {
      ReferenceDerivatives<S> d = on_path_s<S>();
      S* field[] = {&d.psi_rad, &d.kappa_per_m, &d.sigma_per_m2, &d.speed_m_s, &d.accel_m_s2, &d.jerk_m_s3};
      *field[k] = bad;
      f.v_r_m_s = S(9);
      CHECK_EQUAL(int(Status::NotFinite), int(flat_states_from_path<S>(d, f)));
      CHECK_TRUE(flat_zero_s(f));
    }
  }
  CHECK_TRUE(is_finite<S>(moving_s<S>()));
  ReferenceDerivatives<S> back = on_path_s<S>();
  back.speed_m_s = S(-0.5);
  CHECK_EQUAL(int(Status::ReferenceSpeedTooLow), int(flat_states_from_path<S>(back, f)));
  CHECK_TRUE(flat_zero_s(f));
  // From the path: omega_r = kappa v = 1, alpha_r = sigma v^2 + kappa a = 1 + 0.25 (exact).
  CHECK_EQUAL(int(Status::Ok), int(flat_states_from_path<S>(on_path_s<S>(), f)));
  CHECK_TRUE(f.omega_r_rad_s == S(1) && f.alpha_r_rad_s2 == S(1.25) && f.from_path);
  m::clear_arith_status<S>();
}

template <class S>
void tracker_params_refusals() {
  for (int i = 0; i < 3; ++i) {
    const S bad = bad_value<S>(i);
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{bad, S(4), S(4), S(0.1)})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{S(1), S(4), S(4), bad})));
    CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{S(1), bad, S(4), S(0.1)})));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{S(0), S(4), S(4), S(0.1)})));
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{S(-1), S(4), S(4), S(0.1)})));
  CHECK_EQUAL(int(Status::InvalidArgument), int(validate<S>(EpsTrackerParams<S>{S(1), S(4), S(4), S(-0.5)})));
  CHECK_EQUAL(int(Status::Ok), int(validate<S>(EpsTrackerParams<S>{S(1), S(4), S(4), S(0)})));
  m::clear_arith_status<S>();
}

template <class S>
void projection_refusals() {
  PathPoint<S> pp;
  const LineReference<S> line(Vec2<S>(S(0), S(0)), Vec2<S>(S(1), S(0)));
  const Vec2<S> q(S(0), S(0));
  for (int i = 0; i < 3; ++i) {
    const S bad = bad_value<S>(i);
    for (int which = 0; which < 3; ++which) {
      PokedLineS<S> ref;
      ref.which = which;
      ref.value = bad;
      CHECK_EQUAL(int(Status::NotFinite), int(path_point_at(ref, S(1), q, pp)));
    }
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<S>(bad, S(0)), S(0), S(1), pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, Vec2<S>(S(0), bad), S(0), S(1), pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, q, bad, S(1), pp)));
    CHECK_EQUAL(int(Status::NotFinite), int(nearest_on_reference(line, q, S(0), bad, pp)));
    CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), bad, S(0.125), pp)));
    CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), S(1), bad, pp)));
    CHECK_FALSE(valid_steer_geometry(bad, S(0.5), S(0.5), S(1)));
    CHECK_FALSE(valid_steer_geometry(S(2.5), bad, S(0.5), S(1)));
    CHECK_FALSE(valid_steer_geometry(S(2.5), S(0.5), bad, S(1)));
    CHECK_FALSE(valid_steer_geometry(S(2.5), S(0.5), S(0.5), bad));
  }
  CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), S(0), S(0.125), pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), S(1), S(0), pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), S(-1), S(0.125), pp)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(point_at_distance_ahead(line, q, S(0), S(1), S(-1), pp)));
  CHECK_TRUE(valid_steer_geometry(S(2.5), S(0.5), S(0), S(1)));
  CHECK_FALSE(valid_steer_geometry(S(0), S(0.5), S(0.5), S(1)));
  CHECK_FALSE(valid_steer_geometry(S(2.5), S(0), S(0.5), S(1)));
  CHECK_FALSE(valid_steer_geometry(S(2.5), S(0.5), S(-0.5), S(1)));
  CHECK_FALSE(valid_steer_geometry(S(2.5), S(0.5), S(0.5), S(0)));
  m::clear_arith_status<S>();
}

}  // namespace

// float: the refusals of point control, path flat states, tracker parameters and projection.
TEST(ControlEdges, FloatRefusals) {
  point_control_refusals<float>();
  flat_states_refusals<float>();
  tracker_params_refusals<float>();
  projection_refusals<float>();
}

// Fixed (no NaN: +-inf and raw INT64_MIN are its non-finite values): the same refusals.
TEST(ControlEdges, FixedRefusals) {
  point_control_refusals<Fixed>();
  flat_states_refusals<Fixed>();
  tracker_params_refusals<Fixed>();
  projection_refusals<Fixed>();
}
