// The composed trackers (lem:converge_unicycle, thm:eps-path-tracking):
//   ZeroErrorTracker: the eps-point tracks the eps-trajectory q_eps_r, so the vehicle
//                     itself converges to x_r with zero error (thm:eps-path-tracking).
//   PlainEpsTracker:  the eps-point tracks x_r itself (lem:converge_unicycle); the
//                     vehicle error converges to eps (its corollary). Baseline.
// Both produce unicycle inputs (a, alpha) by eq:a_bar_control_input; map_to_bicycle
// (bicycle_mapping.hpp) turns them into (a, xi) for a steered vehicle, whose yaw rate in
// the VehicleState is omega = v tan(phi) / L (bicycle_yaw_rate).
#pragma once

#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/eps_point.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/control/point_control.hpp"
#include "ztrack/control/tracker_output.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Tracker parameters: eps > 0 (m), gains with A - B K Hurwitz, v_min_ref >= 0 (m/s).
template <class S>
struct EpsTrackerParams {
  S eps_m;
  S k_p;
  S k_d;
  S v_min_ref_m_s;
};

/// Ok iff eps > 0, (k_p, k_d) Hurwitz (lem:expo-point-control), v_min_ref >= 0, all finite.
template <class S>
Status validate(const EpsTrackerParams<S>& p) {
  if (!m::isfinite(p.eps_m) || !(p.eps_m > c<S>(0))) return Status::InvalidArgument;
  if (!m::isfinite(p.v_min_ref_m_s) || p.v_min_ref_m_s < c<S>(0)) return Status::InvalidArgument;
  return validate_gains<S>(PointControlGains<S>{p.k_p, p.k_d});
}

namespace detail {

/// Common tail of both trackers: u_eps by lem:expo-point-control against (q_ref, qd_ref,
/// qdd_ref), then (a, alpha) by eq:a_bar_control_input; zeroes the command if not finite.
template <class S>
void eps_command(const EpsTrackerParams<S>& p, const VehicleState<S>& x, const Vec2<S>& q_ref,
                 const Vec2<S>& qd_ref, const Vec2<S>& qdd_ref, TrackerOutput<S>& out) {
  const Heading<S> h = Heading<S>::of(x.psi_rad);  // one sincos for q_eps, R_eps and R_eps^-1
  out.q_eps_m = eps_point<S>(x.x_m, x.y_m, h, p.eps_m);
  const Vec2<S> qd_eps = eps_point_velocity<S>(h, x.v_m_s, x.omega_rad_s, p.eps_m);
  out.u_eps = point_control_input<S>(PointControlGains<S>{p.k_p, p.k_d}, out.q_eps_m, qd_eps, q_ref,
                                     qd_ref, qdd_ref);
  const Vec2<S> a = eps_unicycle_input<S>(h, x.v_m_s, x.omega_rad_s, p.eps_m, out.u_eps);
  out.a_m_s2 = a(0);
  out.alpha_rad_s2 = a(1);
  if (!(m::isfinite(out.a_m_s2) && m::isfinite(out.alpha_rad_s2) && m::isfinite(out.u_eps(0)) &&
        m::isfinite(out.u_eps(1)))) {
    out.status = Status::NotFinite;
  }
}

/// The reversing bicycle seen as a forward one (docs/controller.md, "Reverse"): heading
/// psi + pi, speed -v, steering -phi, yaw rate unchanged; driving it forward moves the rear
/// axle exactly as the reversing vehicle, with a' = -a and alpha' = alpha.
template <class S>
VehicleState<S> mirrored(const VehicleState<S>& x) {
  return VehicleState<S>{x.x_m, x.y_m, x.psi_rad + m::pi<S>(), -x.v_m_s, x.omega_rad_s, -x.phi_rad};
}

/// Zero command with the given reason (the safe output).
template <class S>
TrackerOutput<S> refuse(TrackerOutput<S> out, Status why) {
  out.a_m_s2 = c<S>(0);
  out.alpha_rad_s2 = c<S>(0);
  out.u_eps = Vec2<S>::Zero();
  out.in_proven_region = false;
  out.status = why;
  return out;
}

/// The point the eps-point is steered to (q, qd, qdd) and whether the proven region is
/// bounded by the heading condition |psi_eps_r - psi| < pi/2 (thm:eps-path-tracking).
template <class S>
struct EpsPointTarget {
  Vec2<S> q_m{Vec2<S>::Zero()};
  Vec2<S> qd_m_s{Vec2<S>::Zero()};
  Vec2<S> qdd_m_s2{Vec2<S>::Zero()};
  bool heading_bounds_region{false};
};

/// Parameters and the shared step of both trackers; Tracker supplies only its eps-point target
/// through `static Status eps_target(params, d, out, tgt)` (it fills out's reference fields).
template <class S, class Tracker>
class EpsTrackerBase {
 public:
  /// Validates and stores the parameters; InvalidArgument keeps the tracker unconfigured.
  Status configure(const EpsTrackerParams<S>& p) {
    const Status st = validate<S>(p);
    if (st == Status::Ok) {
      params_ = p;
      configured_ = true;
    }
    return st;
  }

  /// True after a successful configure().
  bool configured() const { return configured_; }
  /// The parameters in use (valid only if configured()).
  const EpsTrackerParams<S>& params() const { return params_; }

  /// Unicycle inputs a = R_eps^-1 u_eps - omega_hat v (eq:a_bar_control_input) with
  /// u_eps = qdd_target - k_p (q_eps - q_target) - k_d (qd_eps - qd_target) (lem:expo-point-control)
  /// for reference ref at time t_s, the target being the tracker's (see the tracker). Errors
  /// (NotReady, NotFinite, ReferenceSpeedTooLow, the reference's own Status) give a = alpha = 0.
  /// A reverse reference (direction -1) is tracked by the mirrored vehicle (mirrored(), eps-point
  /// eps behind the rear axle, on the side of travel); a, psi_r, psi_eps_r and v_r are mapped
  /// back (a = -a', headings + pi, v_r < 0), alpha is unchanged (docs/controller.md, "Reverse").
  template <class Ref>
  TrackerOutput<S> step(const Ref& ref, S t_s, const VehicleState<S>& x) const {
    TrackerOutput<S> out;
    if (!configured_) return refuse<S>(out, Status::NotReady);
    if (!m::isfinite(t_s) || !is_finite<S>(x)) return refuse<S>(out, Status::NotFinite);
    ReferenceDerivatives<S> d;
    const Status rs = ref.evaluate(t_s, d);
    if (rs != Status::Ok) return refuse<S>(out, rs);
    if (!is_finite<S>(d)) return refuse<S>(out, Status::NotFinite);
    out.x_r_m = d.p_m;
    const bool rev = d.direction < 0;
    out.direction = rev ? std::int8_t(-1) : std::int8_t(1);
    const VehicleState<S> xv = rev ? mirrored<S>(x) : x;
    EpsPointTarget<S> tgt;
    const Status ts = Tracker::eps_target(params_, d, out, tgt);
    if (ts != Status::Ok) return refuse<S>(out, ts);
    out.qd_eps_r_m_s = tgt.qd_m_s;
    out.qdd_eps_r_m_s2 = tgt.qdd_m_s2;
    out.status = Status::Ok;
    eps_command<S>(params_, xv, tgt.q_m, tgt.qd_m_s, tgt.qdd_m_s2, out);
    if (out.status != Status::Ok) return refuse<S>(out, out.status);
    // |d| <= 1.5 < pi/2 needs no wrap (wrap_pi(d) is d within rounding there): fmod only beyond.
    const S d_psi = out.psi_eps_r_rad - xv.psi_rad;
    out.in_proven_region = !tgt.heading_bounds_region || m::abs(d_psi) <= c<S>(1.5) ||
                           m::abs(m::wrap_pi<S>(d_psi)) < c<S>(0.5) * m::pi<S>();
    if (rev) {
      out.a_m_s2 = -out.a_m_s2;
      out.psi_r_rad = m::wrap_pi<S>(out.psi_r_rad + m::pi<S>());
      out.psi_eps_r_rad = m::wrap_pi<S>(out.psi_eps_r_rad + m::pi<S>());
      out.v_r_m_s = -out.v_r_m_s;
    }
    return out;
  }

 private:
  EpsTrackerParams<S> params_{};
  bool configured_{false};
};

}  // namespace detail

/// Zero-error eps-trajectory tracker: the eps-point tracks q_eps_r (eq:eps-trajectory,
/// eq:reference_trajectory) so that x -> x_r (thm:eps-path-tracking): step() computes
/// u_eps = qdd_eps_r - k_p (q_eps - q_eps_r) - k_d (qd_eps - qd_eps_r) (lem:expo-point-control).
template <class S>
class ZeroErrorTracker : public detail::EpsTrackerBase<S, ZeroErrorTracker<S>> {
 public:
  /// Target q_eps_r and its derivatives (eq:eps-trajectory, eq:reference_trajectory); needs v_r > v_min_ref.
  static Status eps_target(const EpsTrackerParams<S>& p, const ReferenceDerivatives<S>& d, TrackerOutput<S>& out,
                           detail::EpsPointTarget<S>& tgt) {
    FlatStates<S> f;
    EpsTrajectoryPoint<S> e;
    const Status es = eps_trajectory<S>(d, p.eps_m, p.v_min_ref_m_s, f, e);
    out.psi_r_rad = f.psi_r_rad;
    out.v_r_m_s = f.v_r_m_s;
    out.omega_r_rad_s = f.omega_r_rad_s;
    if (es != Status::Ok) return es;
    out.q_eps_r_m = e.q_m;
    out.psi_eps_r_rad = e.psi_eps_r_rad;
    tgt.q_m = e.q_m;
    tgt.qd_m_s = e.qd_m_s;
    tgt.qdd_m_s2 = e.qdd_m_s2;
    tgt.heading_bounds_region = true;
    return Status::Ok;
  }
};

/// Plain eps-tracker (lem:converge_unicycle): the eps-point tracks x_r, so |x - x_r| -> eps:
/// step() computes u_eps = xdd_r - k_p (q_eps - x_r) - k_d (qd_eps - xd_r).
/// It needs no flat states (it is valid for a stationary reference too); psi_r, v_r, omega_r
/// are reported when v_r > v_min_ref and are 0 otherwise. in_proven_region is always true
/// (lem:converge_unicycle is global).
template <class S>
class PlainEpsTracker : public detail::EpsTrackerBase<S, PlainEpsTracker<S>> {
 public:
  /// Target x_r itself and its derivatives (lem:converge_unicycle); flat states only reported.
  static Status eps_target(const EpsTrackerParams<S>& p, const ReferenceDerivatives<S>& d, TrackerOutput<S>& out,
                           detail::EpsPointTarget<S>& tgt) {
    out.q_eps_r_m = d.p_m;
    FlatStates<S> f;
    if (flat_states<S>(d, p.v_min_ref_m_s, f) == Status::Ok) {
      out.psi_r_rad = f.psi_r_rad;
      out.psi_eps_r_rad = f.psi_r_rad;
      out.v_r_m_s = f.v_r_m_s;
      out.omega_r_rad_s = f.omega_r_rad_s;
    }
    tgt.q_m = d.p_m;
    tgt.qd_m_s = d.v_m_s;
    tgt.qdd_m_s2 = d.a_m_s2;
    tgt.heading_bounds_region = false;
    return Status::Ok;
  }
};

}  // namespace control
}  // namespace ztrack
