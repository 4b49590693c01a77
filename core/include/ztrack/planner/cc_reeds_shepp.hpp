// CC-Reeds-Shepp paths (Fraichard & Scheuer 2004): shortest continuous-curvature paths between
// two poses, forward and reverse, with zero curvature at the start and the goal and the curvature
// continuous at every joint, cusps included (the steering stands still while the vehicle stops),
// built of the same CC turns (cc_turn.hpp) on the same CC circles (cc_circle.hpp) as CC-Dubins,
// plus irregular turns (below).
//
// Direction convention (segment.hpp): a piece travelled in direction d (+1 forward, -1 reverse)
// obeys dx/du = d cos psi, dy/du = d sin psi, dpsi/du = d kappa with u the distance travelled and
// kappa the steering curvature. A reverse turn with steering side s (+1 left) is the forward turn
// of side -s seen from heading psi + pi, so its CC circle lies at r (d sin mu, s cos mu) in the
// frame of the pose that starts it and at r (-d sin mu, s cos mu) in the frame of the pose that
// ends it, and it changes the heading by d s delta (delta >= 0 the deflection).
//
// Joints. Two turns (d1, s1), (d2, s2) meeting at a pose q of heading theta (curvature 0 there)
// have centres Omega_2 - Omega_1 = R(theta) w, w = r (sin mu (d1 + d2), cos mu (s2 - s1)):
// |w| = 2 r for a tangent joint (same direction, opposite steering), 2 r cos mu for a cusp
// (opposite direction and steering), 2 r sin mu for the same side in the same direction; a line of
// signed length lambda (= d_line * length) between them adds (lambda, 0) to w.
//
// Families (steering_functions' CC00_Reeds_Shepp_State_Space considers the same words; here they
// come out of three constructions, each for every direction and steering pattern):
//   line chains   T S T with any directions: TST, TcST, TScT, TcScT (and TT, TcT when the line is
//                 empty); TcT(pi/2)ST, TST(pi/2)cT, TcT(pi/2)ST(pi/2)cT, where a middle turn
//                 beside the line has deflection pi/2 (the CC analogue of Reeds-Shepp's C_{pi/2}:
//                 the line is parallel to the centre line of the cusp joint). All joint offsets
//                 are constant in the frame of the line, so Omega_goal - Omega_start =
//                 R(theta_line) (C + (lambda, 0)): theta_line has two branches (sin beta =
//                 C_y / |Omega_goal - Omega_start|) and lambda follows; the line's sign must match
//                 its direction.
//   middle circle TTT, TcTcT, TcTT, TTcT: the middle centre is an intersection of the circles of
//                 joint radius (2 r or 2 r cos mu) around the start and goal centres; also three
//                 turns of one side (radius 2 r sin mu, CC-Dubins' LLL) in either direction.
//   two middles   TTcTT (isosceles trapezoid of centres, equal middle deflections) and TcTTcT
//                 (centres point-symmetric about the midpoint), both branches of each.
//   E, S, T       start = goal, goal on the line through the start, goal at the end of one turn.
// The candidate set contains every CC-Dubins candidate (forward) and its time reversal, so a
// CC-Reeds-Shepp path is never longer than the forward CC-Dubins path.
// Pruning: joint headings are unit vectors (no trigonometry); a turn's deflection is bounded
// below from its cosine and sine (sin x <= x on each quadrant) and a candidate whose lower bound
// reaches the best length so far is dropped before any atan2, cc_turn or Fresnel evaluation.
// The shortest candidate is emitted and its closed-form end checked against the goal; if it misses
// (degenerate geometry), the candidates are verified in turn, then once more without snapping
// deflections.
// Irregular turns (as steering_functions' CC00-Reeds-Shepp circles): a turn of direction d and
// deflection delta may instead drive both clothoids (deflection delta_min together) in direction
// d and its arc, of deflection |wrap_pi(delta - delta_min)|, in direction -d: the vehicle stops
// twice at full lock (curvature continuous there), the turn starts and ends on the same CC circle
// with the same headings, so every construction above holds unchanged; it is used where it is
// shorter (length 2 kappa/sigma + |wrap_pi(delta - delta_min)| / kappa) and adds two cusps.
// Cost: 40 line chains (two branches each), 40 middle-circle and 24 two-middle candidates per
// query, most pruned before any trigonometry (the two-turn chain of the smallest bound first);
// about 6 us CPU, 6x a CC-Dubins query (double, x86-64 -O3, docs/planner.md); no heap, fixed
// capacity (kMaxSegmentsPerLeg segments per leg).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/plan_legs.hpp"
#include "ztrack/planner/cc_circle.hpp"
#include "ztrack/planner/cc_dubins.hpp"  // CcLimits
#include "ztrack/planner/cc_turn.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

/// Word of a CC-Reeds-Shepp path (c = cusp), as in steering_functions' CC00-Reeds-Shepp.
enum class CcRsFamily : std::uint8_t {
  E, S, T, TT, TcT, TcTcT, TcTT, TTcT, TST, TSTcT, TcTST, TcTSTcT, TTcTT, TcTTcT, TTT, TcST, TScT, TcScT
};

/// Stable name of a family ("TcTST", ...).
constexpr const char* to_string(CcRsFamily f) {
  switch (f) {
    case CcRsFamily::E: return "E";
    case CcRsFamily::S: return "S";
    case CcRsFamily::T: return "T";
    case CcRsFamily::TT: return "TT";
    case CcRsFamily::TcT: return "TcT";
    case CcRsFamily::TcTcT: return "TcTcT";
    case CcRsFamily::TcTT: return "TcTT";
    case CcRsFamily::TTcT: return "TTcT";
    case CcRsFamily::TST: return "TST";
    case CcRsFamily::TSTcT: return "TSTcT";
    case CcRsFamily::TcTST: return "TcTST";
    case CcRsFamily::TcTSTcT: return "TcTSTcT";
    case CcRsFamily::TTcTT: return "TTcTT";
    case CcRsFamily::TcTTcT: return "TcTTcT";
    case CcRsFamily::TTT: return "TTT";
    case CcRsFamily::TcST: return "TcST";
    case CcRsFamily::TScT: return "TScT";
    case CcRsFamily::TcScT: return "TcScT";
  }
  return "?";
}

/// One piece of a CC-Reeds-Shepp path: a CC turn or a line, travelled in direction `dir`.
template <class S>
struct CcRsPiece {
  bool is_line{false};
  std::int8_t dir{1};          ///< +1 forward, -1 reverse
  TurnDir steer{TurnDir::Left};
  S delta_rad{};               ///< turn deflection in [0, 2 pi) (heading change dir * steer * delta)
  CcTurn<S> turn{};            ///< its shape (straight / elementary / full)
  bool arc_reversed{false};    ///< irregular turn: its arc is driven in direction -dir (two cusps at kappa_max)
  S line_m{};                  ///< line length (>= 0)
};

/// A CC-Reeds-Shepp candidate: up to five pieces (four turns and a line).
template <class S>
struct CcRsSolution {
  static constexpr std::size_t kMaxPieces = 5;
  CcRsFamily family{CcRsFamily::E};
  std::uint8_t pieces{0};
  CcRsPiece<S> piece[kMaxPieces]{};
  S length_m{};                ///< total length travelled (sum over both directions)
  std::uint8_t cusps{0};       ///< number of changes of direction
};

/// Shortest-CC-Reeds-Shepp planner (forward and reverse, zero curvature at start and goal,
/// curvature continuous at every joint and cusp) with the CC circle precomputed once per limits.
template <class S>
class CcRsPlanner {
 public:
  /// Maximum number of segments one plan() appends (four full turns and a line).
  static constexpr std::size_t kMaxSegmentsPerLeg = 13;

  /// Precomputes the CC circle for the limits (eq:fresnel_integrals); InvalidArgument on bad
  /// limits (planner then not ready).
  Status configure(const CcLimits<S>& limits) {
    ready_ = false;
    const Status st = make_cc_circle(limits.kappa_max_per_m, limits.sigma_max_per_m2, cc_);
    if (st != Status::Ok) return st;
    turn0_ = shape(S(0), turn0_rev_);
    turn_half_pi_ = shape(m::pi<S>() * c<S>(0.5), turn_half_pi_rev_);
    // Lower bound of an elementary turn (as in CcPlanner): its chord 2 r sin(delta/2 + mu) >=
    // 2 r sin(mu) while delta/2 <= pi - 2 mu.
    elem_lb_ = cc_.delta_min_rad * c<S>(0.5) <= m::pi<S>() - c<S>(2) * cc_.mu_rad ? turn0_.length_m : S(0);
    // Two turns are at least this long (shortest turn: straight, elementary bound or full).
    min_turn_ = m::min(m::min(turn0_.length_m, elem_lb_), c<S>(2) * cc_.clothoid_length_m);
    min_turn_lb2_ = c<S>(2) * min_turn_;
    make_chains();
    for (int d1 = -1; d1 <= 1; d1 += 2) {
      for (int s1 = -1; s1 <= 1; s1 += 2) {
        for (int d2 = -1; d2 <= 1; d2 += 2) {
          for (int s2 = -1; s2 <= 1; s2 += 2) {
            JointW& w = jw_[idx(d1, s1)][idx(d2, s2)];
            joint(d1, s1, d2, s2, w.x, w.y);
            const S w2 = w.x * w.x + w.y * w.y;
            w.inv2 = w2 > S(0) ? S(1) / w2 : S(0);
          }
        }
      }
    }
    // Local displacements of the two clothoids of a full left forward turn.
    clothoid_integral(S(0), cc_.sigma_max_per_m2, cc_.clothoid_length_m, j_up_re_, j_up_im_);
    clothoid_integral(cc_.kappa_max_per_m, -cc_.sigma_max_per_m2, cc_.clothoid_length_m, j_dn_re_, j_dn_im_);
    ready_ = true;
    return Status::Ok;
  }

  /// The CC circle of the configured limits (eq:fresnel_integrals).
  const CcCircle<S>& circle() const { return cc_; }

  /// True after a successful configure().
  bool ready() const { return ready_; }

  /// Shortest valid CC-Reeds-Shepp candidate from start to goal (zero curvature at start and goal,
  /// continuous at every cusp; eq:extended_dubins with direction), its segments emitted into a local path and
  /// verified but not returned; NotReady / InvalidArgument / Infeasible. Cost: a few microseconds.
  Status solve(const Pose2<S>& start, const Pose2<S>& goal, CcRsSolution<S>& out) const {
    CcPath<S, kMaxSegmentsPerLeg> tmp;
    return plan_impl(start, goal, tmp, &out);
  }

  /// APPENDS the segments (with their directions) of the shortest CC-Reeds-Shepp path from start
  /// to goal (zero curvature at both ends, continuous at every cusp; eq:extended_dubins); CapacityExceeded if
  /// it does not fit (out unchanged); InvalidArgument for non-finite poses or coordinates whose
  /// rounding exceeds r/1000. Cost: a few microseconds.
  template <std::size_t N>
  Status plan(const Pose2<S>& start, const Pose2<S>& goal, CcPath<S, N>& out) const {
    CcPath<S, kMaxSegmentsPerLeg> tmp;
    const Status st = plan_impl(start, goal, tmp, nullptr);
    if (st != Status::Ok) return st;
    return append_path(tmp, out);
  }

  /// Clears out, then plans consecutive legs waypoints[i] -> waypoints[i+1], each a CC-Reeds-Shepp
  /// path (zero curvature at every waypoint, so a leg may start in either direction); headings
  /// are kept continuous (unwrapped) across legs. n < 2 or null -> InvalidArgument; NotReady; on
  /// any error out is left empty. Cost: one plan() per leg.
  template <std::size_t N>
  Status plan_waypoints(const Pose2<S>* waypoints, std::size_t n, CcPath<S, N>& out) const {
    out.clear();
    if (waypoints == nullptr || n < 2) return Status::InvalidArgument;
    if (!ready_) return Status::NotReady;
    return plan_waypoint_legs<S>(*this, waypoints, n, out);
  }

 private:
  using Path = CcPath<S, kMaxSegmentsPerLeg>;

  struct Circ {
    S x, y;
    int d, s;  // direction and steering side of the turn on it
  };

  // Joint offset w of turns (d1, s1) -> (d2, s2) (joint()) and 1 / |w|^2 (0 where w = 0: same
  // side, opposite directions, never joined), indexed [idx(d1, s1)][idx(d2, s2)].
  struct JointW {
    S x, y, inv2;
  };

  // Start-to-goal centre vector of one (start circle, goal circle) pair.
  struct Pair {
    S dist;         // |Omega_goal - Omega_start|
    S ux, uy, inv;  // its unit vector and 1 / dist (0 when dist = 0)
  };

  struct Frame {
    S gx, gy, gpsi;   // goal in the start frame
    S tol_p, tol_a;   // position / angle tolerances for degenerate geometry
    Pose2<S> start, goal;
    S tol_res, tol_res_a;
    S cg, sg;           // cos / sin of the goal heading
    Circ sc[4], gc[4];  // start / goal circles, index idx(d, s)
    Pair pair[4][4];    // [start idx][goal idx]
  };

  static int idx(int d, int s) { return (d > 0 ? 2 : 0) + (s > 0 ? 1 : 0); }

  // Circles of both poses and their 16 centre vectors, once per query.
  void prepare(Frame& f) const {
    const S cg = m::cos(f.gpsi);
    const S sg = m::sin(f.gpsi);
    f.cg = cg;
    f.sg = sg;
    const S rs = cc_.r_m * cc_.sin_mu;
    const S rc = cc_.r_m * cc_.cos_mu;
    for (int d = -1; d <= 1; d += 2) {
      for (int s = -1; s <= 1; s += 2) {
        f.sc[idx(d, s)] = Circ{sgn(d) * rs, sgn(s) * rc, d, s};
        const S lx = -sgn(d) * rs;
        const S ly = sgn(s) * rc;
        f.gc[idx(d, s)] = Circ{f.gx + cg * lx - sg * ly, f.gy + sg * lx + cg * ly, d, s};
      }
    }
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        Pair& p = f.pair[i][j];
        const S vx = f.gc[j].x - f.sc[i].x;
        const S vy = f.gc[j].y - f.sc[i].y;
        p.dist = m::sqrt(vx * vx + vy * vy);
        p.inv = p.dist > S(0) ? S(1) / p.dist : S(0);
        p.ux = vx * p.inv;
        p.uy = vy * p.inv;
      }
    }
  }

  // (x, y) rotated by q quarter turns (exact).
  static void quarter(int q, S& x, S& y) {
    const int k = ((q % 4) + 4) % 4;
    const S ox = x, oy = y;
    if (k == 1) { x = -oy; y = ox; }
    else if (k == 2) { x = -ox; y = -oy; }
    else if (k == 3) { x = oy; y = -ox; }
  }

  // Candidate sink: pass 0 keeps the shortest; pass 1 verifies every candidate that would improve
  // on the best verified one.
  struct Sink {
    bool verify{false};
    bool have{false};
    CcRsSolution<S> best{};
    Path* tmp{nullptr};
  };

  static S sgn(int v) { return v > 0 ? S(1) : S(-1); }

  // a - delta_min wrapped to [-pi, pi) for a deflection a in [0, 2 pi) (no fmod; exact, Sterbenz).
  S back_of(S a) const {
    const S b = a - cc_.delta_min_rad;
    return b >= m::pi<S>() ? b - m::two_pi<S>() : b;
  }

  // Angle wrapped to [0, 2 pi), snapped to 0 within tol of 0 or 2 pi (roundoff of a zero turn).
  static S defl(S a, S tol) {
    S d = detail::wrap_2pi_small(a);
    if (d > m::two_pi<S>() - tol || d < tol) d = S(0);
    return d;
  }

  // Shortest turn of deflection delta: the regular CC turn (cc_turn) or the irregular one (arc
  // driven backwards, rev = true) when shorter; the two precomputed ones without evaluation.
  CcTurn<S> turn_of(S delta, bool& rev) const {
    if (delta == S(0)) {
      rev = turn0_rev_;
      return turn0_;
    }
    if (delta == m::pi<S>() * c<S>(0.5)) {
      rev = turn_half_pi_rev_;
      return turn_half_pi_;
    }
    return shape(delta, rev);
  }

  // Regular CC turn of deflection delta in [0, 2 pi) or, when strictly shorter, the irregular
  // turn (as steering_functions' CC00-Reeds-Shepp circles): both clothoids (deflection delta_min
  // together) in the turn's direction and the arc of deflection wrap_pi(delta - delta_min) < 0
  // driven in the opposite direction, so it stops twice at kappa_max (curvature continuous) and
  // ends on the same CC circle; length 2 kappa/sigma + |wrap_pi(delta - delta_min)| / kappa.
  CcTurn<S> shape(S delta, bool& rev) const {
    CcTurn<S> t;
    (void)cc_turn(cc_, delta, t);
    rev = false;
    if (delta == S(0)) return t;  // the straight chord is always shorter
    const S back = back_of(delta);
    if (!(back < S(0))) return t;
    const S arc = -back / cc_.kappa_max_per_m;
    const S len = c<S>(2) * cc_.clothoid_length_m + arc;
    if (!(len < t.length_m)) return t;
    CcTurn<S> ir = cc_full_turn(cc_, cc_.delta_min_rad);
    ir.delta_rad = delta;
    ir.arc_length_m = arc;
    ir.length_m = len;
    rev = true;
    return ir;
  }

  // Lower bound of the length of the turn of deflection delta (exact for full turns, regular or
  // irregular).
  S turn_lb(S delta) const {
    if (delta == S(0)) return turn0_.length_m;
    if (delta >= cc_.delta_min_rad) {
      return c<S>(2) * cc_.clothoid_length_m + m::abs(back_of(delta)) / cc_.kappa_max_per_m;
    }
    return elem_lb_;
  }

  // Lower bound of the deflection in [0, 2 pi) whose cosine and sine are c and sn, from
  // sin x <= x on each quadrant; none near 2 pi, where deflections are snapped to 0.
  S defl_lb(S cs, S sn, S tol) const {
    const S hp = m::pi<S>() * c<S>(0.5);
    if (sn >= S(0)) return cs >= S(0) ? sn : hp - cs;
    if (cs <= S(0)) return m::pi<S>() - sn;
    return -sn <= c<S>(2) * tol ? S(0) : c<S>(3) * hp + cs;
  }

  // Lower bound of the length of any turn of deflection in [delta, 2 pi) (nondecreasing in
  // delta): a full turn's arc deflection min(delta' - delta_min, 2 pi - delta' + delta_min) (the
  // irregular turn near 2 pi) is at least min(delta - delta_min, delta_min).
  S turn_lb_mono(S delta) const {
    if (delta >= cc_.delta_min_rad) {
      return c<S>(2) * cc_.clothoid_length_m +
             m::min(delta - cc_.delta_min_rad, cc_.delta_min_rad) / cc_.kappa_max_per_m;
    }
    return min_turn_;
  }

  // Deflection in [0, 2 pi) of the rotation with cosine cs and sine sn, snapped to 0 within tol.
  S defl_of(S cs, S sn, S tol) const { return defl(m::atan2(sn, cs), tol); }

  // Joint offset w (header) in metres for turns (d1, s1) -> (d2, s2), in the joint pose's frame.
  void joint(int d1, int s1, int d2, int s2, S& wx, S& wy) const {
    wx = cc_.r_m * cc_.sin_mu * static_cast<S>(d1 + d2);
    wy = cc_.r_m * cc_.cos_mu * static_cast<S>(s2 - s1);
  }

  // A turn piece (direction d, side s, deflection delta); its shape is filled in by offer().
  static CcRsPiece<S> turn_piece(int d, int s, S delta) {
    CcRsPiece<S> p;
    p.is_line = false;
    p.dir = static_cast<std::int8_t>(d);
    p.steer = s > 0 ? TurnDir::Left : TurnDir::Right;
    p.delta_rad = delta;
    return p;
  }

  // A line piece of length len >= 0 travelled in direction d.
  static CcRsPiece<S> line_piece(int d, S len) {
    CcRsPiece<S> p;
    p.is_line = true;
    p.dir = static_cast<std::int8_t>(d);
    p.line_m = len;
    return p;
  }

  // Fills the turn shapes, length and cusps of s (pieces and deflections set), prunes by the
  // lower bound, and hands it to the sink.
  void offer(const Frame& f, Sink& k, CcRsSolution<S>& s) const {
    S lb = S(0);
    for (std::uint8_t i = 0; i < s.pieces; ++i) {
      lb += s.piece[i].is_line ? s.piece[i].line_m : turn_lb(s.piece[i].delta_rad);
    }
    if (!m::isfinite(lb)) return;
    if (k.have && lb >= k.best.length_m) return;
    S len = S(0);
    for (std::uint8_t i = 0; i < s.pieces; ++i) {
      CcRsPiece<S>& p = s.piece[i];
      if (p.is_line) {
        len += p.line_m;
      } else {
        p.turn = turn_of(p.delta_rad, p.arc_reversed);
        len += p.turn.length_m;
      }
    }
    s.length_m = len;
    if (!m::isfinite(len) || (k.have && len >= k.best.length_m)) return;
    s.cusps = 0;
    int prev = 0;
    for (std::uint8_t i = 0; i < s.pieces; ++i) {
      const CcRsPiece<S>& p = s.piece[i];
      const bool empty = p.is_line ? !(p.line_m > S(0)) : !(p.turn.length_m > S(0));
      if (empty) continue;
      if (prev != 0 && p.dir != prev) ++s.cusps;
      if (!p.is_line && p.arc_reversed) s.cusps = static_cast<std::uint8_t>(s.cusps + 2);
      prev = p.dir;
    }
    if (k.verify && !verify(s, f, *k.tmp)) return;
    k.best = s;
    k.have = true;
  }

  // Candidate whose pieces are turns on the circles ci[0..N-1] joined without lines; the joint
  // headings follow from the centres (theta = angle(Omega_2 - Omega_1) - angle(w)).
  template <int N>
  void centres_chain(const Frame& f, Sink& k, CcRsFamily fam, const Circ* ci) const {
    // Joint headings as unit vectors, h_j = R(-angle(w)) (Omega_{j+1} - Omega_j) / |.|; h before
    // the first joint is the start heading (1, 0), after the last the goal heading. The
    // constructions place the centres at |Omega_{j+1} - Omega_j| = |w| (up to rounding), so the
    // norm is |w|^2, from the joint table (no sqrt; the atan2 below does not depend on the scale,
    // the bounds see ~1e-16).
    S hx[N + 1], hy[N + 1];
    hx[0] = S(1);
    hy[0] = S(0);
    hx[N] = f.cg;
    hy[N] = f.sg;
    // Rotation of each turn (cosine, sine in its own sense) and a lower bound before any atan2,
    // turn by turn: the candidate is dropped as soon as the partial bound reaches the best.
    S cs[N], sn[N];
    S lb = S(0);
    for (int i = 0; i < N; ++i) {
      if (i + 1 < N) {
        const JointW& w = jw_[idx(ci[i].d, ci[i].s)][idx(ci[i + 1].d, ci[i + 1].s)];
        const S vx = ci[i + 1].x - ci[i].x;
        const S vy = ci[i + 1].y - ci[i].y;
        hx[i + 1] = (vx * w.x + vy * w.y) * w.inv2;
        hy[i + 1] = (vy * w.x - vx * w.y) * w.inv2;
      }
      cs[i] = hx[i] * hx[i + 1] + hy[i] * hy[i + 1];
      sn[i] = sgn(ci[i].d * ci[i].s) * (hx[i] * hy[i + 1] - hy[i] * hx[i + 1]);
      lb += turn_lb_mono(defl_lb(cs[i], sn[i], f.tol_a));
      // The turns after i are at least min_turn_ each.
      if (k.have && lb + static_cast<S>(N - 1 - i) * min_turn_ >= k.best.length_m) return;
    }
    CcRsSolution<S> s;
    s.family = fam;
    s.pieces = static_cast<std::uint8_t>(N);
    for (int j = 0; j < N; ++j) s.piece[j] = turn_piece(ci[j].d, ci[j].s, defl_of(cs[j], sn[j], f.tol_a));
    offer(f, k, s);
  }

  // Line chain: turns (d[i], s[i]), i < n, a line between turn `la` and la + 1, middle turns of
  // deflection pi/2; with two turns the line may run either way (else it runs as turn la). The
  // joint offsets are constant in the line frame: (cx, cy), precomputed in configure().
  struct LineChain {
    CcRsFamily fam;
    int n, la;
    int d[4], s[4];
    S cx, cy;                 // sum of the joint offsets in the line frame
    S cn;                     // |(cx, cy)|: |lambda| >= |Omega_goal - Omega_start| - cn
    int i_start, i_goal;      // indices of the end circles in Frame::pair
    S sd_first, sd_last;      // sgn(d s) of the first and last turn
    int q_first, q_last;      // headings of the first and last joint relative to the line (pi/2)
    S mid_lb;                 // length of the pi/2 middle turns
  };
  static constexpr int kLineChains = 40;
  static constexpr int kTwoTurnChains = 16;  // the first 16 of chains_ (make_chains)

  // The constants of one line chain (directions d, sides s, n turns, line after turn la).
  LineChain make_chain(CcRsFamily fam, const int* d, const int* s, int n, int la) const {
    LineChain lc{};
    lc.fam = fam;
    lc.n = n;
    lc.la = la;
    for (int i = 0; i < n; ++i) {
      lc.d[i] = d[i];
      lc.s[i] = s[i];
    }
    for (int j = 0; j + 1 < n; ++j) {
      // Joint heading relative to the line, in quarter turns (the middle turns are pi/2).
      int a = 0;
      if (j < la) {
        for (int i = j + 1; i <= la; ++i) a -= d[i] * s[i];
      } else {
        for (int i = la + 1; i <= j; ++i) a += d[i] * s[i];
      }
      if (j == 0) lc.q_first = a;
      if (j == n - 2) lc.q_last = a;
      S wx, wy;
      joint(d[j], s[j], d[j + 1], s[j + 1], wx, wy);
      quarter(a, wx, wy);
      lc.cx += wx;
      lc.cy += wy;
    }
    lc.mid_lb = static_cast<S>(n - 2) * turn_half_pi_.length_m;
    lc.cn = m::sqrt(lc.cx * lc.cx + lc.cy * lc.cy);
    lc.i_start = idx(d[0], s[0]);
    lc.i_goal = idx(d[n - 1], s[n - 1]);
    lc.sd_first = sgn(d[0] * s[0]);
    lc.sd_last = sgn(d[n - 1] * s[n - 1]);
    return lc;
  }

  // The 40 line chains, two-turn ones first (they usually give the bound that prunes the rest).
  void make_chains() {
    int nc = 0;
    for (int d1 = -1; d1 <= 1; d1 += 2) {
      for (int s1 = -1; s1 <= 1; s1 += 2) {
        for (int d2 = -1; d2 <= 1; d2 += 2) {
          for (int s2 = -1; s2 <= 1; s2 += 2) {
            const int dd[2] = {d1, d2}, ss[2] = {s1, s2};
            chains_[nc++] = make_chain(CcRsFamily::TST, dd, ss, 2, 0);
          }
        }
      }
    }
    for (int d1 = -1; d1 <= 1; d1 += 2) {
      for (int s1 = -1; s1 <= 1; s1 += 2) {
        for (int s2 = -1; s2 <= 1; s2 += 2) {
          {  // T c T(pi/2) S T
            const int dd[3] = {d1, -d1, -d1}, ss[3] = {s1, -s1, s2};
            chains_[nc++] = make_chain(CcRsFamily::TcTST, dd, ss, 3, 1);
          }
          {  // T S T(pi/2) c T
            const int dd[3] = {d1, d1, -d1}, ss[3] = {s1, s2, -s2};
            chains_[nc++] = make_chain(CcRsFamily::TSTcT, dd, ss, 3, 0);
          }
          {  // T c T(pi/2) S T(pi/2) c T
            const int dd[4] = {d1, -d1, -d1, d1}, ss[4] = {s1, -s1, s2, -s2};
            chains_[nc++] = make_chain(CcRsFamily::TcTSTcT, dd, ss, 4, 1);
          }
        }
      }
    }
  }

  // Omega_goal - Omega_start = R(theta_line) (cx + lambda, cy): theta_line from one asin (two
  // branches), lambda must have the sign of the line's direction.
  void line_chain(const Frame& f, Sink& k, const LineChain& lc) const {
    const int* d = lc.d;
    const int* s = lc.s;
    const int n = lc.n;
    const int la = lc.la;
    const S cx = lc.cx, cy = lc.cy;
    const Pair& pr = f.pair[lc.i_start][lc.i_goal];
    const S dist = pr.dist;
    if (!(dist > f.tol_p) || m::abs(cy) > dist + f.tol_p) return;
    const S mid_lb = lc.mid_lb;
    // Triangle inequality on Omega_goal - Omega_start = R(theta_line) (cx + lambda, cy): no sqrt.
    if (k.have && m::max(dist - lc.cn, S(0)) + mid_lb + min_turn_lb2_ >= k.best.length_m) return;
    const S cb = m::sqrt(m::max(dist * dist - cy * cy, S(0)));  // dist * cos(beta)
    const bool free_dir = n == 2;
    const S hp = m::pi<S>() * c<S>(0.5);
    // Line lengths of both branches first: most chains are pruned before any trigonometry.
    S lams[2] = {cb - cx, -cb - cx};
    bool live[2] = {false, false};
    for (int br = 0; br < 2; ++br) {
      S& lam = lams[br];
      const int dl = free_dir ? (lam >= S(0) ? 1 : -1) : d[la];
      if (m::abs(lam) <= f.tol_p) lam = S(0);
      live[br] = sgn(dl) * lam >= S(0) && !(k.have && m::abs(lam) + mid_lb + min_turn_lb2_ >= k.best.length_m);
    }
    if (!live[0] && !live[1]) return;
    // Unit vectors: centre line v / |v|, then the line heading e^{i theta_line} = v e^{-i beta}
    // (branch 0) or -v e^{i beta} (branch 1), sin(beta) = cy / dist.
    const S ux = pr.ux, uy = pr.uy;
    const S sbn = m::clamp(cy * pr.inv, S(-1), S(1)), cbn = cb * pr.inv;
    for (int br = 0; br < 2; ++br) {
      if (!live[br]) continue;
      S lx, ly;
      if (br == 0) {
        lx = ux * cbn + uy * sbn;
        ly = uy * cbn - ux * sbn;
      } else {
        lx = -(ux * cbn - uy * sbn);
        ly = -(uy * cbn + ux * sbn);
      }
      const S lam = lams[br];
      const int dl = free_dir ? (lam >= S(0) ? 1 : -1) : d[la];
      const S lam_abs = m::abs(lam);
      if (k.have && lam_abs + mid_lb >= k.best.length_m) continue;
      // First turn: from the start heading (1, 0) to the first joint; last: from the last joint
      // to the goal heading.
      S ax = lx, ay = ly, bx = lx, by = ly;
      quarter(lc.q_first, ax, ay);
      quarter(lc.q_last, bx, by);
      const S c_first = ax, s_first = lc.sd_first * ay;
      const S c_last = bx * f.cg + by * f.sg;
      const S s_last = lc.sd_last * (bx * f.sg - by * f.cg);
      if (k.have && lam_abs + mid_lb + turn_lb_mono(defl_lb(c_first, s_first, f.tol_a)) +
                            turn_lb_mono(defl_lb(c_last, s_last, f.tol_a)) >= k.best.length_m) {
        continue;
      }
      const S d_first = defl_of(c_first, s_first, f.tol_a);
      const S d_last = defl_of(c_last, s_last, f.tol_a);
      if (k.have && lam_abs + mid_lb + turn_lb(d_first) + turn_lb(d_last) >= k.best.length_m) continue;
      CcRsSolution<S> sol;
      sol.family = lc.fam;
      std::uint8_t np = 0;
      for (int i = 0; i < n; ++i) {
        const S delta = i == 0 ? d_first : (i == n - 1 ? d_last : hp);
        sol.piece[np++] = turn_piece(d[i], s[i], delta);
        if (i == la && lam != S(0)) sol.piece[np++] = line_piece(dl, lam_abs);
      }
      sol.pieces = np;
      if (free_dir) {
        // Name the two-turn word by its cusps.
        const bool c_in = lam != S(0) && dl != d[0];
        const bool c_out = lam != S(0) && dl != d[1];
        if (lam == S(0)) {
          sol.family = d[0] == d[1] ? CcRsFamily::TT : CcRsFamily::TcT;
        } else if (c_in && c_out) {
          sol.family = CcRsFamily::TcScT;
        } else if (c_in) {
          sol.family = CcRsFamily::TcST;
        } else if (c_out) {
          sol.family = CcRsFamily::TScT;
        } else {
          sol.family = CcRsFamily::TST;
        }
      }
      offer(f, k, sol);
    }
  }

  // Middle-circle families: Omega_m at the joint radii from both end centres (two sides).
  // sm = -s1 (T T with opposite sides: joint radius 2 r, or 2 r cos mu across a cusp) or
  // sm = s1 (three turns of one side in one direction, CC-Dubins' LLL: joint radius 2 r sin mu).
  void middle_circle(const Frame& f, Sink& k, CcRsFamily fam, int d1, int s1, int dm, int d3, int sm) const {
    Circ ci[3];
    ci[0] = f.sc[idx(d1, s1)];
    ci[2] = f.gc[idx(d3, s1)];
    const S r = cc_.r_m;
    S ra, rb;
    if (sm == s1) {
      ra = rb = c<S>(2) * r * cc_.sin_mu;
    } else {
      ra = dm == d1 ? c<S>(2) * r : c<S>(2) * r * cc_.cos_mu;
      rb = dm == d3 ? c<S>(2) * r : c<S>(2) * r * cc_.cos_mu;
    }
    const Pair& pr = f.pair[idx(d1, s1)][idx(d3, s1)];
    const S dist = pr.dist;
    if (!(dist > f.tol_p) || dist > ra + rb + f.tol_p || dist < m::abs(ra - rb) - f.tol_p) return;
    const S a = (ra * ra - rb * rb + dist * dist) * c<S>(0.5) * pr.inv;
    const S h = m::sqrt(m::max(ra * ra - a * a, S(0)));
    const S ux = pr.ux, uy = pr.uy;
    for (int side = -1; side <= 1; side += 2) {
      const S hs = static_cast<S>(side) * h;
      ci[1] = Circ{ci[0].x + a * ux - hs * uy, ci[0].y + a * uy + hs * ux, dm, sm};
      centres_chain<3>(f, k, fam, ci);
      if (h == S(0)) break;
    }
  }

  // TTcTT: trapezoid Omega_a = Omega_1 + R(alpha)(ex, ey), Omega_b = Omega_2 + R(alpha)(-ex, ey),
  // |(ex, ey)| = 2 r, |Omega_b - Omega_a| = 2 r cos mu.
  void ttctt(const Frame& f, Sink& k, int d, int s) const {
    Circ ci[4];
    ci[0] = f.sc[idx(d, s)];
    ci[3] = f.gc[idx(-d, -s)];
    const S r = cc_.r_m;
    const Pair& pr = f.pair[idx(d, s)][idx(-d, -s)];
    const S dist = pr.dist;
    if (!(dist > f.tol_p)) return;
    const S ux = pr.ux, uy = pr.uy;
    const S two_r = c<S>(2) * r;
    for (int pm = -1; pm <= 1; pm += 2) {
      const S ex = (dist + static_cast<S>(pm) * two_r * cc_.cos_mu) * c<S>(0.5);
      if (m::abs(ex) > two_r) continue;
      const S ey0 = m::sqrt(m::max(two_r * two_r - ex * ex, S(0)));
      for (int side = -1; side <= 1; side += 2) {
        const S ey = static_cast<S>(side) * ey0;
        ci[1] = Circ{ci[0].x + ex * ux - ey * uy, ci[0].y + ex * uy + ey * ux, d, -s};
        ci[2] = Circ{ci[3].x - ex * ux - ey * uy, ci[3].y - ex * uy + ey * ux, -d, s};
        centres_chain<4>(f, k, CcRsFamily::TTcTT, ci);
      }
    }
  }

  // TcTTcT: Omega_a = Omega_1 + R(alpha)(ex, ey), Omega_b = Omega_2 - R(alpha)(ex, ey),
  // |(ex, ey)| = 2 r cos mu, |Omega_b - Omega_a| = 2 r.
  void tcttct(const Frame& f, Sink& k, int d, int s) const {
    Circ ci[4];
    ci[0] = f.sc[idx(d, s)];
    ci[3] = f.gc[idx(d, -s)];
    const S r = cc_.r_m;
    const Pair& pr = f.pair[idx(d, s)][idx(d, -s)];
    const S dist = pr.dist;
    if (!(dist > f.tol_p)) return;
    const S ux = pr.ux, uy = pr.uy;
    const S rc = c<S>(2) * r * cc_.cos_mu;
    const S ex = (dist * dist + c<S>(4) * rc * rc - c<S>(4) * r * r) * c<S>(0.25) * pr.inv;
    if (m::abs(ex) > rc) return;
    const S ey0 = m::sqrt(m::max(rc * rc - ex * ex, S(0)));
    for (int side = -1; side <= 1; side += 2) {
      const S ey = static_cast<S>(side) * ey0;
      ci[1] = Circ{ci[0].x + ex * ux - ey * uy, ci[0].y + ex * uy + ey * ux, -d, -s};
      ci[2] = Circ{ci[3].x - ex * ux + ey * uy, ci[3].y - ex * uy - ey * ux, -d, s};
      centres_chain<4>(f, k, CcRsFamily::TcTTcT, ci);
    }
  }

  // Every candidate of every family for the query in f, handed to the sink.
  void candidates(const Frame& f, Sink& k) const {
    // E / S: goal on the line through the start.
    if (m::abs(f.gy) <= f.tol_p && m::abs(f.gpsi) <= f.tol_a) {
      CcRsSolution<S> s;
      if (m::abs(f.gx) <= f.tol_p) {
        s.family = CcRsFamily::E;
        s.pieces = 0;
      } else {
        s.family = CcRsFamily::S;
        s.pieces = 1;
        s.piece[0] = line_piece(f.gx > S(0) ? 1 : -1, m::abs(f.gx));
      }
      offer(f, k, s);
    }
    // T: the goal ends a single turn from the start (start and goal circle coincide).
    for (int d1 = -1; d1 <= 1; d1 += 2) {
      for (int s1 = -1; s1 <= 1; s1 += 2) {
        if (f.pair[idx(d1, s1)][idx(d1, s1)].dist <= f.tol_p) {
          CcRsSolution<S> s;
          s.family = CcRsFamily::T;
          s.pieces = 1;
          s.piece[0] = turn_piece(d1, s1, defl(sgn(d1 * s1) * f.gpsi, f.tol_a));
          offer(f, k, s);
        }
      }
    }
    // The two-turn chain of the smallest sqrt-free bound first: its length usually prunes most
    // of the rest before their trigonometry.
    int first = -1;
    S first_lb = S(0);
    for (int i = 0; i < kTwoTurnChains; ++i) {
      const LineChain& lc = chains_[i];
      const S lb = m::max(f.pair[lc.i_start][lc.i_goal].dist - lc.cn, S(0));
      if (first < 0 || lb < first_lb) {
        first = i;
        first_lb = lb;
      }
    }
    line_chain(f, k, chains_[first]);
    for (int i = 0; i < kLineChains; ++i) {
      if (i != first) line_chain(f, k, chains_[i]);
    }
    // Three and four turns are at least 3 and 4 shortest turns long.
    if (k.have && c<S>(3) * min_turn_ >= k.best.length_m) return;
    const bool four = !(k.have && c<S>(4) * min_turn_ >= k.best.length_m);
    for (int d1 = -1; d1 <= 1; d1 += 2) {
      for (int s1 = -1; s1 <= 1; s1 += 2) {
        middle_circle(f, k, CcRsFamily::TTT, d1, s1, d1, d1, -s1);
        middle_circle(f, k, CcRsFamily::TTT, d1, s1, d1, d1, s1);
        middle_circle(f, k, CcRsFamily::TcTcT, d1, s1, -d1, d1, -s1);
        middle_circle(f, k, CcRsFamily::TcTT, d1, s1, -d1, -d1, -s1);
        middle_circle(f, k, CcRsFamily::TTcT, d1, s1, d1, -d1, -s1);
        if (four) {
          ttctt(f, k, d1, s1);
          tcttct(f, k, d1, s1);
        }
      }
    }
  }

  // Segments of turn t (side s, direction d) from p; returns the end pose.
  // End of a clothoid of a full turn from its precomputed left forward displacement (jr, ji):
  // right turns conjugate it, reverse ones move by -conj (as pose_at does).
  static Pose2<S> full_clothoid_end(const Segment<S>& seg, S jr, S ji, S sg) {
    const S k0 = seg.kappa_start_per_m, sig = seg.sigma_per_m2, len = seg.length_m;
    if (seg.direction < 0) return apply_local_displacement(seg.start, -k0, -sig, len, -jr, sg * ji);
    return apply_local_displacement(seg.start, k0, sig, len, jr, sg * ji);
  }

  // Segments of CC turn t (direction d, side s) from p into tmp; returns the end pose.
  // An irregular turn (rev) drives its arc in direction -d.
  Pose2<S> emit_turn(const CcTurn<S>& t, int d, int s, bool rev, Pose2<S> p, Path& tmp) const {
    const bool full = t.kind == CcTurnKind::Full;
    const S sg = sgn(s);
    const S kap = t.kind == CcTurnKind::Full ? t.kappa_peak_per_m : t.sigma_per_m2 * t.clothoid_length_m;
    Segment<S> seg;
    seg.direction = static_cast<std::int8_t>(d);
    seg.type = SegmentType::Clothoid;
    seg.start = p;
    seg.length_m = t.clothoid_length_m;
    seg.kappa_start_per_m = S(0);
    seg.sigma_per_m2 = sg * t.sigma_per_m2;
    (void)tmp.push(seg);
    p = full ? full_clothoid_end(seg, j_up_re_, j_up_im_, sg) : end_pose(seg);
    if (t.arc_length_m > S(0)) {
      Segment<S> arc;
      arc.direction = static_cast<std::int8_t>(rev ? -d : d);
      arc.type = SegmentType::Arc;
      arc.start = p;
      arc.length_m = t.arc_length_m;
      arc.kappa_start_per_m = sg * kap;
      (void)tmp.push(arc);
      p = end_pose(arc);
    }
    seg.start = p;
    seg.kappa_start_per_m = sg * kap;
    seg.sigma_per_m2 = -sg * t.sigma_per_m2;
    (void)tmp.push(seg);
    return full ? full_clothoid_end(seg, j_dn_re_, j_dn_im_, sg) : end_pose(seg);
  }

  // Emits s from start into tmp (consecutive lines of one direction merged); returns the end pose.
  Pose2<S> emit(const CcRsSolution<S>& s, const Pose2<S>& start, Path& tmp) const {
    tmp.clear();
    Pose2<S> p = start;
    auto push_line = [&](S len, int d) {
      if (!(len > S(0))) return;
      if (!tmp.empty() && tmp[tmp.size() - 1].type == SegmentType::Line &&
          tmp[tmp.size() - 1].direction == d) {
        Segment<S>& last = tmp[tmp.size() - 1];
        last.length_m += len;
        p = end_pose(last);
        return;
      }
      Segment<S> seg;
      seg.type = SegmentType::Line;
      seg.direction = static_cast<std::int8_t>(d);
      seg.start = p;
      seg.length_m = len;
      (void)tmp.push(seg);
      p = end_pose(seg);
    };
    for (std::uint8_t i = 0; i < s.pieces; ++i) {
      const CcRsPiece<S>& pc = s.piece[i];
      if (pc.is_line) {
        push_line(pc.line_m, pc.dir);
      } else if (pc.turn.kind == CcTurnKind::Straight) {
        push_line(pc.turn.length_m, pc.dir);
      } else {
        p = emit_turn(pc.turn, pc.dir, pc.steer == TurnDir::Left ? 1 : -1, pc.arc_reversed, p, tmp);
      }
    }
    return p;
  }

  // Emits cand into tmp and checks that its closed-form end reaches the goal.
  bool verify(const CcRsSolution<S>& cand, const Frame& f, Path& tmp) const {
    const Pose2<S> e = emit(cand, f.start, tmp);
    const S ex = e.x_m - f.goal.x_m;
    const S ey = e.y_m - f.goal.y_m;
    const S ea = m::wrap_pi(e.psi_rad - f.goal.psi_rad);
    return m::sqrt(ex * ex + ey * ey) <= f.tol_res && m::abs(ea) <= f.tol_res_a;
  }

  // Tolerances as in CcPlanner, the candidates, the shortest verified one emitted into tmp.
  Status plan_impl(const Pose2<S>& start, const Pose2<S>& goal, Path& tmp, CcRsSolution<S>* sol) const {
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
    f.start = start;
    f.goal = goal;
    f.gx = c0 * dx + s0 * dy;
    f.gy = -s0 * dx + c0 * dy;
    f.gpsi = m::wrap_pi(goal.psi_rad - start.psi_rad);
    const S dist = m::sqrt(dx * dx + dy * dy);
    const S absmax = m::max(m::max(m::abs(start.x_m), m::abs(start.y_m)),
                            m::max(m::abs(goal.x_m), m::abs(goal.y_m)));
    const S scale = S(1) + dist + cc_.r_m + absmax;
    if (!m::isfinite(scale) || eps * scale > c<S>(1e-3) * cc_.r_m) return Status::InvalidArgument;
    const S psi_mag = m::abs(start.psi_rad) + m::abs(goal.psi_rad);
    f.tol_p = c<S>(64) * eps * scale;
    f.tol_a = c<S>(4) * eps * (S(1) + (dist + absmax) / cc_.r_m + psi_mag);
    f.tol_res = c<S>(1024) * eps * (scale + psi_mag * (dist + c<S>(4) * cc_.r_m));
    f.tol_res_a = c<S>(1024) * eps * (S(1) + (dist + absmax) / cc_.r_m + psi_mag);
    prepare(f);
    {
      Sink k;
      k.tmp = &tmp;
      candidates(f, k);
      if (k.have && verify(k.best, f, tmp)) {
        if (sol != nullptr) *sol = k.best;
        return Status::Ok;
      }
    }
    // Fallback: the shortest verifying candidate with snapped deflections, and the one without
    // snapping (tol_a = 0); the shorter of the two. Snapping a tiny turn to 0 can make the
    // shortest family miss the goal while a longer one verifies (an LSR 1000 r long with turns
    // of 8e-13 rad: TcTSTcT, 4.1 m longer, was returned from the snapped pass alone).
    bool have = false;
    CcRsSolution<S> best{};
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) f.tol_a = S(0);
      Sink k;
      k.tmp = &tmp;
      k.verify = true;
      candidates(f, k);
      if (k.have && (!have || k.best.length_m < best.length_m)) {
        best = k.best;
        have = true;
      }
    }
    if (have) {
      (void)emit(best, start, tmp);
      if (sol != nullptr) *sol = best;
      return Status::Ok;
    }
    tmp.clear();
    return Status::Infeasible;
  }

  CcCircle<S> cc_{};
  CcTurn<S> turn0_{};
  CcTurn<S> turn_half_pi_{};
  bool turn0_rev_{false}, turn_half_pi_rev_{false};
  LineChain chains_[kLineChains]{};
  JointW jw_[4][4]{};
  S min_turn_{}, min_turn_lb2_{};
  S j_up_re_{}, j_up_im_{}, j_dn_re_{}, j_dn_im_{};
  S elem_lb_{};
  bool ready_{false};
};

}  // namespace planner
}  // namespace ztrack
