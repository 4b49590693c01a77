// Jerk-limited speed profile s(t) over a CC path (docs/speed-profile.md): the
// longitudinal half of the trajectory. v(s) is limited by the cruise speed, the
// acceleration and deceleration limits, the jerk limit (the acceleration is continuous)
// and the lateral acceleration v^2 |kappa| <= lat_accel_max; it starts at v_start and
// ends at rest on the path's end (or keeps cruising when stop_at_end is false).
//
// Construction (build, O(n^2) in the number of speed levels at worst, once): the path is
// cut into intervals of one speed cap each (cruise speed, or sqrt(lat / max |kappa|) over
// a segment: on a clothoid |kappa| is largest at one end, so the cap is conservative);
// every interval gets a plateau speed w_k <= cap_k; between two plateaus an S-curve
// (jerk +-J, acceleration up to A) changes the speed, placed inside the interval of the
// HIGHER plateau (so the speed never exceeds a cap); a plateau is lowered (bisection)
// until its interval holds the transitions placed in it, and the passes repeat until
// nothing changes. Where a path is too short to reach cruise the plateau is the highest
// that fits: a lower peak, never an infeasible profile. Each S-curve is then slid into the
// lower level as far as the exact caps there allow (a turn's clothoid: |kappa| falls toward
// the line), and a level is merged into a faster neighbour whenever that shortens the
// profile (a short, mildly curved level would otherwise force a plateau between two
// S-curves of the same direction). Every plateau and every S-curve (on 64 pieces, the
// larger end speed against the largest |kappa| of the piece) is checked against the exact
// caps, so the lateral limit holds everywhere, not only at samples.
//
// The result is a sequence of constant-jerk phases (t0, s0, v0, a0, j); evaluation at t
// is a binary search over the phase start times (O(log n)) and the closed form
// s = s0 + v0 tau + a0 tau^2/2 + j tau^3/6. Fixed capacity P phases, allocation-free.
//
// Cusps (docs/reverse-and-cusps.md): a path whose segments change direction of travel
// (Segment::direction, CC-Reeds-Shepp) is cut into runs of one direction each. Every run is
// profiled as above, from rest (the first from v_start) to rest at its end (the last one to
// rest or cruise, as stop_at_end says), s being the distance travelled u; between two runs the
// profile rests at the cusp for cusp_dwell_s (the gear change), then restarts from rest. So
// v = 0 with a = 0 at every cusp, and the acceleration stays continuous (jerk-limited) there.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace trajectory {

/// Limits of a speed profile (the scenario's trajectory.profile, plus the cruise speed).
template <class S>
struct ProfileLimits {
  S speed_m_s{c<S>(5)};           ///< cruise speed, > 0
  S v_start_m_s{c<S>(0)};         ///< speed at s = 0, in [0, speed]
  S accel_max_m_s2{c<S>(1.5)};    ///< > 0
  S decel_max_m_s2{c<S>(2)};      ///< > 0 (a magnitude)
  S jerk_max_m_s3{c<S>(2)};       ///< > 0
  S lat_accel_max_m_s2{c<S>(2)};  ///< v^2 |kappa| bound, > 0
  bool stop_at_end{true};         ///< end at rest on the last point (else cruise on)
  S cusp_dwell_s{c<S>(0.5)};      ///< rest at each cusp (direction change) before restarting, >= 0
};

/// One constant-jerk phase, valid from t0_s to the next phase's t0_s.
template <class S>
struct ProfilePhase {
  S t0_s{};
  S s0_m{};
  S v0_m_s{};
  S a0_m_s2{};
  S j_m_s3{};
};

/// Arc length and its time derivatives at one instant.
template <class S>
struct ProfileState {
  S s_m{};
  S v_m_s{};
  S a_m_s2{};
  S j_m_s3{};
};

/// Jerk-limited velocity change from v0 to v1 (S-curve): jerk phases of tj_s each with a
/// constant-acceleration phase of ta_s between them; peak acceleration a_peak.
template <class S>
struct SCurve {
  S tj_s{};
  S ta_s{};
  S a_peak_m_s2{};
  S duration_s{};
  S distance_m{};
};

/// S-curve from v0 to v1 under |a| <= A, |j| <= J: dv >= A^2/J: T = dv/A + A/J, else
/// T = 2 sqrt(dv/J); distance (v0 + v1)/2 T (the curve is point-symmetric). Cost: one sqrt.
template <class S>
SCurve<S> s_curve(S v0_m_s, S v1_m_s, S a_max_m_s2, S j_max_m_s3) {
  SCurve<S> c_out;
  const S dv = m::abs(v1_m_s - v0_m_s);
  if (!(dv > S(0))) return c_out;
  if (dv >= a_max_m_s2 * a_max_m_s2 / j_max_m_s3) {
    c_out.tj_s = a_max_m_s2 / j_max_m_s3;
    c_out.ta_s = m::max(S(0), dv / a_max_m_s2 - c_out.tj_s);
    c_out.a_peak_m_s2 = a_max_m_s2;
  } else {
    c_out.tj_s = m::sqrt(dv / j_max_m_s3);
    c_out.a_peak_m_s2 = j_max_m_s3 * c_out.tj_s;
  }
  c_out.duration_s = c<S>(2) * c_out.tj_s + c_out.ta_s;
  c_out.distance_m = c<S>(0.5) * (v0_m_s + v1_m_s) * c_out.duration_s;
  return c_out;
}

/// Speed cap of a segment: min(cruise, sqrt(lat / max |kappa|)) with max |kappa| at the
/// segment's ends (|kappa| is linear in s on a clothoid, constant on arcs and lines).
template <class S>
S segment_speed_cap(const planner::Segment<S>& seg, S speed_m_s, S lat_accel_max_m_s2) {
  const S k = m::max(m::abs(planner::kappa_at(seg, S(0))), m::abs(planner::kappa_at(seg, seg.length_m)));
  if (!(k > S(0))) return speed_m_s;
  return m::min(speed_m_s, m::sqrt(lat_accel_max_m_s2 / k));
}

/// Ok iff the limits are finite, in range (v_start in [0, speed], the four limits > 0, the
/// cusp dwell >= 0).
template <class S>
Status validate(const ProfileLimits<S>& l) {
  const bool finite = m::isfinite(l.speed_m_s) && m::isfinite(l.v_start_m_s) && m::isfinite(l.accel_max_m_s2) &&
                      m::isfinite(l.decel_max_m_s2) && m::isfinite(l.jerk_max_m_s3) &&
                      m::isfinite(l.lat_accel_max_m_s2) && m::isfinite(l.cusp_dwell_s);
  if (!finite || !(l.speed_m_s > S(0)) || l.v_start_m_s < S(0) || l.v_start_m_s > l.speed_m_s ||
      !(l.accel_max_m_s2 > S(0)) || !(l.decel_max_m_s2 > S(0)) || !(l.jerk_max_m_s3 > S(0)) ||
      !(l.lat_accel_max_m_s2 > S(0)) || l.cusp_dwell_s < S(0)) {
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

/// s(t) of a jerk-limited speed profile, at most P constant-jerk phases (4 per speed level
/// plus 4 suffice: capacity 4 N + 4 for an N-segment path).
template <class S, std::size_t P>
class SpeedProfile {
 public:
  static constexpr std::size_t capacity = P;

  /// Builds the profile over `path` under `lim` (see the file comment). InvalidArgument for
  /// bad limits, an empty path, v_start above the first cap, or a start too fast to stop
  /// (or slow down for a curve) within the path; CapacityExceeded when more than P phases
  /// are needed. On error the profile is unbuilt. A path that changes direction is profiled run
  /// by run (rest at every cusp, file comment); when `run_start_s` / `run_first_segment` are
  /// given they receive, per run k < runs(), the time at which it begins (0 for the first run,
  /// the instant of the stop at cusp k for the others: the reference's direction switches then)
  /// and its first segment. Cost per run: one plan is O(L^2 x 60) for L levels plus
  /// O(L x 24 x 64) cap checks; the merging tries at most 2 L plans per round, L rounds.
  template <std::size_t N>
  Status build(const planner::CcPath<S, N>& path, const ProfileLimits<S>& lim,
               std::array<S, N>* run_start_s = nullptr, std::array<std::size_t, N>* run_first_segment = nullptr) {
    ready_ = false;
    count_ = 0;
    runs_ = 0;
    if (validate<S>(lim) != Status::Ok || path.empty()) return Status::InvalidArgument;
    std::array<S, N> seg_s{};
    S total = S(0);
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (planner::segment_status(path[i]) != Status::Ok) return Status::InvalidArgument;
      seg_s[i] = total;
      total += path[i].length_m;
    }
    if (!m::isfinite(total)) return Status::InvalidArgument;
    std::size_t first = 0;
    S t_begin = S(0);
    S t_switch = S(0);
    while (first < path.size()) {
      // The run: the segments up to the next one of positive length in the other direction.
      const std::int8_t dir = run_direction(path, first);
      std::size_t last = first + 1;
      while (last < path.size() && !(path[last].length_m > S(0) && path[last].direction != dir)) ++last;
      ProfileLimits<S> rl = lim;
      if (first > 0) rl.v_start_m_s = S(0);
      if (last < path.size()) rl.stop_at_end = true;
      if (run_start_s != nullptr) (*run_start_s)[runs_] = t_switch;
      if (run_first_segment != nullptr) (*run_first_segment)[runs_] = first;
      const S s1 = last < path.size() ? seg_s[last] : total;
      S t_end = S(0);
      lim_ = rl;
      const Status st = build_run(path, seg_s, first, last, s1, t_begin, t_end);
      lim_ = lim;
      if (st != Status::Ok) {
        count_ = 0;
        runs_ = 0;
        return st;
      }
      ++runs_;
      t_switch = t_end;
      t_begin = t_end + (last < path.size() ? lim.cusp_dwell_s : S(0));
      first = last;
    }
    length_m_ = total;
    ready_ = true;
    return Status::Ok;
  }

  /// Number of runs of one direction of travel (cusps + 1) of the last successful build().
  std::size_t runs() const { return ready_ ? runs_ : 0; }

  /// s, v, a, j at t_s (closed form of the phase containing t; O(log phases)). Before t = 0:
  /// rest at s = 0 for v_start = 0, else the line s = v_start t. After the last phase:
  /// rest at the end (stop_at_end) or the last level's cruise.
  ProfileState<S> at(S t_s) const {
    ProfileState<S> out;
    if (!ready_ || count_ == 0) return out;
    if (t_s < S(0)) {
      out.v_m_s = lim_.v_start_m_s;
      out.s_m = lim_.v_start_m_s * t_s;
      return out;
    }
    const ProfilePhase<S>& p = phases_[find(t_s)];
    const S tau = t_s - p.t0_s;
    out.j_m_s3 = p.j_m_s3;
    out.a_m_s2 = p.a0_m_s2 + p.j_m_s3 * tau;
    out.v_m_s = p.v0_m_s + tau * (p.a0_m_s2 + c<S>(0.5) * p.j_m_s3 * tau);
    out.s_m = p.s0_m + tau * (p.v0_m_s + tau * (c<S>(0.5) * p.a0_m_s2 + p.j_m_s3 * tau / c<S>(6)));
    if (out.v_m_s < S(0)) out.v_m_s = S(0);  // rounding at the end of a stop
    return out;
  }

  /// Time to reach the end of the path (the stop, or where the last level's cruise passes it), seconds.
  S duration_s() const { return ready_ ? duration_s_ : S(0); }
  /// Path length L covered by the profile, metres.
  S length_m() const { return ready_ ? length_m_ : S(0); }
  /// Speed at the end of the path (0 with stop_at_end).
  S v_end_m_s() const { return ready_ ? v_end_m_s_ : S(0); }
  /// The limits in use.
  const ProfileLimits<S>& limits() const { return lim_; }
  /// Number of phases.
  std::size_t size() const { return ready_ ? count_ : 0; }
  /// Phase i (i < size()).
  const ProfilePhase<S>& phase(std::size_t i) const { return phases_[i]; }
  /// True after a successful build().
  bool ready() const { return ready_; }

 private:
  /// Direction of travel of the run starting at segment `first`: that of its first segment of
  /// positive length (of `first` itself if there is none).
  template <std::size_t N>
  static std::int8_t run_direction(const planner::CcPath<S, N>& path, std::size_t first) {
    for (std::size_t i = first; i < path.size(); ++i) {
      if (path[i].length_m > S(0)) return path[i].direction;
    }
    return path[first].direction;
  }

  /// Profiles the run of segments [first, last) (arc lengths seg_s[first] to s_end) from t_begin
  /// under lim_ (v_start, stop_at_end of the run) and appends its phases; t_end_out: the time it
  /// reaches its end. Errors as build().
  template <std::size_t N>
  Status build_run(const planner::CcPath<S, N>& path, const std::array<S, N>& seg_s, std::size_t first,
                   std::size_t last, S s_end, S t_begin, S& t_end_out) {
    const ProfileLimits<S>& lim = lim_;
    // Speed levels: consecutive segments of equal cap merge; zero-length segments are skipped.
    std::array<S, N> len{};
    std::array<S, N> cap{};
    std::size_t n = 0;
    const S tol = c<S>(1e-6) * lim.speed_m_s;
    S total = S(0);
    for (std::size_t i = first; i < last; ++i) {
      const planner::Segment<S>& seg = path[i];
      total += seg.length_m;
      if (!(seg.length_m > S(0))) continue;
      const S ck = segment_speed_cap<S>(seg, lim.speed_m_s, lim.lat_accel_max_m_s2);
      if (n > 0 && m::abs(ck - cap[n - 1]) <= tol) {
        len[n - 1] += seg.length_m;
        cap[n - 1] = m::min(cap[n - 1], ck);
        continue;
      }
      len[n] = seg.length_m;
      cap[n] = ck;
      ++n;
    }
    if (n == 0 || !m::isfinite(total)) return Status::InvalidArgument;
    const S s_begin = seg_s[first];
    if (lim.v_start_m_s > cap[0] + tol) return Status::InvalidArgument;
    // Plan on the levels; then merge a level into a faster neighbour while that shortens the
    // profile and keeps it under the exact caps (a short, mildly curved level otherwise forces
    // a plateau between two S-curves of the same direction).
    S best = S(0);
    Status st = plan(path, seg_s, n, len, cap, s_begin, s_end, t_begin, false, best);
    if (st != Status::Ok) return st;
    bool improved = true;
    for (std::size_t round = 0; improved && n > 1 && round < N; ++round) {
      improved = false;
      for (std::size_t k = 0; k < n && !improved; ++k) {
        for (int dir = -1; dir <= 1 && !improved; dir += 2) {
          if ((dir < 0 && k == 0) || (dir > 0 && k + 1 >= n)) continue;
          const std::size_t j = dir < 0 ? k - 1 : k + 1;
          if (!(cap[j] > cap[k])) continue;
          std::array<S, N> len2{};
          std::array<S, N> cap2{};
          std::size_t n2 = 0;
          for (std::size_t q = 0; q < n; ++q) {
            if (q == k) continue;
            len2[n2] = len[q] + (q == j ? len[k] : S(0));
            cap2[n2] = cap[q];
            ++n2;
          }
          S dur = S(0);
          if (plan(path, seg_s, n2, len2, cap2, s_begin, s_end, t_begin, false, dur) == Status::Ok && dur < best) {
            len = len2;
            cap = cap2;
            n = n2;
            best = dur;
            improved = true;
          }
        }
      }
    }
    st = plan(path, seg_s, n, len, cap, s_begin, s_end, t_begin, true, best);
    if (st != Status::Ok) return st;
    t_end_out = best;
    return Status::Ok;
  }


  /// Plateau speeds, slides and phases for the levels (len, cap) of the run from arc length
  /// s_begin (at time t_begin) to total (file comment). With store the phases are appended, else
  /// only the end time is computed (duration_out); Infeasible when a piece of the result exceeds
  /// the exact caps, InvalidArgument when the start cannot fit.
  template <std::size_t N>
  Status plan(const planner::CcPath<S, N>& path, const std::array<S, N>& seg_s, std::size_t n,
              const std::array<S, N>& len, const std::array<S, N>& cap, S s_begin, S total, S t_begin, bool store,
              S& duration_out) {
    const ProfileLimits<S>& lim = lim_;
    std::array<S, N> w{};
    for (std::size_t k = 0; k < n; ++k) w[k] = cap[k];
    w[0] = m::max(w[0], lim.v_start_m_s);
    // Lower plateaus until every interval holds its transitions (fixpoint, monotone in w).
    bool changed = true;
    for (std::size_t pass = 0; changed && pass < 4 * n + 8; ++pass) {
      changed = false;
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = (pass % 2 == 0) ? q : n - 1 - q;
        if (fits(k, n, w[k], w, len)) continue;
        S lo = (k == 0) ? lim.v_start_m_s : S(0);
        if (!fits(k, n, lo, w, len)) return Status::InvalidArgument;
        S hi = w[k];
        for (int it = 0; it < 60; ++it) {
          const S mid = c<S>(0.5) * (lo + hi);
          if (fits(k, n, mid, w, len)) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
        w[k] = lo;
        changed = true;
      }
    }
    if (changed) return Status::InvalidArgument;
    // Each boundary's S-curve lies in the higher level; slide it into the lower level as far
    // as the exact caps there allow (on a turn's clothoid |kappa| falls toward the line), at
    // most half of the lower level's free plateau.
    std::array<S, N> free_m{};
    std::array<S, N> level_s{};
    {
      S acc = s_begin;
      for (std::size_t k = 0; k < n; ++k) {
        level_s[k] = acc;
        acc += len[k];
        free_m[k] = len[k] - used(k, n, w[k], w);
      }
    }
    std::array<S, N> over{};  // over[k]: slide of the curve between levels k and k+1
    for (std::size_t k = 0; k + 1 < n; ++k) {
      if (w[k] == w[k + 1]) continue;
      const bool down = w[k] > w[k + 1];
      const std::size_t lower = down ? k + 1 : k;
      const S o_max = m::max(S(0), c<S>(0.5) * free_m[lower]);
      if (!(o_max > S(0))) continue;
      const S b = level_s[k + 1];
      S lo = S(0), hi = o_max;
      if (slide_ok(path, seg_s, b, hi, w[k], w[k + 1], down)) {
        lo = hi;
      } else {
        for (int it = 0; it < 24; ++it) {
          const S mid = c<S>(0.5) * (lo + hi);
          if (slide_ok(path, seg_s, b, mid, w[k], w[k + 1], down)) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
      }
      over[k] = lo;
    }
    // Phases, level by level: plateau of level k, then the curve to level k + 1 (or the stop).
    ProfilePhase<S> cur;
    cur.t0_s = t_begin;
    cur.s0_m = s_begin;
    cur.v0_m_s = lim.v_start_m_s;
    if (w[0] > lim.v_start_m_s) {
      const Status es = emit_curve(path, seg_s, store, cur, lim.v_start_m_s, w[0], lim.accel_max_m_s2);
      if (es != Status::Ok) return es;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const S s_end = level_s[k] + len[k];
      S next_start = s_end;  // where the next curve starts
      S v_next = w[k];
      bool has_curve = false;
      S a_lim = lim.accel_max_m_s2;
      if (k + 1 < n) {
        v_next = w[k + 1];
        has_curve = w[k] != w[k + 1];
        if (w[k] > w[k + 1]) {
          a_lim = lim.decel_max_m_s2;
          next_start = s_end + over[k] - s_curve<S>(w[k], v_next, a_lim, lim.jerk_max_m_s3).distance_m;
        } else {
          next_start = s_end - over[k];
        }
      } else if (lim.stop_at_end && w[k] > S(0)) {
        v_next = S(0);
        has_curve = true;
        a_lim = lim.decel_max_m_s2;
        next_start = s_end - s_curve<S>(w[k], S(0), a_lim, lim.jerk_max_m_s3).distance_m;
      }
      const S plateau = next_start - cur.s0_m;
      if (plateau > S(0) && w[k] > S(0)) {
        if (!region_ok(path, seg_s, cur.s0_m, next_start, w[k])) return Status::Infeasible;
        if (store && push_phase(cur) != Status::Ok) return Status::CapacityExceeded;
        cur.t0_s += plateau / w[k];
        cur.s0_m += plateau;
      }
      cur.s0_m = m::max(cur.s0_m, next_start);  // snap rounding
      if (has_curve) {
        const Status es = emit_curve(path, seg_s, store, cur, w[k], v_next, a_lim);
        if (es != Status::Ok) return es;
      }
    }
    duration_out = cur.t0_s;
    if (!store) return Status::Ok;
    length_m_ = total;
    duration_s_ = cur.t0_s;
    v_end_m_s_ = cur.v0_m_s;
    // The final phase: rest, or the cruise of the last level on (run-out).
    cur.s0_m = total;
    cur.a0_m_s2 = S(0);
    cur.j_m_s3 = S(0);
    return push_phase(cur);
  }

  /// Distance the transitions placed in level k take at plateau speed wk (the S-curves to
  /// lower neighbours, the start's and the stop's).
  template <std::size_t N>
  S used(std::size_t k, std::size_t n, S wk, const std::array<S, N>& w) const {
    const S left = (k == 0) ? lim_.v_start_m_s : w[k - 1];
    S d = S(0);
    if (wk > left) d += s_curve<S>(left, wk, lim_.accel_max_m_s2, lim_.jerk_max_m_s3).distance_m;
    if (k + 1 < n) {
      if (wk > w[k + 1]) d += s_curve<S>(wk, w[k + 1], lim_.decel_max_m_s2, lim_.jerk_max_m_s3).distance_m;
    } else if (lim_.stop_at_end) {
      d += s_curve<S>(wk, S(0), lim_.decel_max_m_s2, lim_.jerk_max_m_s3).distance_m;
    }
    return d;
  }

  /// True when level k holds its transitions at plateau speed wk.
  template <std::size_t N>
  bool fits(std::size_t k, std::size_t n, S wk, const std::array<S, N>& w, const std::array<S, N>& len) const {
    return used(k, n, wk, w) <= len[k] * (S(1) + c<S>(16) * m::epsilon<S>());
  }

  /// True when the S-curve between levels of speeds (w_a before b, w_b after b), slid by o
  /// into the lower level, stays under the exact caps there (64 samples of the curve).
  template <std::size_t N>
  bool slide_ok(const planner::CcPath<S, N>& path, const std::array<S, N>& seg_s, S b, S o, S w_a, S w_b,
                bool down) const {
    const S a_lim = down ? lim_.decel_max_m_s2 : lim_.accel_max_m_s2;
    const SCurve<S> sc = s_curve<S>(w_a, w_b, a_lim, lim_.jerk_max_m_s3);
    const S J = (down ? S(-1) : S(1)) * lim_.jerk_max_m_s3;
    // The curve starts at s0: a down curve ends at b + o, an up curve starts at b - o.
    const S s0 = down ? b + o - sc.distance_m : b - o;
    // Between b and the curve the higher level's plateau reaches into the lower level.
    if (down && s0 > b && !region_ok(path, seg_s, b, s0, w_a)) return false;
    if (!down && s0 + sc.distance_m < b && !region_ok(path, seg_s, s0 + sc.distance_m, b, w_b)) return false;
    // The curve on 64 pieces: on each piece in the lower level the larger end speed must be
    // under the exact cap of the whole piece (conservative, exact in kappa).
    S x_prev = S(0), v_prev = w_a;
    for (int i = 1; i <= 64; ++i) {
      const S tau = sc.duration_s * static_cast<S>(i) / c<S>(64);
      S x = S(0), v = S(0);
      curve_state(sc, w_a, J, tau, x, v);
      const S p0 = s0 + x_prev, p1 = s0 + x;
      const S lo_s = down ? m::max(p0, b) : p0;
      const S hi_s = down ? p1 : m::min(p1, b);
      if (lo_s < hi_s && !region_ok(path, seg_s, lo_s, hi_s, m::max(v, v_prev))) return false;
      x_prev = x;
      v_prev = v;
    }
    return true;
  }

  /// True when speed v is under the exact cap on [p0, p1): |kappa| is linear on each
  /// segment, so its largest values are at p0, p1 and the segment joints between (exact, up
  /// to a relative 1e-9 + 64 eps for rounding). A segment starting at p1 is left to the next
  /// piece, which starts there with its own speed (a curve ending on the joint of a line and an
  /// arc was refused: its larger end speed was checked against the arc). Cost O(log n + joints
  /// in the range).
  template <std::size_t N>
  bool region_ok(const planner::CcPath<S, N>& path, const std::array<S, N>& seg_s, S p0, S p1, S v) const {
    const S lat = lim_.lat_accel_max_m_s2 * (S(1) + c<S>(1e-9)) + c<S>(64) * m::epsilon<S>();
    const S v2 = v * v;
    std::size_t lo = 0, hi = path.size();
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (seg_s[mid] <= p0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    for (std::size_t i = lo; i < path.size() && (i == lo || seg_s[i] < p1); ++i) {
      const planner::Segment<S>& seg = path[i];
      const S a = m::clamp(p0 - seg_s[i], S(0), seg.length_m);
      const S e = m::clamp(p1 - seg_s[i], S(0), seg.length_m);
      if (v2 * m::abs(planner::kappa_at(seg, a)) > lat) return false;
      if (v2 * m::abs(planner::kappa_at(seg, e)) > lat) return false;
    }
    // 1e-9 alone rounds away in float (a 30 m line at 3.3 m/s was refused: the up curve's last
    // sample lands 2 ulp above the cruise speed).
    return !(v > lim_.speed_m_s * (S(1) + c<S>(1e-9) + c<S>(64) * m::epsilon<S>()));
  }

  /// Distance x and speed v at time tau into the S-curve sc from v0 with jerk J (signed).
  static void curve_state(const SCurve<S>& sc, S v0, S J, S tau, S& x, S& v) {
    const S d[3] = {sc.tj_s, sc.ta_s, sc.tj_s};
    const S j[3] = {J, S(0), -J};
    S a = S(0);
    x = S(0);
    v = v0;
    S left = tau;
    for (int i = 0; i < 3 && left > S(0); ++i) {
      const S h = m::min(left, d[i]);
      x += h * (v + h * (c<S>(0.5) * a + j[i] * h / c<S>(6)));
      v += h * (a + c<S>(0.5) * j[i] * h);
      a += j[i] * h;
      left -= h;
    }
  }

  /// Appends the S-curve from v0 to v1 (acceleration limit a_max) to the phases (if store),
  /// advancing cur; Infeasible if a piece of it exceeds the exact caps (64 pieces, as slide_ok).
  template <std::size_t N>
  Status emit_curve(const planner::CcPath<S, N>& path, const std::array<S, N>& seg_s, bool store,
                    ProfilePhase<S>& cur, S v0, S v1, S a_max) {
    const SCurve<S> sc = s_curve<S>(v0, v1, a_max, lim_.jerk_max_m_s3);
    const S sgn = v1 > v0 ? S(1) : S(-1);
    const S J = sgn * lim_.jerk_max_m_s3;
    {
      S x_prev = S(0), v_prev = v0;
      for (int i = 1; i <= 64; ++i) {
        const S tau = sc.duration_s * static_cast<S>(i) / c<S>(64);
        S x = S(0), v = S(0);
        curve_state(sc, v0, J, tau, x, v);
        if (!region_ok(path, seg_s, cur.s0_m + x_prev, cur.s0_m + x, m::max(v, v_prev))) return Status::Infeasible;
        x_prev = x;
        v_prev = v;
      }
    }
    cur.v0_m_s = v0;
    cur.a0_m_s2 = S(0);
    const S durations[3] = {sc.tj_s, sc.ta_s, sc.tj_s};
    const S jerks[3] = {J, S(0), -J};
    for (int i = 0; i < 3; ++i) {
      if (!(durations[i] > S(0))) continue;
      cur.j_m_s3 = jerks[i];
      if (store && push_phase(cur) != Status::Ok) return Status::CapacityExceeded;
      const S tau = durations[i];
      cur.s0_m += tau * (cur.v0_m_s + tau * (c<S>(0.5) * cur.a0_m_s2 + cur.j_m_s3 * tau / c<S>(6)));
      cur.v0_m_s += tau * (cur.a0_m_s2 + c<S>(0.5) * cur.j_m_s3 * tau);
      cur.a0_m_s2 += cur.j_m_s3 * tau;
      cur.t0_s += tau;
    }
    cur.v0_m_s = v1;  // exact end state of the curve
    cur.a0_m_s2 = S(0);
    cur.j_m_s3 = S(0);
    return Status::Ok;
  }

  /// Appends cur as a phase (a plateau when its jerk and acceleration are zero).
  Status push_phase(const ProfilePhase<S>& cur) {
    if (count_ >= P) return Status::CapacityExceeded;
    ProfilePhase<S> p = cur;
    if (count_ > 0 && phases_[count_ - 1].t0_s == p.t0_s) {
      phases_[count_ - 1] = p;  // a zero-duration phase is replaced
      return Status::Ok;
    }
    phases_[count_++] = p;
    return Status::Ok;
  }

  /// Last phase with t0 <= t (t >= 0): right-continuous at phase joints.
  std::size_t find(S t_s) const {
    std::size_t lo = 0, hi = count_;
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (phases_[mid].t0_s <= t_s) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo;
  }

  std::array<ProfilePhase<S>, P> phases_{};
  std::size_t count_{0};
  std::size_t runs_{0};
  ProfileLimits<S> lim_{};
  S length_m_{};
  S duration_s_{};
  S v_end_m_s_{};
  bool ready_{false};
};

}  // namespace trajectory
}  // namespace ztrack
