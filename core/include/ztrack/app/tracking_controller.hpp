// The product controller, the one the ECU runs every period (and the simulator runs
// in-process): the zero-error eps-tracker (thm:eps-path-tracking) with the bicycle
// mapping (eq:bicycle-angular-accel); measurement in, saturated actuator command out,
// never NaN.
//
// Configured once (variant, discretisation, gains, period, vehicle limits), started on a
// reference (a CcTrajectory, or any Reference) at t0_us; then step(t_us, measurement)
// every period_us. Time enters as integer microseconds; inside, t_s = m::seconds_from_us(t_us - t0_us)
// (exact for Fixed).
//
// Variant (ControllerParams::controller): ZeroErrorEps, the product, tracks the
// eps-trajectory q_eps_r (eq:eps-trajectory), so the rear axle converges to x_r itself;
// PlainEps, its documented variant, puts the eps-point on x_r (lem:converge_unicycle),
// so the error tends to eps. Any other ControllerType is refused (the geometric
// baselines are eval::PurePursuitController and eval::StanleyController).
//
// The tracker's unicycle inputs (a, alpha) (eq:a_bar_control_input) are mapped to
// (a, xi) (eq:bicycle-angular-accel). With Discretisation::Midpoint the law is evaluated
// once at (t_k, x_k), the bicycle state is predicted to t_k + T/2 under that command
// (RK4), and the law is evaluated again there, with its feed-forward replaced by the mean
// over [t_k, t_k + T] of the tracked point's acceleration, (qd(t_k + T) - qd(t_k)) / T
// (exact also across the jerk jumps at the CC path's joints; Simpson's rule on smooth
// intervals where the difference quotient would only add rounding noise); that command
// is held (docs/discretisation.md: error O(T^2) instead of O(T) on smooth references,
// and no O(T) kick at the joints).
//
// Stopping on the goal: on a reference that ends at rest on its final point (a profiled
// CcTrajectory with stop_at_end: ReferenceDerivatives::at_goal once t >= its duration),
// the first step at which the vehicle is also slower than kGoalStopSpeed_m_s latches
// goal_reached: from then on every step commands the standstill (steering held, steering
// rate 0, braking at brake_accel, ControllerOutput::standstill set), so the vehicle stays
// where it stopped and never creeps toward a residual error; diag.goal_reached reports it.
//
// Actuator dynamics (ControllerParams::compensate_actuators, docs/actuator-dynamics.md): the
// law above is evaluated a dead time ahead, on the state predicted with the commands already
// sent, and its input is passed through the inverse of the actuator lag
// (app/actuator_compensation.hpp); without an actuator model the step is the one above.
//
// Saturation and the safe command: app/command_saturation.hpp. Bad input (non-finite
// measurement, step before start or unconfigured) gives the safe command: zero steering
// rate, braking deceleration, steering angle held, and a Status. So does an arithmetic error
// of the Scalar during the step (m::arith_status: a Fixed overflow, division by zero or domain
// error; NotFinite or InvalidArgument), never a silently saturated command.
//
// The member functions are defined out of the class, so a translation unit that sees an
// `extern template` declaration of an instantiation (core/instances/) compiles none of
// them: the host build instantiates the controller once per scalar.
#pragma once

#include <cstdint>

#include "ztrack/app/actuator_compensation.hpp"

// ZTRACK_ACTUATOR_COMPENSATION (default 1): 0 builds the controller without the actuator
// compensation's code (configure() then refuses compensate_actuators with InvalidArgument).
// The Cortex-M4F paper image and the Cortex-M3 loop are built so: with it they exceed their
// 64 KiB flash budgets (73,712 B measured for ztrack-fw-paper; docs/actuator-dynamics.md).
#ifndef ZTRACK_ACTUATOR_COMPENSATION
#define ZTRACK_ACTUATOR_COMPENSATION 1  // NOLINT(cppcoreguidelines-macro-usage): a build switch set with -D
#endif
#include "ztrack/app/command_saturation.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/eps_point.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/control/tracker_output.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/reference/reference_cache.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace app {

/// Below this speed (m/s) on a reference resting on its goal the controller holds standstill.
constexpr double kGoalStopSpeed_m_s = 0.05;

/// The zero-error eps tracking controller (plain eps as variant) over one reference, allocation-free.
template <class S, class Ref>
class TrackingController {
 public:
  /// Validates and stores the parameters; InvalidArgument (controller unconfigured) if any
  /// is out of range or p.controller is not ZeroErrorEps / PlainEps.
  Status configure(const ControllerParams<S>& p);

  /// Binds the reference (kept by pointer, must outlive the controller) and the start time t0_us
  /// (the reference's t = 0); steps are accepted from t0_us - lead_in_us on, the reference's
  /// lead-in (a CcTrajectory's line before its start): a controller compensating dead times
  /// engages that early so its commands are in the actuators' pipeline when the path begins.
  /// InvalidArgument if lead_in_us is negative or above 10 s, NotReady if unconfigured.
  Status start(const Ref& ref, std::int64_t t0_us, std::int64_t lead_in_us = 0);

  /// Task period T in microseconds (the controller is scheduled every period_us).
  std::int64_t period_us() const { return p_.period_us; }
  /// True after a successful configure().
  bool configured() const { return configured_; }
  /// True once the vehicle stopped on the goal of a profiled reference (standstill held).
  bool goal_reached() const { return goal_reached_; }
  /// The parameters in use.
  const ControllerParams<S>& params() const { return p_; }

  /// One control step at time t_us for measurement `meas`: the saturated command to hold
  /// over [t_us, t_us + T) (thm:eps-path-tracking, eq:bicycle-angular-accel). Cost: one
  /// tracker evaluation (two with Midpoint, plus one RK4 step and one reference evaluation);
  /// with an actuator model, that law once or twice (once if the dead times differ by whole
  /// periods, within 1e-3 T) plus
  /// the prediction over the longer dead time (about d / T RK4 steps of the 7-state model).
  ControllerOutput<S> step(std::int64_t t_us, const Measurement<S>& meas);

  /// The actuator compensator (its model, history and estimates), for diagnostics and tests.
  const ActuatorCompensator<S>& actuator_compensator() const { return comp_; }

 private:
  /// The lag-free law at (t_s, x): the tracker's output `to` mapped to the bicycle in `bc`,
  /// re-evaluated at the midpoint with Discretisation::Midpoint; false if the tracker or the
  /// mapping is not usable (to and bc then hold the failing evaluation).
  bool law_command(S t_s, const control::VehicleState<S>& x, control::TrackerOutput<S>& to,
                   control::BicycleCommand<S>& bc) const;

  /// The step with actuator compensation (docs/actuator-dynamics.md): prediction over each
  /// channel's dead time, the law there, lag inversion; the commands are recorded.
  ControllerOutput<S>& compensated_step(S t_s, const control::VehicleState<S>& x, const Measurement<S>& meas,
                                        ControllerOutput<S>& out);

  /// The configured eps tracker's unicycle inputs at (t_s, x) (eq:a_bar_control_input).
  control::TrackerOutput<S> track(S t_s, const control::VehicleState<S>& x) const;

  /// Bicycle state advanced by h under held (a, xi): one RK4 step of
  /// eq:ackermann_dynamic_state_equations, steering angle kept within its limit.
  control::VehicleState<S> predict(const control::VehicleState<S>& x0, S a, S xi, S h) const;

  /// Velocity and acceleration of the point the eps-point tracks at t_s: q_eps_r
  /// (eq:reference_trajectory) for the zero-error tracker, x_r for plain eps-tracking.
  bool tracked_point_rates(S t_s, Vec2<S>& qd, Vec2<S>& qdd) const;

  /// du = mean - qdd(t + T/2), the mean of the tracked point's acceleration over the hold
  /// interval [t, t+T] minus its midpoint value (docs/discretisation.md).
  bool interval_mean_correction(S t_s, const control::TrackerOutput<S>& to,
                                const control::TrackerOutput<S>& tm, Vec2<S>& du) const;

  /// The safe command with status `why` (app/command_saturation.hpp).
  ControllerOutput<S>& safe(ControllerOutput<S>& out, const Measurement<S>& meas, Status why) {
    return safe_command<S>(p_.vehicle, meas, last_steer_rad_, why, out);
  }

  /// True for the statuses under which the tracker's command is usable (possibly degraded).
  static bool usable(Status s) {
    return s == Status::Ok || s == Status::SpeedTooLowForSteering || s == Status::OutsideProvenRegion;
  }

  ControllerParams<S> p_{};
  control::BicycleParams<S> bicycle_{};
  control::ZeroErrorTracker<S> zero_error_{};
  control::PlainEpsTracker<S> plain_{};
  const Ref* ref_{nullptr};
  /// x_r at the interval end t + T, kept by the midpoint step for the next step's law (mutable:
  /// a cache, the answers are the reference's).
  mutable reference::ReferenceCache<S, Ref> ref_cache_{};
  std::int64_t t0_us_{0};
  std::int64_t lead_in_us_{0};  ///< steps accepted from t0_us_ - lead_in_us_ on (t_s < 0 there)
  S period_s_{c<S>(0.01)};
  ActuatorCompensator<S> comp_{};
  S last_steer_rad_{};
  bool configured_{false};
  bool goal_reached_{false};
};

template <class S, class Ref>
Status TrackingController<S, Ref>::configure(const ControllerParams<S>& p) {
  configured_ = false;
  ref_ = nullptr;
  control::BicycleParams<S> bp;
  S period_s{};
  if (configure_common<S>(p, bp, period_s) != Status::Ok) return Status::InvalidArgument;
  control::EpsTrackerParams<S> ep{};
  ep.eps_m = p.eps.eps_m;
  ep.k_p = p.eps.k_p;
  ep.k_d = p.eps.k_d;
  ep.v_min_ref_m_s = p.eps.v_min_ref_m_s;
  Status st = Status::InvalidArgument;
  if (p.controller == ControllerType::ZeroErrorEps) st = zero_error_.configure(ep);
  if (p.controller == ControllerType::PlainEps) st = plain_.configure(ep);
  if (st != Status::Ok) return Status::InvalidArgument;
#if ZTRACK_ACTUATOR_COMPENSATION
  if (p.compensate_actuators && comp_.configure(p.actuator, p.vehicle, period_s) != Status::Ok) {
    return Status::InvalidArgument;
  }
#else
  if (p.compensate_actuators) return Status::InvalidArgument;
#endif
  p_ = p;
  bicycle_ = bp;
  period_s_ = period_s;
  configured_ = true;
  return Status::Ok;
}

template <class S, class Ref>
Status TrackingController<S, Ref>::start(const Ref& ref, std::int64_t t0_us, std::int64_t lead_in_us) {
  if (!configured_) return Status::NotReady;
  if (lead_in_us < 0 || lead_in_us > 10000000) return Status::InvalidArgument;
  lead_in_us_ = lead_in_us;
  ref_ = &ref;
  ref_cache_.reset(&ref);
  t0_us_ = t0_us;
  last_steer_rad_ = S(0);
  goal_reached_ = false;
  comp_.reset();
  return Status::Ok;
}

template <class S, class Ref>
control::TrackerOutput<S> TrackingController<S, Ref>::track(S t_s, const control::VehicleState<S>& x) const {
  return p_.controller == ControllerType::ZeroErrorEps ? zero_error_.step(ref_cache_, t_s, x)
                                                       : plain_.step(ref_cache_, t_s, x);
}

template <class S, class Ref>
control::VehicleState<S> TrackingController<S, Ref>::predict(const control::VehicleState<S>& x0, S a, S xi,
                                                             S h) const {
  const S L = p_.vehicle.wheelbase_m;
  model::BicycleStateVec<S> x;
  x << x0.x_m, x0.y_m, x0.psi_rad, x0.v_m_s, x0.phi_rad;
  const model::BicycleModel<S> f{L, a, xi};
  const model::BicycleStateVec<S> y = model::rk4_step<S, 5>(f, x, h);
  const S phi = m::clamp(y(model::BicycleIndex::phi_rad), -p_.vehicle.max_steer_rad, p_.vehicle.max_steer_rad);
  return control::bicycle_vehicle_state<S>(y(model::BicycleIndex::x_m), y(model::BicycleIndex::y_m),
                                           y(model::BicycleIndex::psi_rad), y(model::BicycleIndex::v_m_s), phi,
                                           L);
}

template <class S, class Ref>
bool TrackingController<S, Ref>::tracked_point_rates(S t_s, Vec2<S>& qd, Vec2<S>& qdd) const {
  ReferenceDerivatives<S> d;
  if (ref_cache_.evaluate_and_keep(t_s, d) != Status::Ok) return false;
  if (p_.controller == ControllerType::PlainEps) {
    qd = d.v_m_s;
    qdd = d.a_m_s2;
    return true;
  }
  control::FlatStates<S> f;
  if (control::flat_states<S>(d, p_.eps.v_min_ref_m_s, f) != Status::Ok) return false;
  control::EpsTrajectoryPoint<S> e;
  if (control::eps_trajectory<S>(d.p_m, f, p_.eps.eps_m, e) != Status::Ok) return false;
  qd = e.qd_m_s;
  qdd = e.qdd_m_s2;
  return true;
}

// The mean is (qd(t+T) - qd(t)) / T, exact across the jerk jumps at the path's joints;
// where that difference is within rounding noise of Simpson's
// (qdd(t) + 4 qdd(t+T/2) + qdd(t+T)) / 6 (a smooth interval; in float the difference
// quotient loses digits as T shrinks), Simpson's. The rates at t and t + T/2 are the
// trackers' own targets (to at t_s, tm at t_s + T/2, both Ok); only t + T is evaluated here.
template <class S, class Ref>
bool TrackingController<S, Ref>::interval_mean_correction(S t_s, const control::TrackerOutput<S>& to,
                                                          const control::TrackerOutput<S>& tm,
                                                          Vec2<S>& du) const {
  Vec2<S> qd1, qdd1;
  // t + T: when it rounds to the next step's t_s (most steps), that step's law reuses this
  // evaluation of x_r (ref_cache_).
  if (!tracked_point_rates(t_s + period_s_, qd1, qdd1)) return false;
  const Vec2<S>& qd0 = to.qd_eps_r_m_s;
  const Vec2<S>& qdd0 = to.qdd_eps_r_m_s2;
  const Vec2<S>& qddm = tm.qdd_eps_r_m_s2;
  const Vec2<S> mean_fd = (qd1 - qd0) / period_s_;
  const Vec2<S> mean_simpson = (qdd0 + c<S>(4) * qddm + qdd1) / c<S>(6);
  const S noise = c<S>(64) * m::epsilon<S>() * (qd0.norm() + qd1.norm()) / period_s_;
  const Vec2<S> mean = (mean_fd - mean_simpson).norm() > noise ? mean_fd : mean_simpson;
  du = mean - qddm;
  return m::isfinite(du(0)) && m::isfinite(du(1));
}

template <class S, class Ref>
bool TrackingController<S, Ref>::law_command(S t_s, const control::VehicleState<S>& x, control::TrackerOutput<S>& to,
                                             control::BicycleCommand<S>& bc) const {
  // Tracker (thm:eps-path-tracking or lem:converge_unicycle), bicycle mapping (eq:bicycle-angular-accel).
  to = track(t_s, x);
  bc = control::map_to_bicycle<S>(to, x, bicycle_);
  if (to.status != Status::Ok || !usable(bc.status)) return false;
  if (p_.discretisation == Discretisation::Midpoint) {
    // Midpoint re-evaluation with the interval-mean feed-forward (docs/discretisation.md).
    const S h = c<S>(0.5) * period_s_;
    const S xi0 = m::clamp(bc.xi_rad_s, -p_.vehicle.max_steer_rate_rad_s, p_.vehicle.max_steer_rate_rad_s);
    const S a0 = m::clamp(bc.a_m_s2, -p_.vehicle.max_accel_m_s2, p_.vehicle.max_accel_m_s2);
    const control::VehicleState<S> xm = predict(x, a0, xi0, h);
    control::TrackerOutput<S> tm = track(t_s + h, xm);
    // Feed-forward: the exact mean of the tracked point's acceleration over the hold
    // interval replaces its midpoint value (they differ where x_r's jerk jumps).
    Vec2<S> du = Vec2<S>::Zero();
    if (tm.status == Status::Ok && interval_mean_correction(t_s, to, tm, du)) {
      if (tm.direction < 0) {
        // Reverse: the correction of the mirrored vehicle (heading + pi), a' = -a.
        const Vec2<S> da = control::r_eps_inv<S>(xm.psi_rad + m::pi<S>(), p_.eps.eps_m) * du;
        tm.a_m_s2 -= da(0);
        tm.alpha_rad_s2 += da(1);
      } else {
        const Vec2<S> da = control::r_eps_inv<S>(xm.psi_rad, p_.eps.eps_m) * du;
        tm.a_m_s2 += da(0);
        tm.alpha_rad_s2 += da(1);
      }
    }
    const control::BicycleCommand<S> bm = control::map_to_bicycle<S>(tm, xm, bicycle_);
    // Keep the sample-time command if the midpoint evaluation is not usable.
    if (tm.status == Status::Ok && usable(bm.status) && m::isfinite(bm.a_m_s2) && m::isfinite(bm.xi_rad_s)) {
      bc = bm;
    }
  }
  return true;
}

template <class S, class Ref>
ControllerOutput<S>& TrackingController<S, Ref>::compensated_step(S t_s, const control::VehicleState<S>& x,
                                                                  const Measurement<S>& meas,
                                                                  ControllerOutput<S>& out) {
  // Step 1: the actuators' states now, from the commands sent.
  comp_.update_estimate(t_s);
  const ActuatedStateVec<S> z0 = comp_.state_now(x.x_m, x.y_m, x.psi_rad, x.v_m_s, x.phi_rad);
  // Step 2: the channel with the shorter dead time first (its command is queued k periods),
  // each on the state predicted to its design point with the commands already computed.
  const ActuatorChannel ch1 = comp_.first_channel();
  const ActuatorChannel ch2 = comp_.second_channel();
  const S t1 = comp_.design_time_s(ch1, t_s);
  const S t2 = comp_.design_time_s(ch2, t_s);
  const S L = p_.vehicle.wheelbase_m;
  const auto input_of = [](ActuatorChannel ch, const control::BicycleCommand<S>& b) {
    return ch == ActuatorChannel::Steer ? b.xi_rad_s : b.a_m_s2;
  };
  const ActuatedStateVec<S> z1 = comp_.predict(z0, t_s, t1);
  control::TrackerOutput<S> to1;
  control::BicycleCommand<S> bc1;
  bool ok = law_command(t1, control::bicycle_vehicle_state<S>(z1[0], z1[1], z1[2], z1[3], z1[4], L), to1, bc1) &&
            m::isfinite(bc1.a_m_s2) && m::isfinite(bc1.xi_rad_s);
  bool first_ok = ok;
  control::TrackerOutput<S> to2 = to1;
  control::BicycleCommand<S> bc2 = bc1;
  ActuatedStateVec<S> z2 = z1;
  S c1 = S(0), c2 = S(0);
  if (ok) {
    // Step 3: lag inversion of the first channel; recorded before the second prediction needs it.
    c1 = comp_.command_for(ch1, input_of(ch1, bc1), z1);
    comp_.record(ch1, t_s, c1);
    // A second design point within the time tolerance of the first (dead times that differ by
    // whole periods, as Autoware's values) is the same point: the first law evaluation serves.
    if (t2 > t1 + c<S>(1e-3) * period_s_) {
      z2 = comp_.predict(z1, t1, t2);
      ok = law_command(t2, control::bicycle_vehicle_state<S>(z2[0], z2[1], z2[2], z2[3], z2[4], L), to2, bc2) &&
           m::isfinite(bc2.a_m_s2) && m::isfinite(bc2.xi_rad_s);
    }
    if (ok) {
      c2 = comp_.command_for(ch2, input_of(ch2, bc2), z2);
      comp_.record(ch2, t_s, c2);
    }
  }
  const bool steer_second = ch2 == ActuatorChannel::Steer;
  const control::TrackerOutput<S>& ts = steer_second ? to2 : to1;
  const control::BicycleCommand<S>& bs = steer_second ? bc2 : bc1;
  const ActuatedStateVec<S>& zs = steer_second ? z2 : z1;
  // Diagnostics: the reference now; the eps-points at the steering design point.
  ReferenceDerivatives<S> d;
  out.diag.x_r_m = ref_->evaluate(t_s, d) == Status::Ok ? d.p_m : ts.x_r_m;
  out.diag.q_eps_m = ts.q_eps_m;
  out.diag.q_eps_r_m = ts.q_eps_r_m;
  out.diag.in_proven_region = ts.in_proven_region;
  out.diag.error_m = (Vec2<S>(x.x_m, x.y_m) - out.diag.x_r_m).norm();
  const S xi_c = comp_.to_send(ActuatorChannel::Steer, t_s);
  const S a_c = comp_.to_send(ActuatorChannel::Accel, t_s);
  if (!ok || !(m::isfinite(xi_c) && m::isfinite(a_c))) {
    // The evaluation that failed (the second if the first was usable) gives the reason;
    // the safe command is sent now and recorded for the channels not recorded yet.
    const control::TrackerOutput<S>& tf = first_ok ? to2 : to1;
    const control::BicycleCommand<S>& bf = first_ok ? bc2 : bc1;
    const Status why = tf.status != Status::Ok ? tf.status : (usable(bf.status) ? Status::NotFinite : bf.status);
    safe(out, meas, why);
    if (!first_ok) comp_.record(ch1, t_s, ch1 == ActuatorChannel::Steer ? out.cmd.steer_rate_rad_s : out.cmd.accel_m_s2);
    comp_.record(ch2, t_s, ch2 == ActuatorChannel::Steer ? out.cmd.steer_rate_rad_s : out.cmd.accel_m_s2);
    return out;
  }
  out.diag.steering_mapped = bs.steering_mapped;
  out.diag.steer_saturated = bs.saturated;
  out.diag.accel_saturated = m::abs(a_c) >= p_.vehicle.max_accel_m_s2;
  out.cmd.steer_rate_rad_s = xi_c;
  out.cmd.accel_m_s2 = a_c;
  // The servo's angle setpoint at the end of this period (phi + tau xi at the design point).
  const S phi_c = zs[4] + p_.actuator.tau_steer_s * zs[5];
  out.cmd.steer_rad = m::clamp(phi_c + xi_c * period_s_, -p_.vehicle.max_steer_rad, p_.vehicle.max_steer_rad);
  const Status arith = m::arith_status<S>();
  if (arith != Status::Ok) return safe(out, meas, arith);
  out.cmd.gear = ts.direction;
  gear_interlock<S>(x.v_m_s, out.cmd.gear, out.cmd.accel_m_s2);
  out.status = !ts.in_proven_region ? Status::OutsideProvenRegion : bs.status;
  last_steer_rad_ = out.cmd.steer_rad;
  return out;
}

template <class S, class Ref>
ControllerOutput<S> TrackingController<S, Ref>::step(std::int64_t t_us, const Measurement<S>& meas) {
  ControllerOutput<S> out;
  // The step's fixed-point arithmetic errors (overflow, division by zero, domain) are counted
  // from here and checked before the command leaves (always Ok for float and double).
  m::clear_arith_status<S>();
  S t_s{};
  control::VehicleState<S> x{};
  const Status in =
      begin_step<S>(configured_ && ref_ != nullptr, t_us, t0_us_ - lead_in_us_, meas, p_.vehicle, t_s, x);
  if (in != Status::Ok) return safe(out, meas, in);
  if (lead_in_us_ != 0) t_s = m::seconds_from_us<S>(t_us - t0_us_);  // negative on the lead-in
  out.diag.t_s = t_s;
  if (!goal_reached_) {
    ReferenceDerivatives<S> d;
    const bool ref_ok = ref_->evaluate(t_s, d) == Status::Ok;
    const bool slow = m::abs(meas.v_m_s) < static_cast<S>(kGoalStopSpeed_m_s);
    goal_reached_ = ref_ok && d.at_goal && slow;
    if (ref_ok && d.at_cusp && slow) {
      // Standstill on a cusp for its dwell (docs/reverse-and-cusps.md): steering held, braking
      // to rest, then holding in the next direction's gear (the vehicle engages it at rest).
      standstill_command<S>(p_.vehicle, meas, last_steer_rad_, d.direction, Status::Ok, out);
      out.diag.in_proven_region = true;
      out.diag.x_r_m = d.p_m;
      out.diag.error_m = (Vec2<S>(x.x_m, x.y_m) - d.p_m).norm();
      return out;
    }
  }
  if (goal_reached_) {
    // Standstill on the goal: held brake and steering in the last direction's gear, Ok (the
    // run's intended end).
    ReferenceDerivatives<S> d;
    ref_->evaluate(t_s, d);
    standstill_command<S>(p_.vehicle, meas, last_steer_rad_, d.direction, Status::Ok, out);
    out.diag.goal_reached = true;
    out.diag.in_proven_region = true;
    out.diag.x_r_m = d.p_m;
    out.diag.error_m = (Vec2<S>(x.x_m, x.y_m) - d.p_m).norm();
    return out;
  }
#if ZTRACK_ACTUATOR_COMPENSATION
  if (p_.compensate_actuators) return compensated_step(t_s, x, meas, out);
#endif
  // Tracker (thm:eps-path-tracking or lem:converge_unicycle), bicycle mapping (eq:bicycle-angular-accel).
  control::TrackerOutput<S> to;
  control::BicycleCommand<S> bc;
  const bool ok = law_command(t_s, x, to, bc);
  out.diag.x_r_m = to.x_r_m;
  out.diag.q_eps_m = to.q_eps_m;
  out.diag.q_eps_r_m = to.q_eps_r_m;
  out.diag.in_proven_region = to.in_proven_region;
  out.diag.error_m = (Vec2<S>(x.x_m, x.y_m) - to.x_r_m).norm();
  if (!ok) return safe(out, meas, to.status != Status::Ok ? to.status : bc.status);
  if (!(m::isfinite(bc.a_m_s2) && m::isfinite(bc.xi_rad_s))) return safe(out, meas, Status::NotFinite);
  out.diag.steering_mapped = bc.steering_mapped;
  out.diag.steer_saturated = bc.saturated;
  saturate_command<S>(p_.vehicle, period_s_, x.phi_rad, bc.xi_rad_s, bc.a_m_s2, out);
  // An arithmetic error anywhere in the step (a saturated Fixed value, even one that a clamp
  // brought back into range) makes the command untrustworthy: safe command with that Status.
  const Status arith = m::arith_status<S>();
  if (arith != Status::Ok) return safe(out, meas, arith);
  out.cmd.gear = to.direction;
  // Never a gear against the motion: a vehicle still rolling the other way only brakes.
  gear_interlock<S>(x.v_m_s, out.cmd.gear, out.cmd.accel_m_s2);
  out.status = !to.in_proven_region ? Status::OutsideProvenRegion : bc.status;
  last_steer_rad_ = out.cmd.steer_rad;
  return out;
}

}  // namespace app
}  // namespace ztrack
