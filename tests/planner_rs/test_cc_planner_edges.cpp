// Edge cases of planner/cc_reeds_shepp.hpp and planner/cc_dubins.hpp: refused limits and poses
// (NaN / inf in every coordinate, kappa or sigma <= 0, coordinates too large for the scalar,
// unconfigured waypoint plans) in both the float and the double instantiation, and the
// degenerate geometries that the random and grid sweeps do not hit exactly: a goal at the end of
// a single CC turn (start and goal circle coincide), two tangent turns without a line between
// them (TT, TcT), a U-turn whose end circles coincide across a cusp, the chord goal whose two
// left circles coincide exactly, a turn of deflection exactly delta_min (no arc), and a float
// planner so sharp that 2 r sin(mu) is below the position tolerance.
//
// Goals are built here from the CC circle alone (header of cc_reeds_shepp.hpp: a turn of
// direction d, side s runs on the circle at r (d sin mu, s cos mu) of the pose that starts it
// and at r (-d sin mu, s cos mu) of the pose that ends it, and changes the heading by d s delta).
// Every returned path is integrated independently (long-double Gauss-Legendre quadrature of
// segment.hpp's equations, as tests/planner_rs/test_cc_reeds_shepp.cpp does) from the start,
// using only each segment's type, direction, length, kappa_start and sigma, and must reach the
// goal. Pinned lengths are closed forms: a full CC turn of deflection delta is
// 2 kappa/sigma + (delta - kappa^2/sigma) / kappa long, a straight line its length.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "quadrature.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/planner/segment_eval.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

namespace zp = ztrack::planner;
using ztrack::Pose2;
using ztrack::Status;

namespace {

constexpr std::size_t kCap = 32;

struct Integrated {
  long double x, y, psi;
};

/// End of one segment from p by quadrature of the model of segment.hpp (test-side, long double).
template <class S>
Integrated integrate_segment(const zp::Segment<S>& s, const Integrated& p) {
  const long double k0 = s.type == zp::SegmentType::Line ? 0.0L : static_cast<long double>(s.kappa_start_per_m);
  const long double sg = s.type == zp::SegmentType::Clothoid ? static_cast<long double>(s.sigma_per_m2) : 0.0L;
  const long double d = s.direction;
  const long double len = static_cast<long double>(s.length_m);
  auto psi = [&](long double u) { return p.psi + d * (k0 * u + 0.5L * sg * u * u); };
  const long double turn = std::fabs(k0) * len + 0.5L * std::fabs(sg) * len * len;
  const int panels = 1 + static_cast<int>(turn / 0.25L) + static_cast<int>(len / 8.0L);
  Integrated e;
  e.x = p.x + d * ztrack_test::integrate([&](long double u) { return std::cos(psi(u)); }, 0.0L, len, panels);
  e.y = p.y + d * ztrack_test::integrate([&](long double u) { return std::sin(psi(u)); }, 0.0L, len, panels);
  e.psi = psi(len);
  return e;
}

long double angle_err(long double a, long double b) {
  return std::fabs(std::remainder(a - b, 6.283185307179586476925286766559005768L));
}

/// Integrates path from start; true if it ends within pos_tol / ang_tol of goal, with every
/// stored segment start on the integrated path (within pos_tol) and curvature 0 at both ends.
template <class S, std::size_t N>
bool reaches(const zp::CcPath<S, N>& path, const Pose2<S>& start, const Pose2<S>& goal, double pos_tol,
             double ang_tol) {
  Integrated p{start.x_m, start.y_m, start.psi_rad};
  bool ok = true;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const zp::Segment<S>& s = path[i];
    if (std::hypot(static_cast<double>(s.start.x_m - p.x), static_cast<double>(s.start.y_m - p.y)) > pos_tol) {
      ok = false;
    }
    p = integrate_segment(s, p);
  }
  if (path.size() > 0) {
    const zp::Segment<S>& a = path[0];
    const zp::Segment<S>& b = path[path.size() - 1];
    const double k0 = a.type == zp::SegmentType::Line ? 0.0 : static_cast<double>(a.kappa_start_per_m);
    double k1 = 0.0;
    if (b.type == zp::SegmentType::Arc) k1 = static_cast<double>(b.kappa_start_per_m);
    if (b.type == zp::SegmentType::Clothoid) k1 = static_cast<double>(b.kappa_start_per_m + b.sigma_per_m2 * b.length_m);
    if (std::fabs(k0) > 1e-5 || std::fabs(k1) > 1e-5) ok = false;
  }
  const double ep = std::hypot(static_cast<double>(p.x - goal.x_m), static_cast<double>(p.y - goal.y_m));
  const double eh = static_cast<double>(angle_err(p.psi, goal.psi_rad));
  return ok && ep <= pos_tol && eh <= ang_tol;
}

/// Pose at the end of a turn (direction d, side s, deflection delta) from p, from the CC circle
/// geometry only: centre O = p + R(psi) r (d sin mu, s cos mu); the end pose e has heading
/// psi + d s delta and O = e + R(psi_e) r (-d sin mu, s cos mu).
template <class S>
Pose2<S> after_turn(const zp::CcCircle<S>& c, const Pose2<S>& p, int d, int s, S delta) {
  const S ax = c.r_m * c.sin_mu * static_cast<S>(d);
  const S ay = c.r_m * c.cos_mu * static_cast<S>(s);
  const S ox = p.x_m + std::cos(p.psi_rad) * ax - std::sin(p.psi_rad) * ay;
  const S oy = p.y_m + std::sin(p.psi_rad) * ax + std::cos(p.psi_rad) * ay;
  const S psi = p.psi_rad + static_cast<S>(d * s) * delta;
  const S lx = -static_cast<S>(d) * c.r_m * c.sin_mu;
  const S ly = static_cast<S>(s) * c.r_m * c.cos_mu;
  return Pose2<S>{ox - (std::cos(psi) * lx - std::sin(psi) * ly), oy - (std::sin(psi) * lx + std::cos(psi) * ly), psi};
}

/// Every way a pose can be refused for not being finite: each of the six coordinates NaN, +inf, -inf.
template <class S, class Fn>
int count_refused_non_finite(Fn plan_one) {
  const S bad[3] = {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                    -std::numeric_limits<S>::infinity()};
  int refused = 0;
  for (int which = 0; which < 6; ++which) {
    for (S b : bad) {
      S v[6] = {S(0), S(0), S(0), S(5), S(5), S(1)};
      v[which] = b;
      if (plan_one(Pose2<S>{v[0], v[1], v[2]}, Pose2<S>{v[3], v[4], v[5]}) == Status::InvalidArgument) ++refused;
    }
  }
  return refused;
}

/// configure() refusals of both planners: kappa or sigma zero, negative, NaN or infinite; the
/// planner is left not ready (a failed reconfigure also un-readies a configured planner).
template <class S, class P>
void check_bad_limits() {
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const S bad[5] = {S(0), S(-0.2), nan, inf, -inf};
  P pl;
  CHECK_FALSE(pl.ready());
  for (S b : bad) {
    CHECK_TRUE(pl.configure(zp::CcLimits<S>{S(0.2), S(0.05)}) == Status::Ok);
    CHECK_TRUE(pl.ready());
    CHECK_TRUE(pl.configure(zp::CcLimits<S>{b, S(0.05)}) == Status::InvalidArgument);
    CHECK_FALSE(pl.ready());
    CHECK_TRUE(pl.configure(zp::CcLimits<S>{S(0.2), b}) == Status::InvalidArgument);
    CHECK_FALSE(pl.ready());
  }
  // Not ready: every entry point says so (plan_waypoints after its own argument checks).
  zp::CcPath<S, kCap> path;
  const Pose2<S> wp[2] = {Pose2<S>{S(0), S(0), S(0)}, Pose2<S>{S(10), S(0), S(0)}};
  CHECK_TRUE(pl.plan(wp[0], wp[1], path) == Status::NotReady);
  CHECK_TRUE(pl.plan_waypoints(wp, 2, path) == Status::NotReady);
  CHECK_TRUE(pl.plan_waypoints(wp, 1, path) == Status::InvalidArgument);
  LONGS_EQUAL(0, static_cast<long>(path.size()));
}

/// Non-finite poses and coordinates too large for the scalar are refused by plan() and solve()
/// of a configured planner, and plan() leaves its output unchanged.
template <class S, class P, class Sol>
void check_bad_poses() {
  P pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<S>{S(0.2), S(0.05)}) == Status::Ok);
  zp::CcPath<S, kCap> path;
  zp::Segment<S> marker;
  marker.length_m = S(1);
  (void)path.push(marker);
  LONGS_EQUAL(18, (count_refused_non_finite<S>([&](const Pose2<S>& a, const Pose2<S>& b) { return pl.plan(a, b, path); })));
  Sol sol;
  LONGS_EQUAL(18, (count_refused_non_finite<S>([&](const Pose2<S>& a, const Pose2<S>& b) { return pl.solve(a, b, sol); })));
  // eps * scale > r / 1000: float eps 1.2e-7 at 1e5 m against r / 1000 ~ 6e-3 m; double at 1e300.
  const S far = std::numeric_limits<S>::epsilon() > S(1e-10) ? S(1e5) : S(1e300);
  CHECK_TRUE(pl.plan(Pose2<S>{S(0), S(0), S(0)}, Pose2<S>{far, S(0), S(0)}, path) == Status::InvalidArgument);
  CHECK_TRUE(pl.solve(Pose2<S>{-far, S(0), S(0)}, Pose2<S>{S(0), S(1), S(0)}, sol) == Status::InvalidArgument);
  // Coordinates whose sum overflows the scale to infinity.
  const S huge = std::numeric_limits<S>::max();
  CHECK_TRUE(pl.plan(Pose2<S>{-huge, S(0), S(0)}, Pose2<S>{huge, S(0), S(0)}, path) == Status::InvalidArgument);
  LONGS_EQUAL(1, static_cast<long>(path.size()));
  CHECK_TRUE(path[0].length_m == S(1));
}

}  // namespace

TEST_GROUP(CcPlannerEdges){};

// configure() refuses kappa / sigma <= 0, NaN, +-inf (double), leaving the RS planner not ready.
TEST(CcPlannerEdges, RsBadLimitsDouble) { check_bad_limits<double, zp::CcRsPlanner<double>>(); }

// Same refusals for the float RS planner.
TEST(CcPlannerEdges, RsBadLimitsFloat) { check_bad_limits<float, zp::CcRsPlanner<float>>(); }

// Same refusals for the double CC-Dubins planner.
TEST(CcPlannerEdges, DubinsBadLimitsDouble) { check_bad_limits<double, zp::CcPlanner<double>>(); }

// Same refusals for the float CC-Dubins planner.
TEST(CcPlannerEdges, DubinsBadLimitsFloat) { check_bad_limits<float, zp::CcPlanner<float>>(); }

// RS plan()/solve() refuse each of the 6 coordinates NaN/+inf/-inf and too-far coordinates (double).
TEST(CcPlannerEdges, RsBadPosesDouble) {
  check_bad_poses<double, zp::CcRsPlanner<double>, zp::CcRsSolution<double>>();
}

// Same refusals for the float RS planner.
TEST(CcPlannerEdges, RsBadPosesFloat) { check_bad_poses<float, zp::CcRsPlanner<float>, zp::CcRsSolution<float>>(); }

// Same refusals for the double CC-Dubins planner.
TEST(CcPlannerEdges, DubinsBadPosesDouble) {
  check_bad_poses<double, zp::CcPlanner<double>, zp::CcDubinsSolution<double>>();
}

// Same refusals for the float CC-Dubins planner.
TEST(CcPlannerEdges, DubinsBadPosesFloat) {
  check_bad_poses<float, zp::CcPlanner<float>, zp::CcDubinsSolution<float>>();
}

// Names of out-of-range enum values ("?") and the mirror of an out-of-range word (itself);
// every CC-RS family has its own name.
TEST(CcPlannerEdges, FamilyNamesOutOfRange) {
  STRCMP_EQUAL("?", zp::to_string(static_cast<zp::CcDubinsFamily>(200)));
  STRCMP_EQUAL("?", zp::to_string(static_cast<zp::CcRsFamily>(200)));
  CHECK_TRUE(zp::mirror(static_cast<zp::CcDubinsFamily>(77)) == static_cast<zp::CcDubinsFamily>(77));
  const char* rs_names[] = {"E",   "S",     "T",     "TT",      "TcT",   "TcTcT",  "TcTT", "TTcT", "TST",
                            "TSTcT", "TcTST", "TcTSTcT", "TTcTT", "TcTTcT", "TTT",  "TcST", "TScT", "TcScT"};
  for (int i = 0; i < 18; ++i) STRCMP_EQUAL(rs_names[i], zp::to_string(static_cast<zp::CcRsFamily>(i)));
  STRCMP_EQUAL("RRR", zp::to_string(zp::CcDubinsFamily::RRR));
  CHECK_TRUE(zp::mirror(zp::CcDubinsFamily::RRR) == zp::CcDubinsFamily::LLL);
}

// A goal at the end of one CC turn, each direction and side: family T, one turn piece of that
// direction and side, no cusp; full turns (delta >= delta_min = 1) are 2 + (delta - 1) m long
// (kappa = sigma = 1); the path integrates to the goal.
TEST(CcPlannerEdges, RsSingleTurnGoalIsFamilyT) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const Pose2<double> start{0.0, 0.0, 0.0};
  for (int d = -1; d <= 1; d += 2) {
    for (int s = -1; s <= 1; s += 2) {
      for (double delta : {0.5, 1.0, 1.5, 3.0}) {
        const Pose2<double> goal = after_turn(rs.circle(), start, d, s, delta);
        zp::CcRsSolution<double> sol;
        CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
        CHECK_TRUE(sol.family == zp::CcRsFamily::T);
        LONGS_EQUAL(1, sol.pieces);
        CHECK_FALSE(sol.piece[0].is_line);
        LONGS_EQUAL(d, sol.piece[0].dir);
        CHECK_TRUE(sol.piece[0].steer == (s > 0 ? zp::TurnDir::Left : zp::TurnDir::Right));
        LONGS_EQUAL(0, sol.cusps);
        DOUBLES_EQUAL(delta, sol.piece[0].delta_rad, 1e-12);
        if (delta >= 1.0) DOUBLES_EQUAL(2.0 + (delta - 1.0), sol.length_m, 1e-12);
        zp::CcPath<double, kCap> path;
        CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
        CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
        DOUBLES_EQUAL(sol.length_m, path.length_m(), 1e-12);
        for (std::size_t i = 0; i < path.size(); ++i) LONGS_EQUAL(d, path[i].direction);
      }
    }
  }
}

// Two full turns of 1.5 rad tangent at a joint with no line between them: TT (same direction,
// opposite sides) or TcT (a cusp between opposite directions and sides), each 2 pieces,
// 2 * (2 + 0.5) = 5 m long (kappa = sigma = 1), cusps 0 / 1; the path integrates to the goal.
TEST(CcPlannerEdges, RsTwoTangentTurnsWithoutLine) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const Pose2<double> start{0.0, 0.0, 0.0};
  struct Case {
    int d1, s1, d2, s2;
    zp::CcRsFamily fam;
    int cusps;
  };
  const Case cases[] = {{1, 1, 1, -1, zp::CcRsFamily::TT, 0},
                        {-1, 1, -1, -1, zp::CcRsFamily::TT, 0},
                        {1, -1, 1, 1, zp::CcRsFamily::TT, 0},
                        {1, 1, -1, -1, zp::CcRsFamily::TcT, 1},
                        {-1, -1, 1, 1, zp::CcRsFamily::TcT, 1}};
  for (const Case& c : cases) {
    for (double delta : {1.5, 2.0}) {
      const Pose2<double> mid = after_turn(rs.circle(), start, c.d1, c.s1, delta);
      const Pose2<double> goal = after_turn(rs.circle(), mid, c.d2, c.s2, delta);
      zp::CcRsSolution<double> sol;
      CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
      // TcT ties with TScT whose line is empty (the cusp circles are tangent): on a target that
      // fuses multiply-adds (aarch64) rounding picks TScT or TcST with a line of 2.3e-9 m, the same path;
      // the family and pieces are pinned where the tie does not arise, length and cusps always.
      if (c.cusps == 0 || sol.family == c.fam) {
        CHECK_TEXT(sol.family == c.fam, zp::to_string(sol.family));
        LONGS_EQUAL(2, sol.pieces);
        LONGS_EQUAL(c.d1, sol.piece[0].dir);
        LONGS_EQUAL(c.d2, sol.piece[1].dir);
      } else {
        CHECK_TEXT(sol.family == zp::CcRsFamily::TScT || sol.family == zp::CcRsFamily::TcST, zp::to_string(sol.family));
      }
      LONGS_EQUAL(c.cusps, sol.cusps);
      // The empty line is 2.3e-9 m long on aarch64 (measured): the same path within the planner's tolerance.
      DOUBLES_EQUAL(2.0 * (2.0 + (delta - 1.0)), sol.length_m, sol.family == c.fam ? 1e-12 : 1e-8);
      zp::CcPath<double, kCap> path;
      CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
      CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
    }
  }
}

// U-turn to (2 r sin mu, 0, pi): the forward-left start circle and the reverse-right goal circle
// coincide (the TTcTT construction has no centre line). Sharp limits (kappa 1, sigma 10,
// delta_min 0.1): the answer is TcTcT, three full turns whose heading changes d s delta add up to
// pi, so its length is pi + 3 (0.2 - 0.1) m; the path integrates to the goal.
TEST(CcPlannerEdges, RsUTurnOnCoincidentCuspCircles) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 10.0}) == Status::Ok);
  const zp::CcCircle<double>& c = rs.circle();
  const Pose2<double> start{0.0, 0.0, 0.0};
  const Pose2<double> goal{2.0 * c.r_m * c.sin_mu, 0.0, M_PI};
  zp::CcRsSolution<double> sol;
  CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
  CHECK_TEXT(sol.family == zp::CcRsFamily::TcTcT, zp::to_string(sol.family));
  LONGS_EQUAL(3, sol.pieces);
  LONGS_EQUAL(2, sol.cusps);
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    CHECK_TRUE(sol.piece[i].delta_rad >= c.delta_min_rad);
    sum += sol.piece[i].delta_rad;
  }
  DOUBLES_EQUAL(M_PI, sum, 1e-12);
  DOUBLES_EQUAL(M_PI + 0.3, sol.length_m, 1e-12);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
}

// Float RS planner: a single-turn goal (T, full turn 2 + 0.5 m at kappa = sigma = 1) through
// solve() and plan(), and start == goal (E, no piece, empty path).
TEST(CcPlannerEdges, RsFloatSolveAndDegenerate) {
  zp::CcRsPlanner<float> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<float>{1.0f, 1.0f}) == Status::Ok);
  CHECK_TRUE(rs.ready());
  const Pose2<float> start{0.0f, 0.0f, 0.0f};
  const Pose2<float> goal = after_turn(rs.circle(), start, 1, -1, 1.5f);
  zp::CcRsSolution<float> sol;
  CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcRsFamily::T);
  DOUBLES_EQUAL(2.5, static_cast<double>(sol.length_m), 1e-5);
  zp::CcPath<float, kCap> path;
  CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-4, 1e-4));
  const Pose2<float> p{3.0f, -4.0f, 1.0f};
  CHECK_TRUE(rs.solve(p, p, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcRsFamily::E);
  LONGS_EQUAL(0, sol.pieces);
  DOUBLES_EQUAL(0.0, static_cast<double>(sol.length_m), 0.0);
  path.clear();
  CHECK_TRUE(rs.plan(p, p, path) == Status::Ok);
  LONGS_EQUAL(0, static_cast<long>(path.size()));
}

// CC-Dubins chord goal (2 r sin mu, 0, 0): the two left circles coincide exactly (distance 0) and
// the answer is the straight line of length 2 r sin mu, in double and in float.
TEST(CcPlannerEdges, DubinsChordGoalIsOneLine) {
  zp::CcPlanner<double> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  CHECK_TRUE(pl.ready());
  const double chord = 2.0 * (pl.circle().r_m * pl.circle().sin_mu);
  zp::CcDubinsSolution<double> sol;
  CHECK_TRUE(pl.solve(Pose2<double>{}, Pose2<double>{chord, 0.0, 0.0}, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::S);
  DOUBLES_EQUAL(chord, sol.length_m, 1e-15);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{chord, 0.0, 0.0}, path) == Status::Ok);
  LONGS_EQUAL(1, static_cast<long>(path.size()));
  CHECK_TRUE(path[0].type == zp::SegmentType::Line);
  DOUBLES_EQUAL(chord, path[0].length_m, 1e-15);

  zp::CcPlanner<float> pf;
  CHECK_TRUE(pf.configure(zp::CcLimits<float>{1.0f, 1.0f}) == Status::Ok);
  const float chord_f = 2.0f * (pf.circle().r_m * pf.circle().sin_mu);
  zp::CcDubinsSolution<float> sf;
  CHECK_TRUE(pf.solve(Pose2<float>{}, Pose2<float>{chord_f, 0.0f, 0.0f}, sf) == Status::Ok);
  CHECK_TRUE(sf.family == zp::CcDubinsFamily::S);
  DOUBLES_EQUAL(static_cast<double>(chord_f), static_cast<double>(sf.length_m), 1e-7);
  DOUBLES_EQUAL(chord, static_cast<double>(chord_f), 1e-6);
}

// CC-Dubins turn of deflection exactly delta_min (kappa = sigma = 1: 1 rad): one L turn of two
// clothoids and no arc, 2 kappa / sigma = 2 m long (float: 1 m), in double and in float; paths
// integrate to the goal.
TEST(CcPlannerEdges, DubinsTurnOfExactlyDeltaMinHasNoArc) {
  zp::CcPlanner<double> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const Pose2<double> start{0.0, 0.0, 0.0};
  const Pose2<double> goal = after_turn(pl.circle(), start, 1, 1, 1.0);
  zp::CcDubinsSolution<double> sol;
  CHECK_TRUE(pl.solve(start, goal, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::L);
  CHECK_TRUE(sol.turn[0].kind == zp::CcTurnKind::Full);
  DOUBLES_EQUAL(0.0, sol.turn[0].arc_length_m, 0.0);
  DOUBLES_EQUAL(2.0, sol.length_m, 1e-12);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(pl.plan(start, goal, path) == Status::Ok);
  LONGS_EQUAL(2, static_cast<long>(path.size()));
  CHECK_TRUE(path[0].type == zp::SegmentType::Clothoid && path[1].type == zp::SegmentType::Clothoid);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));

  // Float: kappa 1, sigma 2, delta_min 0.5 rad, 1 m long; 0.5 is chosen because the float
  // wrap of the goal heading (fmod(0.5 + pi, 2 pi) - pi) is exact for it (1.0 is not).
  zp::CcPlanner<float> pf;
  CHECK_TRUE(pf.configure(zp::CcLimits<float>{1.0f, 2.0f}) == Status::Ok);
  CHECK_TRUE(pf.circle().delta_min_rad == 0.5f);
  const Pose2<float> sf{0.0f, 0.0f, 0.0f};
  const Pose2<float> gf = after_turn(pf.circle(), sf, 1, 1, 0.5f);
  zp::CcPath<float, kCap> pathf;
  CHECK_TRUE(pf.plan(sf, gf, pathf) == Status::Ok);
  LONGS_EQUAL(2, static_cast<long>(pathf.size()));
  DOUBLES_EQUAL(1.0, static_cast<double>(pathf.length_m()), 1e-6);
  CHECK_TRUE(reaches(pathf, sf, gf, 1e-4, 1e-4));
}

// Float CC-Dubins with sigma so sharp (kappa 1, sigma 1e5) that 2 r sin mu = 1e-5 m is below the
// position tolerance: a single 2 rad left turn is still found (L, 2e-5 + (2 - 1e-5) m) and
// reaches the goal.
TEST(CcPlannerEdges, DubinsFloatSharpSingleTurn) {
  zp::CcPlanner<float> pf;
  CHECK_TRUE(pf.configure(zp::CcLimits<float>{1.0f, 1e5f}) == Status::Ok);
  const Pose2<float> start{0.0f, 0.0f, 0.0f};
  const Pose2<float> goal = after_turn(pf.circle(), start, 1, 1, 2.0f);
  zp::CcDubinsSolution<float> sol;
  CHECK_TRUE(pf.solve(start, goal, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::L);
  DOUBLES_EQUAL(2.0 + 1e-5, static_cast<double>(sol.length_m), 1e-5);
  zp::CcPath<float, kCap> path;
  CHECK_TRUE(pf.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-4, 1e-4));
}

// Float CC-Dubins start == goal: S of length 0, empty path.
TEST(CcPlannerEdges, DubinsFloatStartEqualsGoal) {
  zp::CcPlanner<float> pf;
  CHECK_TRUE(pf.configure(zp::CcLimits<float>{0.2f, 0.05f}) == Status::Ok);
  const Pose2<float> p{3.0f, -4.0f, 1.0f};
  zp::CcDubinsSolution<float> sol;
  CHECK_TRUE(pf.solve(p, p, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::S);
  DOUBLES_EQUAL(0.0, static_cast<double>(sol.length_m), 0.0);
  zp::CcPath<float, kCap> path;
  CHECK_TRUE(pf.plan(p, p, path) == Status::Ok);
  LONGS_EQUAL(0, static_cast<long>(path.size()));
}

namespace {

/// Goal of a left turn of delta, a line of length line_m, and a right turn of delta (forward),
/// from the origin (built in double from the CC circle of kappa = sigma = 1).
Pose2<double> lsr_goal(double delta, double line_m) {
  zp::CcPlanner<double> pl;
  (void)pl.configure(zp::CcLimits<double>{1.0, 1.0});
  Pose2<double> p = after_turn(pl.circle(), Pose2<double>{0.0, 0.0, 0.0}, 1, 1, delta);
  p.x_m += line_m * std::cos(p.psi_rad);
  p.y_m += line_m * std::sin(p.psi_rad);
  return after_turn(pl.circle(), p, 1, -1, delta);
}

}  // namespace

// Snap fallback: 1000 r away, an LSR whose turns deflect by delta = 0.9 of the snap tolerance
// 4 eps (1 + dist / r): the first pass snaps both turns to straight chords and misses the goal by
// ~delta * 1000 r, beyond the residual 1024 eps scale, so the planner re-ranks every candidate and
// plans once more without snapping. CC-Dubins returns LSR with the genuine deflection (not 0) and
// the length of the two vanishing turns plus the line, 1000 r + 2 (2 r sin mu); double and float;
// both paths integrate to the goal.
TEST(CcPlannerEdges, DubinsSnapFallbackFindsTheUnsnappedPath) {
  zp::CcPlanner<double> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const zp::CcCircle<double>& c = pl.circle();
  const double line = 1000.0 * c.r_m;
  const double delta = 0.9 * 4.0 * std::numeric_limits<double>::epsilon() * 1001.0;
  const Pose2<double> start{0.0, 0.0, 0.0};
  const Pose2<double> goal = lsr_goal(delta, line);
  zp::CcDubinsSolution<double> sol;
  CHECK_TRUE(pl.solve(start, goal, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::LSR);
  CHECK_TRUE(sol.delta_rad[0] > 0.5 * delta && sol.delta_rad[0] < 2.0 * delta);
  DOUBLES_EQUAL(line + 4.0 * c.r_m * c.sin_mu, sol.length_m, 1e-9);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(pl.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));

  zp::CcPlanner<float> pf;
  CHECK_TRUE(pf.configure(zp::CcLimits<float>{1.0f, 1.0f}) == Status::Ok);
  const double delta_f = 0.9 * 4.0 * static_cast<double>(std::numeric_limits<float>::epsilon()) * 1001.0;
  const Pose2<double> gd = lsr_goal(delta_f, line);
  const Pose2<float> gf{static_cast<float>(gd.x_m), static_cast<float>(gd.y_m), 0.0f};
  zp::CcDubinsSolution<float> sf;
  CHECK_TRUE(pf.solve(Pose2<float>{}, gf, sf) == Status::Ok);
  CHECK_TRUE(sf.family == zp::CcDubinsFamily::LSR);
  CHECK_TRUE(sf.delta_rad[0] > 0.0f);
  // Float turns of 4.3e-4 rad are no longer chord-like to 1e-9: the reference is the double
  // planner's answer for the same (float-rounded) goal, which needs no snap fallback.
  zp::CcDubinsSolution<double> ref;
  CHECK_TRUE(pl.solve(start, Pose2<double>{static_cast<double>(gf.x_m), static_cast<double>(gf.y_m), 0.0}, ref) ==
             Status::Ok);
  CHECK_TRUE(ref.family == zp::CcDubinsFamily::LSR);
  DOUBLES_EQUAL(ref.length_m, static_cast<double>(sf.length_m), 2e-4);
  zp::CcPath<float, kCap> pathf;
  CHECK_TRUE(pf.plan(Pose2<float>{}, gf, pathf) == Status::Ok);
  CHECK_TRUE(reaches(pathf, Pose2<float>{}, gf, 1e-3, 1e-5));
}

// Same snap fallback for CC-Reeds-Shepp (double and float): the answer is the forward LSR of
// CC-Dubins above (1000 r + 4 r sin mu, never longer than CC-Dubins) and integrates to the goal.
// Found by this test: the snapped pass alone returned TcTSTcT, 1159.45 m, 4.13 m longer.
TEST(CcPlannerEdges, RsSnapFallbackStillReachesTheGoal) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const double line = 1000.0 * rs.circle().r_m;
  const double delta = 0.9 * 4.0 * std::numeric_limits<double>::epsilon() * 1001.0;
  const Pose2<double> start{0.0, 0.0, 0.0};
  const Pose2<double> goal = lsr_goal(delta, line);
  zp::CcRsSolution<double> sol;
  CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
  DOUBLES_EQUAL(line + 4.0 * rs.circle().r_m * rs.circle().sin_mu, sol.length_m, 1e-9);
  CHECK_EQUAL(0, int(sol.cusps));
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
  DOUBLES_EQUAL(sol.length_m, path.length_m(), 1e-9);

  zp::CcRsPlanner<float> rf;
  CHECK_TRUE(rf.configure(zp::CcLimits<float>{1.0f, 1.0f}) == Status::Ok);
  const double delta_f = 0.9 * 4.0 * static_cast<double>(std::numeric_limits<float>::epsilon()) * 1001.0;
  const Pose2<double> gd = lsr_goal(delta_f, line);
  const Pose2<float> gf{static_cast<float>(gd.x_m), static_cast<float>(gd.y_m), 0.0f};
  zp::CcRsSolution<float> sf;
  CHECK_TRUE(rf.solve(Pose2<float>{}, gf, sf) == Status::Ok);
  zp::CcPath<float, kCap> pathf;
  CHECK_TRUE(rf.plan(Pose2<float>{}, gf, pathf) == Status::Ok);
  CHECK_TRUE(reaches(pathf, Pose2<float>{}, gf, 1e-3, 1e-5));
}

// Every CC-Dubins and CC-RS word by a value only known at run time (a volatile byte, so the
// constexpr switches run instead of folding): each name, "?" past the last word, the mirror of
// each Dubins word (L <-> R swapped letter by letter, S itself) and an out-of-range word's mirror.
TEST(CcPlannerEdges, FamilyNamesAtRunTime) {
  const char* dubins[] = {"S", "L", "R", "LSL", "RSR", "LSR", "RSL", "LRL", "RLR", "LLL", "RRR"};
  volatile std::uint8_t v = 0;
  for (int i = 0; i < 11; ++i) {
    v = static_cast<std::uint8_t>(i);
    const zp::CcDubinsFamily f = static_cast<zp::CcDubinsFamily>(v);
    STRCMP_EQUAL(dubins[i], zp::to_string(f));
    char swapped[4] = {0, 0, 0, 0};
    for (int j = 0; j < 3 && dubins[i][j] != 0; ++j) {
      const char ch = dubins[i][j];
      swapped[j] = ch == 'L' ? 'R' : (ch == 'R' ? 'L' : ch);
    }
    STRCMP_EQUAL(swapped, zp::to_string(zp::mirror(f)));
  }
  v = 11;
  STRCMP_EQUAL("?", zp::to_string(static_cast<zp::CcDubinsFamily>(v)));
  CHECK_TRUE(zp::mirror(static_cast<zp::CcDubinsFamily>(v)) == static_cast<zp::CcDubinsFamily>(11));
  const char* rs_names[] = {"E",   "S",     "T",     "TT",      "TcT",   "TcTcT",  "TcTT", "TTcT", "TST",
                            "TSTcT", "TcTST", "TcTSTcT", "TTcTT", "TcTTcT", "TTT",  "TcST", "TScT", "TcScT"};
  for (int i = 0; i < 18; ++i) {
    v = static_cast<std::uint8_t>(i);
    STRCMP_EQUAL(rs_names[i], zp::to_string(static_cast<zp::CcRsFamily>(v)));
  }
  v = 18;
  STRCMP_EQUAL("?", zp::to_string(static_cast<zp::CcRsFamily>(v)));
}

// CC-RS goal = a 5 m line then a full left turn of 2 rad (kappa = sigma = 1): the shortest path is
// that line and that turn, 5 + 2 + (2 - 1) = 8 m, no cusp; the path integrates to the goal.
TEST(CcPlannerEdges, RsLineThenTurn) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const Pose2<double> start{0.0, 0.0, 0.0};
  const Pose2<double> goal = after_turn(rs.circle(), Pose2<double>{5.0, 0.0, 0.0}, 1, 1, 2.0);
  zp::CcRsSolution<double> sol;
  CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
  DOUBLES_EQUAL(8.0, sol.length_m, 1e-9);
  LONGS_EQUAL(0, sol.cusps);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
  DOUBLES_EQUAL(8.0, path.length_m(), 1e-9);
}

// Snap fallback where both passes verify: a far LSL (a tiny first left turn of 0.9 x 4 eps x 1500
// rad, a line of 1000 r, a full left turn of pi/2; kappa = sigma = 1). The pruned pass snaps the
// tiny turn to a chord and misses the goal; the snapped ranking then verifies a longer word (its
// tiny turn snapped too, LSL fails but LSR verifies), the unsnapped pass the genuine LSL, and the
// shorter one wins: LSL of length 1000 r + 2 r sin mu + 2 + (pi/2 - 1); the path reaches the goal.
TEST(CcPlannerEdges, DubinsFallbackKeepsTheShorterOfBothPasses) {
  zp::CcPlanner<double> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const zp::CcCircle<double>& c = pl.circle();
  const double line = 1000.0 * c.r_m;
  const double tiny = 0.9 * 4.0 * std::numeric_limits<double>::epsilon() * 1500.0;
  const double half_pi = 1.5707963267948966;
  Pose2<double> p = after_turn(c, Pose2<double>{0.0, 0.0, 0.0}, 1, 1, tiny);
  p.x_m += line * std::cos(p.psi_rad);
  p.y_m += line * std::sin(p.psi_rad);
  const Pose2<double> goal = after_turn(c, p, 1, 1, half_pi);
  const Pose2<double> start{0.0, 0.0, 0.0};
  zp::CcDubinsSolution<double> sol;
  CHECK_TRUE(pl.solve(start, goal, sol) == Status::Ok);
  CHECK_TRUE(sol.family == zp::CcDubinsFamily::LSL);
  CHECK_TRUE(sol.delta_rad[0] > 0.5 * tiny && sol.delta_rad[0] < 2.0 * tiny);
  DOUBLES_EQUAL(line + 2.0 * c.r_m * c.sin_mu + 2.0 + (half_pi - 1.0), sol.length_m, 1e-9);
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(pl.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
  DOUBLES_EQUAL(sol.length_m, path.length_m(), 1e-9);
}

// CC-RS goal whose forward-left start and goal circles are exactly 4 r apart (+2e-14 m): the
// L-R-L middle circle touches both (h = 0, one centre only). Built as left 1.5 rad, right
// turn to the heading that puts the three centres on one line, left 1.5 rad. The planner still
// answers with a path that reaches the goal, no cusp, between the straight distance and the
// length of that L-R-L (full turns 2 + (delta - 1) each, kappa = sigma = 1).
TEST(CcPlannerEdges, RsTangentMiddleCircle) {
  zp::CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(zp::CcLimits<double>{1.0, 1.0}) == Status::Ok);
  const zp::CcCircle<double>& c = rs.circle();
  const double r = c.r_m, sm = c.sin_mu, cm = c.cos_mu;
  const double mu = std::atan2(sm, cm);
  const double d1 = 1.5, d3 = 1.5;
  const Pose2<double> e1 = after_turn(c, Pose2<double>{0.0, 0.0, 0.0}, 1, 1, d1);
  // Start left circle C0 = r (sin mu, cos mu); the right circle started at e1: C1 = e1 + R(psi1) r (sin mu, -cos mu).
  const double c0x = r * sm, c0y = r * cm;
  const double c1x = e1.x_m + std::cos(e1.psi_rad) * r * sm + std::sin(e1.psi_rad) * r * cm;
  const double c1y = e1.y_m + std::sin(e1.psi_rad) * r * sm - std::cos(e1.psi_rad) * r * cm;
  DOUBLES_EQUAL(2.0 * r, std::hypot(c1x - c0x, c1y - c0y), 1e-12);
  // The next left circle is C1 + 2 r R(psi2) (sin mu, cos mu): on the line C0 C1 for this psi2.
  const double psi2 = std::atan2(c1y - c0y, c1x - c0x) - (0.5 * 3.14159265358979323846 - mu);
  const double d2 = e1.psi_rad - psi2;
  CHECK_TRUE(d2 > 1.0 && d2 < 3.0);
  const Pose2<double> e2 = after_turn(c, e1, 1, -1, d2);
  Pose2<double> goal = after_turn(c, e2, 1, 1, d3);
  // Goal left circle C2 = goal + R(psi_g) r (-sin mu, cos mu), 4 r from C0; push it 2e-14 m further.
  const double c2x = goal.x_m - std::cos(goal.psi_rad) * r * sm - std::sin(goal.psi_rad) * r * cm;
  const double c2y = goal.y_m - std::sin(goal.psi_rad) * r * sm + std::cos(goal.psi_rad) * r * cm;
  const double dist = std::hypot(c2x - c0x, c2y - c0y);
  DOUBLES_EQUAL(4.0 * r, dist, 1e-12);
  goal.x_m += 2e-14 * (c2x - c0x) / dist;
  goal.y_m += 2e-14 * (c2y - c0y) / dist;
  const Pose2<double> start{0.0, 0.0, 0.0};
  zp::CcRsSolution<double> sol;
  CHECK_TRUE(rs.solve(start, goal, sol) == Status::Ok);
  LONGS_EQUAL(0, sol.cusps);
  const double lrl = (2.0 + (d1 - 1.0)) + (2.0 + (d2 - 1.0)) + (2.0 + (d3 - 1.0));
  CHECK_TRUE(sol.length_m <= lrl);
  CHECK_TRUE(sol.length_m >= std::hypot(goal.x_m, goal.y_m));
  zp::CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan(start, goal, path) == Status::Ok);
  CHECK_TRUE(reaches(path, start, goal, 1e-9, 1e-9));
  DOUBLES_EQUAL(sol.length_m, path.length_m(), 1e-9);
}
