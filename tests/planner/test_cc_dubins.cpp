// CC-Dubins planner: edge cases (start == goal, goal 1e-6 m away, straight ahead, behind, U-turns),
// random queries, multi-waypoint legs through the paper's waypoints, and API errors. Every path is
// checked structurally (joints, curvature continuity, limits) and by an independent RK4 of the
// extended Dubins model driven only by segment lengths and sharpness.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "path_check.hpp"
#include "ztrack/planner/cc_dubins.hpp"

// CppUTest last: its leak detector redefines operator new for what follows (Eigen).
#include "test_scale.hpp"
#include "CppUTest/TestHarness.h"

namespace zp = ztrack::planner;
using ztrack::Pose2;
using ztrack::Status;

namespace {

constexpr double kTolPos = 1e-9;
constexpr double kTolAng = 1e-9;

struct PathFigures {
  double length;
  double turning;      // integral of |kappa| ds
  double rk4_err;      // RK4 end vs goal
  double closed_err;   // closed-form end vs goal
};

/// Plans start -> goal and checks everything; returns the figures of the path.
template <std::size_t N>
PathFigures check_plan(const zp::CcPlanner<double>& pl, const Pose2<double>& start, const Pose2<double>& goal,
                       zp::CcPath<double, N>& path, long double rk4_step_m = 0.005L) {
  path.clear();
  const Status st = pl.plan(start, goal, path);
  CHECK_TRUE(st == Status::Ok);
  const double kmax = pl.circle().kappa_max_per_m;
  const double smax = pl.circle().sigma_max_per_m2;
  ztrack_test::State s{start.x_m, start.y_m, start.psi_rad, 0.0L};
  double k_prev = 0.0;
  PathFigures fig{0.0, 0.0, 0.0, 0.0};
  Pose2<double> end = start;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const zp::Segment<double>& sg = path[i];
    CHECK_TRUE(zp::segment_status(sg) == Status::Ok);
    CHECK_TRUE(sg.length_m > 0.0);
    // Joint: the start pose is the previous end (closed form), exactly.
    DOUBLES_EQUAL(end.x_m, sg.start.x_m, 0.0);
    DOUBLES_EQUAL(end.y_m, sg.start.y_m, 0.0);
    DOUBLES_EQUAL(end.psi_rad, sg.start.psi_rad, 0.0);
    // Curvature continuity and limits.
    DOUBLES_EQUAL(k_prev, zp::kappa_at(sg, 0.0), 1e-12);
    const double k0 = zp::kappa_at(sg, 0.0), k1 = zp::kappa_at(sg, sg.length_m);
    CHECK_TRUE(std::fabs(k0) <= kmax * (1.0 + 1e-12));
    CHECK_TRUE(std::fabs(k1) <= kmax * (1.0 + 1e-12));
    CHECK_TRUE(std::fabs(sg.sigma_per_m2) <= smax * (1.0 + 1e-12));
    if (sg.type == zp::SegmentType::Line) {
      DOUBLES_EQUAL(0.0, sg.kappa_start_per_m, 0.0);
    }
    // Integral of |kappa| (kappa is linear along the segment).
    if (k0 * k1 >= 0.0) {
      fig.turning += 0.5 * (std::fabs(k0) + std::fabs(k1)) * sg.length_m;
    } else {
      fig.turning += 0.5 * (k0 * k0 + k1 * k1) / std::fabs(k1 - k0) * sg.length_m;
    }
    k_prev = k1;
    fig.length += sg.length_m;
    s = ztrack_test::rk4_segment(s, sg.length_m, ztrack_test::model_sigma(sg), rk4_step_m);
    end = zp::end_pose(sg);
  }
  DOUBLES_EQUAL(0.0, k_prev, 1e-12);  // zero curvature at the goal
  DOUBLES_EQUAL(fig.length, path.length_m(), 1e-9);
  fig.closed_err = std::fmax(std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m),
                             std::fabs(ztrack_test::angle_diff(end.psi_rad, goal.psi_rad)));
  const double rx = static_cast<double>(s.x - goal.x_m), ry = static_cast<double>(s.y - goal.y_m);
  fig.rk4_err = std::fmax(std::hypot(rx, ry), std::fabs(ztrack_test::angle_diff(s.psi, goal.psi_rad)));
  CHECK_TRUE(std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m) <= kTolPos);
  CHECK_TRUE(std::fabs(ztrack_test::angle_diff(end.psi_rad, goal.psi_rad)) <= kTolAng);
  CHECK_TRUE(std::hypot(rx, ry) <= kTolPos);
  CHECK_TRUE(std::fabs(ztrack_test::angle_diff(s.psi, goal.psi_rad)) <= kTolAng);
  return fig;
}

/// The same query expressed in a rotated and shifted world frame.
Pose2<double> transform(const Pose2<double>& p, double tx, double ty, double rot) {
  const double c = std::cos(rot), s = std::sin(rot);
  return Pose2<double>{tx + c * p.x_m - s * p.y_m, ty + s * p.x_m + c * p.y_m, p.psi_rad + rot};
}

Pose2<double> mirror(const Pose2<double>& p) { return Pose2<double>{p.x_m, -p.y_m, -p.psi_rad}; }

/// Checks a query, its mirror image (same length), the reverse query, and a moved copy (same length).
PathFigures check_all_ways(const zp::CcPlanner<double>& pl, const Pose2<double>& a, const Pose2<double>& b) {
  zp::CcPath<double, 16> p;
  const PathFigures f = check_plan(pl, a, b, p);
  const PathFigures fm = check_plan(pl, mirror(a), mirror(b), p);
  DOUBLES_EQUAL(f.length, fm.length, 1e-9);
  (void)check_plan(pl, b, a, p);
  const PathFigures ft = check_plan(pl, transform(a, 120.0, -75.0, 2.1), transform(b, 120.0, -75.0, 2.1), p);
  DOUBLES_EQUAL(f.length, ft.length, 1e-9);
  return f;
}

zp::CcPlanner<double> make_planner(double k, double s) {
  zp::CcPlanner<double> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{k, s}) == Status::Ok);
  return pl;
}

}  // namespace

TEST_GROUP(CcDubins){};

TEST(CcDubins, StartEqualsGoalGivesEmptyPath) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  zp::CcPath<double, 16> p;
  const Pose2<double> a{3.0, -4.0, 1.0};
  const PathFigures f = check_plan(pl, a, a, p);
  CHECK_EQUAL(0u, p.size());
  DOUBLES_EQUAL(0.0, f.length, 0.0);
  // Same pose with the heading given as +2 pi.
  (void)check_plan(pl, a, Pose2<double>{3.0, -4.0, 1.0 + 2.0 * M_PI}, p);
  CHECK_EQUAL(0u, p.size());
}

TEST(CcDubins, GoalStraightAheadIsOneLine) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  zp::CcPath<double, 16> p;
  for (double d : {1e-6, 0.5, 3.0, 7.9, 20.0, 500.0}) {
    const PathFigures f = check_plan(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{d, 0.0, 0.0}, p);
    CHECK_EQUAL(1u, p.size());
    CHECK_TRUE(p[0].type == zp::SegmentType::Line);
    DOUBLES_EQUAL(d, f.length, 1e-12);
    (void)check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{d, 0.0, 0.0});
  }
}

TEST(CcDubins, GoalVeryCloseBesideOrAngled) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  const double r = pl.circle().r_m;
  // 1e-6 m beside, 1e-6 m ahead with a 1e-6 rad heading change, 1e-6 m behind: valid paths
  // (CC paths cannot shift sideways by 1e-6 m without turning, so these contain turns).
  const Pose2<double> goals[4] = {{0.0, 1e-6, 0.0}, {1e-6, 0.0, 1e-6}, {-1e-6, 0.0, 0.0}, {1e-6, 1e-6, 0.0}};
  for (const Pose2<double>& g : goals) {
    const PathFigures f = check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, g);
    CHECK_TRUE(f.length < 4.0 * M_PI * r);
  }
}

TEST(CcDubins, GoalBehind) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  (void)check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{-10.0, 0.0, 0.0});
  (void)check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{-10.0, 0.0, M_PI});
  (void)check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{-30.0, 2.0, 0.5});
}

TEST(CcDubins, UTurnsHaveNoExtraLoop) {
  // U-turn to a parallel lane at lateral distance W, both sides: total turning must be exactly pi
  // (no 2 pi loop) for every W at or above the single-turn width 2 r cos(mu).
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  const double r = pl.circle().r_m;
  const double mu = pl.circle().mu_rad;
  const double widths[6] = {2.0 * r * std::cos(mu), 2.0 * r, 2.0 * r * (std::cos(mu) + std::sin(mu)), 3.0 * r, 4.0 * r, 10.0 * r};
  for (double w : widths) {
    for (double side : {1.0, -1.0}) {
      const PathFigures f = check_all_ways(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{0.0, side * w, M_PI});
      DOUBLES_EQUAL(M_PI, f.turning, 1e-9);
      CHECK_TRUE(f.length < 2.0 * M_PI * r + w);
    }
  }
  // The single-turn U-turn: 2 kappa/sigma + (pi - kappa^2/sigma)/kappa = 8 + 5 (pi - 0.8).
  zp::CcPath<double, 16> p;
  const PathFigures f1 = check_plan(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{0.0, 2.0 * r * std::cos(mu), M_PI}, p);
  DOUBLES_EQUAL(8.0 + 5.0 * (M_PI - 0.8), f1.length, 1e-9);
  CHECK_EQUAL(3u, p.size());
  // The lane of width 2 r: pi r + 10.4 m (measured 27.686 m), far below a 2 pi r loop.
  const PathFigures f2 = check_plan(pl, Pose2<double>{0.0, 0.0, 0.0}, Pose2<double>{0.0, 2.0 * r, M_PI}, p);
  DOUBLES_EQUAL(27.686455, f2.length, 1e-5);
}

TEST(CcDubins, TurnThenStraightHasNoSpuriousLoop) {
  // Goals reached exactly by one CC turn plus a line (or a line plus a turn): a zero deflection
  // computed as 2 pi - roundoff must not turn into a loop.
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  for (double delta : {0.3, M_PI / 2.0, 2.0, M_PI}) {
    for (zp::TurnDir dir : {zp::TurnDir::Left, zp::TurnDir::Right}) {
      zp::CcTurn<double> t;
      CHECK_TRUE(zp::cc_turn(pl.circle(), delta, t) == Status::Ok);
      zp::CcPath<double, 4> tp;
      Pose2<double> e;
      CHECK_TRUE(zp::append_cc_turn(t, dir, Pose2<double>{}, tp, e) == Status::Ok);
      const Pose2<double> g1{e.x_m + 10.0 * std::cos(e.psi_rad), e.y_m + 10.0 * std::sin(e.psi_rad), e.psi_rad};
      const PathFigures f1 = check_all_ways(pl, Pose2<double>{}, g1);
      DOUBLES_EQUAL(t.length_m + 10.0, f1.length, 1e-9);
      tp.clear();
      CHECK_TRUE(zp::append_cc_turn(t, dir, Pose2<double>{10.0, 0.0, 0.0}, tp, e) == Status::Ok);
      const PathFigures f2 = check_all_ways(pl, Pose2<double>{}, e);
      DOUBLES_EQUAL(t.length_m + 10.0, f2.length, 1e-9);
      // The same far from the origin, where the roundoff of the geometry is larger.
      zp::CcPath<double, 16> p;
      const PathFigures f3 = check_plan(pl, transform(Pose2<double>{}, 1.0e4, -3.0e4, 0.7), transform(g1, 1.0e4, -3.0e4, 0.7), p);
      DOUBLES_EQUAL(t.length_m + 10.0, f3.length, 1e-9);
    }
  }
}

TEST(CcDubins, RandomQueriesSeveralLimits) {
  const double lim[3][2] = {{0.2, 0.05}, {1.0, 1.0}, {0.1, 0.02}};
  std::uint64_t state = 0x2545F4914F6CDD1DULL;
  auto uniform = [&state](double lo, double hi) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  double worst_rk4 = 0.0, worst_closed = 0.0;
  for (const auto& l : lim) {
    const zp::CcPlanner<double> pl = make_planner(l[0], l[1]);
    const double span = 6.0 * pl.circle().r_m;
    zp::CcPath<double, 16> p;
    for (int i = 0; i < 60; ++i) {
      const Pose2<double> a{uniform(-span, span), uniform(-span, span), uniform(-M_PI, M_PI)};
      const Pose2<double> b{uniform(-span, span), uniform(-span, span), uniform(-M_PI, M_PI)};
      if (!ztrack_test::keep_sample(i)) continue;
      const PathFigures f = check_plan(pl, a, b, p);
      worst_rk4 = std::fmax(worst_rk4, f.rk4_err);
      worst_closed = std::fmax(worst_closed, f.closed_err);
      // Never shorter than the straight-line distance.
      CHECK_TRUE(f.length >= std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) - 1e-9);
    }
  }
  CHECK_TRUE(worst_rk4 < 1e-10);
  CHECK_TRUE(worst_closed < 1e-12);
}

TEST(CcDubins, FarFromOrigin) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  zp::CcPath<double, 16> p;
  (void)check_plan(pl, Pose2<double>{1.0e4, -2.0e4, 1.0}, Pose2<double>{1.0e4 + 40.0, -2.0e4 + 15.0, -2.0}, p);
  CHECK_TRUE(p.size() > 0u);
}

TEST(CcDubins, PaperWaypoints) {
  // [0,0,0] -> [30,5,5pi/4] -> [50,0,pi/4] with kappa_max = 0.2, sigma_max = 0.05.
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  const Pose2<double> wps[3] = {{0.0, 0.0, 0.0}, {30.0, 5.0, 5.0 * M_PI / 4.0}, {50.0, 0.0, M_PI / 4.0}};
  zp::CcPath<double, 32> path;
  CHECK_TRUE(pl.plan_waypoints(wps, 3, path) == Status::Ok);
  CHECK_TRUE(path.size() >= 2u);
  // Walk the path with RK4 and the closed form; every waypoint must be a joint of the path with
  // its heading and zero curvature, in order.
  ztrack_test::State s{0.0L, 0.0L, 0.0L, 0.0L};
  std::size_t next_wp = 1;
  double k_prev = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const zp::Segment<double>& sg = path[i];
    DOUBLES_EQUAL(k_prev, zp::kappa_at(sg, 0.0), 1e-12);
    CHECK_TRUE(std::fabs(sg.sigma_per_m2) <= 0.05 * (1.0 + 1e-12));
    CHECK_TRUE(std::fabs(zp::kappa_at(sg, 0.0)) <= 0.2 * (1.0 + 1e-12));
    if (i > 0) {
      const Pose2<double> pe = zp::end_pose(path[i - 1]);
      DOUBLES_EQUAL(pe.x_m, sg.start.x_m, 1e-9);
      DOUBLES_EQUAL(pe.y_m, sg.start.y_m, 1e-9);
      DOUBLES_EQUAL(pe.psi_rad, sg.start.psi_rad, 1e-9);
    }
    s = ztrack_test::rk4_segment(s, sg.length_m, ztrack_test::model_sigma(sg), 0.005L);
    k_prev = zp::kappa_at(sg, sg.length_m);
    const Pose2<double> e = zp::end_pose(sg);
    if (next_wp < 3 && std::hypot(e.x_m - wps[next_wp].x_m, e.y_m - wps[next_wp].y_m) < 1e-6) {
      CHECK_TRUE(std::hypot(e.x_m - wps[next_wp].x_m, e.y_m - wps[next_wp].y_m) <= 1e-9);
      CHECK_TRUE(std::fabs(ztrack_test::angle_diff(e.psi_rad, wps[next_wp].psi_rad)) <= 1e-9);
      CHECK_TRUE(std::hypot(static_cast<double>(s.x) - wps[next_wp].x_m, static_cast<double>(s.y) - wps[next_wp].y_m) <= 1e-9);
      CHECK_TRUE(std::fabs(ztrack_test::angle_diff(s.psi, wps[next_wp].psi_rad)) <= 1e-9);
      DOUBLES_EQUAL(0.0, k_prev, 1e-12);
      ++next_wp;
    }
  }
  CHECK_EQUAL(3u, next_wp);
  // Measured: leg 1 LSR 45.8605 m, leg 2 LSL 32.6709 m.
  DOUBLES_EQUAL(45.860519 + 32.670854, path.length_m(), 1e-5);
}

TEST(CcDubins, ManyLegsKeepHeadingsContinuous) {
  // Ten waypoints circling twice counter-clockwise: headings unwrap past 4 pi; every leg joint is
  // continuous (position, heading, zero curvature) to 1e-9 and the RK4 of the whole path passes
  // every waypoint.
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  Pose2<double> wps[10];
  for (int i = 0; i < 10; ++i) {
    const double a = 2.0 * M_PI * i / 5.0;
    wps[i] = Pose2<double>{40.0 * std::cos(a), 40.0 * std::sin(a), a + M_PI / 2.0};
  }
  zp::CcPath<double, 128> path;
  CHECK_TRUE(pl.plan_waypoints(wps, 10, path) == Status::Ok);
  ztrack_test::State s{wps[0].x_m, wps[0].y_m, wps[0].psi_rad, 0.0L};
  std::size_t next_wp = 1;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const zp::Segment<double>& sg = path[i];
    if (i > 0) {
      const Pose2<double> pe = zp::end_pose(path[i - 1]);
      DOUBLES_EQUAL(pe.x_m, sg.start.x_m, 1e-9);
      DOUBLES_EQUAL(pe.y_m, sg.start.y_m, 1e-9);
      DOUBLES_EQUAL(pe.psi_rad, sg.start.psi_rad, 1e-9);  // unwrapped, no 2 pi jumps
      DOUBLES_EQUAL(zp::kappa_at(path[i - 1], path[i - 1].length_m), zp::kappa_at(sg, 0.0), 1e-12);
    }
    s = ztrack_test::rk4_segment(s, sg.length_m, ztrack_test::model_sigma(sg), 0.005L);
    const Pose2<double> e = zp::end_pose(sg);
    if (next_wp < 10 && std::hypot(e.x_m - wps[next_wp].x_m, e.y_m - wps[next_wp].y_m) < 1e-6) {
      CHECK_TRUE(std::hypot(static_cast<double>(s.x) - wps[next_wp].x_m, static_cast<double>(s.y) - wps[next_wp].y_m) <= 1e-9);
      CHECK_TRUE(std::fabs(ztrack_test::angle_diff(s.psi, wps[next_wp].psi_rad)) <= 1e-9);
      ++next_wp;
    }
  }
  CHECK_EQUAL(10u, next_wp);
  // Two counter-clockwise laps, each leg turning +72 degrees net: the final unwrapped heading is
  // the last waypoint's (already unwrapped) heading, 9 * 72 degrees after the first.
  const Pose2<double> last = zp::end_pose(path[path.size() - 1]);
  DOUBLES_EQUAL(wps[9].psi_rad, last.psi_rad, 1e-9);
}

TEST(CcDubins, ExtremeInputs) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  zp::CcPath<double, 16> p;
  // Coordinates whose rounding exceeds r/1000: refused, not a wrong path.
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{1e300, 0.0, 0.0}, p) == Status::InvalidArgument);
  CHECK_TRUE(pl.plan(Pose2<double>{-1e300, 0.0, 0.0}, Pose2<double>{1e300, 0.0, 0.0}, p) == Status::InvalidArgument);
  CHECK_EQUAL(0u, p.size());
  // Huge unwrapped headings are accepted; their own rounding (1e-10 rad at 1e6 rad) bounds the error.
  CHECK_TRUE(pl.plan(Pose2<double>{0.0, 0.0, 1e6}, Pose2<double>{10.0, 10.0, -1e6}, p) == Status::Ok);
  const Pose2<double> e = zp::end_pose(p[p.size() - 1]);
  CHECK_TRUE(std::hypot(e.x_m - 10.0, e.y_m - 10.0) < 1e-8);
  // A 100 km query (closed form only: 2e7 RK4 steps would accumulate their own rounding).
  p.clear();
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{1e5, 3e4, 1.0}, p) == Status::Ok);
  const Pose2<double> e100 = zp::end_pose(p[p.size() - 1]);
  CHECK_TRUE(std::hypot(e100.x_m - 1e5, e100.y_m - 3e4) <= 1e-9);
  // Very loose (r = 1 km, an 8.3 km path) and very tight limits (2 m path).
  const zp::CcPlanner<double> loose = make_planner(1e-3, 1e-6);
  (void)check_plan(loose, Pose2<double>{}, Pose2<double>{10.0, 10.0, 1.0}, p, 0.05L);
  const zp::CcPlanner<double> sharp = make_planner(5.0, 1e4);
  (void)check_plan(sharp, Pose2<double>{}, Pose2<double>{1.0, 1.0, -2.0}, p, 0.0005L);
}

TEST(CcDubins, ApiErrors) {
  zp::CcPlanner<double> pl;
  zp::CcPath<double, 16> p;
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{10.0, 0.0, 0.0}, p) == Status::NotReady);
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{0.0, 0.05}) == Status::InvalidArgument);
  CHECK_FALSE(pl.ready());
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{0.2, std::nan("")}) == Status::InvalidArgument);
  CHECK_TRUE(pl.configure(zp::CcLimits<double>{0.2, 0.05}) == Status::Ok);
  CHECK_TRUE(pl.ready());
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{std::nan(""), 0.0, 0.0}, p) == Status::InvalidArgument);
  CHECK_TRUE(pl.plan(Pose2<double>{0.0, 0.0, HUGE_VAL}, Pose2<double>{}, p) == Status::InvalidArgument);
  CHECK_EQUAL(0u, p.size());
  // Capacity: a path that needs 6 segments into room for 4 (one already used) -> unchanged.
  zp::CcPath<double, 4> small;
  zp::Segment<double> seg;
  seg.length_m = 1.0;
  (void)small.push(seg);
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{30.0, 5.0, 5.0 * M_PI / 4.0}, small) == Status::CapacityExceeded);
  CHECK_EQUAL(1u, small.size());
  // plan() appends.
  zp::CcPath<double, 16> two;
  CHECK_TRUE(pl.plan(Pose2<double>{}, Pose2<double>{10.0, 0.0, 0.0}, two) == Status::Ok);
  CHECK_TRUE(pl.plan(Pose2<double>{10.0, 0.0, 0.0}, Pose2<double>{20.0, 0.0, 0.0}, two) == Status::Ok);
  CHECK_EQUAL(2u, two.size());
  // plan_waypoints: n < 2, null, and it clears the output first.
  const Pose2<double> wps[2] = {{0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}};
  CHECK_TRUE(pl.plan_waypoints(wps, 1, two) == Status::InvalidArgument);
  CHECK_EQUAL(0u, two.size());
  CHECK_TRUE(pl.plan_waypoints(static_cast<const Pose2<double>*>(nullptr), 3, two) == Status::InvalidArgument);
  CHECK_TRUE(pl.plan_waypoints(wps, 2, two) == Status::Ok);
  CHECK_EQUAL(1u, two.size());
  zp::CcPath<double, 5> tiny;
  const Pose2<double> wps3[3] = {{0.0, 0.0, 0.0}, {30.0, 5.0, 5.0 * M_PI / 4.0}, {50.0, 0.0, M_PI / 4.0}};
  CHECK_TRUE(pl.plan_waypoints(wps3, 3, tiny) == Status::CapacityExceeded);
  CHECK_EQUAL(0u, tiny.size());
}

TEST(CcDubins, SolveReportsFamily) {
  const zp::CcPlanner<double> pl = make_planner(0.2, 0.05);
  zp::CcDubinsSolution<double> sol;
  CHECK_TRUE(pl.solve(Pose2<double>{}, Pose2<double>{30.0, 5.0, 5.0 * M_PI / 4.0}, sol) == Status::Ok);
  STRCMP_EQUAL("LSR", zp::to_string(sol.family));
  CHECK_TRUE(pl.solve(Pose2<double>{}, Pose2<double>{30.0, 0.0, 0.0}, sol) == Status::Ok);
  STRCMP_EQUAL("S", zp::to_string(sol.family));
  DOUBLES_EQUAL(30.0, sol.length_m, 1e-12);
}

TEST(CcDubins, MirrorOfEveryWordSwapsLeftAndRight) {
  using F = zp::CcDubinsFamily;
  const F all[] = {F::S, F::L, F::R, F::LSL, F::RSR, F::LSR, F::RSL, F::LRL, F::RLR, F::LLL, F::RRR};
  for (F f : all) {
    CHECK_TRUE(zp::mirror(zp::mirror(f)) == f);
    const char* name = zp::to_string(f);
    const char* image = zp::to_string(zp::mirror(f));
    CHECK_EQUAL(std::strlen(name), std::strlen(image));
    for (std::size_t i = 0; name[i] != '\0'; ++i) {
      const char expect = name[i] == 'L' ? 'R' : (name[i] == 'R' ? 'L' : name[i]);
      CHECK_EQUAL(expect, image[i]);
    }
  }
  CHECK_TRUE(zp::mirror(zp::TurnDir::Left) == zp::TurnDir::Right);
  CHECK_TRUE(zp::mirror(zp::TurnDir::Right) == zp::TurnDir::Left);
}

// The right-handed words are the left-handed construction on the reflected query, so a query
// reflected about the start's x-axis gets the mirrored word with the same deflections, line
// and length (to the rounding of the goal heading's wrap to [-pi, pi), which is not exactly
// odd: fmod(psi + pi, 2 pi) - pi). On a query that is its own mirror image (goal on the x-axis,
// same heading) both handednesses tie exactly and the left-handed word, tried first, is chosen.
TEST(CcDubins, ReflectedQueryGivesTheMirroredWord) {
  const double lim[3][2] = {{0.2, 0.05}, {1.0, 1.0}, {0.1, 0.02}};
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  auto uniform = [&state](double lo, double hi) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  int right_handed = 0;
  for (const auto& l : lim) {
    const zp::CcPlanner<double> pl = make_planner(l[0], l[1]);
    const double span = 5.0 * pl.circle().r_m;
    for (int i = 0; i < 400; ++i) {
      const Pose2<double> goal{uniform(-span, span), uniform(-span, span), uniform(-3.0, 3.0)};
      zp::CcDubinsSolution<double> s, sm;
      CHECK_TRUE(pl.solve(Pose2<double>{}, goal, s) == Status::Ok);
      CHECK_TRUE(pl.solve(Pose2<double>{}, mirror(goal), sm) == Status::Ok);
      CHECK_TRUE(sm.family == zp::mirror(s.family));
      CHECK_EQUAL(s.turns, sm.turns);
      for (int k = 0; k < s.turns; ++k) {
        CHECK_TRUE(sm.dir[k] == zp::mirror(s.dir[k]));
        DOUBLES_EQUAL(s.delta_rad[k], sm.delta_rad[k], 1e-13);
      }
      DOUBLES_EQUAL(s.line_m, sm.line_m, 1e-12);
      DOUBLES_EQUAL(s.length_m, sm.length_m, 1e-12);
      if (s.family == zp::CcDubinsFamily::RSR || s.family == zp::CcDubinsFamily::RSL ||
          s.family == zp::CcDubinsFamily::RLR || s.family == zp::CcDubinsFamily::RRR) {
        ++right_handed;
      }
    }
    // goal straight behind: its own mirror image, LRL and RLR equally long -> LRL
    const double r = pl.circle().r_m;
    for (double behind : {0.2 * r, 0.25 * r, 0.3 * r}) {
      zp::CcDubinsSolution<double> s;
      CHECK_TRUE(pl.solve(Pose2<double>{}, Pose2<double>{-behind, 0.0, 0.0}, s) == Status::Ok);
      const bool left_handed = s.family == zp::CcDubinsFamily::LRL || s.family == zp::CcDubinsFamily::LSL ||
                               s.family == zp::CcDubinsFamily::LLL || s.family == zp::CcDubinsFamily::LSR;
      CHECK_TEXT(left_handed, zp::to_string(s.family));
    }
  }
  CHECK_TRUE(right_handed > 100);  // both handednesses were exercised
}

TEST(CcDubins, FloatInstantiation) {
  zp::CcPlanner<float> pl;
  CHECK_TRUE(pl.configure(zp::CcLimits<float>{0.2f, 0.05f}) == Status::Ok);
  zp::CcPath<float, 16> p;
  const Pose2<float> goal{30.0f, 5.0f, 3.9269908f};
  CHECK_TRUE(pl.plan(Pose2<float>{}, goal, p) == Status::Ok);
  const Pose2<float> e = zp::end_pose(p[p.size() - 1]);
  DOUBLES_EQUAL(30.0, static_cast<double>(e.x_m), 1e-3);
  DOUBLES_EQUAL(5.0, static_cast<double>(e.y_m), 1e-3);
  DOUBLES_EQUAL(0.0, ztrack_test::angle_diff(static_cast<long double>(e.psi_rad), 3.9269908L), 1e-4);
  DOUBLES_EQUAL(45.860519, static_cast<double>(p.length_m()), 1e-3);
}
