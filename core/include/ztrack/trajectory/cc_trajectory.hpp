// Time-indexed continuous-curvature trajectory (sec:CCPath-Tracking).
//
// A CC path (lines, arcs, clothoids, parametrised by arc length s) is driven at a
// constant speed v > 0, so s = v t (eq:trajectory_spacing). Along a segment the
// extended Dubins states (eq:extended_dubins) are closed form:
//     psi(s)   = psi_0 + kappa_0 s + sigma_s s^2 / 2,    kappa(s) = kappa_0 + sigma_s s
// with sigma_s the sharpness per arc length (NOTES erratum 3; the time rate is
// sigma_t = v sigma_s) and the time derivatives of the position are
//     dp   = v [cos psi, sin psi]
//     ddp  = v^2 kappa [-sin psi, cos psi]
//     dddp = v^3 sigma_s [-sin psi, cos psi] - v^3 kappa^2 [cos psi, sin psi]
// (so the angular acceleration on a clothoid is v^2 sigma_s, NOTES erratum 4).
//
// Time indexing: segment i starts at t_i = s_i / v (s_i the cumulative length).
// Lookup is a binary search over t_i; at a joint the segment that starts there is
// used, so every derivative is right-continuous (NOTES erratum 6).
// Outside [0, duration): for t < 0 the reference is the straight line through the
// start pose, run backwards at speed v; for t >= duration it runs out on the straight
// line along the final heading at speed v. Both have kappa = sigma = 0, so ddp and
// dddp are zero there and v_r = v never drops (NOTES erratum 7).
//
// With a speed profile (build(path, ProfileLimits), docs/speed-profile.md) the path is
// driven by the jerk-limited s(t) of speed_profile.hpp instead: with T = [cos psi, sin psi],
// N = [-sin psi, cos psi], v = ds/dt, a, j and sigma = dkappa/ds (chain rule)
//     dp = T v,  ddp = T a + N kappa v^2,  dddp = T (j - kappa^2 v^3) + N (3 kappa v a + sigma v^3)
// and the samples carry the path geometry (ReferenceDerivatives::has_path) so that the
// flat states stay defined at v = 0. Before t = 0 the reference rests on the start (or runs
// in at v_start); after the stop it rests on the end pose (at_goal), or, without
// stop_at_end, runs out at the last level's speed.
//
// Both directions of travel (docs/reverse-and-cusps.md): a segment of direction d = -1 is driven
// backwards, u = s the distance travelled, psi the vehicle's heading and kappa its steering
// curvature, dp/du = d [cos psi, sin psi], dpsi/du = d kappa. In the frame of travel
// theta = psi + pi (d = -1), kappa_m = d kappa, sigma_m = d sigma the curve is an ordinary
// forward one (dp/du = [cos theta, sin theta], dtheta/du = kappa_m), so the chain rule above
// holds with (theta, kappa_m, sigma_m) for T, N, kappa, sigma; the samples carry direction d and
// that frame (ReferenceDerivatives::psi_rad = theta, kappa_per_m = kappa_m), which is the
// mirrored vehicle's of the tracker. The profiled build stops at every cusp (direction change):
// the direction switches at the instant of the stop, the reference rests there for
// cusp_dwell_s (at_cusp) and restarts from rest. A constant-speed build refuses reverse
// segments (it cannot stop).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/speed_profile.hpp"
#include "ztrack/trajectory/trajectory_sample.hpp"

namespace ztrack {
namespace trajectory {

/// Speed-profile phases that always suffice for an N-segment path (speed_profile.hpp).
/// (4 per speed level and 4 per run of one direction: 8 N + 4 covers any number of cusps.)
constexpr std::size_t profile_capacity(std::size_t n_segments) { return 8 * n_segments + 4; }

/// A CC path of at most N segments indexed by time at constant speed (sec:CCPath-Tracking),
/// or by a speed profile of at most P phases (P = 0, the default, has no profile and costs
/// no memory: build(path, ProfileLimits) then reports CapacityExceeded; use
/// P = profile_capacity(N)).
template <class S, std::size_t N, std::size_t P = 0>
class CcTrajectory {
 public:
  static constexpr std::size_t capacity = N;

  /// Copies `path`, checks it and precomputes start times t_i = s_i / v (eq:trajectory_spacing).
  /// InvalidArgument (trajectory left unbuilt) for v <= 0 or not finite, an empty path,
  /// a segment with a non-finite field or negative length, consecutive segments whose
  /// end and start poses disagree by more than a position/heading tolerance (or whose
  /// closed-form end pose is not finite), a non-finite end pose of the last segment, or a
  /// reverse segment (direction -1: only a speed profile can stop at a cusp).
  Status build(const planner::CcPath<S, N>& path, S speed_m_s) {
    profiled_ = false;
    runs_ = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].direction != 1) {
        ready_ = false;
        return Status::InvalidArgument;
      }
    }
    return build_path(path, speed_m_s);
  }

  /// Builds the trajectory with the jerk-limited speed profile of `lim` (speed_profile.hpp):
  /// the path checks of build() plus the profile's (InvalidArgument / CapacityExceeded).
  /// Cost: O(n) checks plus the profile's construction.
  Status build(const planner::CcPath<S, N>& path, const ProfileLimits<S>& lim) {
    profiled_ = false;
    runs_ = 0;
    const Status st = build_path(path, lim.speed_m_s);
    if (st != Status::Ok) return st;
    if constexpr (P == 0) {
      ready_ = false;  // no phase memory: bad limits are still named first
      return validate<S>(lim) != Status::Ok ? Status::InvalidArgument : Status::CapacityExceeded;
    } else {
      const Status ps = profile_.build(path, lim, &run_start_s_, &run_first_);
      if (ps != Status::Ok) {
        ready_ = false;
        return ps;
      }
      runs_ = profile_.runs();
      for (std::size_t k = 0; k < runs_; ++k) run_dir_[k] = direction_from(run_first_[k]);
    }
    profiled_ = true;
    duration_s_ = profile_.duration_s();
    return Status::Ok;
  }

 private:
  /// The path checks and the constant-speed time indexing of build() (eq:trajectory_spacing).
  Status build_path(const planner::CcPath<S, N>& path, S speed_m_s) {
    ready_ = false;
    if (!m::isfinite(speed_m_s) || !(speed_m_s > S(0))) return Status::InvalidArgument;
    if (path.empty()) return Status::InvalidArgument;
    S total_m = S(0);
    S scale_m = S(1);
    for (std::size_t i = 0; i < path.size(); ++i) {
      const planner::Segment<S>& seg = path[i];
      if (planner::segment_status(seg) != Status::Ok) return Status::InvalidArgument;
      total_m += seg.length_m;
      scale_m = m::max(scale_m, m::max(m::abs(seg.start.x_m), m::abs(seg.start.y_m)));
    }
    scale_m = m::max(scale_m, total_m);
    if (!m::isfinite(total_m) || !m::isfinite(total_m / speed_m_s)) return Status::InvalidArgument;
    // Joints must meet: tolerance sqrt(eps) relative to the path's size.
    const S tol_m = m::sqrt(m::epsilon<S>()) * scale_m;
    const S tol_rad = m::sqrt(m::epsilon<S>()) * m::max(S(1), total_m * max_abs_kappa(path));
    // Written as !(err <= tol) so that a non-finite closed-form end pose (finite fields can
    // overflow it, e.g. an absurd sharpness) is refused rather than passing every comparison.
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Pose2<S> e = planner::end_pose(path[i]);
      const Pose2<S>& b = path[i + 1].start;
      if (!(m::hypot(e.x_m - b.x_m, e.y_m - b.y_m) <= tol_m)) return Status::InvalidArgument;
      if (!(m::abs(m::wrap_pi(e.psi_rad - b.psi_rad)) <= tol_rad)) return Status::InvalidArgument;
    }
    const Pose2<S> end = planner::end_pose(path[path.size() - 1]);
    if (!m::isfinite(end.x_m) || !m::isfinite(end.y_m) || !m::isfinite(end.psi_rad)) {
      return Status::InvalidArgument;
    }
    path_ = path;
    speed_m_s_ = speed_m_s;
    S s_m = S(0);
    for (std::size_t i = 0; i < path.size(); ++i) {
      t_start_s_[i] = s_m / speed_m_s;
      s_start_m_[i] = s_m;
      cos_start_[i] = m::cos(path[i].start.psi_rad);
      sin_start_[i] = m::sin(path[i].start.psi_rad);
      s_m += path[i].length_m;
    }
    length_m_ = s_m;
    duration_s_ = s_m / speed_m_s;
    end_pose_ = end;
    cos_end_ = m::cos(end.psi_rad);
    sin_end_ = m::sin(end.psi_rad);
    ready_ = true;
    return Status::Ok;
  }

 public:

  /// x_r(t) and its first three time derivatives at t_s (eq:extended_dubins with s = v t);
  /// the Reference interface. NotReady before a successful build, NotFinite for a
  /// non-finite t_s; on error `out` holds the start point with zero derivatives.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    TrajectorySample<S> smp;
    const Status st = sample(t_s, smp);
    out = smp.d;
    return st;
  }

  /// Reference derivatives plus psi, kappa, sigma_s, s and the segment at t_s
  /// (eq:extended_dubins, eq:straight_cctraj for the run-out lines); errors as evaluate().
  Status sample(S t_s, TrajectorySample<S>& out) const {
    out = TrajectorySample<S>{};
    if (!ready_) return Status::NotReady;
    if (!m::isfinite(t_s)) {
      out.d.p_m = Vec2<S>(path_[0].start.x_m, path_[0].start.y_m);
      out.psi_rad = path_[0].start.psi_rad;
      return Status::NotFinite;
    }
    if constexpr (P > 0) {
      if (profiled_) return sample_profiled(t_s, out);
    }
    const S v = speed_m_s_;
    if (t_s < S(0)) {
      const Pose2<S>& p0 = path_[0].start;
      fill_line(p0, cos_start_[0], sin_start_[0], v * t_s, out);
      out.s_m = v * t_s;
      out.segment_index = 0;
      out.phase = TrajectoryPhase::BeforeStart;
      return Status::Ok;
    }
    if (!(t_s < duration_s_)) {
      fill_line(end_pose_, cos_end_, sin_end_, v * (t_s - duration_s_), out);
      out.s_m = length_m_ + v * (t_s - duration_s_);
      out.segment_index = path_.size();
      out.phase = TrajectoryPhase::RunOut;
      return Status::Ok;
    }
    const std::size_t i = find_segment(t_s);
    const planner::Segment<S>& seg = path_[i];
    const S s_loc = m::clamp(v * (t_s - t_start_s_[i]), S(0), seg.length_m);
    const Pose2<S> pose = planner::pose_at(seg, s_loc, cos_start_[i], sin_start_[i]);
    // The segment type decides which fields count (segment_eval.hpp): lines have
    // kappa = sigma = 0, arcs sigma = 0.
    const S kappa = planner::kappa_at(seg, s_loc);
    const S sigma = seg.type == planner::SegmentType::Clothoid ? seg.sigma_per_m2 : S(0);
    S sn, cs;
    m::sincos(pose.psi_rad, sn, cs);
    fill_derivatives(pose, cs, sn, kappa, sigma, out);
    out.s_m = s_start_m_[i] + s_loc;
    out.segment_index = i;
    out.phase = TrajectoryPhase::OnPath;
    return Status::Ok;
  }

  /// Total time of the planned part, seconds: T = L / v (eq:trajectory_spacing), or the
  /// profile's time to the end of the path (the stop).
  S duration_s() const { return ready_ ? duration_s_ : S(0); }
  /// Total arc length L of the planned part, metres.
  S length_m() const { return ready_ ? length_m_ : S(0); }
  /// Constant speed v (the cruise speed of a profile), m/s.
  S speed_m_s() const { return ready_ ? speed_m_s_ : S(0); }
  /// Number of segments.
  std::size_t size() const { return ready_ ? path_.size() : 0; }
  /// True after a successful build().
  bool ready() const { return ready_; }
  /// True when built with a speed profile.
  bool profiled() const { return ready_ && profiled_; }
  /// The speed profile (meaningful only if profiled()).
  const SpeedProfile<S, P>& profile() const { return profile_; }
  /// Start time t_i = s_i / v of segment i (i < size()) at constant speed, seconds.
  S segment_start_s(std::size_t i) const { return (ready_ && i < path_.size()) ? t_start_s_[i] : S(0); }
  /// The underlying path.
  const planner::CcPath<S, N>& path() const { return path_; }
  /// Number of cusps (changes of the direction of travel) of a profiled trajectory; 0 otherwise.
  std::size_t cusps() const { return profiled() && runs_ > 0 ? runs_ - 1 : 0; }
  /// Time of the stop at cusp k (1 <= k <= cusps()), where the direction switches, seconds.
  S cusp_time_s(std::size_t k) const { return (k >= 1 && k <= cusps()) ? run_start_s_[k] : S(0); }
  /// Pose of cusp k (1 <= k <= cusps()): the start of the first segment driven after it.
  Pose2<S> cusp_pose(std::size_t k) const {
    return (k >= 1 && k <= cusps()) ? path_[run_first_[k]].start : Pose2<S>{};
  }

 private:

  static S max_abs_kappa(const planner::CcPath<S, N>& path) {
    S k = S(0);
    for (std::size_t i = 0; i < path.size(); ++i) {
      const planner::Segment<S>& seg = path[i];
      k = m::max(k, m::abs(planner::kappa_at(seg, S(0))));
      k = m::max(k, m::abs(planner::kappa_at(seg, seg.length_m)));
    }
    return k;
  }

  /// Last segment i with t_i <= t (0 <= t < duration): right-continuous at joints.
  std::size_t find_segment(S t_s) const {
    std::size_t lo = 0;              // invariant: t_start_s_[lo] <= t_s
    std::size_t hi = path_.size();   // invariant: hi == size() or t_start_s_[hi] > t_s
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (t_start_s_[mid] <= t_s) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo;
  }

  /// Straight line through `p` with heading p.psi, at signed distance ds_m (eq:straight_cctraj).
  /// c, sn: cos and sin of p.psi_rad (kept by build()).
  void fill_line(const Pose2<S>& p, S c, S sn, S ds_m, TrajectorySample<S>& out) const {
    Pose2<S> q = p;
    q.x_m = p.x_m + ds_m * c;
    q.y_m = p.y_m + ds_m * sn;
    fill_derivatives(q, c, sn, S(0), S(0), out);
  }

  /// Closed-form time derivatives of the position for (psi, kappa, sigma_s) at speed v, given
  /// c = cos(psi), sn = sin(psi) (eq:extended_dubins differentiated with s = v t).
  void fill_derivatives(const Pose2<S>& pose, S c, S sn, S kappa, S sigma, TrajectorySample<S>& out) const {
    const S v = speed_m_s_;
    const Vec2<S> t_hat(c, sn);
    const Vec2<S> n_hat(-sn, c);
    const S v2 = v * v;
    const S v3 = v2 * v;
    out.d.p_m = Vec2<S>(pose.x_m, pose.y_m);
    out.d.v_m_s = v * t_hat;
    out.d.a_m_s2 = (v2 * kappa) * n_hat;
    out.d.j_m_s3 = (v3 * sigma) * n_hat - (v3 * kappa * kappa) * t_hat;
    out.psi_rad = pose.psi_rad;
    out.kappa_per_m = kappa;
    out.sigma_per_m2 = sigma;
  }

  /// Last segment i in [lo, hi) with s_i <= s (s_lo <= s): right-continuous at joints.
  std::size_t find_segment_s(S s_m, std::size_t lo, std::size_t hi) const {
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (s_start_m_[mid] <= s_m) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo;
  }

  /// Direction of travel of the run starting at segment `first`: its first segment of positive
  /// length (as the profile's runs).
  std::int8_t direction_from(std::size_t first) const {
    for (std::size_t i = first; i < path_.size(); ++i) {
      if (path_[i].length_m > S(0)) return path_[i].direction < 0 ? std::int8_t(-1) : std::int8_t(1);
    }
    return path_[first].direction < 0 ? std::int8_t(-1) : std::int8_t(1);
  }

  /// Last run k with run_start_s_[k] <= t (t >= 0): the direction switches at the stop on a cusp.
  std::size_t find_run(S t_s) const {
    std::size_t lo = 0, hi = runs_;
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (run_start_s_[mid] <= t_s) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo;
  }

  /// sample() with the speed profile: s(t) from the profile (O(log phases)), the run of one
  /// direction by time and the segment in it by arc length (O(log n)), the chain-rule
  /// derivatives of the file comment in the frame of travel.
  Status sample_profiled(S t_s, TrajectorySample<S>& out) const {
    const ProfileState<S> ps = profile_.at(t_s);
    const ProfileLimits<S>& lim = profile_.limits();
    if (t_s < S(0)) {
      const Pose2<S>& p0 = path_[0].start;
      const S ds = run_dir_[0] < 0 ? -ps.s_m : ps.s_m;
      const Pose2<S> q{p0.x_m + ds * m::cos(p0.psi_rad), p0.y_m + ds * m::sin(p0.psi_rad), p0.psi_rad};
      fill_profiled(q, S(0), S(0), ps, run_dir_[0], out);
      out.s_m = ps.s_m;
      out.segment_index = 0;
      out.phase = TrajectoryPhase::BeforeStart;
      return Status::Ok;
    }
    if (!(t_s < duration_s_)) {
      const std::int8_t dir = run_dir_[runs_ - 1];
      const S ds = lim.stop_at_end ? S(0) : ps.s_m - length_m_;
      const S dsd = dir < 0 ? -ds : ds;
      const S kappa_end = lim.stop_at_end ? planner::kappa_at(path_[path_.size() - 1], path_[path_.size() - 1].length_m)
                                          : S(0);
      const Pose2<S> q{end_pose_.x_m + dsd * m::cos(end_pose_.psi_rad), end_pose_.y_m + dsd * m::sin(end_pose_.psi_rad),
                       end_pose_.psi_rad};
      ProfileState<S> rest = ps;
      if (lim.stop_at_end) rest = ProfileState<S>{length_m_, S(0), S(0), S(0)};
      fill_profiled(q, kappa_end, S(0), rest, dir, out);
      out.d.at_goal = lim.stop_at_end;
      out.s_m = length_m_ + ds;
      out.segment_index = path_.size();
      out.phase = TrajectoryPhase::RunOut;
      return Status::Ok;
    }
    const std::size_t k = find_run(t_s);
    const std::size_t first = run_first_[k];
    const std::size_t end = k + 1 < runs_ ? run_first_[k + 1] : path_.size();
    const S s_lo = s_start_m_[first];
    const S s_hi = end < path_.size() ? s_start_m_[end] : length_m_;
    const S s_m = m::clamp(ps.s_m, s_lo, s_hi);
    const std::size_t i = find_segment_s(s_m, first, end);
    const planner::Segment<S>& seg = path_[i];
    const S s_loc = m::clamp(s_m - s_start_m_[i], S(0), seg.length_m);
    const Pose2<S> pose = planner::pose_at(seg, s_loc);
    const S kappa = planner::kappa_at(seg, s_loc);
    const S sigma = seg.type == planner::SegmentType::Clothoid ? seg.sigma_per_m2 : S(0);
    fill_profiled(pose, kappa, sigma, ps, run_dir_[k], out);
    // Resting on a cusp, already in the next direction, until the dwell is over.
    out.d.at_cusp = k > 0 && t_s < run_start_s_[k] + lim.cusp_dwell_s;
    out.s_m = s_m;
    out.segment_index = i;
    out.phase = TrajectoryPhase::OnPath;
    return Status::Ok;
  }

  /// Chain-rule derivatives of x_r(t) = path(s(t)) at `pose` (vehicle heading psi, steering
  /// curvature kappa, sigma) in direction dir and the profile state (v, a, j): the file comment's
  /// formulas in the frame of travel (theta = psi + pi, kappa_m = -kappa, sigma_m = -sigma when
  /// dir = -1); sets the path geometry fields (in that frame) and the sample's own (the vehicle's).
  static void fill_profiled(const Pose2<S>& pose, S kappa, S sigma, const ProfileState<S>& ps, std::int8_t dir,
                            TrajectorySample<S>& out) {
    const bool rev = dir < 0;
    const S c0 = m::cos(pose.psi_rad);
    const S s0 = m::sin(pose.psi_rad);
    const Vec2<S> t_hat = rev ? Vec2<S>(-c0, -s0) : Vec2<S>(c0, s0);
    const Vec2<S> n_hat = rev ? Vec2<S>(s0, -c0) : Vec2<S>(-s0, c0);
    const S km = rev ? -kappa : kappa;
    const S sm = rev ? -sigma : sigma;
    const S v = ps.v_m_s, a = ps.a_m_s2, j = ps.j_m_s3;
    const S v2 = v * v;
    const S v3 = v2 * v;
    out.d.p_m = Vec2<S>(pose.x_m, pose.y_m);
    out.d.v_m_s = v * t_hat;
    out.d.a_m_s2 = a * t_hat + (km * v2) * n_hat;
    out.d.j_m_s3 = (j - km * km * v3) * t_hat + (c<S>(3) * km * v * a + sm * v3) * n_hat;
    out.d.direction = rev ? std::int8_t(-1) : std::int8_t(1);
    out.d.has_path = true;
    out.d.psi_rad = rev ? pose.psi_rad + m::pi<S>() : pose.psi_rad;
    out.d.kappa_per_m = km;
    out.d.sigma_per_m2 = sm;
    out.d.speed_m_s = v;
    out.d.accel_m_s2 = a;
    out.d.jerk_m_s3 = j;
    out.psi_rad = pose.psi_rad;
    out.kappa_per_m = kappa;
    out.sigma_per_m2 = sigma;
  }

  planner::CcPath<S, N> path_{};
  SpeedProfile<S, P> profile_{};
  bool profiled_{false};
  std::array<S, N> t_start_s_{};
  std::array<S, N> s_start_m_{};
  std::array<S, N> cos_start_{};  ///< cos of each segment's start heading (pose_at without trig per call)
  std::array<S, N> sin_start_{};  ///< sin of each segment's start heading
  // Runs of one direction (profiled only: no memory for P = 0, the firmware's constant speed).
  static constexpr std::size_t kRuns = P > 0 ? N : 1;
  std::array<S, kRuns> run_start_s_{};          ///< profiled: time run k begins (the stop on cusp k, 0 for k = 0)
  std::array<std::size_t, kRuns> run_first_{};  ///< profiled: first segment of run k
  std::array<std::int8_t, kRuns> run_dir_{};    ///< profiled: direction of travel of run k
  std::size_t runs_{0};                     ///< profiled: runs of one direction (cusps + 1)
  Pose2<S> end_pose_{};
  S cos_end_{S(1)};  ///< cos and sin of end_pose_.psi_rad (the run-out line)
  S sin_end_{S(0)};
  S speed_m_s_{S(0)};
  S length_m_{S(0)};
  S duration_s_{S(0)};
  bool ready_{false};
};

}  // namespace trajectory
}  // namespace ztrack
