// Pins the refusals and degraded paths of the product controller (app/tracking_controller.hpp):
// configure() with an actuator model the compensator refuses, start()'s lead-in bounds, steps
// on the lead-in, the goal latch and the cusp standstill, the safe command when the reference
// fails, SpeedTooLowForSteering / OutsideProvenRegion, the midpoint discretisation falling back
// when the midpoint or the interval end cannot be evaluated, and the actuator-compensated step
// when the first or the second law evaluation fails (reason, safe command, what is recorded).
// The references misbehave on purpose: ScriptRef is the 5 m/s line x_r(t) = (5 t, 0) with time
// windows where it fails, rests, or has non-finite or enormous derivatives.
// One instantiation of the controller only (double, ScriptRef): with several in one translation
// unit, gcov 12's text output (what gcovr 5.2 reads) drops step()'s branch records.
#include <cmath>
#include <cstdint>
#include <limits>

#include "ztrack/app/tracking_controller.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// [lo, hi) in seconds; empty by default.
struct Window {
  double lo{1e9};
  double hi{1e9};
  bool has(double t) const { return t >= lo && t < hi; }
};

/// The line x_r(t) = (5 t, 0) at 5 m/s with misbehaving windows (double only).
struct ScriptRef {
  Window fail;      ///< evaluate() -> OutOfRange
  Window rest;      ///< v = 0: a resting reference (flat states undefined)
  Window huge_acc;  ///< a = (1e308, 1e308): finite, but the bicycle map overflows to inf - inf
  Window nan_ax;    ///< a = (NaN, 0), Status Ok (a broken reference)
  Window nan_ay;    ///< a = (0, NaN), Status Ok
  double goal_from{1e9};  ///< at_goal for t >= goal_from
  bool cusp{false};       ///< at_cusp everywhere
  std::int8_t direction{1};

  Status evaluate(double t, ReferenceDerivatives<double>& d) const {
    d = ReferenceDerivatives<double>{};
    if (fail.has(t)) return Status::OutOfRange;
    d.p_m = Vec2<double>(5.0 * t, 0.0);
    d.v_m_s = rest.has(t) ? Vec2<double>(0.0, 0.0) : Vec2<double>(5.0, 0.0);
    if (huge_acc.has(t)) d.a_m_s2 = Vec2<double>(1e308, 1e308);
    if (nan_ax.has(t)) d.a_m_s2(0) = kNaN;
    if (nan_ay.has(t)) d.a_m_s2(1) = kNaN;
    d.direction = direction;
    d.at_goal = t >= goal_from;
    d.at_cusp = cusp;
    return Status::Ok;
  }
};

using Ctl = app::TrackingController<double, ScriptRef>;
using M = app::Measurement<double>;
using Out = app::ControllerOutput<double>;
using app::ActuatorChannel;

// Thin wrappers of the controller's calls (one place to read what a test does to it).
template <class C, class S>
Status configure(C& c, const app::ControllerParams<S>& p) {
  return c.configure(p);
}
template <class C, class R>
Status start(C& c, const R& r, std::int64_t t0_us, std::int64_t lead_in_us = 0) {
  return c.start(r, t0_us, lead_in_us);
}
template <class C, class S>
app::ControllerOutput<S> step(C& c, std::int64_t t_us, const app::Measurement<S>& m) {
  return c.step(t_us, m);
}

/// The parameters of tests/app/test_controllers.cpp (T = 10 ms, L = 2.5 m, brake 2 m/s^2).
template <class S>
app::ControllerParams<S> params(app::ControllerType t, app::Discretisation d) {
  app::ControllerParams<S> p;
  p.controller = t;
  p.discretisation = d;
  p.period_us = 10000;
  p.vehicle.wheelbase_m = S(2.5);
  p.vehicle.max_steer_rad = S(0.6);
  p.vehicle.max_steer_rate_rad_s = S(2.0);
  p.vehicle.max_accel_m_s2 = S(4.0);
  p.vehicle.brake_accel_m_s2 = S(2.0);
  return p;
}

app::ControllerParams<double> zoh(app::ControllerType t = app::ControllerType::ZeroErrorEps) {
  return params<double>(t, app::Discretisation::Zoh);
}
app::ControllerParams<double> midpoint(app::ControllerType t = app::ControllerType::ZeroErrorEps) {
  return params<double>(t, app::Discretisation::Midpoint);
}

/// Compensation of the given dead times and lags (seconds).
app::ControllerParams<double> compensated(double d_steer, double tau_steer, double d_accel, double tau_accel,
                                          app::ControllerType t = app::ControllerType::ZeroErrorEps) {
  app::ControllerParams<double> p = zoh(t);
  p.compensate_actuators = true;
  p.actuator.delay_steer_s = d_steer;
  p.actuator.tau_steer_s = tau_steer;
  p.actuator.delay_accel_s = d_accel;
  p.actuator.tau_accel_s = tau_accel;
  return p;
}

/// The inf - inf case of the bicycle map: plain eps with eps = 1 m, steering limit 1.3 rad, so
/// that on a reference accelerating at (1e308, 1e308) the tracker's (a, alpha) are finite
/// (about 1e308 each) but L alpha and a tan(phi) at phi = 1.2 both overflow to +inf.
app::ControllerParams<double> overflowing(app::ControllerParams<double> p) {
  p.eps.eps_m = 1.0;
  p.vehicle.max_steer_rad = 1.3;
  return p;
}

/// The safe command (app/command_saturation.hpp) for a forward or resting vehicle.
void check_safe(const Out& o, Status why, double held_steer) {
  CHECK_EQUAL(int(why), int(o.status));
  DOUBLES_EQUAL(held_steer, o.cmd.steer_rad, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(-2.0, o.cmd.accel_m_s2, 0.0);
  CHECK_EQUAL(1, int(o.cmd.gear));
  CHECK_FALSE(o.standstill);
}

/// Bit-for-bit equality of two commands.
void check_same_command(const Out& a, const Out& b) {
  CHECK_EQUAL(int(a.status), int(b.status));
  CHECK(a.cmd.steer_rad == b.cmd.steer_rad);
  CHECK(a.cmd.steer_rate_rad_s == b.cmd.steer_rate_rad_s);
  CHECK(a.cmd.accel_m_s2 == b.cmd.accel_m_s2);
  CHECK_EQUAL(int(a.cmd.gear), int(b.cmd.gear));
}

bool same_command(const Out& a, const Out& b) {
  return a.cmd.steer_rad == b.cmd.steer_rad && a.cmd.steer_rate_rad_s == b.cmd.steer_rate_rad_s &&
         a.cmd.accel_m_s2 == b.cmd.accel_m_s2;
}

/// Step time of the single-step tests and a measurement off the line (both commands non-zero).
constexpr std::int64_t kT_us = 1000000;
constexpr double kT = 1.0;
const M kOff{5.0 * kT - 0.3, 0.4, 0.1, 4.5, 0.05};

/// One step of a fresh controller with p on r at kT_us.
Out one_step(const app::ControllerParams<double>& p, const ScriptRef& r, const M& m) {
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, p)));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  return step(c, kT_us, m);
}

}  // namespace

TEST_GROUP(TrackingControllerEdges){};

// ---- configure / start ----------------------------------------------------------------------

// An actuator model the compensator refuses (negative dead time; a dead time longer than the
// history covers: CapacityExceeded inside) fails configure() with InvalidArgument and leaves the
// controller unconfigured; the same model with compensate_actuators off is ignored.
TEST(TrackingControllerEdges, ConfigureRefusesTheCompensatorsModel) {
  Ctl c;
  app::ControllerParams<double> p = compensated(-0.01, 0.0, 0.02, 0.0);
  CHECK_EQUAL(int(Status::InvalidArgument), int(configure(c, p)));
  CHECK_FALSE(c.configured());
  p = compensated(1.0, 0.0, 0.02, 0.0);
  p.period_us = 5000;  // 1 s = 200 periods > 128 - 3
  CHECK_EQUAL(int(Status::InvalidArgument), int(configure(c, p)));
  CHECK_FALSE(c.configured());
  ScriptRef r;
  CHECK_EQUAL(int(Status::NotReady), int(start(c, r, 0)));
  check_safe(step(c, 0, M{0, 0, 0, 5, 0.1}), Status::NotReady, 0.1);
  p.compensate_actuators = false;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, p)));
  CHECK(c.configured());
  CHECK_EQUAL(std::int64_t(5000), c.period_us());
  CHECK_FALSE(c.params().compensate_actuators);
}

// A valid model is kept: params() returns it, the compensator holds it and orders the channels
// by dead time (steering first when its dead time is the shorter one).
TEST(TrackingControllerEdges, ConfigureKeepsTheModel) {
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.02, 0.05, 0.05, 0.1))));
  CHECK(c.configured());
  CHECK(c.params().compensate_actuators);
  DOUBLES_EQUAL(0.02, c.params().actuator.delay_steer_s, 0.0);
  DOUBLES_EQUAL(0.1, c.actuator_compensator().model().tau_accel_s, 0.0);
  CHECK(c.actuator_compensator().first_channel() == ActuatorChannel::Steer);
  CHECK(c.actuator_compensator().second_channel() == ActuatorChannel::Accel);
}

// A failed configure() after a good one unbinds the reference: the next step is NotReady.
TEST(TrackingControllerEdges, FailedReconfigureUnbindsTheReference) {
  Ctl c;
  ScriptRef r;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  CHECK_EQUAL(int(Status::Ok), int(step(c, kT_us, M{5, 0, 0, 5, 0}).status));
  CHECK_EQUAL(int(Status::InvalidArgument), int(configure(c, compensated(2.0, 0, 0, 0))));
  check_safe(step(c, kT_us, M{5, 0, 0, 5, 0.2}), Status::NotReady, 0.2);
}

// Configured but never started (no reference bound): NotReady, safe command.
TEST(TrackingControllerEdges, StepBeforeStartIsNotReady) {
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  check_safe(step(c, 0, M{0, 0, 0, 5, -0.3}), Status::NotReady, -0.3);
}

// start() takes a lead-in in [0, 10 s]: -1 us and 10 s + 1 us are InvalidArgument and leave the
// controller unstarted (NotReady); exactly 10 s is accepted.
TEST(TrackingControllerEdges, StartBoundsTheLeadIn) {
  Ctl c;
  ScriptRef r;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  CHECK_EQUAL(int(Status::InvalidArgument), int(start(c, r, 0, -1)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(start(c, r, 0, 10000001)));
  CHECK_EQUAL(int(Status::NotReady), int(step(c, 0, M{0, 0, 0, 5, 0}).status));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 20000000, 10000000)));
  const Out o = step(c, 10000000, M{-50, 0, 0, 5, 0});  // t = -10 s, the lead-in's first step
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(-10.0, o.diag.t_s, 1e-12);
}

// On the lead-in (t0 - lead_in <= t_us < t0) the step runs at negative t: t = -0.1 s gives
// x_r = (-0.5, 0); a vehicle exactly on it is commanded nothing (error 0, Ok); before the
// lead-in the step is OutOfRange.
TEST(TrackingControllerEdges, LeadInRunsAtNegativeTime) {
  Ctl c;
  ScriptRef r;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 1000000, 200000)));
  const Out o = step(c, 900000, M{-0.5, 0, 0, 5, 0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(-0.1, o.diag.t_s, 1e-15);
  DOUBLES_EQUAL(-0.5, o.diag.x_r_m(0), 1e-15);
  DOUBLES_EQUAL(0.0, o.diag.error_m, 1e-15);
  DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 1e-12);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 1e-12);
  check_safe(step(c, 799999, M{-1, 0, 0, 5, 0}), Status::OutOfRange, 0.0);
}

// ---- goal and cusp --------------------------------------------------------------------------

// The goal latches only on a reference at its goal with the vehicle below 0.05 m/s: slow before
// the goal or fast on it keeps tracking; once latched, every step is the standstill (steering
// held, rate 0, braking at 2 m/s^2, Ok) even if the vehicle moves again; start() clears it.
TEST(TrackingControllerEdges, GoalLatchesOnlyWhenSlowOnTheGoal) {
  Ctl c;
  ScriptRef r;
  r.goal_from = 1.0;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  Out o = step(c, 990000, M{4.95, 0, 0, 0.01, 0});  // slow, before the goal
  CHECK_FALSE(o.standstill);
  CHECK_FALSE(c.goal_reached());
  o = step(c, 1000000, M{5, 0, 0, 1.0, 0});  // on the goal, too fast
  CHECK_FALSE(o.standstill);
  CHECK_FALSE(o.diag.goal_reached);
  CHECK_FALSE(c.goal_reached());
  o = step(c, 1010000, M{5, 0.1, 0, 0.049, 0.2});
  CHECK(c.goal_reached());
  CHECK(o.standstill);
  CHECK(o.diag.goal_reached);
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.2, o.cmd.steer_rad, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(-2.0, o.cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(5.05, o.diag.x_r_m(0), 1e-12);
  DOUBLES_EQUAL(std::hypot(0.05, 0.1), o.diag.error_m, 1e-12);
  o = step(c, 1020000, M{5, 0.1, 0, 3.0, 0.2});  // moving again: still the standstill
  CHECK(o.standstill);
  CHECK(o.diag.goal_reached);
  DOUBLES_EQUAL(-2.0, o.cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  CHECK_FALSE(c.goal_reached());
}

// On a cusp the standstill is held only while the vehicle is slow (in the next direction's
// gear, at rest: reverse holds at +brake); a fast vehicle on a cusp sample is tracked.
TEST(TrackingControllerEdges, CuspStandstillOnlyWhenSlow) {
  Ctl c;
  ScriptRef r;
  r.cusp = true;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, zoh())));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  Out o = step(c, kT_us, M{5, 0, 0, 5, 0});
  CHECK_FALSE(o.standstill);
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 1e-12);
  ScriptRef rr;
  rr.cusp = true;
  rr.direction = -1;
  CHECK_EQUAL(int(Status::Ok), int(start(c, rr, 0)));
  o = step(c, kT_us, M{5, 0.2, 0, 0.0, -0.1});
  CHECK(o.standstill);
  CHECK_FALSE(o.diag.goal_reached);
  CHECK_FALSE(c.goal_reached());
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  CHECK_EQUAL(-1, int(o.cmd.gear));
  DOUBLES_EQUAL(2.0, o.cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(-0.1, o.cmd.steer_rad, 0.0);
  DOUBLES_EQUAL(0.2, o.diag.error_m, 1e-12);
}

// ---- degraded and failing law (sample-time law) -----------------------------------------------

// A reference that fails at the step time gives the safe command with the reference's Status.
TEST(TrackingControllerEdges, ReferenceFailureGivesItsStatus) {
  ScriptRef r;
  r.fail = Window{0.5, 2.0};
  check_safe(one_step(zoh(), r, M{5, 0, 0, 5, 0.1}), Status::OutOfRange, 0.1);
  check_safe(one_step(midpoint(app::ControllerType::PlainEps), r, M{5, 0, 0, 5, -0.1}), Status::OutOfRange, -0.1);
}

// Below v_min_steer the step is the low-speed command, SpeedTooLowForSteering: on the line at
// 0.05 m/s with the vehicle on x_r the steering target is straight (rate 0) and
// u = k_d (5 - 0.05) = 9.9 m/s^2, saturated to 4.
TEST(TrackingControllerEdges, LowSpeedIsSpeedTooLowForSteering) {
  ScriptRef r;
  const Out o = one_step(zoh(), r, M{5, 0, 0, 0.05, 0});
  CHECK_EQUAL(int(Status::SpeedTooLowForSteering), int(o.status));
  CHECK_FALSE(o.diag.steering_mapped);
  CHECK(o.diag.in_proven_region);
  CHECK(o.diag.accel_saturated);
  DOUBLES_EQUAL(4.0, o.cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
}

// Heading 2 rad off the line (|psi_eps_r - psi| > pi/2): OutsideProvenRegion, command still sent.
TEST(TrackingControllerEdges, OffHeadingIsOutsideProvenRegion) {
  ScriptRef r;
  const Out o = one_step(zoh(), r, M{5, 0, 2.0, 3.0, 0});
  CHECK_EQUAL(int(Status::OutsideProvenRegion), int(o.status));
  CHECK_FALSE(o.diag.in_proven_region);
  CHECK(o.diag.steering_mapped);
  CHECK(std::fabs(o.cmd.steer_rate_rad_s) > 0.0);
}

// The tracker fine but the bicycle map not finite (inf - inf in eq:bicycle-angular-accel):
// safe command with the map's Status, NotFinite. Not on targets that fuse multiply-adds
// (__FP_FAST_FMA, aarch64): there the difference is one fma whose exact product does not
// overflow the same way, the map stays finite and the saturated command is sent.
#ifndef __FP_FAST_FMA
TEST(TrackingControllerEdges, NonFiniteMapGivesNotFinite) {
  ScriptRef r;
  r.huge_acc = Window{0.5, 2.0};
  check_safe(one_step(overflowing(zoh(app::ControllerType::PlainEps)), r, M{5, 0, 0, 5, 1.2}), Status::NotFinite,
             1.2);
}
#endif

// ---- midpoint fallbacks ---------------------------------------------------------------------

// Reference: the midpoint law differs from the sample-time law off the line (so the fallbacks
// below are observable).
TEST(TrackingControllerEdges, MidpointDiffersFromZohOffTheLine) {
  ScriptRef r;
  const Out m = one_step(midpoint(), r, kOff);
  const Out z = one_step(zoh(), r, kOff);
  CHECK_EQUAL(int(Status::Ok), int(m.status));
  CHECK_FALSE(same_command(m, z));
}

// The midpoint evaluation unusable (the reference fails at t + T/2, or the midpoint map is not
// finite): the sample-time command is kept, bit for bit the ZOH controller's.
TEST(TrackingControllerEdges, UnusableMidpointKeepsTheSampleTimeCommand) {
  ScriptRef r;
  r.fail = Window{kT + 0.004, kT + 0.006};
  check_same_command(one_step(midpoint(), r, kOff), one_step(zoh(), r, kOff));
  check_same_command(one_step(midpoint(app::ControllerType::PlainEps), r, kOff),
                     one_step(zoh(app::ControllerType::PlainEps), r, kOff));
  // Midpoint map overflow: a = (1e308, 1e308) at t + T/2 only, the interval end failing (no
  // correction to cancel it); phi = 1.2.
  ScriptRef h;
  h.huge_acc = Window{kT + 0.004, kT + 0.006};
  h.fail = Window{kT + 0.008, kT + 0.012};
  const M m{5.0 * kT - 0.3, 0.4, 0.0, 5.0, 1.2};
  const app::ControllerParams<double> pm = overflowing(midpoint(app::ControllerType::PlainEps));
  const app::ControllerParams<double> pz = overflowing(zoh(app::ControllerType::PlainEps));
  const Out om = one_step(pm, h, m);
  check_same_command(om, one_step(pz, h, m));
  CHECK_EQUAL(int(Status::Ok), int(om.status));
}

// The interval end t + T not usable for the interval-mean feed-forward (reference fails there,
// rests there (zero-error: no flat states), or has a NaN acceleration component there): the midpoint law without the
// correction. On the line the correction is exactly zero, so the command is bit for bit the
// clean reference's midpoint command (and not the sample-time one).
TEST(TrackingControllerEdges, UnusableIntervalEndDropsOnlyTheCorrection) {
  const Window end{kT + 0.008, kT + 0.012};
  const ScriptRef clean;
  for (app::ControllerType t : {app::ControllerType::ZeroErrorEps, app::ControllerType::PlainEps}) {
    const Out want = one_step(midpoint(t), clean, kOff);
    CHECK_FALSE(same_command(want, one_step(zoh(t), clean, kOff)));
    for (int k = 0; k < 4; ++k) {
      // Plain eps tracks x_r's own rates, which need no flat states: a reference resting at
      // t + T is a usable (if violent) interval end for it, so k = 1 is the zero-error case only.
      if (k == 1 && t == app::ControllerType::PlainEps) continue;
      ScriptRef r;
      if (k == 0) r.fail = end;
      if (k == 1) r.rest = end;
      if (k == 2) r.nan_ax = end;
      if (k == 3) r.nan_ay = end;
      check_same_command(want, one_step(midpoint(t), r, kOff));
    }
  }
}

// ---- actuator-compensated step --------------------------------------------------------------

// Compensated step on the lead-in where the reference is undefined now (t < 0) but defined at
// the design point t + d = +0.05 s: the diagnostics' x_r is the design point's, (0.25, 0).
TEST(TrackingControllerEdges, CompensatedDiagnosticsFromTheDesignPoint) {
  Ctl c;
  ScriptRef r;
  r.fail = Window{-1e9, 0.0};
  CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.1, 0.05, 0.1, 0.05))));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 1000000, 100000)));
  const Out o = step(c, 950000, M{-0.25, 0, 0, 5, 0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(-0.05, o.diag.t_s, 1e-15);
  DOUBLES_EQUAL(0.25, o.diag.x_r_m(0), 1e-12);
  DOUBLES_EQUAL(0.0, o.diag.x_r_m(1), 0.0);
  DOUBLES_EQUAL(0.5, o.diag.error_m, 1e-12);
}

// The first law evaluation fails (reference undefined at the first design point t + 0.05):
// the safe command with the tracker's Status, recorded for both channels (accel first with
// equal dead times; steering first, queued 3 periods, with the shorter steering dead time).
TEST(TrackingControllerEdges, CompensatedFirstLawFails) {
  ScriptRef r;
  r.fail = Window{kT + 0.045, kT + 0.055};
  {
    Ctl c;
    CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.05, 0.0, 0.05, 0.0))));
    CHECK(c.actuator_compensator().first_channel() == ActuatorChannel::Accel);
    CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
    check_safe(step(c, kT_us, M{5, 0, 0, 5, 0.1}), Status::OutOfRange, 0.1);
    const app::ActuatorCompensator<double>& k = c.actuator_compensator();
    CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Accel)));
    CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Steer)));
    DOUBLES_EQUAL(-2.0, k.to_send(ActuatorChannel::Accel, kT), 0.0);
    DOUBLES_EQUAL(0.0, k.to_send(ActuatorChannel::Steer, kT), 0.0);
  }
  {
    Ctl c;
    CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.02, 0.0, 0.05, 0.0))));
    CHECK(c.actuator_compensator().first_channel() == ActuatorChannel::Steer);
    CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
    check_safe(step(c, kT_us, M{5, 0, 0, 5, 0.1}), Status::OutOfRange, 0.1);
    const app::ActuatorCompensator<double>& k = c.actuator_compensator();
    CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Accel)));
    CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Steer)));
    DOUBLES_EQUAL(-2.0, k.to_send(ActuatorChannel::Accel, kT), 0.0);
  }
}

// The second law evaluation fails (accel first at t + 0.02 + 3 T = t + 0.05, steering at
// t + 0.055, the reference undefined only there): the first channel keeps its law command
// (vehicle 1 m behind on the line, no lag: a = k_p 1 m = 1 m/s^2, queued to t + 0.03), the
// steering gets the safe rate 0, and the command sent now is the safe one with OutOfRange.
TEST(TrackingControllerEdges, CompensatedSecondLawFails) {
  ScriptRef r;
  r.fail = Window{kT + 0.053, kT + 0.058};
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.055, 0.0, 0.02, 0.0))));
  CHECK(c.actuator_compensator().first_channel() == ActuatorChannel::Accel);
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  check_safe(step(c, kT_us, M{4, 0, 0, 5, 0.0}), Status::OutOfRange, 0.0);
  const app::ActuatorCompensator<double>& k = c.actuator_compensator();
  CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Accel)));
  CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Steer)));
  DOUBLES_EQUAL(0.0, k.to_send(ActuatorChannel::Accel, kT), 0.0);  // queued: not sent yet
  DOUBLES_EQUAL(1.0, k.to_send(ActuatorChannel::Accel, kT + 0.03), 1e-9);
  DOUBLES_EQUAL(0.0, k.to_send(ActuatorChannel::Steer, kT), 0.0);
}

// Dead times 0.055 s (steering) and 0.02 s (accel, queued 3 periods): both law evaluations run
// (design points t + 0.05 and t + 0.055); 1 m behind on the line without lags the accel law is
// k_p 1 m = 1 m/s^2, queued to t + 0.03, so nothing is sent now (0: no command before it) and
// the steering law is 0; Ok.
TEST(TrackingControllerEdges, CompensatedDistinctDeadTimesRunBothLaws) {
  ScriptRef r;
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, compensated(0.055, 0.0, 0.02, 0.0))));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  const Out o = step(c, kT_us, M{4, 0, 0, 5, 0.0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 1e-12);
  const app::ActuatorCompensator<double>& k = c.actuator_compensator();
  CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Accel)));
  CHECK_EQUAL(1u, unsigned(k.history_size(ActuatorChannel::Steer)));
  DOUBLES_EQUAL(1.0, k.to_send(ActuatorChannel::Accel, kT + 0.03), 1e-9);
  DOUBLES_EQUAL(0.0, k.to_send(ActuatorChannel::Steer, kT), 1e-12);
}

// Compensated, the tracker fine but the map not finite: the reason is the map's, NotFinite
// (not where multiply-adds are fused: see NonFiniteMapGivesNotFinite).
#ifndef __FP_FAST_FMA
TEST(TrackingControllerEdges, CompensatedNonFiniteMapGivesNotFinite) {
  ScriptRef r;
  r.huge_acc = Window{0.5, 2.0};
  Ctl c;
  CHECK_EQUAL(int(Status::Ok), int(configure(c, overflowing(compensated(0, 0, 0, 0, app::ControllerType::PlainEps)))));
  CHECK_EQUAL(int(Status::Ok), int(start(c, r, 0)));
  check_safe(step(c, kT_us, M{5, 0, 0, 5, 1.2}), Status::NotFinite, 1.2);
  CHECK_EQUAL(1u, unsigned(c.actuator_compensator().history_size(ActuatorChannel::Accel)));
  CHECK_EQUAL(1u, unsigned(c.actuator_compensator().history_size(ActuatorChannel::Steer)));
}
#endif

// Compensated statuses: low speed gives SpeedTooLowForSteering, heading 2 rad off gives
// OutsideProvenRegion (both with the command sent, not the safe one).
TEST(TrackingControllerEdges, CompensatedDegradedStatuses) {
  ScriptRef r;
  Out o = one_step(compensated(0.02, 0.0, 0.02, 0.0), r, M{5, 0, 0, 0.05, 0});
  CHECK_EQUAL(int(Status::SpeedTooLowForSteering), int(o.status));
  CHECK_FALSE(o.diag.steering_mapped);
  CHECK(o.diag.in_proven_region);
  DOUBLES_EQUAL(4.0, o.cmd.accel_m_s2, 0.0);
  o = one_step(compensated(0.02, 0.0, 0.02, 0.0), r, M{5, 0, 2.0, 3.0, 0});
  CHECK_EQUAL(int(Status::OutsideProvenRegion), int(o.status));
  CHECK_FALSE(o.diag.in_proven_region);
}
