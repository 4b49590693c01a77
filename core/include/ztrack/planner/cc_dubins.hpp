// CC-Dubins paths (Fraichard & Scheuer 2004): forward continuous-curvature paths between two
// poses with zero curvature at both ends, built of CC turns (cc_turn.hpp) on CC circles.
//
// Geometry (start frame, r and mu of the CC circle). A left CC circle of a pose lies at
// r (sin mu, cos mu) in the pose frame when the pose starts a turn, and at r (-sin mu, cos mu)
// when it ends one (right: mirror, y -> -y). With Omega_1, Omega_2 the centres, v = Omega_2 - Omega_1,
// d = |v|, theta = atan2(v):
//   LSL / RSR (outer tangent): line heading theta, length d - 2 r sin(mu); exists iff d >= 2 r sin(mu).
//   LSR / RSL (inner tangent): line length l = sqrt(d^2 - 4 r^2 cos^2 mu) - 2 r sin(mu), heading
//       theta +- atan2(2 r cos mu, l + 2 r sin mu); exists iff d >= 2 r.
//   LRL / RLR: middle circle at 2 r from both (both sides tried); exists iff d <= 4 r.
//   LLL / RRR: three turns joined without lines (consecutive same-side circles are 2 r sin(mu)
//       apart along the junction heading); exists iff d <= 4 r sin(mu). This family closes the gap
//       where LSL does not exist (d < 2 r sin mu), e.g. U-turns into a lane slightly wider than
//       the single-turn U-turn, which would otherwise need a 2 pi loop.
//   L / R: goal on the end of a single turn from the start; S: goal straight ahead.
// The shortest existing candidate whose closed-form end reaches the goal is emitted.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/cc_circle.hpp"
#include "ztrack/planner/cc_turn.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

/// Curvature and sharpness limits of the vehicle (sigma per metre of arc length).
template <class S>
struct CcLimits {
  S kappa_max_per_m{};
  S sigma_max_per_m2{};
};

/// Word of a CC-Dubins path.
enum class CcDubinsFamily : std::uint8_t { S, L, R, LSL, RSR, LSR, RSL, LRL, RLR, LLL, RRR };

/// Stable upper-case name of a family ("LSL", ...).
constexpr const char* to_string(CcDubinsFamily f) {
  switch (f) {
    case CcDubinsFamily::S: return "S";
    case CcDubinsFamily::L: return "L";
    case CcDubinsFamily::R: return "R";
    case CcDubinsFamily::LSL: return "LSL";
    case CcDubinsFamily::RSR: return "RSR";
    case CcDubinsFamily::LSR: return "LSR";
    case CcDubinsFamily::RSL: return "RSL";
    case CcDubinsFamily::LRL: return "LRL";
    case CcDubinsFamily::RLR: return "RLR";
    case CcDubinsFamily::LLL: return "LLL";
    case CcDubinsFamily::RRR: return "RRR";
  }
  return "?";
}

/// One CC-Dubins candidate: up to three turns, and a line after the first turn (CSC) or alone (S).
template <class S>
struct CcDubinsSolution {
  CcDubinsFamily family{CcDubinsFamily::S};
  std::uint8_t turns{0};           ///< number of turns (0..3)
  TurnDir dir[3]{TurnDir::Left, TurnDir::Left, TurnDir::Left};
  S delta_rad[3]{};                ///< deflection of each turn, [0, 2 pi)
  CcTurn<S> turn[3]{};             ///< shape of each turn (elementary / full / straight)
  S line_m{};                      ///< straight length (after turn 0 for CSC; the whole path for S)
  S length_m{};                    ///< total length
};

/// Shortest-CC-Dubins planner with CC circle parameters precomputed once per limits.
template <class S>
class CcPlanner {
 public:
  /// Maximum number of segments one plan() appends (three full turns).
  static constexpr std::size_t kMaxSegmentsPerLeg = 9;
  /// Maximum number of candidate paths examined per query.
  static constexpr std::size_t kMaxCandidates = 16;

  /// Precomputes the CC circle (r, mu, delta_min) for the limits (eq:fresnel_integrals);
  /// InvalidArgument on bad limits (planner then not ready).
  Status configure(const CcLimits<S>& limits) {
    ready_ = false;
    const Status st = make_cc_circle(limits.kappa_max_per_m, limits.sigma_max_per_m2, cc_);
    if (st != Status::Ok) return st;
    turn0_ = CcTurn<S>{};
    (void)cc_turn(cc_, S(0), turn0_);
    // Local displacements of the two clothoids of a full left turn (right: complex conjugate).
    clothoid_integral(S(0), cc_.sigma_max_per_m2, cc_.clothoid_length_m, j_up_re_, j_up_im_);
    clothoid_integral(cc_.kappa_max_per_m, -cc_.sigma_max_per_m2, cc_.clothoid_length_m, j_dn_re_, j_dn_im_);
    // Lower bound of an elementary turn: its chord 2 r sin(delta/2 + mu) >= 2 r sin(mu) while
    // delta/2 <= pi - 2 mu (always for delta < delta_min when delta_min/2 <= pi - 2 mu).
    elem_lb_ = cc_.delta_min_rad * c<S>(0.5) <= m::pi<S>() - c<S>(2) * cc_.mu_rad ? turn0_.length_m : S(0);
    ready_ = true;
    return Status::Ok;
  }

  /// The CC circle of the configured limits, zeros before configure() (eq:fresnel_integrals).
  const CcCircle<S>& circle() const { return cc_; }

  /// True after a successful configure() (limits of subsec:Waypoint-Following-Clothoids).
  bool ready() const { return ready_; }

  /// Shortest valid CC-Dubins candidate from start to goal (zero curvature at both ends), without
  /// emitting segments (sec:CCPath-Tracking); NotReady / InvalidArgument / Infeasible.
  Status solve(const Pose2<S>& start, const Pose2<S>& goal, CcDubinsSolution<S>& out) const {
    CcPath<S, kMaxSegmentsPerLeg> tmp;
    return plan_impl(start, goal, tmp, &out);
  }

  /// APPENDS the segments of the shortest CC-Dubins path from start to goal (zero curvature at both
  /// ends; sec:CCPath-Tracking, eq:extended_dubins); CapacityExceeded if it does not fit (out
  /// unchanged); InvalidArgument for non-finite poses or coordinates so large that their rounding
  /// exceeds r/1000 (plan in a local frame).
  template <std::size_t N>
  Status plan(const Pose2<S>& start, const Pose2<S>& goal, CcPath<S, N>& out) const {
    CcPath<S, kMaxSegmentsPerLeg> tmp;
    const Status st = plan_impl(start, goal, tmp, nullptr);
    if (st != Status::Ok) return st;
    if (out.size() + tmp.size() > N) return Status::CapacityExceeded;
    for (std::size_t i = 0; i < tmp.size(); ++i) (void)out.push(tmp[i]);
    return Status::Ok;
  }

  /// Clears out, then plans consecutive legs waypoints[i] -> waypoints[i+1] (each a CC-Dubins path
  /// with zero curvature at every waypoint, sec:CCPath-Tracking); headings are kept continuous
  /// (unwrapped) across legs.
  /// n < 2 or null -> InvalidArgument; on any error out is left empty.
  template <std::size_t N>
  Status plan_waypoints(const Pose2<S>* waypoints, std::size_t n, CcPath<S, N>& out) const {
    out.clear();
    if (waypoints == nullptr || n < 2) return Status::InvalidArgument;
    if (!ready_) return Status::NotReady;
    Pose2<S> leg_start = waypoints[0];
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Status st = plan(leg_start, waypoints[i + 1], out);
      if (st != Status::Ok) {
        out.clear();
        return st;
      }
      // Next leg starts exactly on the waypoint (plan() verified the residual), with the heading
      // of the path's end so that headings stay continuous.
      const S end_psi = out.empty() ? leg_start.psi_rad : end_pose(out[out.size() - 1]).psi_rad;
      Pose2<S> next = waypoints[i + 1];
      const S turns = m::floor((end_psi - next.psi_rad) / m::two_pi<S>() + c<S>(0.5));
      next.psi_rad = next.psi_rad + turns * m::two_pi<S>();
      leg_start = next;
    }
    return Status::Ok;
  }

 private:
  struct Frame {
    S gx, gy, gpsi;        // goal in the start frame
    S tol_p, tol_a;        // position / angle tolerances for degenerate geometry
  };

  static S dist2(S x, S y) { return m::sqrt(x * x + y * y); }

  // Deflection wrapped to [0, 2 pi), with values within tol of 0 or 2 pi snapped to 0.
  static S defl(S a, S tol) {
    S d = detail::wrap_2pi_small(a);
    if (d > m::two_pi<S>() - tol || d < tol) d = S(0);
    return d;
  }

  CcTurn<S> turn_of(S delta) const {
    if (delta == S(0)) return turn0_;
    CcTurn<S> t;
    (void)cc_turn(cc_, delta, t);
    return t;
  }

  // Cheap lower bound of turn_len (exact except for elementary turns).
  S turn_lb(S delta) const {
    if (delta == S(0)) return turn0_.length_m;
    if (delta >= cc_.delta_min_rad) {
      return c<S>(2) * cc_.clothoid_length_m + (delta - cc_.delta_min_rad) / cc_.kappa_max_per_m;
    }
    return elem_lb_;
  }

  // True if a candidate with this lower bound cannot beat the best one found so far.
  static bool pruned(bool prune, const CcDubinsSolution<S>* cands, std::size_t nc, S lb) {
    return prune && nc > 0 && lb >= cands[0].length_m;
  }

  // Pruning pass: keep only the best candidate (cands has room for one); full pass: keep all, sorted.
  void add(CcDubinsSolution<S>* cands, std::size_t& nc, bool prune, const CcDubinsSolution<S>& s) const {
    if (!m::isfinite(s.length_m)) return;
    if (prune) {
      if (nc == 0 || s.length_m < cands[0].length_m) cands[0] = s;
      nc = 1;
      return;
    }
    if (nc >= kMaxCandidates) return;
    // insertion sort by length
    std::size_t i = nc;
    while (i > 0 && s.length_m < cands[i - 1].length_m) {
      cands[i] = cands[i - 1];
      --i;
    }
    cands[i] = s;
    ++nc;
  }

  void try3(CcDubinsSolution<S>* cands, std::size_t& nc, bool prune, CcDubinsFamily f, TurnDir a,
            TurnDir b, TurnDir cdir, S d1, S d2, S d3) const {
    if (pruned(prune, cands, nc, turn_lb(d1) + turn_lb(d2) + turn_lb(d3))) return;
    CcDubinsSolution<S> s;
    s.family = f;
    s.turns = 3;
    s.dir[0] = a;
    s.dir[1] = b;
    s.dir[2] = cdir;
    s.delta_rad[0] = d1;
    s.delta_rad[1] = d2;
    s.delta_rad[2] = d3;
    s.line_m = S(0);
    s.turn[0] = turn_of(d1);
    s.turn[1] = turn_of(d2);
    s.turn[2] = turn_of(d3);
    s.length_m = s.turn[0].length_m + s.turn[1].length_m + s.turn[2].length_m;
    add(cands, nc, prune, s);
  }

  void try2(CcDubinsSolution<S>* cands, std::size_t& nc, bool prune, CcDubinsFamily f, TurnDir a,
            TurnDir b, S d1, S line, S d2) const {
    if (pruned(prune, cands, nc, turn_lb(d1) + line + turn_lb(d2))) return;
    CcDubinsSolution<S> s;
    s.family = f;
    s.turns = 2;
    s.dir[0] = a;
    s.dir[1] = b;
    s.delta_rad[0] = d1;
    s.delta_rad[1] = d2;
    s.line_m = line;
    s.turn[0] = turn_of(d1);
    s.turn[1] = turn_of(d2);
    s.length_m = s.turn[0].length_m + line + s.turn[1].length_m;
    add(cands, nc, prune, s);
  }

  void candidates(const Frame& f, bool prune, CcDubinsSolution<S>* cands, std::size_t& nc) const {
    const S r = cc_.r_m;
    const S sm = cc_.sin_mu;
    const S cm = cc_.cos_mu;
    const S mu = cc_.mu_rad;
    const S hp = m::pi<S>() * c<S>(0.5);
    const S ta = f.tol_a;
    const S cg = m::cos(f.gpsi);
    const S sg = m::sin(f.gpsi);
    // Centres: start circles (turn starts), goal circles (turn ends).
    const S slx = r * sm, sly = r * cm;
    const S srx = r * sm, sry = -r * cm;
    const S glx = f.gx + r * (-sm * cg - cm * sg), gly = f.gy + r * (-sm * sg + cm * cg);
    const S grx = f.gx + r * (-sm * cg + cm * sg), gry = f.gy + r * (-sm * sg - cm * cg);

    // S: goal straight ahead.
    if (m::abs(f.gy) <= f.tol_p && m::abs(f.gpsi) <= ta && f.gx >= -f.tol_p) {
      CcDubinsSolution<S> s;
      s.family = CcDubinsFamily::S;
      s.turns = 0;
      s.line_m = f.gx > S(0) ? f.gx : S(0);
      s.length_m = s.line_m;
      add(cands, nc, prune, s);
    }
    // Same-side circle pairs.
    const S vllx = glx - slx, vlly = gly - sly;
    const S vrrx = grx - srx, vrry = gry - sry;
    const S dll = dist2(vllx, vlly);
    const S drr = dist2(vrrx, vrry);
    // L / R: single turn.
    if (dll <= f.tol_p) {
      CcDubinsSolution<S> s;
      s.family = CcDubinsFamily::L;
      s.turns = 1;
      s.dir[0] = TurnDir::Left;
      s.delta_rad[0] = defl(f.gpsi, ta);
      s.turn[0] = turn_of(s.delta_rad[0]);
      s.length_m = s.turn[0].length_m;
      add(cands, nc, prune, s);
    }
    if (drr <= f.tol_p) {
      CcDubinsSolution<S> s;
      s.family = CcDubinsFamily::R;
      s.turns = 1;
      s.dir[0] = TurnDir::Right;
      s.delta_rad[0] = defl(-f.gpsi, ta);
      s.turn[0] = turn_of(s.delta_rad[0]);
      s.length_m = s.turn[0].length_m;
      add(cands, nc, prune, s);
    }
    const S two_r_sm = c<S>(2) * r * sm;
    // Directions of the same-side centre vectors (theta = 0 when the centres coincide).
    const S th_ll = dll > S(0) ? m::atan2(vlly, vllx) : S(0);
    const S th_rr = drr > S(0) ? m::atan2(vrry, vrrx) : S(0);
    // LSL / RSR.
    if (dll >= two_r_sm - f.tol_p && dll > f.tol_p) {
      const S th = th_ll;
      const S line = m::max(dll - two_r_sm, S(0));
      try2(cands, nc, prune, CcDubinsFamily::LSL, TurnDir::Left, TurnDir::Left, defl(th, ta), line,
                           defl(f.gpsi - th, ta));
    }
    if (drr >= two_r_sm - f.tol_p && drr > f.tol_p) {
      const S th = th_rr;
      const S line = m::max(drr - two_r_sm, S(0));
      try2(cands, nc, prune, CcDubinsFamily::RSR, TurnDir::Right, TurnDir::Right, defl(-th, ta), line,
                           defl(th - f.gpsi, ta));
    }
    // LSR / RSL.
    const S two_r = c<S>(2) * r;
    {
      const S vx = grx - slx, vy = gry - sly;
      const S d = dist2(vx, vy);
      if (d >= two_r - f.tol_p) {
        const S q = d * d - two_r * two_r * cm * cm;
        const S line = m::max(m::sqrt(m::max(q, S(0))) - two_r_sm, S(0));
        // h = atan2(v) + atan2(b, a), as one atan2 of the rotated vector.
        const S a = line + two_r_sm, b = two_r * cm;
        const S h = m::atan2(vy * a + vx * b, vx * a - vy * b);
        try2(cands, nc, prune, CcDubinsFamily::LSR, TurnDir::Left, TurnDir::Right, defl(h, ta), line,
                             defl(h - f.gpsi, ta));
      }
    }
    {
      const S vx = glx - srx, vy = gly - sry;
      const S d = dist2(vx, vy);
      if (d >= two_r - f.tol_p) {
        const S q = d * d - two_r * two_r * cm * cm;
        const S line = m::max(m::sqrt(m::max(q, S(0))) - two_r_sm, S(0));
        // h = atan2(v) - atan2(b, a), as one atan2 of the rotated vector.
        const S a = line + two_r_sm, b = two_r * cm;
        const S h = m::atan2(vy * a - vx * b, vx * a + vy * b);
        try2(cands, nc, prune, CcDubinsFamily::RSL, TurnDir::Right, TurnDir::Left, defl(-h, ta), line,
                             defl(f.gpsi - h, ta));
      }
    }
    // LRL / RLR: middle circle 2 r from both. The centre triangle is isosceles (2 r, 2 r, d), so
    // Omega_2 - Omega_1 has direction theta + side alpha and Omega_3 - Omega_2 theta - side alpha,
    // with cos(alpha) = d / (4 r).
    const S four_r = c<S>(4) * r;
    if (dll <= four_r + f.tol_p) {
      const S al = m::acos(m::min(dll / four_r, S(1)));
      for (int side = -1; side <= 1; side += 2) {
        const S sd = static_cast<S>(side);
        const S b1 = th_ll + sd * al;
        const S b2 = th_ll - sd * al;
        const S h1 = b1 + hp - mu;
        const S h2 = b2 - hp + mu;
        try3(cands, nc, prune, CcDubinsFamily::LRL, TurnDir::Left, TurnDir::Right, TurnDir::Left,
                             defl(h1, ta), defl(h1 - h2, ta), defl(f.gpsi - h2, ta));
      }
    }
    if (drr <= four_r + f.tol_p) {
      const S al = m::acos(m::min(drr / four_r, S(1)));
      for (int side = -1; side <= 1; side += 2) {
        const S sd = static_cast<S>(side);
        const S b1 = th_rr + sd * al;
        const S b2 = th_rr - sd * al;
        const S h1 = b1 - hp + mu;
        const S h2 = b2 + hp - mu;
        try3(cands, nc, prune, CcDubinsFamily::RLR, TurnDir::Right, TurnDir::Left, TurnDir::Right,
                             defl(-h1, ta), defl(h2 - h1, ta), defl(h2 - f.gpsi, ta));
      }
    }
    // LLL / RRR: three same-side turns, no lines.
    const S four_r_sm = c<S>(2) * two_r_sm;
    if (dll <= four_r_sm + f.tol_p) {
      const S th = th_ll;
      const S ga = m::acos(m::min(dll / four_r_sm, S(1)));
      for (int side = -1; side <= 1; side += 2) {
        const S h1 = th - static_cast<S>(side) * ga;
        const S h2 = th + static_cast<S>(side) * ga;
        try3(cands, nc, prune, CcDubinsFamily::LLL, TurnDir::Left, TurnDir::Left, TurnDir::Left,
                             defl(h1, ta), defl(h2 - h1, ta), defl(f.gpsi - h2, ta));
      }
    }
    if (drr <= four_r_sm + f.tol_p) {
      const S th = th_rr;
      const S ga = m::acos(m::min(drr / four_r_sm, S(1)));
      for (int side = -1; side <= 1; side += 2) {
        const S h1 = th - static_cast<S>(side) * ga;
        const S h2 = th + static_cast<S>(side) * ga;
        try3(cands, nc, prune, CcDubinsFamily::RRR, TurnDir::Right, TurnDir::Right, TurnDir::Right,
                             defl(-h1, ta), defl(h1 - h2, ta), defl(h2 - f.gpsi, ta));
      }
    }
  }

  // Emits candidate s from start into tmp (consecutive lines merged); returns the end pose.
  Pose2<S> emit(const CcDubinsSolution<S>& s, const Pose2<S>& start, CcPath<S, kMaxSegmentsPerLeg>& tmp) const {
    tmp.clear();
    Pose2<S> p = start;
    auto push_line = [&](S len) {
      if (!(len > S(0))) return;
      if (!tmp.empty() && tmp[tmp.size() - 1].type == SegmentType::Line) {
        Segment<S>& last = tmp[tmp.size() - 1];
        last.length_m += len;
        p = end_pose(last);
        return;
      }
      Segment<S> seg;
      seg.type = SegmentType::Line;
      seg.start = p;
      seg.length_m = len;
      (void)tmp.push(seg);
      p = end_pose(seg);
    };
    if (s.turns == 0) push_line(s.line_m);
    for (std::uint8_t i = 0; i < s.turns; ++i) {
      const CcTurn<S>& t = s.turn[i];
      if (t.kind == CcTurnKind::Straight) {
        push_line(t.length_m);
      } else if (t.kind == CcTurnKind::Full) {
        p = emit_full(t, s.dir[i], p, tmp);
      } else {
        Pose2<S> e;
        (void)append_cc_turn(t, s.dir[i], p, tmp, e);
        p = e;
      }
      if (s.turns == 2 && i == 0) push_line(s.line_m);
    }
    return p;
  }

  // Full turn from p with the precomputed clothoid displacements; same arithmetic as end_pose.
  Pose2<S> emit_full(const CcTurn<S>& t, TurnDir dir, Pose2<S> p, CcPath<S, kMaxSegmentsPerLeg>& tmp) const {
    const S sgn = dir == TurnDir::Left ? S(1) : S(-1);
    const S k = sgn * cc_.kappa_max_per_m;
    const S sg = sgn * cc_.sigma_max_per_m2;
    const S len = cc_.clothoid_length_m;
    Segment<S> seg;
    seg.type = SegmentType::Clothoid;
    seg.start = p;
    seg.length_m = len;
    seg.kappa_start_per_m = S(0);
    seg.sigma_per_m2 = sg;
    (void)tmp.push(seg);
    p = apply_local_displacement(p, S(0), sg, len, j_up_re_, sgn * j_up_im_);
    if (t.arc_length_m > S(0)) {
      Segment<S> arc;
      arc.type = SegmentType::Arc;
      arc.start = p;
      arc.length_m = t.arc_length_m;
      arc.kappa_start_per_m = k;
      (void)tmp.push(arc);
      p = end_pose(arc);
    }
    seg.start = p;
    seg.kappa_start_per_m = k;
    seg.sigma_per_m2 = -sg;
    (void)tmp.push(seg);
    return apply_local_displacement(p, k, -sg, len, j_dn_re_, sgn * j_dn_im_);
  }

  // Emits candidate c into tmp and checks that its closed-form end reaches the goal.
  bool verify(const CcDubinsSolution<S>& cand, const Pose2<S>& start, const Pose2<S>& goal,
              CcPath<S, kMaxSegmentsPerLeg>& tmp, S tol_res, S tol_res_a) const {
    const Pose2<S> e = emit(cand, start, tmp);
    const S ex = e.x_m - goal.x_m;
    const S ey = e.y_m - goal.y_m;
    const S ea = m::wrap_pi(e.psi_rad - goal.psi_rad);
    return dist2(ex, ey) <= tol_res && m::abs(ea) <= tol_res_a;
  }

  Status plan_impl(const Pose2<S>& start, const Pose2<S>& goal, CcPath<S, kMaxSegmentsPerLeg>& tmp,
                   CcDubinsSolution<S>* sol) const {
    if (!ready_) return Status::NotReady;
    if (!m::isfinite(start.x_m) || !m::isfinite(start.y_m) || !m::isfinite(start.psi_rad) ||
        !m::isfinite(goal.x_m) || !m::isfinite(goal.y_m) || !m::isfinite(goal.psi_rad)) {
      return Status::InvalidArgument;
    }
    const S eps = m::epsilon<S>();
    const S c0 = m::cos(start.psi_rad);
    const S s0 = m::sin(start.psi_rad);
    const S dx = goal.x_m - start.x_m;
    const S dy = goal.y_m - start.y_m;
    Frame f;
    f.gx = c0 * dx + s0 * dy;
    f.gy = -s0 * dx + c0 * dy;
    f.gpsi = m::wrap_pi(goal.psi_rad - start.psi_rad);
    const S dist = dist2(dx, dy);
    const S absmax = m::max(m::max(m::abs(start.x_m), m::abs(start.y_m)),
                            m::max(m::abs(goal.x_m), m::abs(goal.y_m)));
    const S scale = S(1) + dist + cc_.r_m + absmax;
    // Coordinates whose rounding exceeds r/1000 cannot be planned meaningfully in this scalar.
    if (!m::isfinite(scale) || eps * scale > c<S>(1e-3) * cc_.r_m) return Status::InvalidArgument;
    const S psi_mag = m::abs(start.psi_rad) + m::abs(goal.psi_rad);
    f.tol_p = c<S>(64) * eps * scale;
    // Deflections within tol_a of 0 or 2 pi are roundoff of a zero turn (else: spurious loops).
    f.tol_a = c<S>(4) * eps * (S(1) + (dist + absmax) / cc_.r_m + psi_mag);
    // Residual accepted at the goal: a few hundred roundings at the problem's scale.
    // (Large unwrapped headings carry their own rounding into every segment direction.)
    const S tol_res = c<S>(1024) * eps * (scale + psi_mag * (dist + c<S>(4) * cc_.r_m));
    const S tol_res_a = c<S>(1024) * eps * (S(1) + (dist + absmax) / cc_.r_m + psi_mag);

    // First pass prunes candidates that cannot be shortest and keeps only the best; if that one
    // does not verify, every candidate is ranked and tried in order of length, then once more
    // without snapping deflections.
    {
      CcDubinsSolution<S> best[1];
      std::size_t nb = 0;
      candidates(f, true, best, nb);
      if (nb > 0 && verify(best[0], start, goal, tmp, tol_res, tol_res_a)) {
        if (sol != nullptr) *sol = best[0];
        return Status::Ok;
      }
    }
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) f.tol_a = S(0);
      CcDubinsSolution<S> all[kMaxCandidates];
      std::size_t na = 0;
      candidates(f, false, all, na);
      for (std::size_t i = 0; i < na; ++i) {
        if (verify(all[i], start, goal, tmp, tol_res, tol_res_a)) {
          if (sol != nullptr) *sol = all[i];
          return Status::Ok;
        }
      }
    }
    tmp.clear();
    return Status::Infeasible;
  }

  CcCircle<S> cc_{};
  CcTurn<S> turn0_{};
  S j_up_re_{}, j_up_im_{}, j_dn_re_{}, j_dn_im_{};
  S elem_lb_{};
  bool ready_{false};
};

}  // namespace planner
}  // namespace ztrack
