// Unicycle states and inputs that follow a reference exactly, from its derivatives
// (eq:reference_trajectory_flat_states, app:Calculating-System-States).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// psi_r, v_r, a_r, omega_r, alpha_r of eq:reference_trajectory_flat_states.
template <class S>
struct FlatStates {
  S psi_r_rad{};
  S v_r_m_s{};
  S a_r_m_s2{};
  S omega_r_rad_s{};
  S alpha_r_rad_s2{};
  bool from_path{false};  ///< taken from the path geometry (defined at v_r = 0)
  S kappa_r_per_m{};      ///< path curvature (from_path only)
};

/// True when every component of the reference derivatives is finite.
template <class S>
bool is_finite(const ReferenceDerivatives<S>& d) {
  return m::isfinite(d.p_m(0)) && m::isfinite(d.p_m(1)) && m::isfinite(d.v_m_s(0)) &&
         m::isfinite(d.v_m_s(1)) && m::isfinite(d.a_m_s2(0)) && m::isfinite(d.a_m_s2(1)) &&
         m::isfinite(d.j_m_s3(0)) && m::isfinite(d.j_m_s3(1));
}

/// Flat states from a path reference (d.has_path; eq:reference_trajectory_flat_states with
/// x_r = path(s(t))): psi_r = theta(s), v_r = v, a_r = a, omega_r = kappa v,
/// alpha_r = sigma v^2 + kappa a; defined at v = 0. NotFinite for non-finite input, and
/// ReferenceSpeedTooLow for v < 0 (a path reference never reverses); out zeroed on error.
template <class S>
Status flat_states_from_path(const ReferenceDerivatives<S>& d, FlatStates<S>& out) {
  out = FlatStates<S>{};
  if (!is_finite<S>(d) || !m::isfinite(d.psi_rad) || !m::isfinite(d.kappa_per_m) || !m::isfinite(d.sigma_per_m2) ||
      !m::isfinite(d.speed_m_s) || !m::isfinite(d.accel_m_s2) || !m::isfinite(d.jerk_m_s3)) {
    return Status::NotFinite;
  }
  if (d.speed_m_s < c<S>(0)) return Status::ReferenceSpeedTooLow;
  FlatStates<S> f;
  const S v = d.speed_m_s;
  f.psi_r_rad = d.psi_rad;
  f.v_r_m_s = v;
  f.a_r_m_s2 = d.accel_m_s2;
  f.omega_r_rad_s = d.kappa_per_m * v;
  f.alpha_r_rad_s2 = d.sigma_per_m2 * v * v + d.kappa_per_m * d.accel_m_s2;
  f.from_path = true;
  f.kappa_r_per_m = d.kappa_per_m;
  out = f;
  return Status::Ok;
}

/// Flat states of the reference (eq:reference_trajectory_flat_states); a path reference
/// (d.has_path) goes to flat_states_from_path (v_min_ref not applied), otherwise
/// psi_r = atan2(yd, xd), v_r = |xd_r|, a_r = (xd xdd + yd ydd)/v_r,
/// omega_r = (xd ydd - yd xdd)/v_r^2, alpha_r = (xd y3 - yd x3)/v_r^2 - 2 a_r omega_r / v_r.
/// v_r <= v_min_ref -> ReferenceSpeedTooLow (NOTES erratum 7), non-finite input -> NotFinite;
/// in both cases out is all zeros (never NaN).
template <class S>
Status flat_states(const ReferenceDerivatives<S>& d, S v_min_ref_m_s, FlatStates<S>& out) {
  out = FlatStates<S>{};
  if (d.has_path) return flat_states_from_path<S>(d, out);
  if (!is_finite<S>(d) || !m::isfinite(v_min_ref_m_s)) return Status::NotFinite;
  const S xd = d.v_m_s(0), yd = d.v_m_s(1);
  const S v = m::hypot(xd, yd);
  if (!(v > v_min_ref_m_s) || !(v > c<S>(0))) return Status::ReferenceSpeedTooLow;
  const S xdd = d.a_m_s2(0), ydd = d.a_m_s2(1);
  const S x3 = d.j_m_s3(0), y3 = d.j_m_s3(1);
  const S inv_v = c<S>(1) / v;
  const S inv_v2 = inv_v * inv_v;
  FlatStates<S> f;
  f.psi_r_rad = m::atan2(yd, xd);
  f.v_r_m_s = v;
  f.a_r_m_s2 = (xd * xdd + yd * ydd) * inv_v;
  f.omega_r_rad_s = (xd * ydd - yd * xdd) * inv_v2;
  f.alpha_r_rad_s2 = (xd * y3 - yd * x3) * inv_v2 - c<S>(2) * f.a_r_m_s2 * f.omega_r_rad_s * inv_v;
  if (!(m::isfinite(f.a_r_m_s2) && m::isfinite(f.omega_r_rad_s) && m::isfinite(f.alpha_r_rad_s2))) {
    return Status::NotFinite;
  }
  out = f;
  return Status::Ok;
}

}  // namespace control
}  // namespace ztrack
