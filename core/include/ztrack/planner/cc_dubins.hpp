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
//
// Each family is written once, for its left-handed word (L, LSL, LSR, LRL, LLL). The
// right-handed word is the same construction on the query reflected about the start's x-axis
// (goal (x, -y, -psi)), whose path reflected back is the original's with L and R swapped:
// the deflections are the same, the turn directions and the word are mirrored (mirror()).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/plan_legs.hpp"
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

/// The direction of the mirror-image turn (reflection about the start's x-axis): L <-> R.
constexpr TurnDir mirror(TurnDir d) { return d == TurnDir::Left ? TurnDir::Right : TurnDir::Left; }

/// The word of the mirror-image path (reflection about the start's x-axis): every L becomes R
/// and every R becomes L (LSR <-> RSL, LLL <-> RRR, ...); S is its own image.
constexpr CcDubinsFamily mirror(CcDubinsFamily f) {
  switch (f) {
    case CcDubinsFamily::S: return CcDubinsFamily::S;
    case CcDubinsFamily::L: return CcDubinsFamily::R;
    case CcDubinsFamily::R: return CcDubinsFamily::L;
    case CcDubinsFamily::LSL: return CcDubinsFamily::RSR;
    case CcDubinsFamily::RSR: return CcDubinsFamily::LSL;
    case CcDubinsFamily::LSR: return CcDubinsFamily::RSL;
    case CcDubinsFamily::RSL: return CcDubinsFamily::LSR;
    case CcDubinsFamily::LRL: return CcDubinsFamily::RLR;
    case CcDubinsFamily::RLR: return CcDubinsFamily::LRL;
    case CcDubinsFamily::LLL: return CcDubinsFamily::RRR;
    case CcDubinsFamily::RRR: return CcDubinsFamily::LLL;
  }
  return f;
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

  // Tolerances of a query, in units of eps (the rounding unit of S) at the query's scale
  // (scale = 1 + |goal - start| + r + max |coordinate|, metres; angles: that over the lever r,
  // plus the headings' own magnitude). The factors are power-of-two margins over rough counts
  // of the roundings behind each quantity, not tight bounds; what pins them is that the
  // planner answers every property-test query and verifies every answer (tests/planner_props,
  // docs/planner.md). Their order matters more than their values: a decision tolerance must
  // stay far inside the residual accepted at the goal, or a snapped decision would be refused.

  /// Two circle centres within kPositionRoundings eps scale of each other coincide (the goal
  /// ends a single turn; the goal lies on the start's x-axis), and the existence bounds of the
  /// families are widened by as much, so roundoff cannot make every family vanish at a
  /// boundary. A centre is the goal rotated into the start frame (2 products and a sum with
  /// 1-ulp cos/sin: ~4 roundings), plus an offset r(...) (~4), minus another centre and
  /// normed (~3): about 12; 64 leaves a margin of 5 and is 16 times inside the goal residual.
  static constexpr int kPositionRoundings = 64;
  /// Deflections within kSnapRoundings eps (angle scale) of 0 or 2 pi are a zero turn; without
  /// the snap the roundoff of a turn that should vanish becomes a 2 pi loop. A zero deflection
  /// is a difference of two directions, each an atan2 (1 ulp) of positions rounded at the
  /// query's scale over a lever of at least ~r, then wrapped: about 3 roundings of the angle
  /// scale; 4 is kept tight on purpose, because snapping a genuine deflection of that size moves
  /// the path's end by up to its lever times the snap, which must stay well inside the residual.
  static constexpr int kSnapRoundings = 4;
  /// The emitted path's end must be within kResidualRoundings eps scale of the goal (position)
  /// and kResidualRoundings eps (angle scale) of its heading. The end is chained through up to
  /// kMaxSegmentsPerLeg closed-form segment ends (each a Fresnel evaluation and a rotation, a
  /// few tens of roundings): a few hundred roundings; 1024 is the next power of two with a
  /// margin. The position residual adds eps |psi| times the lever |goal - start| + 4 r for the
  /// rounding that large unwrapped headings carry into every segment direction. Measured worst
  /// over 200,000 random queries (5 limit pairs, 3 r to 100 r): 4.1 (double) and 100 (float,
  /// where snapped deflections dominate) position units, 2.7 / 3.6 angle units.
  static constexpr int kResidualRoundings = 1024;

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
    two_r_m_ = c<S>(2) * cc_.r_m;
    four_r_m_ = c<S>(4) * cc_.r_m;
    two_r_sin_mu_m_ = c<S>(2) * cc_.r_m * cc_.sin_mu;
    four_r_sin_mu_m_ = c<S>(2) * two_r_sin_mu_m_;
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
    return append_path(tmp, out);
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
    return plan_waypoint_legs<S>(*this, waypoints, n, out);
  }


 private:
  // ----------------------------------------------------------------------------------------
  // The query and its reflection
  // ----------------------------------------------------------------------------------------

  /// The goal seen from the start pose: position in the start frame, heading relative to the
  /// start heading (wrapped to [-pi, pi)), and that heading's cosine and sine.
  struct GoalInStartFrame {
    S x_m, y_m, psi_rad, cos_psi, sin_psi;
  };

  /// The query reflected about the start's x-axis (y -> -y, psi -> -psi). A left turn of the
  /// reflected query is a right turn of the original with the same deflection, so a path of
  /// the reflected query reflected back is a path of the original with L and R swapped in its
  /// word (the mirror symmetry of Dubins words). cos is even and sin odd: the reflected pair is
  /// exact, no trigonometry is recomputed.
  static GoalInStartFrame reflected(const GoalInStartFrame& g) {
    return GoalInStartFrame{g.x_m, -g.y_m, -g.psi_rad, g.cos_psi, -g.sin_psi};
  }

  /// Decision tolerances of one query (plan_impl derives them).
  struct Tolerances {
    S position_m;  ///< two centres this close coincide; existence boundaries widened by it
    S snap_rad;    ///< deflections this close to 0 or 2 pi are a zero turn (0 disables the snap)
  };

  struct Vec2 {
    S x, y;
  };

  static S norm(const Vec2& v) { return m::sqrt(v.x * v.x + v.y * v.y); }

  /// What the left-handed families need of one query, the original (mirrored == false) or the
  /// reflected one (mirrored == true, whose words come out with L and R swapped). Circle centres
  /// in the start frame (cc_circle.hpp): a turn leaving a pose runs on the left circle at
  /// r (sin mu, cos mu) of that pose's frame, a turn arriving at a pose on the one at
  /// r (-sin mu, cos mu); right circles are their mirror images (y -> -y).
  struct LeftHandedView {
    GoalInStartFrame goal;
    bool mirrored;
    Vec2 start_left;        ///< centre of the left circle of a turn leaving the start
    Vec2 goal_left;         ///< centre of the left circle of a turn arriving at the goal
    Vec2 goal_right;        ///< centre of the right circle of a turn arriving at the goal
    S left_to_left_m;       ///< |goal_left - start_left| (d of the same-side families)
    S left_to_left_rad;     ///< direction of goal_left - start_left (theta; 0 if they coincide)
  };

  LeftHandedView view_of(const GoalInStartFrame& g, bool mirrored) const {
    const S r = cc_.r_m;
    const S sm = cc_.sin_mu;
    const S cm = cc_.cos_mu;
    LeftHandedView v{};
    v.goal = g;
    v.mirrored = mirrored;
    v.start_left = Vec2{r * sm, r * cm};
    v.goal_left = Vec2{g.x_m + r * (-sm * g.cos_psi - cm * g.sin_psi), g.y_m + r * (-sm * g.sin_psi + cm * g.cos_psi)};
    v.goal_right = Vec2{g.x_m + r * (-sm * g.cos_psi + cm * g.sin_psi), g.y_m + r * (-sm * g.sin_psi - cm * g.cos_psi)};
    const Vec2 left_to_left{v.goal_left.x - v.start_left.x, v.goal_left.y - v.start_left.y};
    v.left_to_left_m = norm(left_to_left);
    v.left_to_left_rad = v.left_to_left_m > S(0) ? m::atan2(left_to_left.y, left_to_left.x) : S(0);
    return v;
  }

  /// A left-handed word's family and turn direction as the view's query sees them.
  static CcDubinsFamily word_of(const LeftHandedView& v, CcDubinsFamily left_handed) {
    return v.mirrored ? mirror(left_handed) : left_handed;
  }
  static TurnDir dir_of(const LeftHandedView& v, TurnDir left_handed) {
    return v.mirrored ? mirror(left_handed) : left_handed;
  }
  /// Which side of the centre line a CCC middle circle lies on, as a sign in the view's frame
  /// (side_in_query: -1 / +1 in the original query's frame). Both handednesses try the sides in
  /// the same order of the original frame, so equal-length candidates rank as they always did.
  static S side_sign(const LeftHandedView& v, int side_in_query) {
    return static_cast<S>(v.mirrored ? -side_in_query : side_in_query);
  }

  // ----------------------------------------------------------------------------------------
  // Turns and the candidate list
  // ----------------------------------------------------------------------------------------

  /// Deflection of a turn: a wrapped to [0, 2 pi), values within snap_rad of 0 or 2 pi -> 0.
  static S deflection(S a, S snap_rad) {
    S d = detail::wrap_2pi_small(a);
    if (d > m::two_pi<S>() - snap_rad || d < snap_rad) d = S(0);
    return d;
  }

  CcTurn<S> turn_of(S delta) const {
    if (delta == S(0)) return turn0_;
    CcTurn<S> t;
    (void)cc_turn(cc_, delta, t);
    return t;
  }

  /// Cheap lower bound of the length of a turn of deflection delta (exact except for
  /// elementary turns, where it is elem_lb_).
  S turn_lb(S delta) const {
    if (delta == S(0)) return turn0_.length_m;
    if (delta >= cc_.delta_min_rad) {
      return c<S>(2) * cc_.clothoid_length_m + (delta - cc_.delta_min_rad) / cc_.kappa_max_per_m;
    }
    return elem_lb_;
  }

  /// The candidates of one query. keep_best_only (the pruning pass): items has room for one and
  /// holds the shortest so far; otherwise up to kMaxCandidates sorted by length, equal lengths
  /// in the order they were offered.
  struct CandidateList {
    CcDubinsSolution<S>* items;
    std::size_t n;
    bool keep_best_only;

    /// True if a candidate at least lower_bound_m long cannot beat the best one kept.
    bool cannot_win(S lower_bound_m) const { return keep_best_only && n > 0 && lower_bound_m >= items[0].length_m; }

    /// Keeps s (finite length only) as the pass requires.
    void offer(const CcDubinsSolution<S>& s) {
      if (!m::isfinite(s.length_m)) return;
      if (keep_best_only) {
        if (n == 0 || s.length_m < items[0].length_m) items[0] = s;
        n = 1;
        return;
      }
      if (n >= kMaxCandidates) return;
      std::size_t i = n;  // insertion sort by length
      while (i > 0 && s.length_m < items[i - 1].length_m) {
        items[i] = items[i - 1];
        --i;
      }
      items[i] = s;
      ++n;
    }
  };

  /// Offers turn(first) + line + turn(last) of the view's word CSC.
  void offer_csc(const LeftHandedView& v, CcDubinsFamily left_word, TurnDir first, TurnDir last,
                 S first_rad, S line_m, S last_rad, CandidateList& list) const {
    if (list.cannot_win(turn_lb(first_rad) + line_m + turn_lb(last_rad))) return;
    CcDubinsSolution<S> s;
    s.family = word_of(v, left_word);
    s.turns = 2;
    s.dir[0] = dir_of(v, first);
    s.dir[1] = dir_of(v, last);
    s.delta_rad[0] = first_rad;
    s.delta_rad[1] = last_rad;
    s.line_m = line_m;
    s.turn[0] = turn_of(first_rad);
    s.turn[1] = turn_of(last_rad);
    s.length_m = s.turn[0].length_m + line_m + s.turn[1].length_m;
    list.offer(s);
  }

  /// Offers three turns joined without lines, of the view's word CCC (middle direction given).
  void offer_ccc(const LeftHandedView& v, CcDubinsFamily left_word, TurnDir middle, S first_rad,
                 S middle_rad, S last_rad, CandidateList& list) const {
    if (list.cannot_win(turn_lb(first_rad) + turn_lb(middle_rad) + turn_lb(last_rad))) return;
    CcDubinsSolution<S> s;
    s.family = word_of(v, left_word);
    s.turns = 3;
    s.dir[0] = dir_of(v, TurnDir::Left);
    s.dir[1] = dir_of(v, middle);
    s.dir[2] = dir_of(v, TurnDir::Left);
    s.delta_rad[0] = first_rad;
    s.delta_rad[1] = middle_rad;
    s.delta_rad[2] = last_rad;
    s.line_m = S(0);
    s.turn[0] = turn_of(first_rad);
    s.turn[1] = turn_of(middle_rad);
    s.turn[2] = turn_of(last_rad);
    s.length_m = s.turn[0].length_m + s.turn[1].length_m + s.turn[2].length_m;
    list.offer(s);
  }

  // ----------------------------------------------------------------------------------------
  // The families, each written once for its left-handed word
  // ----------------------------------------------------------------------------------------

  /// S: the goal straight ahead with the start heading (its own mirror image).
  void straight(const GoalInStartFrame& g, const Tolerances& tol, CandidateList& list) const {
    if (!(m::abs(g.y_m) <= tol.position_m && m::abs(g.psi_rad) <= tol.snap_rad && g.x_m >= -tol.position_m)) return;
    CcDubinsSolution<S> s;
    s.family = CcDubinsFamily::S;
    s.turns = 0;
    s.line_m = g.x_m > S(0) ? g.x_m : S(0);
    s.length_m = s.line_m;
    list.offer(s);
  }

  /// L: the goal ends one left turn from the start (the two left circles coincide).
  void single_turn(const LeftHandedView& v, const Tolerances& tol, CandidateList& list) const {
    if (!(v.left_to_left_m <= tol.position_m)) return;
    CcDubinsSolution<S> s;
    s.family = word_of(v, CcDubinsFamily::L);
    s.turns = 1;
    s.dir[0] = dir_of(v, TurnDir::Left);
    s.delta_rad[0] = deflection(v.goal.psi_rad, tol.snap_rad);
    s.turn[0] = turn_of(s.delta_rad[0]);
    s.length_m = s.turn[0].length_m;
    list.offer(s);
  }

  /// LSL: outer tangent of the two left circles: line heading theta, length d - 2 r sin mu
  /// (the line leaves each circle at angle mu); exists iff d >= 2 r sin mu.
  void outer_tangent(const LeftHandedView& v, const Tolerances& tol, CandidateList& list) const {
    const S d = v.left_to_left_m;
    if (!(d >= two_r_sin_mu_m_ - tol.position_m && d > tol.position_m)) return;
    const S theta = v.left_to_left_rad;
    const S line_m = m::max(d - two_r_sin_mu_m_, S(0));
    offer_csc(v, CcDubinsFamily::LSL, TurnDir::Left, TurnDir::Left, deflection(theta, tol.snap_rad), line_m,
              deflection(v.goal.psi_rad - theta, tol.snap_rad), list);
  }

  /// LSR: inner tangent from the start's left circle to the goal's right circle, w = their
  /// centre vector: line length l = sqrt(|w|^2 - 4 r^2 cos^2 mu) - 2 r sin mu, heading
  /// atan2(w) + atan2(2 r cos mu, l + 2 r sin mu); exists iff |w| >= 2 r.
  void inner_tangent(const LeftHandedView& v, const Tolerances& tol, CandidateList& list) const {
    const Vec2 w{v.goal_right.x - v.start_left.x, v.goal_right.y - v.start_left.y};
    const S d = norm(w);
    if (!(d >= two_r_m_ - tol.position_m)) return;
    const S q = d * d - two_r_m_ * two_r_m_ * cc_.cos_mu * cc_.cos_mu;
    const S line_m = m::max(m::sqrt(m::max(q, S(0))) - two_r_sin_mu_m_, S(0));
    // heading = atan2(w) + atan2(across, along), as one atan2 of w rotated by (along, across)
    const S along_m = line_m + two_r_sin_mu_m_;
    const S across_m = two_r_m_ * cc_.cos_mu;
    const S heading_rad = m::atan2(w.y * along_m + w.x * across_m, w.x * along_m - w.y * across_m);
    offer_csc(v, CcDubinsFamily::LSR, TurnDir::Left, TurnDir::Right, deflection(heading_rad, tol.snap_rad), line_m,
              deflection(heading_rad - v.goal.psi_rad, tol.snap_rad), list);
  }

  /// LRL: a right circle tangent to both left circles, its centre 2 r from each; the centre
  /// triangle is isosceles (2 r, 2 r, d), so the centre vectors first -> middle and middle ->
  /// last have directions theta +- alpha and theta -+ alpha, cos alpha = d / (4 r); the
  /// headings at the two junctions are those directions rotated by -+ (pi/2 - mu). Exists iff
  /// d <= 4 r; both sides are tried.
  void opposite_middle(const LeftHandedView& v, const Tolerances& tol, CandidateList& list) const {
    const S d = v.left_to_left_m;
    if (!(d <= four_r_m_ + tol.position_m)) return;
    const S theta = v.left_to_left_rad;
    const S alpha = m::acos(m::min(d / four_r_m_, S(1)));
    const S quarter_turn = m::pi<S>() * c<S>(0.5);
    for (int side = -1; side <= 1; side += 2) {
      const S sign = side_sign(v, side);
      const S first_to_middle_rad = theta + sign * alpha;
      const S middle_to_last_rad = theta - sign * alpha;
      const S first_junction_rad = first_to_middle_rad + quarter_turn - cc_.mu_rad;
      const S second_junction_rad = middle_to_last_rad - quarter_turn + cc_.mu_rad;
      offer_ccc(v, CcDubinsFamily::LRL, TurnDir::Right, deflection(first_junction_rad, tol.snap_rad),
                deflection(first_junction_rad - second_junction_rad, tol.snap_rad),
                deflection(v.goal.psi_rad - second_junction_rad, tol.snap_rad), list);
    }
  }

  /// LLL: three left turns without lines; consecutive left circles are 2 r sin mu apart along
  /// the junction heading, so the junction headings are theta -+ gamma with
  /// cos gamma = d / (4 r sin mu). Exists iff d <= 4 r sin mu, the gap below LSL's 2 r sin mu
  /// (e.g. U-turns into a lane slightly wider than a single-turn U-turn); both sides are tried.
  void same_middle(const LeftHandedView& v, const Tolerances& tol, CandidateList& list) const {
    const S d = v.left_to_left_m;
    if (!(d <= four_r_sin_mu_m_ + tol.position_m)) return;
    const S theta = v.left_to_left_rad;
    const S gamma = m::acos(m::min(d / four_r_sin_mu_m_, S(1)));
    for (int side = -1; side <= 1; side += 2) {
      const S sign = side_sign(v, side);
      const S first_junction_rad = theta - sign * gamma;
      const S second_junction_rad = theta + sign * gamma;
      offer_ccc(v, CcDubinsFamily::LLL, TurnDir::Left, deflection(first_junction_rad, tol.snap_rad),
                deflection(second_junction_rad - first_junction_rad, tol.snap_rad),
                deflection(v.goal.psi_rad - second_junction_rad, tol.snap_rad), list);
    }
  }

  /// Every candidate of the query: S, then each family for its left-handed word on the query
  /// and on the reflected query (which yields the right-handed word), in the order
  /// L R LSL RSR LSR RSL LRL RLR LLL RRR (the order decides between equal lengths).
  void candidates(const GoalInStartFrame& goal, const Tolerances& tol, CandidateList& list) const {
    straight(goal, tol, list);
    const LeftHandedView views[2] = {view_of(goal, false), view_of(reflected(goal), true)};
    for (const LeftHandedView& v : views) single_turn(v, tol, list);
    for (const LeftHandedView& v : views) outer_tangent(v, tol, list);
    for (const LeftHandedView& v : views) inner_tangent(v, tol, list);
    for (const LeftHandedView& v : views) opposite_middle(v, tol, list);
    for (const LeftHandedView& v : views) same_middle(v, tol, list);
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
    return norm(Vec2{ex, ey}) <= tol_res && m::abs(ea) <= tol_res_a;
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
    GoalInStartFrame g{};
    g.x_m = c0 * dx + s0 * dy;
    g.y_m = -s0 * dx + c0 * dy;
    g.psi_rad = m::wrap_pi(goal.psi_rad - start.psi_rad);
    g.cos_psi = m::cos(g.psi_rad);
    g.sin_psi = m::sin(g.psi_rad);
    const S dist_m = norm(Vec2{dx, dy});
    const S max_coordinate_m = m::max(m::max(m::abs(start.x_m), m::abs(start.y_m)),
                                      m::max(m::abs(goal.x_m), m::abs(goal.y_m)));
    // The magnitude every position of this query is rounded at.
    const S scale_m = S(1) + dist_m + cc_.r_m + max_coordinate_m;
    // Coordinates whose rounding exceeds r/1000 cannot be planned meaningfully in this scalar.
    if (!m::isfinite(scale_m) || eps * scale_m > c<S>(1e-3) * cc_.r_m) return Status::InvalidArgument;
    // Large unwrapped headings carry their own rounding eps |psi| into every direction.
    const S heading_mag_rad = m::abs(start.psi_rad) + m::abs(goal.psi_rad);
    // An angle derived from positions rounded at the query's scale, seen over the lever r.
    const S angle_scale_rad = S(1) + (dist_m + max_coordinate_m) / cc_.r_m + heading_mag_rad;
    Tolerances tol{};
    tol.position_m = c<S>(kPositionRoundings) * eps * scale_m;
    tol.snap_rad = c<S>(kSnapRoundings) * eps * angle_scale_rad;
    const S residual_m = c<S>(kResidualRoundings) * eps * (scale_m + heading_mag_rad * (dist_m + c<S>(4) * cc_.r_m));
    const S residual_rad = c<S>(kResidualRoundings) * eps * angle_scale_rad;

    // First pass prunes candidates that cannot be shortest and keeps only the best; if that one
    // does not verify, every candidate is ranked and tried in order of length, with snapped
    // deflections and once more without snapping; the shorter of the two passes' first verifying
    // candidates is the answer (a snapped pass alone can verify a longer family).
    {
      CcDubinsSolution<S> best[1];
      CandidateList list{best, 0, true};
      candidates(g, tol, list);
      if (list.n > 0 && verify(best[0], start, goal, tmp, residual_m, residual_rad)) {
        if (sol != nullptr) *sol = best[0];
        return Status::Ok;
      }
    }
    bool have = false;
    CcDubinsSolution<S> found{};
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) tol.snap_rad = S(0);
      CcDubinsSolution<S> all[kMaxCandidates];
      CandidateList list{all, 0, false};
      candidates(g, tol, list);
      for (std::size_t i = 0; i < list.n; ++i) {
        if (verify(all[i], start, goal, tmp, residual_m, residual_rad)) {
          if (!have || all[i].length_m < found.length_m) {
            found = all[i];
            have = true;
          }
          break;
        }
      }
    }
    if (have) {
      (void)emit(found, start, tmp);  // tmp holds the last verified candidate's path
      if (sol != nullptr) *sol = found;
      return Status::Ok;
    }
    tmp.clear();
    return Status::Infeasible;
  }

  CcCircle<S> cc_{};
  CcTurn<S> turn0_{};
  S j_up_re_{}, j_up_im_{}, j_dn_re_{}, j_dn_im_{};
  S elem_lb_{};
  S two_r_m_{};         ///< 2 r: inner-tangent existence bound (LSR)
  S four_r_m_{};        ///< 4 r: opposite-middle existence bound (LRL)
  S two_r_sin_mu_m_{};  ///< 2 r sin mu: what a tangent line loses to the two turns (LSL, LSR)
  S four_r_sin_mu_m_{}; ///< 4 r sin mu: same-middle existence bound (LLL)
  bool ready_{false};
};

}  // namespace planner
}  // namespace ztrack
