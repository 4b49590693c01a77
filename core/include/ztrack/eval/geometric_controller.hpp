// The evaluation baselines' controller, written once over a geometric steering law
// (pure pursuit, Stanley: not in the paper): the steering angle from the path geometry,
// servoed by a rate-limited steering rate xi = (delta - phi) / T; the speed by the loop
// a = a_r + k_v (v_r + k_s e_along - v) on the time-indexed reference. Same interface as
// the product (app::TrackingController): configure, start, step, period_us; the same
// saturation and safe command (app/command_saturation.hpp). Simulator and tests only:
// the ECU's controller does not include eval/.
#pragma once

#include <cstdint>

#include "ztrack/app/command_saturation.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/reference_projection.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/eval/baseline_params.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace eval {

/// A geometric baseline over reference Ref; Law names the steering law and its control
/// point (eval::PurePursuitLaw, eval::StanleyLaw). Allocation-free.
template <class S, class Ref, class Law>
class GeometricController {
 public:
  /// Validates and stores the parameters (p.controller is not consulted: Law decides);
  /// InvalidArgument (unconfigured) if any is out of range.
  Status configure(const app::ControllerParams<S>& p, const BaselineParams<S>& b = BaselineParams<S>{}) {
    configured_ = false;
    ref_ = nullptr;
    const bool speed_ok = m::isfinite(b.speed.k_v_per_s) && m::isfinite(b.speed.k_s_per_s) &&
                          !(b.speed.k_v_per_s < S(0)) && !(b.speed.k_s_per_s < S(0));
    control::BicycleParams<S> bp;
    S period_s{};
    if (!speed_ok || app::configure_common<S>(p, bp, period_s) != Status::Ok) return Status::InvalidArgument;
    if (law_.configure(Law::gains(b), p.vehicle.wheelbase_m, p.vehicle.max_steer_rad) != Status::Ok) {
      return Status::InvalidArgument;
    }
    p_ = p;
    speed_ = b.speed;
    period_s_ = period_s;
    configured_ = true;
    return Status::Ok;
  }

  /// Binds the reference (kept by pointer, must outlive the controller) and the start time t0_us.
  Status start(const Ref& ref, std::int64_t t0_us) {
    if (!configured_) return Status::NotReady;
    ref_ = &ref;
    t0_us_ = t0_us;
    hint_valid_ = false;
    last_steer_rad_ = S(0);
    return Status::Ok;
  }

  /// Task period T in microseconds.
  std::int64_t period_us() const { return p_.period_us; }
  /// True after a successful configure().
  bool configured() const { return configured_; }
  /// The parameters in use.
  const app::ControllerParams<S>& params() const { return p_; }

  /// One step at t_us: steering angle from the law (foot-point search from the last
  /// foot point), servoed over the period; speed loop on x_r(t); saturated command.
  /// Cost: one foot-point search of the law plus one on the time-indexed reference.
  app::ControllerOutput<S> step(std::int64_t t_us, const app::Measurement<S>& meas) {
    app::ControllerOutput<S> out;
    S t_s{};
    control::VehicleState<S> x{};
    const Status in = app::begin_step<S>(configured_ && ref_ != nullptr, t_us, t0_us_, meas, p_.vehicle, t_s, x);
    if (in != Status::Ok) return safe(out, meas, in);
    out.diag.t_s = t_s;
    const Vec2<S> rear(x.x_m, x.y_m);
    // Time-indexed reference for the speed loop and the error figure.
    control::PathPoint<S> r;
    const Status sr = control::path_point_at<S>(*ref_, t_s, rear, r);
    if (sr != Status::Ok) return safe(out, meas, sr);
    out.diag.x_r_m = r.p_m;
    out.diag.error_m = r.dist_m;
    const S hint = hint_valid_ ? hint_t_s_ : t_s;
    const control::GeometricSteer<S> g = law_.step(*ref_, hint, S(0), rear, x.psi_rad, x.v_m_s);
    out.diag.q_eps_m = Law::control_point(law_, rear, x.psi_rad);
    if (g.status != Status::Ok || !m::isfinite(g.steer_rad)) {
      return safe(out, meas, g.status != Status::Ok ? g.status : Status::NotFinite);
    }
    hint_t_s_ = g.nearest.t_s;
    hint_valid_ = true;
    out.diag.q_eps_r_m = g.target.p_m;
    const Vec2<S> hd(m::cos(x.psi_rad), m::sin(x.psi_rad));
    out.diag.in_proven_region = hd.dot(g.nearest.tangent) > S(0);
    const S e_along = r.tangent.dot(r.p_m - rear);
    const S a = r.a_m_s2 + speed_.k_v_per_s * (r.v_m_s + speed_.k_s_per_s * e_along - x.v_m_s);
    const S xi = (g.steer_rad - x.phi_rad) / period_s_;
    out.diag.steer_saturated = g.saturated;
    if (!(m::isfinite(a) && m::isfinite(xi))) return safe(out, meas, Status::NotFinite);
    app::saturate_command<S>(p_.vehicle, period_s_, x.phi_rad, xi, a, out);
    out.status = Status::Ok;
    last_steer_rad_ = out.cmd.steer_rad;
    return out;
  }

 private:
  /// The safe command with status `why` (app/command_saturation.hpp).
  app::ControllerOutput<S>& safe(app::ControllerOutput<S>& out, const app::Measurement<S>& meas, Status why) {
    return app::safe_command<S>(p_.vehicle, meas, last_steer_rad_, why, out);
  }

  app::ControllerParams<S> p_{};
  SpeedLoopParams<S> speed_{};
  typename Law::Steer law_{};
  const Ref* ref_{nullptr};
  std::int64_t t0_us_{0};
  S period_s_{c<S>(0.01)};
  S hint_t_s_{};
  S last_steer_rad_{};
  bool hint_valid_{false};
  bool configured_{false};
};

}  // namespace eval
}  // namespace ztrack
