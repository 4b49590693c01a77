// The application step the ECU runs every period (and the simulator runs in-process):
// measurement in, saturated actuator command out, never NaN.
//
// Configured once (controller, gains, period, vehicle limits), started on a reference
// (a CcTrajectory, or any Reference) at t0_us; then step(t_us, measurement) every
// period_us. Time enters as integer microseconds; inside, t_s = (t_us - t0_us) 1e-6.
//
// Eps controllers (ZeroErrorEps, PlainEps): the tracker's unicycle inputs (a, alpha)
// (eq:a_bar_control_input) are mapped to (a, xi) (eq:bicycle-angular-accel). With
// Discretisation::Midpoint the law is evaluated once at (t_k, x_k), the bicycle state is
// predicted to t_k + T/2 under that command (RK4), and the law is evaluated again there,
// with its feed-forward replaced by the mean over [t_k, t_k + T] of the tracked point's
// acceleration, (qd(t_k + T) - qd(t_k)) / T (exact also across the jerk jumps at the CC
// path's joints; Simpson's rule on smooth intervals where the difference quotient would
// only add rounding noise); that command is held (docs/discretisation.md: error O(T^2)
// instead of O(T) on smooth references, and no O(T) kick at the joints).
// Geometric controllers (PurePursuit, Stanley): steering angle from the path geometry,
// servoed by a rate-limited steering rate; speed by a = a_r + k_v (v_r + k_s e_along - v).
//
// Saturation: |xi| <= max_steer_rate, |phi + xi T| <= max_steer, |a| <= max_accel.
// Bad input (non-finite measurement, step before start or unconfigured) gives the safe
// command: zero steering rate, braking deceleration, steering angle held, and a Status.
#pragma once

#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/eps_point.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/stanley.hpp"
#include "ztrack/control/tracker_output.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/reference/reference_cache.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace app {

/// The application step: one controller over one reference, allocation-free.
template <class S, class Ref>
class ControlApp {
 public:
  /// Validates and stores the parameters; InvalidArgument (app unconfigured) if any is out of range.
  Status configure(const ControlAppParams<S>& p) {
    configured_ = false;
    ref_ = nullptr;
    const VehicleLimits<S>& v = p.vehicle;
    // Wheelbase and steering limits are checked by control::validate(BicycleParams) below.
    const bool finite = m::isfinite(v.max_accel_m_s2) && m::isfinite(v.brake_accel_m_s2) &&
                        m::isfinite(p.speed.k_v_per_s) && m::isfinite(p.speed.k_s_per_s);
    if (!finite || p.period_us <= 0 || p.period_us > 1000000 || !(v.max_accel_m_s2 > S(0)) ||
        !(v.brake_accel_m_s2 > S(0)) || p.speed.k_v_per_s < S(0) || p.speed.k_s_per_s < S(0)) {
      return Status::InvalidArgument;
    }
    control::EpsTrackerParams<S> ep;
    ep.eps_m = p.eps.eps_m;
    ep.k_p = p.eps.k_p;
    ep.k_d = p.eps.k_d;
    ep.v_min_ref_m_s = p.eps.v_min_ref_m_s;
    control::BicycleParams<S> bp;
    bp.wheelbase_m = v.wheelbase_m;
    bp.v_min_steer_m_s = v.v_min_steer_m_s;
    bp.max_steer_rad = v.max_steer_rad;
    bp.max_steer_rate_rad_s = v.max_steer_rate_rad_s;
    if (control::validate<S>(bp) != Status::Ok) return Status::InvalidArgument;
    Status st = Status::Ok;
    switch (p.controller) {
      case ControllerType::ZeroErrorEps: st = zero_error_.configure(ep); break;
      case ControllerType::PlainEps: st = plain_.configure(ep); break;
      case ControllerType::PurePursuit:
        st = pure_pursuit_.configure(p.pure_pursuit, v.wheelbase_m, v.max_steer_rad);
        break;
      case ControllerType::Stanley:
        st = stanley_.configure(p.stanley, v.wheelbase_m, v.max_steer_rad);
        break;
      default: st = Status::InvalidArgument; break;
    }
    if (st != Status::Ok) return Status::InvalidArgument;
    p_ = p;
    bicycle_ = bp;
    period_s_ = static_cast<S>(p.period_us) * c<S>(1e-6);
    configured_ = true;
    return Status::Ok;
  }

  /// Binds the reference (kept by pointer, must outlive the app) and the start time t0_us.
  Status start(const Ref& ref, std::int64_t t0_us) {
    if (!configured_) return Status::NotReady;
    ref_ = &ref;
    ref_cache_.reset(&ref);
    t0_us_ = t0_us;
    hint_valid_ = false;
    last_steer_rad_ = S(0);
    return Status::Ok;
  }

  /// Task period T in microseconds (the app is scheduled every period_us).
  std::int64_t period_us() const { return p_.period_us; }
  /// True after a successful configure().
  bool configured() const { return configured_; }
  /// The parameters in use.
  const ControlAppParams<S>& params() const { return p_; }

  /// One control step at time t_us for measurement `meas`: the saturated command to hold
  /// over [t_us, t_us + T) (thm:eps-path-tracking for the eps controllers, eq:bicycle-angular-accel).
  AppOutput<S> step(std::int64_t t_us, const Measurement<S>& meas) {
    AppOutput<S> out;
    if (!configured_ || ref_ == nullptr) return safe(out, meas, Status::NotReady);
    if (!(m::isfinite(meas.x_m) && m::isfinite(meas.y_m) && m::isfinite(meas.psi_rad) &&
          m::isfinite(meas.v_m_s) && m::isfinite(meas.steer_rad))) {
      return safe(out, meas, Status::NotFinite);
    }
    if (t_us < t0_us_) return safe(out, meas, Status::OutOfRange);
    const S t_s = static_cast<S>(t_us - t0_us_) * c<S>(1e-6);
    out.diag.t_s = t_s;
    const S phi = m::clamp(meas.steer_rad, -p_.vehicle.max_steer_rad, p_.vehicle.max_steer_rad);
    const control::VehicleState<S> x = control::bicycle_vehicle_state<S>(
        meas.x_m, meas.y_m, meas.psi_rad, meas.v_m_s, phi, p_.vehicle.wheelbase_m);
    switch (p_.controller) {
      case ControllerType::ZeroErrorEps:
      case ControllerType::PlainEps: return step_eps(t_s, x, out, meas);
      case ControllerType::PurePursuit:
      case ControllerType::Stanley: return step_geometric(t_s, x, out, meas);
    }
    return safe(out, meas, Status::InvalidArgument);
  }

 private:
  /// The safe command: hold the steering angle, zero steering rate, brake. p_ always holds
  /// valid limits: the last configured ones, or the VehicleLimits defaults before any.
  AppOutput<S>& safe(AppOutput<S>& out, const Measurement<S>& meas, Status why) {
    const S lim = p_.vehicle.max_steer_rad;
    const S held = m::isfinite(meas.steer_rad) ? meas.steer_rad : last_steer_rad_;
    out.cmd.steer_rad = m::clamp(m::isfinite(held) ? held : S(0), -lim, lim);
    out.cmd.steer_rate_rad_s = S(0);
    out.cmd.accel_m_s2 = -p_.vehicle.brake_accel_m_s2;
    out.status = why;
    last_steer_rad_ = out.cmd.steer_rad;
    return out;
  }

  /// Saturates steering rate (rate and end-of-period angle limits) and acceleration.
  void saturate(S phi, S xi, S a, AppOutput<S>& out) {
    const VehicleLimits<S>& v = p_.vehicle;
    const S T = period_s_;
    S rate = m::clamp(xi, -v.max_steer_rate_rad_s, v.max_steer_rate_rad_s);
    // Do not drive the angle past its limit within the period.
    const S hi = (v.max_steer_rad - phi) / T;
    const S lo = (-v.max_steer_rad - phi) / T;
    rate = m::clamp(rate, m::min(lo, S(0)), m::max(hi, S(0)));
    out.diag.steer_saturated = out.diag.steer_saturated || !(rate == xi);
    const S acc = m::clamp(a, -v.max_accel_m_s2, v.max_accel_m_s2);
    out.diag.accel_saturated = !(acc == a);
    out.cmd.steer_rate_rad_s = rate;
    out.cmd.accel_m_s2 = acc;
    out.cmd.steer_rad = m::clamp(phi + rate * T, -v.max_steer_rad, v.max_steer_rad);
  }

  /// The configured eps tracker's unicycle inputs at (t_s, x) (eq:a_bar_control_input).
  control::TrackerOutput<S> track(S t_s, const control::VehicleState<S>& x) const {
    return p_.controller == ControllerType::ZeroErrorEps ? zero_error_.step(ref_cache_, t_s, x)
                                                         : plain_.step(ref_cache_, t_s, x);
  }

  /// True for the statuses under which the tracker's command is usable (possibly degraded).
  static bool usable(Status s) {
    return s == Status::Ok || s == Status::SpeedTooLowForSteering || s == Status::OutsideProvenRegion;
  }

  /// Bicycle state advanced by h under held (a, xi): one RK4 step of
  /// eq:ackermann_dynamic_state_equations, steering angle kept within its limit.
  control::VehicleState<S> predict(const control::VehicleState<S>& x0, S a, S xi, S h) const {
    const S L = p_.vehicle.wheelbase_m;
    model::BicycleStateVec<S> x;
    x << x0.x_m, x0.y_m, x0.psi_rad, x0.v_m_s, x0.phi_rad;
    const model::BicycleModel<S> f{L, a, xi};
    const model::BicycleStateVec<S> y = model::rk4_step<S, 5>(f, x, h);
    const S phi = m::clamp(y(model::BicycleIndex::phi_rad), -p_.vehicle.max_steer_rad,
                           p_.vehicle.max_steer_rad);
    return control::bicycle_vehicle_state<S>(y(model::BicycleIndex::x_m), y(model::BicycleIndex::y_m),
                                             y(model::BicycleIndex::psi_rad),
                                             y(model::BicycleIndex::v_m_s), phi, L);
  }

  /// Velocity and acceleration of the point the eps-point tracks at t_s: q_eps_r
  /// (eq:reference_trajectory) for the zero-error tracker, x_r for plain eps-tracking.
  bool tracked_point_rates(S t_s, Vec2<S>& qd, Vec2<S>& qdd) {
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

  /// du = mean - qdd(t + T/2), the mean of the tracked point's acceleration over the hold
  /// interval [t, t+T] minus its midpoint value (docs/discretisation.md). The mean is
  /// (qd(t+T) - qd(t)) / T, exact across the jerk jumps at the path's joints; where that
  /// difference is within rounding noise of Simpson's (qdd(t) + 4 qdd(t+T/2) + qdd(t+T)) / 6
  /// (a smooth interval; in float the difference quotient loses digits as T shrinks), Simpson's.
  /// The rates at t and t + T/2 are the trackers' own targets (to at t_s, tm at t_s + T/2,
  /// both Ok); only t + T is evaluated here.
  bool interval_mean_correction(S t1_s, const control::TrackerOutput<S>& to,
                                const control::TrackerOutput<S>& tm, Vec2<S>& du) {
    Vec2<S> qd1, qdd1;
    if (!tracked_point_rates(t1_s, qd1, qdd1)) return false;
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

  /// Eps controllers: tracker (thm:eps-path-tracking or lem:converge_unicycle), midpoint
  /// re-evaluation with the interval-mean feed-forward, bicycle mapping (eq:bicycle-angular-accel).
  AppOutput<S>& step_eps(S t_s, const control::VehicleState<S>& x, AppOutput<S>& out,
                         const Measurement<S>& meas) {
    const control::TrackerOutput<S> to = track(t_s, x);
    control::BicycleCommand<S> bc = control::map_to_bicycle<S>(to, x, bicycle_);
    out.diag.x_r_m = to.x_r_m;
    out.diag.q_eps_m = to.q_eps_m;
    out.diag.q_eps_r_m = to.q_eps_r_m;
    out.diag.in_proven_region = to.in_proven_region;
    out.diag.error_m = (Vec2<S>(x.x_m, x.y_m) - to.x_r_m).norm();
    if (to.status != Status::Ok || !usable(bc.status)) {
      return safe(out, meas, to.status != Status::Ok ? to.status : bc.status);
    }
    if (p_.discretisation == Discretisation::Midpoint) {
      const S h = c<S>(0.5) * period_s_;
      const S xi0 = m::clamp(bc.xi_rad_s, -p_.vehicle.max_steer_rate_rad_s, p_.vehicle.max_steer_rate_rad_s);
      const S a0 = m::clamp(bc.a_m_s2, -p_.vehicle.max_accel_m_s2, p_.vehicle.max_accel_m_s2);
      const control::VehicleState<S> xm = predict(x, a0, xi0, h);
      control::TrackerOutput<S> tm = track(t_s + h, xm);
      // Feed-forward: the exact mean of the tracked point's acceleration over the hold
      // interval replaces its midpoint value (they differ where x_r's jerk jumps).
      Vec2<S> du = Vec2<S>::Zero();
      // The interval's end t_s + T: when it rounds to the next step's t_s (most steps), that step's
      // law reuses this evaluation of x_r (ref_cache_).
      if (tm.status == Status::Ok && interval_mean_correction(t_s + period_s_, to, tm, du)) {
        const Vec2<S> da = control::r_eps_inv<S>(xm.psi_rad, p_.eps.eps_m) * du;
        tm.a_m_s2 += da(0);
        tm.alpha_rad_s2 += da(1);
      }
      const control::BicycleCommand<S> bm = control::map_to_bicycle<S>(tm, xm, bicycle_);
      // Keep the sample-time command if the midpoint evaluation is not usable.
      if (tm.status == Status::Ok && usable(bm.status) && m::isfinite(bm.a_m_s2) &&
          m::isfinite(bm.xi_rad_s)) {
        bc = bm;
      }
    }
    if (!(m::isfinite(bc.a_m_s2) && m::isfinite(bc.xi_rad_s))) return safe(out, meas, Status::NotFinite);
    out.diag.steering_mapped = bc.steering_mapped;
    out.diag.steer_saturated = bc.saturated;
    saturate(x.phi_rad, bc.xi_rad_s, bc.a_m_s2, out);
    out.status = !to.in_proven_region ? Status::OutsideProvenRegion : bc.status;
    last_steer_rad_ = out.cmd.steer_rad;
    return out;
  }

  /// Geometric controllers: steering angle from pure pursuit or Stanley, servoed by the
  /// steering rate; speed loop a = a_r + k_v (v_r + k_s e_along - v).
  AppOutput<S>& step_geometric(S t_s, const control::VehicleState<S>& x, AppOutput<S>& out,
                               const Measurement<S>& meas) {
    const Vec2<S> rear(x.x_m, x.y_m);
    // Time-indexed reference for the speed loop and the error figure.
    control::PathPoint<S> r;
    const Status sr = control::path_point_at<S>(*ref_, t_s, rear, r);
    if (sr != Status::Ok) return safe(out, meas, sr);
    out.diag.x_r_m = r.p_m;
    out.diag.error_m = r.dist_m;
    const S hint = hint_valid_ ? hint_t_s_ : t_s;
    control::GeometricSteer<S> g;
    if (p_.controller == ControllerType::PurePursuit) {
      g = pure_pursuit_.step(*ref_, hint, S(0), rear, x.psi_rad, x.v_m_s);
      out.diag.q_eps_m = rear;
    } else {
      g = stanley_.step(*ref_, hint, S(0), rear, x.psi_rad, x.v_m_s);
      out.diag.q_eps_m = stanley_.front_axle_m(rear, x.psi_rad);
    }
    if (g.status != Status::Ok || !m::isfinite(g.steer_rad)) {
      return safe(out, meas, g.status != Status::Ok ? g.status : Status::NotFinite);
    }
    hint_t_s_ = g.nearest.t_s;
    hint_valid_ = true;
    out.diag.q_eps_r_m = g.target.p_m;
    const Vec2<S> hd(m::cos(x.psi_rad), m::sin(x.psi_rad));
    out.diag.in_proven_region = hd.dot(g.nearest.tangent) > S(0);
    const S e_along = r.tangent.dot(r.p_m - rear);
    const S a = r.a_m_s2 + p_.speed.k_v_per_s * (r.v_m_s + p_.speed.k_s_per_s * e_along - x.v_m_s);
    const S xi = (g.steer_rad - x.phi_rad) / period_s_;
    out.diag.steer_saturated = g.saturated;
    if (!(m::isfinite(a) && m::isfinite(xi))) return safe(out, meas, Status::NotFinite);
    saturate(x.phi_rad, xi, a, out);
    out.status = Status::Ok;
    last_steer_rad_ = out.cmd.steer_rad;
    return out;
  }

  ControlAppParams<S> p_{};
  control::BicycleParams<S> bicycle_{};
  control::ZeroErrorTracker<S> zero_error_{};
  control::PlainEpsTracker<S> plain_{};
  control::PurePursuit<S> pure_pursuit_{};
  control::Stanley<S> stanley_{};
  const Ref* ref_{nullptr};
  reference::ReferenceCache<S, Ref> ref_cache_{};  ///< x_r at the next sample time, kept by the midpoint step
  std::int64_t t0_us_{0};
  S period_s_{c<S>(0.01)};
  S hint_t_s_{};
  S last_steer_rad_{};
  bool hint_valid_{false};
  bool configured_{false};
};

}  // namespace app
}  // namespace ztrack
