// CC turns (Fraichard & Scheuer 2004): forward turns of deflection delta that start on a CC circle
// heading mu inwards from its tangent and end on it heading mu outwards. The end is the start
// rotated about the circle centre by delta + 2 mu, so the chord has direction psi0 + delta/2 and
// length 2 r sin(delta/2 + mu).
//   delta >= delta_min = kappa^2/sigma: clothoid (sigma_max) + arc of length (delta - delta_min)/kappa
//                                       + clothoid (-sigma_max), total 2 kappa/sigma + arc.
//   0 < delta < delta_min: elementary path, two symmetric clothoids of sharpness
//       sigma' = pi D^2 / (r sin(delta/2 + mu))^2,  D = C(x) cos(delta/2) + S(x) sin(delta/2),
//       x = sqrt(delta/pi), each of length sqrt(delta/sigma'), peak curvature sqrt(sigma' delta),
//       which puts the end on the circle; used when sigma' <= sigma_max and kappa' <= kappa_max,
//       else the full turn of deflection delta + 2 pi k (a loop).
//   delta = 0: straight line of length 2 r sin(mu).
// Left turns have positive curvature; a right turn is the mirror image.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/cc_circle.hpp"
#include "ztrack/planner/fresnel.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

namespace detail {
/// Deflection wrapped to [0, 2 pi) without fmod for the small multiples of 2 pi the planner
/// produces (turn deflection delta, sec:CCPath-Tracking).
template <class S>
S wrap_2pi_small(S a) {
  const S tp = m::two_pi<S>();
  if (a >= S(0) && a < tp) return a;
  if (a >= -c<S>(2) * tp && a < c<S>(3) * tp) {
    while (a < S(0)) a += tp;
    while (a >= tp) a -= tp;
    return a;
  }
  return m::wrap_2pi(a);
}
}  // namespace detail

/// Direction of a turn: +1 left (counter-clockwise, kappa > 0), -1 right.
enum class TurnDir : std::int8_t { Left = 1, Right = -1 };

/// Shape of a CC turn.
enum class CcTurnKind : std::uint8_t { Straight, Elementary, Full };

/// A CC turn of one deflection, independent of direction and placement.
template <class S>
struct CcTurn {
  CcTurnKind kind{CcTurnKind::Straight};
  S delta_rad{};          ///< heading change actually made (>= 0; includes any 2 pi loop)
  S length_m{};           ///< total arc length
  S sigma_per_m2{};       ///< sharpness magnitude of the clothoids (sigma_max, or sigma' if elementary)
  S kappa_peak_per_m{};   ///< largest |kappa| along the turn
  S clothoid_length_m{};  ///< length of each of the two clothoids
  S arc_length_m{};       ///< length of the circular arc (Full only)
};

/// Elementary-path sharpness sigma' and clothoid length for deflection delta in (0, delta_min)
/// (F&S 2004 elementary paths, eq:fresnel_integrals); false if it does not exist within the limits.
template <class S>
bool cc_elementary(const CcCircle<S>& cc, S delta_rad, S& sigma_per_m2, S& clothoid_length_m) {
  const S x = m::sqrt(delta_rad / m::pi<S>());
  S fc;
  S fs;
  fresnel(x, fc, fs);
  const S h = delta_rad * c<S>(0.5);
  const S ch = m::cos(h);
  const S sh = m::sin(h);
  const S d = fc * ch + fs * sh;
  if (!(d > S(0))) return false;
  const S half_chord = cc.r_m * (sh * cc.cos_mu + ch * cc.sin_mu);  // r sin(h + mu)
  const S len = x * half_chord / d;  // sqrt(delta / sigma')
  if (!(len > S(0)) || !m::isfinite(len)) return false;
  const S sig = delta_rad / (len * len);
  const S kap = sig * len;
  const S slack = S(1) + c<S>(64) * m::epsilon<S>();
  if (sig > cc.sigma_max_per_m2 * slack || kap > cc.kappa_max_per_m * slack) return false;
  sigma_per_m2 = sig;
  clothoid_length_m = len;
  return true;
}

/// Full CC turn (clothoid, arc, clothoid) of deflection delta >= delta_min (sec:CCPath-Tracking).
template <class S>
CcTurn<S> cc_full_turn(const CcCircle<S>& cc, S delta_rad) {
  CcTurn<S> t;
  t.kind = CcTurnKind::Full;
  t.delta_rad = delta_rad;
  t.sigma_per_m2 = cc.sigma_max_per_m2;
  t.kappa_peak_per_m = cc.kappa_max_per_m;
  t.clothoid_length_m = cc.clothoid_length_m;
  const S arc = (delta_rad - cc.delta_min_rad) / cc.kappa_max_per_m;
  t.arc_length_m = arc > S(0) ? arc : S(0);
  t.length_m = c<S>(2) * t.clothoid_length_m + t.arc_length_m;
  return t;
}

/// Shortest CC turn of deflection delta (wrapped to [0, 2 pi)) that starts and ends on the CC
/// circle (sec:CCPath-Tracking, F&S 2004); non-finite delta -> InvalidArgument and a straight turn.
template <class S>
Status cc_turn(const CcCircle<S>& cc, S delta_rad, CcTurn<S>& out) {
  out = CcTurn<S>{};
  out.length_m = c<S>(2) * cc.r_m * cc.sin_mu;
  if (!m::isfinite(delta_rad)) return Status::InvalidArgument;
  const S d = detail::wrap_2pi_small(delta_rad);
  if (!(d > S(0))) return Status::Ok;  // straight chord, 2 r sin(mu)
  if (d >= cc.delta_min_rad) {
    out = cc_full_turn(cc, d);
    return Status::Ok;
  }
  S sig;
  S len;
  if (cc_elementary(cc, d, sig, len)) {
    out.kind = CcTurnKind::Elementary;
    out.delta_rad = d;
    out.sigma_per_m2 = sig;
    out.clothoid_length_m = len;
    out.kappa_peak_per_m = sig * len;
    out.arc_length_m = S(0);
    out.length_m = c<S>(2) * len;
    return Status::Ok;
  }
  // No elementary path within the limits: loop until the deflection reaches delta_min.
  S dl = d + m::two_pi<S>() * m::floor((cc.delta_min_rad - d) / m::two_pi<S>());
  if (dl < cc.delta_min_rad) dl += m::two_pi<S>();
  out = cc_full_turn(cc, dl);
  return Status::Ok;
}

/// Length of the shortest CC turn of deflection delta (sec:CCPath-Tracking); see cc_turn.
template <class S>
S cc_turn_length(const CcCircle<S>& cc, S delta_rad) {
  CcTurn<S> t;
  (void)cc_turn(cc, delta_rad, t);
  return t.length_m;
}

/// Appends the segments of turn `t` in direction `dir` from `start` (zero-length pieces omitted),
/// chaining each start pose through end_pose (eq:extended_dubins); `end` gets the final pose.
/// CapacityExceeded (path unchanged, end = start) if it does not fit.
template <class S, std::size_t N>
Status append_cc_turn(const CcTurn<S>& t, TurnDir dir, const Pose2<S>& start, CcPath<S, N>& path,
                      Pose2<S>& end) {
  end = start;
  Segment<S> seg[3];
  std::size_t n = 0;
  const S sgn = dir == TurnDir::Left ? S(1) : S(-1);
  if (t.kind == CcTurnKind::Straight) {
    seg[n].type = SegmentType::Line;
    seg[n].length_m = t.length_m;
    ++n;
  } else {
    const S kap = t.kind == CcTurnKind::Full ? t.kappa_peak_per_m : t.sigma_per_m2 * t.clothoid_length_m;
    seg[n].type = SegmentType::Clothoid;
    seg[n].length_m = t.clothoid_length_m;
    seg[n].kappa_start_per_m = S(0);
    seg[n].sigma_per_m2 = sgn * t.sigma_per_m2;
    ++n;
    if (t.arc_length_m > S(0)) {
      seg[n].type = SegmentType::Arc;
      seg[n].length_m = t.arc_length_m;
      seg[n].kappa_start_per_m = sgn * kap;
      ++n;
    }
    seg[n].type = SegmentType::Clothoid;
    seg[n].length_m = t.clothoid_length_m;
    seg[n].kappa_start_per_m = sgn * kap;
    seg[n].sigma_per_m2 = -sgn * t.sigma_per_m2;
    ++n;
  }
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (seg[i].length_m > S(0)) ++used;
  }
  if (path.size() + used > N) return Status::CapacityExceeded;
  Pose2<S> p = start;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(seg[i].length_m > S(0))) continue;
    seg[i].start = p;
    (void)path.push(seg[i]);
    p = end_pose(seg[i]);
  }
  end = p;
  return Status::Ok;
}

}  // namespace planner
}  // namespace ztrack
