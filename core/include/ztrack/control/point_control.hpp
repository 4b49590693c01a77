// Exponential tracking of a free point with double-integrator dynamics
// (eq:point-control-dynamics, lem:expo-point-control): u = qdd_r - K (p - p_r),
// K = [k_p I, k_d I].
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Gains of K = [k_p I, k_d I] (lem:expo-point-control).
template <class S>
struct PointControlGains {
  S k_p{};  ///< position gain, 1/s^2
  S k_d{};  ///< velocity gain, 1/s
};

/// Open-loop A of eq:point-control-dynamics: [[0, I], [0, 0]] on p = [q, qdot].
template <class S>
Mat<S, 4, 4> point_A() {
  Mat<S, 4, 4> A = Mat<S, 4, 4>::Zero();
  A(0, 2) = c<S>(1);
  A(1, 3) = c<S>(1);
  return A;
}

/// Input matrix B of eq:point-control-dynamics: [0; I].
template <class S>
Mat<S, 4, 2> point_B() {
  Mat<S, 4, 2> B = Mat<S, 4, 2>::Zero();
  B(2, 0) = c<S>(1);
  B(3, 1) = c<S>(1);
  return B;
}

/// Feedback matrix K = [k_p I, k_d I] (lem:expo-point-control).
template <class S>
Mat<S, 2, 4> point_K(const PointControlGains<S>& g) {
  Mat<S, 2, 4> K = Mat<S, 2, 4>::Zero();
  K(0, 0) = g.k_p;
  K(1, 1) = g.k_p;
  K(0, 2) = g.k_d;
  K(1, 3) = g.k_d;
  return K;
}

/// Closed-loop matrix A - B K of the error z = p - p_r (lem:expo-point-control proof).
template <class S>
Mat<S, 4, 4> point_closed_loop(const PointControlGains<S>& g) {
  return point_A<S>() - point_B<S>() * point_K<S>(g);
}

/// Coefficients [c3, c2, c1, c0] of det(sI - M) = s^4 + c3 s^3 + c2 s^2 + c1 s + c0
/// (Faddeev-LeVerrier), for the Hurwitz test of lem:expo-point-control.
template <class S>
Vec4<S> characteristic_polynomial(const Mat<S, 4, 4>& M) {
  // M_k = M (M_{k-1} + c_{n-k+1} I), c_{n-k} = -tr(M_k)/k.
  Vec4<S> coeff;
  Mat<S, 4, 4> Mk = M;
  const Mat<S, 4, 4> I = Mat<S, 4, 4>::Identity();
  S ck = -Mk.trace();
  coeff(0) = ck;  // c3
  for (int k = 2; k <= 4; ++k) {
    Mk = M * (Mk + ck * I);
    ck = -Mk.trace() / static_cast<S>(k);
    coeff(k - 1) = ck;  // c2, c1, c0
  }
  return coeff;
}

/// Routh-Hurwitz test of the quartic s^4 + c3 s^3 + c2 s^2 + c1 s + c0: true iff every
/// root has negative real part (the condition on A - B K in lem:expo-point-control).
template <class S>
bool quartic_is_hurwitz(const Vec4<S>& coeff) {
  const S c3 = coeff(0), c2 = coeff(1), c1 = coeff(2), c0 = coeff(3);
  if (!(m::isfinite(c3) && m::isfinite(c2) && m::isfinite(c1) && m::isfinite(c0))) return false;
  if (!(c3 > c<S>(0) && c2 > c<S>(0) && c1 > c<S>(0) && c0 > c<S>(0))) return false;
  // Routh array first column: c3, (c3 c2 - c1)/c3, c1 - c3^2 c0/(c3 c2 - c1), c0.
  const S b1 = c3 * c2 - c1;
  if (!(b1 > c<S>(0))) return false;
  return b1 * c1 - c3 * c3 * c0 > c<S>(0);
}

/// True iff every eigenvalue of the 4x4 matrix has negative real part (lem:expo-point-control).
template <class S>
bool is_hurwitz(const Mat<S, 4, 4>& M) {
  return quartic_is_hurwitz<S>(characteristic_polynomial<S>(M));
}

/// Ok iff the gains are finite and A - B K is Hurwitz, else InvalidArgument (lem:expo-point-control).
/// det(sI - (A - B K)) = (s^2 + k_d s + k_p)^2, so Hurwitz iff k_p > 0 and k_d > 0; tested in
/// that closed form (the general is_hurwitz loses the answer to rounding for widely spread
/// gains, e.g. k_p = 1e-6, k_d = 100 in double or k_p = 1e4, k_d = 0.01 in float).
template <class S>
Status validate_gains(const PointControlGains<S>& g) {
  if (!m::isfinite(g.k_p) || !m::isfinite(g.k_d)) return Status::InvalidArgument;
  return g.k_p > c<S>(0) && g.k_d > c<S>(0) ? Status::Ok : Status::InvalidArgument;
}

/// Gains placing both poles of each axis, s^2 + k_d s + k_p = (s - p1)(s - p2), at the
/// real values p1, p2 < 0 (lem:expo-point-control); InvalidArgument otherwise.
template <class S>
Result<PointControlGains<S>> gains_from_real_poles(S p1_per_s, S p2_per_s) {
  Result<PointControlGains<S>> r;
  r.value = PointControlGains<S>{p1_per_s * p2_per_s, -(p1_per_s + p2_per_s)};
  if (!m::isfinite(p1_per_s) || !m::isfinite(p2_per_s) || !(p1_per_s < c<S>(0)) ||
      !(p2_per_s < c<S>(0))) {
    r.value = PointControlGains<S>{};
    r.status = Status::InvalidArgument;
    return r;
  }
  r.status = validate_gains<S>(r.value);
  return r;
}

/// Gains for s^2 + 2 zeta wn s + wn^2 per axis: k_p = wn^2, k_d = 2 zeta wn
/// (lem:expo-point-control); wn > 0 and zeta > 0 required, else InvalidArgument.
template <class S>
Result<PointControlGains<S>> gains_from_wn_zeta(S wn_rad_s, S zeta) {
  Result<PointControlGains<S>> r;
  if (!m::isfinite(wn_rad_s) || !m::isfinite(zeta) || !(wn_rad_s > c<S>(0)) || !(zeta > c<S>(0))) {
    r.status = Status::InvalidArgument;
    return r;
  }
  r.value = PointControlGains<S>{wn_rad_s * wn_rad_s, c<S>(2) * zeta * wn_rad_s};
  r.status = validate_gains<S>(r.value);
  return r;
}

/// Point-control input u = qdd_r - k_p (q - q_r) - k_d (qdot - qdot_r) (lem:expo-point-control).
template <class S>
Vec2<S> point_control_input(const PointControlGains<S>& g, const Vec2<S>& q_m, const Vec2<S>& qd_m_s,
                            const Vec2<S>& q_r_m, const Vec2<S>& qd_r_m_s,
                            const Vec2<S>& qdd_r_m_s2) {
  return qdd_r_m_s2 - g.k_p * (q_m - q_r_m) - g.k_d * (qd_m_s - qd_r_m_s);
}

}  // namespace control
}  // namespace ztrack
