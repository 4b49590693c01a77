// Closed-form evaluation of a Segment (line, arc, clothoid) at arc length s.
//
// Along a segment (see segment.hpp), psi(u) = psi0 + k0 u + sigma u^2 / 2 and the position is
// start + R(psi0) J(s), with the local displacement J(s) = int_0^s exp(i (k0 u + sigma u^2/2)) du
// (eq:fresnel_integrals, the extended Dubins model eq:extended_dubins integrated in s).
// J is computed without iteration over s:
//   line / arc:           elementary closed forms;
//   clothoid from k0 = 0: one Fresnel pair, J = (C(w) +- i S(w)) / a, w = sqrt(|sigma|/pi) s;
//   short clothoid        (|k0| s <= 1 and |sigma| s^2 <= 1): the Taylor series of the integrand
//                         (no cancellation, works for any tiny sigma);
//   long clothoid:        completed square, w = sqrt(|sigma|/pi) (u + k0/sigma), and normalised
//                         Fresnel integrals; when both ends have |w| >= 1.5 the auxiliary function
//                         g(w) is used instead, so that no large phases or differences of nearly
//                         equal Fresnel values appear (near-circular clothoids with small sigma).
// The type decides which fields are used: Line ignores kappa and sigma, Arc ignores sigma.
// Reverse segments (direction -1: dx/du = -cos psi, dpsi/du = -kappa, segment.hpp) move by
// -conj(J) in the start frame and turn by -(k0 s + sigma s^2/2); forward ones are unchanged.
// s is clamped to [0, length_m]; a non-finite s evaluates at s = 0.
#pragma once

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/fresnel.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {
namespace detail {

/// Taylor series of J(s) for a short curve, |k0 s| <= 1 and |sigma s^2| <= 1 (eq:fresnel_integrals).
template <class S>
void clothoid_integral_series(S k0, S sigma, S s, S& j_re, S& j_im) {
  static constexpr Reciprocals<S> rc{};
  // d_n = c_n s^n with (n+1) d_{n+1} = i (A d_n + B d_{n-1}), A = k0 s, B = sigma s^2.
  const S A = k0 * s;
  const S B = sigma * s * s;
  S dm_re = S(0), dm_im = S(0);  // d_{n-1}
  S d_re = S(1), d_im = S(0);    // d_n
  S sum_re = S(1), sum_im = S(0);
  for (int n = 0; n < 80; ++n) {
    const S t_re = A * d_re + B * dm_re;
    const S t_im = A * d_im + B * dm_im;
    const S inv = rc.v[n + 1];
    const S nd_re = -t_im * inv;  // i * t / (n+1)
    const S nd_im = t_re * inv;
    dm_re = d_re;
    dm_im = d_im;
    d_re = nd_re;
    d_im = nd_im;
    const S w = rc.v[n + 2];
    sum_re += d_re * w;
    sum_im += d_im * w;
    const S mag = m::abs(d_re) + m::abs(d_im) + m::abs(dm_re) + m::abs(dm_im);
    if (n >= 2 && mag <= m::epsilon<S>() * c<S>(0.125)) break;
  }
  j_re = s * sum_re;
  j_im = s * sum_im;
}

/// J(s) for sigma > 0 and a clothoid that is not short, via Fresnel integrals (eq:fresnel_integrals).
template <class S>
void clothoid_integral_fresnel_pos(S k0, S sigma, S s, S& j_re, S& j_im) {
  const S a = m::sqrt(sigma / m::pi<S>());
  const S w0 = k0 / m::sqrt(m::pi<S>() * sigma);
  const S w1 = w0 + a * s;
  const S sw = fresnel_switch<S>();
  if (w0 >= sw || w1 <= -sw) {
    // Both ends far from the inflection point: J = +-(1/a) [g(|w0|) - e^{i psi(s)} g(|w1|)].
    S g0_re, g0_im, g1_re, g1_im;
    fresnel_aux(w0, g0_re, g0_im);
    fresnel_aux(w1, g1_re, g1_im);
    const S ps = k0 * s + sigma * s * s * c<S>(0.5);
    const S cs = m::cos(ps);
    const S sn = m::sin(ps);
    const S e_re = cs * g1_re - sn * g1_im;
    const S e_im = sn * g1_re + cs * g1_im;
    const S sgn = w0 >= sw ? S(1) : S(-1);
    j_re = sgn * (g0_re - e_re) / a;
    j_im = sgn * (g0_im - e_im) / a;
    return;
  }
  S c0, s0, c1, s1;
  fresnel(w0, c0, s0);
  fresnel(w1, c1, s1);
  // e^{i phi}, phi = -k0^2 / (2 sigma) = -(pi/2) w0^2 (reduced modulo 2 pi through w0^2 mod 4).
  const S ph = -m::pi<S>() * c<S>(0.5) * m::fmod(w0 * w0, c<S>(4));
  const S cs = m::cos(ph);
  const S sn = m::sin(ph);
  const S dc = c1 - c0;
  const S ds = s1 - s0;
  j_re = (cs * dc - sn * ds) / a;
  j_im = (sn * dc + cs * ds) / a;
}

}  // namespace detail

/// Local displacement J = int_0^s exp(i (k0 u + sigma u^2 / 2)) du of a curve leaving the origin
/// with heading 0, curvature k0 and sharpness sigma (eq:fresnel_integrals); s >= 0.
template <class S>
void clothoid_integral(S k0_per_m, S sigma_per_m2, S s_m, S& j_re, S& j_im) {
  if (!(s_m > S(0))) {
    j_re = S(0);
    j_im = S(0);
    return;
  }
  // |sigma| s^2 <= eps: the sharpness moves the end by less than s eps, below rounding; computed
  // as the arc, because sqrt(|sigma|/pi) and k0/sqrt(pi |sigma|) would underflow / overflow.
  if (sigma_per_m2 == S(0) || m::abs(sigma_per_m2) * s_m * s_m <= m::epsilon<S>()) {
    const S th = k0_per_m * s_m;
    if (m::abs(th) < c<S>(1e-4)) {
      const S t2 = th * th;
      j_re = s_m * (S(1) - t2 / c<S>(6) + t2 * t2 / c<S>(120));
      j_im = s_m * th * (c<S>(0.5) - t2 / c<S>(24) + t2 * t2 / c<S>(720));
    } else {
      const S h = m::sin(th * c<S>(0.5));
      j_re = m::sin(th) / k0_per_m;
      j_im = c<S>(2) * h * h / k0_per_m;
    }
    return;
  }
  if (k0_per_m == S(0)) {
    // Starts at the inflection point: J = (C(w) +- i S(w)) / a, w = a s, a = sqrt(|sigma|/pi).
    const S a = m::sqrt(m::abs(sigma_per_m2) / m::pi<S>());
    S fc, fs;
    fresnel(a * s_m, fc, fs);
    j_re = fc / a;
    j_im = sigma_per_m2 > S(0) ? fs / a : -fs / a;
    return;
  }
  if (m::abs(k0_per_m) * s_m <= S(1) && m::abs(sigma_per_m2) * s_m * s_m <= S(1)) {
    detail::clothoid_integral_series(k0_per_m, sigma_per_m2, s_m, j_re, j_im);
    return;
  }
  if (sigma_per_m2 > S(0)) {
    detail::clothoid_integral_fresnel_pos(k0_per_m, sigma_per_m2, s_m, j_re, j_im);
  } else {
    // Mirror image: J(k0, sigma) = conj(J(-k0, -sigma)).
    detail::clothoid_integral_fresnel_pos(-k0_per_m, -sigma_per_m2, s_m, j_re, j_im);
    j_im = -j_im;
  }
}

/// Ok if the segment is usable: finite fields, length >= 0, direction +-1 (eq:extended_dubins);
/// else InvalidArgument.
template <class S>
Status segment_status(const Segment<S>& seg) {
  const bool finite = m::isfinite(seg.start.x_m) && m::isfinite(seg.start.y_m) &&
                      m::isfinite(seg.start.psi_rad) && m::isfinite(seg.length_m) &&
                      m::isfinite(seg.kappa_start_per_m) && m::isfinite(seg.sigma_per_m2);
  if (!finite || seg.length_m < S(0)) return Status::InvalidArgument;
  if (seg.direction != 1 && seg.direction != -1) return Status::InvalidArgument;
  return Status::Ok;
}

/// Arc length s clamped to [0, length_m]; non-finite s gives 0 (eq:extended_dubins domain).
template <class S>
S clamp_arc_length(const Segment<S>& seg, S s_m) {
  if (!m::isfinite(s_m)) return S(0);
  const S len = seg.length_m > S(0) ? seg.length_m : S(0);
  return m::clamp(s_m, S(0), len);
}

/// Curvature kappa(s) = kappa_start + sigma s (eq:extended_dubins), s clamped to the segment.
template <class S>
S kappa_at(const Segment<S>& seg, S s_m) {
  switch (seg.type) {
    case SegmentType::Line: return S(0);
    case SegmentType::Arc: return seg.kappa_start_per_m;
    case SegmentType::Clothoid: break;
  }
  return seg.kappa_start_per_m + seg.sigma_per_m2 * clamp_arc_length(seg, s_m);
}

/// Pose reached from `start` along a curve (k0, sigma) of length s whose local displacement J is
/// given: start + R(psi0) J, psi0 + k0 s + sigma s^2/2 (eq:extended_dubins, eq:fresnel_integrals).
/// c0, s0: cos and sin of start.psi_rad, given (a caller that keeps them saves two trig calls).
template <class S>
Pose2<S> apply_local_displacement(const Pose2<S>& start, S c0, S s0, S k0, S sigma, S s, S j_re, S j_im) {
  Pose2<S> p;
  p.x_m = start.x_m + c0 * j_re - s0 * j_im;
  p.y_m = start.y_m + s0 * j_re + c0 * j_im;
  p.psi_rad = start.psi_rad + (k0 + sigma * s * c<S>(0.5)) * s;
  return p;
}

/// apply_local_displacement with cos/sin of start.psi_rad computed here.
template <class S>
Pose2<S> apply_local_displacement(const Pose2<S>& start, S k0, S sigma, S s, S j_re, S j_im) {
  return apply_local_displacement(start, m::cos(start.psi_rad), m::sin(start.psi_rad), k0, sigma, s, j_re, j_im);
}

/// Pose after travelling s: psi = psi0 + d (k0 s + sigma s^2 / 2) (eq:extended_dubins, d the
/// direction), position by the closed-form clothoid integral (eq:fresnel_integrals); heading is
/// not wrapped. c0, s0: cos and sin of seg.start.psi_rad, given (CcTrajectory keeps them per segment).
template <class S>
Pose2<S> pose_at(const Segment<S>& seg, S s_m, S c0, S s0) {
  const S s = clamp_arc_length(seg, s_m);
  S k0 = seg.kappa_start_per_m;
  S sg = seg.sigma_per_m2;
  if (seg.type == SegmentType::Line) {
    k0 = S(0);
    sg = S(0);
  } else if (seg.type == SegmentType::Arc) {
    sg = S(0);
  }
  S j_re, j_im;
  clothoid_integral(k0, sg, s, j_re, j_im);
  if (seg.direction < 0) {
    // Reverse: displacement -conj(J), heading psi0 - (k0 s + sigma s^2/2).
    return apply_local_displacement(seg.start, c0, s0, -k0, -sg, s, -j_re, j_im);
  }
  return apply_local_displacement(seg.start, c0, s0, k0, sg, s, j_re, j_im);
}

/// pose_at with cos/sin of the segment's start heading computed here.
template <class S>
Pose2<S> pose_at(const Segment<S>& seg, S s_m) {
  return pose_at(seg, s_m, m::cos(seg.start.psi_rad), m::sin(seg.start.psi_rad));
}

/// Pose at the end of the segment, pose_at(seg, length_m) (eq:extended_dubins, eq:fresnel_integrals).
template <class S>
Pose2<S> end_pose(const Segment<S>& seg) {
  return pose_at(seg, seg.length_m);
}

}  // namespace planner
}  // namespace ztrack
