// CC-Reeds-Shepp planner (cc_reeds_shepp.hpp) against steering_functions' CC00-Reeds-Shepp
// answers (data/cc00_reeds_shepp_oracle.tsv, 500 queries) and on seeded random queries.
// Every path is integrated independently here with exactly the equations of segment.hpp,
//     dx/du = d cos psi, dy/du = d sin psi, psi(u) = psi0 + d (kappa_start u + sigma u^2 / 2),
// by long-double Gauss-Legendre quadrature (tests/planner/quadrature.hpp) from the query's start,
// using only each segment's type, direction, length, kappa_start and sigma (not its stored start
// pose nor the planner's closed forms), then checked: goal within 1e-9 m / 1e-9 rad, every stored
// segment start on the integrated path, |kappa| <= kappa_max, |sigma| <= sigma_max, curvature
// continuous at every joint (cusps included: the steering stands still while the vehicle stops) and
// 0 at start and goal, length <= CC-Dubins and <= the oracle's length + 1e-6 m on every query.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pose_helpers.hpp"
#include "quadrature.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/planner/segment_eval.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "test_scale.hpp"
#include "CppUTest/TestHarness.h"

using ztrack::Pose2;
using ztrack::Status;
using ztrack::planner::CcLimits;
using ztrack::planner::CcPath;
using ztrack::planner::CcPlanner;
using ztrack::planner::CcRsPlanner;
using ztrack::planner::CcRsSolution;
using ztrack::planner::Segment;
using ztrack::planner::SegmentType;

namespace {

constexpr std::size_t kCap = 32;
constexpr double kPosTol_m = 1e-9;
constexpr double kHeadTol_rad = 1e-9;
constexpr double kKappaTol = 1e-12;

struct Integrated {
  long double x, y, psi;
};

/// End of one segment from p by quadrature of the model of segment.hpp (test-side, long double).
Integrated integrate_segment(const Segment<double>& s, const Integrated& p) {
  const long double k0 = s.type == SegmentType::Line ? 0.0L : s.kappa_start_per_m;
  const long double sg = s.type == SegmentType::Clothoid ? s.sigma_per_m2 : 0.0L;
  const long double d = s.direction;
  const long double len = s.length_m;
  auto psi = [&](long double u) { return p.psi + d * (k0 * u + 0.5L * sg * u * u); };
  const long double turn = std::fabs(k0) * len + 0.5L * std::fabs(sg) * len * len;
  const int panels = 1 + static_cast<int>(turn / 0.25L) + static_cast<int>(len / 8.0L);
  Integrated e;
  e.x = p.x + d * ztrack_test::integrate([&](long double u) { return std::cos(psi(u)); }, 0.0L, len, panels);
  e.y = p.y + d * ztrack_test::integrate([&](long double u) { return std::sin(psi(u)); }, 0.0L, len, panels);
  e.psi = psi(len);
  return e;
}

double angle_err(long double a, long double b) {
  return std::fabs(std::remainder(static_cast<double>(a - b), 2.0 * M_PI));
}

struct Stats {
  int queries = 0;
  int failures = 0;         // plan() not Ok
  int violations = 0;       // any property broken
  int longer_than_dubins = 0;
  double max_goal_pos_m = 0, max_goal_head_rad = 0;
  double max_joint_pos_m = 0;
  double max_kappa_ratio = 0, max_sigma_ratio = 0;
  double max_kappa_jump = 0;
  double max_cusp_kappa = 0;
  double max_len_over_dubins = 0;  // max (L_rs - L_dubins)
  double min_ratio_dubins = 1e300;
  int with_cusps = 0;
  int max_segments = 0;
};

int cusp_count(const CcPath<double, kCap>& p) {
  int n = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].direction != p[i - 1].direction) ++n;
  }
  return n;
}

double kappa_end(const Segment<double>& s) {
  if (s.type == SegmentType::Line) return 0.0;
  if (s.type == SegmentType::Arc) return s.kappa_start_per_m;
  return s.kappa_start_per_m + s.sigma_per_m2 * s.length_m;
}

double kappa_begin(const Segment<double>& s) { return s.type == SegmentType::Line ? 0.0 : s.kappa_start_per_m; }

/// Checks every property of one planned path; true if all hold.
bool check_path(const CcPath<double, kCap>& path, const Pose2<double>& a, const Pose2<double>& b,
                const CcLimits<double>& lim, Stats& st) {
  bool ok = true;
  st.max_segments = std::max(st.max_segments, int(path.size()));
  Integrated p{a.x_m, a.y_m, a.psi_rad};
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Segment<double>& s = path[i];
    if (!(s.length_m > 0.0) || !std::isfinite(s.length_m)) ok = false;
    if (s.direction != 1 && s.direction != -1) ok = false;
    const double jp = std::hypot(double(s.start.x_m - p.x), double(s.start.y_m - p.y));
    st.max_joint_pos_m = std::max(st.max_joint_pos_m, jp);
    if (jp > kPosTol_m || angle_err(s.start.psi_rad, p.psi) > kHeadTol_rad) ok = false;
    const double k0 = kappa_begin(s), k1 = kappa_end(s);
    const double kr = std::max(std::fabs(k0), std::fabs(k1)) / lim.kappa_max_per_m;
    const double sr = (s.type == SegmentType::Clothoid ? std::fabs(s.sigma_per_m2) : 0.0) / lim.sigma_max_per_m2;
    st.max_kappa_ratio = std::max(st.max_kappa_ratio, kr);
    st.max_sigma_ratio = std::max(st.max_sigma_ratio, sr);
    if (kr > 1.0 + 1e-12 || sr > 1.0 + 1e-12) ok = false;
    if (i == 0 && std::fabs(k0) > kKappaTol) ok = false;
    if (i + 1 == path.size() && std::fabs(k1) > kKappaTol) ok = false;
    if (i + 1 < path.size()) {
      const double jump = std::fabs(kappa_begin(path[i + 1]) - k1);
      st.max_kappa_jump = std::max(st.max_kappa_jump, jump);
      if (jump > kKappaTol) ok = false;
      // At a cusp the steering stands still: the jump check above holds there too; |kappa| at
      // the cusp may be up to kappa_max (irregular turns stop at full lock).
      if (path[i + 1].direction != s.direction) st.max_cusp_kappa = std::max(st.max_cusp_kappa, std::fabs(k1));
    }
    p = integrate_segment(s, p);
  }
  const double ep = std::hypot(double(p.x - b.x_m), double(p.y - b.y_m));
  const double eh = angle_err(p.psi, b.psi_rad);
  st.max_goal_pos_m = std::max(st.max_goal_pos_m, ep);
  st.max_goal_head_rad = std::max(st.max_goal_head_rad, eh);
  if (ep > kPosTol_m || eh > kHeadTol_rad) ok = false;
  if (cusp_count(path) > 0) ++st.with_cusps;
  return ok;
}

/// Plans one query with both planners and checks it; returns the CC-RS length (or -1).
double run_query(const CcRsPlanner<double>& rs, const CcPlanner<double>& dub, const CcLimits<double>& lim,
                 const Pose2<double>& a, const Pose2<double>& b, Stats& st, CcPath<double, kCap>& path) {
  ++st.queries;
  path.clear();
  if (rs.plan(a, b, path) != Status::Ok) {
    ++st.failures;
    return -1.0;
  }
  if (!check_path(path, a, b, lim, st)) ++st.violations;
  CcPath<double, kCap> dp;
  if (dub.plan(a, b, dp) == Status::Ok) {
    const double over = path.length_m() - dp.length_m();
    st.max_len_over_dubins = std::max(st.max_len_over_dubins, over);
    if (dp.length_m() > 0) st.min_ratio_dubins = std::min(st.min_ratio_dubins, path.length_m() / dp.length_m());
    if (over > 1e-9) ++st.longer_than_dubins;
  }
  return path.length_m();
}

void print_stats(const char* name, const Stats& st) {
  std::printf(
      "\n[planner_rs] %s: %d queries, %d failures, %d violations, %d longer than CC-Dubins "
      "(max excess %.3g m, min ratio to CC-Dubins %.4f), %d with cusps; goal error max %.3g m / %.3g rad, "
      "joint %.3g m; max |kappa|/kappa_max %.12f, |sigma|/sigma_max %.12f, kappa jump %.3g, "
      "|kappa| at cusps %.3g, max segments %d\n",
      name, st.queries, st.failures, st.violations, st.longer_than_dubins, st.max_len_over_dubins,
      st.min_ratio_dubins, st.with_cusps, st.max_goal_pos_m, st.max_goal_head_rad, st.max_joint_pos_m,
      st.max_kappa_ratio, st.max_sigma_ratio, st.max_kappa_jump, st.max_cusp_kappa, st.max_segments);
}

struct OracleRow {
  Pose2<double> a, b;
  double kappa, sigma, length;
  int cusps;
  bool steers_at_cusp;  // its path has a cusp with kappa != 0 (an "irregular" turn reversing inside)
};

std::vector<OracleRow> load_oracle() {
  std::vector<OracleRow> rows;
  std::ifstream in(ZTRACK_RS_ORACLE_TSV);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string f[13];
    for (int i = 0; i < 13 && std::getline(ls, f[i], '\t'); ++i) {
    }
    OracleRow r;
    r.a = Pose2<double>{std::stod(f[0]), std::stod(f[1]), std::stod(f[2])};
    r.b = Pose2<double>{std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
    r.kappa = std::stod(f[6]);
    r.sigma = std::stod(f[7]);
    r.length = std::stod(f[8]);
    r.cusps = std::stoi(f[9]);
    // Controls delta_s:kappa:sigma;... : curvature at the end of a control is kappa + sigma |delta_s|.
    r.steers_at_cusp = false;
    std::istringstream cs(f[10]);
    std::string ctl;
    double prev_ds = 0.0, prev_k1 = 0.0;
    while (std::getline(cs, ctl, ';')) {
      double ds = 0, k = 0, sg = 0;
      if (std::sscanf(ctl.c_str(), "%lf:%lf:%lf", &ds, &k, &sg) != 3) continue;
      if (prev_ds * ds < 0.0 && std::fabs(prev_k1) > 1e-9) r.steers_at_cusp = true;
      prev_ds = ds;
      prev_k1 = k + sg * std::fabs(ds);
    }
    rows.push_back(r);
  }
  return rows;
}

void random_queries(double kappa, double sigma, std::uint64_t seed, int n) {
  const CcLimits<double> lim{kappa, sigma};
  CcRsPlanner<double> rs;
  CcPlanner<double> dub;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  CHECK_TRUE(dub.configure(lim) == Status::Ok);
  ztrack_test::RandomPoses poses(seed, 4.0 / kappa);
  Stats st;
  CcPath<double, kCap> path;
  for (int i = 0; i < n; ++i) {
    const Pose2<double> a = poses.next();
    const Pose2<double> b = poses.next();
    (void)run_query(rs, dub, lim, a, b, st, path);
  }
  char name[96];
  std::snprintf(name, sizeof name, "random, kappa_max %g, sigma_max %g", kappa, sigma);
  print_stats(name, st);
  LONGS_EQUAL(0, st.failures);
  LONGS_EQUAL(0, st.violations);
  LONGS_EQUAL(0, st.longer_than_dubins);
}

}  // namespace

TEST_GROUP(CcReedsShepp){};

TEST(CcReedsShepp, OracleQueries) {
  const std::vector<OracleRow> rows = load_oracle();
  LONGS_EQUAL(500, int(rows.size()));
  Stats st;
  int shorter = 0, equal = 0, longer = 0, cusps_same = 0, steering_oracles = 0, steering_ours = 0;
  int steering_longer = 0;
  double worst_ratio = 0.0, best_ratio = 1e300, max_excess = -1e300;
  CcPath<double, kCap> path;
  for (const OracleRow& r : rows) {
    const CcLimits<double> lim{r.kappa, r.sigma};
    CcRsPlanner<double> rs;
    CcPlanner<double> dub;
    CHECK_TRUE(rs.configure(lim) == Status::Ok);
    CHECK_TRUE(dub.configure(lim) == Status::Ok);
    const double len = run_query(rs, dub, lim, r.a, r.b, st, path);
    if (len < 0) continue;
    const double diff = len - r.length;
    if (diff < -1e-6) ++shorter;
    else if (diff <= 1e-6) ++equal;
    else {
      ++longer;
      if (r.steers_at_cusp) ++steering_longer;
      std::printf("\n[planner_rs] longer than the oracle by %.6g m: goal (%.17g, %.17g, %.17g), limits %g %g\n",
                  diff, r.b.x_m, r.b.y_m, r.b.psi_rad, r.kappa, r.sigma);
    }
    if (r.steers_at_cusp) ++steering_oracles;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      if (path[i + 1].direction != path[i].direction && std::fabs(kappa_end(path[i])) > 1e-9) {
        ++steering_ours;
        break;
      }
    }
    max_excess = std::max(max_excess, diff);
    worst_ratio = std::max(worst_ratio, len / r.length);
    best_ratio = std::min(best_ratio, len / r.length);
    if (cusp_count(path) == r.cusps) ++cusps_same;
  }
  print_stats("oracle (steering_functions CC00-Reeds-Shepp, 500 queries)", st);
  std::printf(
      "[planner_rs] vs oracle: %d shorter, %d equal (1e-6), %d longer; length ratio worst %.9f best %.6f, "
      "max excess %.3g m; cusp count equal on %d / %d; paths stopping with kappa != 0 at a cusp: %d oracle "
      "(%d of them longer here), %d here\n",
      shorter, equal, longer, worst_ratio, best_ratio, max_excess, cusps_same, int(rows.size()), steering_oracles,
      steering_longer, steering_ours);
  LONGS_EQUAL(0, st.failures);
  LONGS_EQUAL(0, st.violations);
  LONGS_EQUAL(0, st.longer_than_dubins);
  // Never longer than the oracle (irregular turns stop at full lock as the oracle's do).
  LONGS_EQUAL(0, longer);
  CHECK_TRUE(steering_ours > 0);
}

TEST(CcReedsShepp, RandomQueriesKappa02Sigma005) { random_queries(0.2, 0.05, 12, ztrack_test::scaled_count(10000)); }

TEST(CcReedsShepp, RandomQueriesKappa1Sigma1) { random_queries(1.0, 1.0, 34, ztrack_test::scaled_count(10000)); }

// Degenerate geometry: goals on a grid of half turning radii around a start away from the
// origin, headings in multiples of pi/4, each also offset by 1e-12 ... 1e-4 (aligned, coincident
// and tangent circles, the cases a tolerance-based implementation snaps and misses).
void grid_queries(double kappa, double sigma) {
  const CcLimits<double> lim{kappa, sigma};
  CcRsPlanner<double> rs;
  CcPlanner<double> dub;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  CHECK_TRUE(dub.configure(lim) == Status::Ok);
  Stats st;
  CcPath<double, kCap> path;
  const Pose2<double> a{100.0, -50.0, 0.3};
  const double offs[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-4};
  long index = 0;
  for (int ix = -8; ix <= 8; ++ix) {
    for (int iy = -8; iy <= 8; ++iy) {
      for (int ih = 0; ih < 8; ++ih) {
        for (double o : offs) {
          if (!ztrack_test::keep_sample(index++)) continue;
          const double gx = ix * 0.5 / kappa, gy = iy * 0.5 / kappa + o, gh = ih * M_PI / 4.0 + o;
          const Pose2<double> b{a.x_m + std::cos(a.psi_rad) * gx - std::sin(a.psi_rad) * gy,
                                a.y_m + std::sin(a.psi_rad) * gx + std::cos(a.psi_rad) * gy, a.psi_rad + gh};
          (void)run_query(rs, dub, lim, a, b, st, path);
        }
      }
    }
  }
  char name[96];
  std::snprintf(name, sizeof name, "degenerate grid, kappa_max %g, sigma_max %g", kappa, sigma);
  print_stats(name, st);
  LONGS_EQUAL(0, st.failures);
  LONGS_EQUAL(0, st.violations);
  LONGS_EQUAL(0, st.longer_than_dubins);
}

TEST(CcReedsShepp, DegenerateGridKappa02Sigma005) { grid_queries(0.2, 0.05); }

// delta_min = kappa^2 / sigma = 25 rad: no elementary turn bound, loops in CC turns.
TEST(CcReedsShepp, DegenerateGridKappa05Sigma001) { grid_queries(0.5, 0.01); }

TEST(CcReedsShepp, FloatQueries) {
  const CcLimits<float> lim{0.2f, 0.05f};
  CcRsPlanner<float> rs;
  CcPlanner<float> dub;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  CHECK_TRUE(dub.configure(lim) == Status::Ok);
  ztrack_test::RandomPoses poses(56, 20.0);
  int failures = 0, bad = 0, longer = 0;
  double worst_pos = 0, worst_head = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose2<float> a = poses.next<float>();
    const Pose2<float> b = poses.next<float>();
    CcPath<float, kCap> p;
    if (rs.plan(a, b, p) != Status::Ok) {
      ++failures;
      continue;
    }
    const Pose2<float> e = ztrack::planner::end_pose(p[p.size() - 1]);
    const double ep = std::hypot(double(e.x_m - b.x_m), double(e.y_m - b.y_m));
    const double eh = angle_err(e.psi_rad, b.psi_rad);
    worst_pos = std::max(worst_pos, ep);
    worst_head = std::max(worst_head, eh);
    if (ep > 1e-3 || eh > 1e-4) ++bad;
    // Curvature continuous at every joint, cusps included; zero at start and goal.
    auto k_begin = [](const ztrack::planner::Segment<float>& g) {
      return g.type == SegmentType::Line ? 0.0f : g.kappa_start_per_m;
    };
    auto k_end = [](const ztrack::planner::Segment<float>& g) {
      if (g.type == SegmentType::Line) return 0.0f;
      return g.kappa_start_per_m + (g.type == SegmentType::Clothoid ? g.sigma_per_m2 * g.length_m : 0.0f);
    };
    if (p.size() > 0 && (std::fabs(k_begin(p[0])) > 1e-5f || std::fabs(k_end(p[p.size() - 1])) > 1e-5f)) ++bad;
    for (std::size_t j = 0; j + 1 < p.size(); ++j) {
      if (std::fabs(k_end(p[j]) - k_begin(p[j + 1])) > 1e-5f) ++bad;
    }
    CcPath<float, kCap> dp;
    if (dub.plan(a, b, dp) == Status::Ok && p.length_m() > dp.length_m() * (1.0f + 1e-5f)) ++longer;
  }
  std::printf("\n[planner_rs] float: 2000 queries, %d failures, %d bad, %d longer than CC-Dubins, "
              "goal error max %.3g m / %.3g rad\n", failures, bad, longer, worst_pos, worst_head);
  LONGS_EQUAL(0, failures);
  LONGS_EQUAL(0, bad);
  LONGS_EQUAL(0, longer);
}

TEST(CcReedsShepp, ReverseIsUsed) {
  const CcLimits<double> lim{0.2, 0.05};
  CcRsPlanner<double> rs;
  CcPlanner<double> dub;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  CHECK_TRUE(dub.configure(lim) == Status::Ok);
  Stats st;
  CcPath<double, kCap> path;
  // Straight back: one reverse line of 5 m.
  CHECK_TRUE(run_query(rs, dub, lim, {0, 0, 0}, {-5, 0, 0}, st, path) > 0);
  LONGS_EQUAL(1, int(path.size()));
  LONGS_EQUAL(-1, int(path[0].direction));
  DOUBLES_EQUAL(5.0, path.length_m(), 1e-12);
  // Sideways shift by 2 m (parallel parking): much shorter than CC-Dubins, with cusps.
  CcPath<double, kCap> dp;
  CHECK_TRUE(dub.plan({0, 0, 0}, {0, 2, 0}, dp) == Status::Ok);
  CHECK_TRUE(run_query(rs, dub, lim, {0, 0, 0}, {0, 2, 0}, st, path) > 0);
  CHECK_TRUE(cusp_count(path) >= 1);
  CHECK_TRUE(path.length_m() < 0.5 * dp.length_m());
  // Start equals goal: empty path.
  path.clear();
  CHECK_TRUE(rs.plan({1, 2, 3}, {1, 2, 3}, path) == Status::Ok);
  LONGS_EQUAL(0, int(path.size()));
  LONGS_EQUAL(0, st.violations);
  CcRsSolution<double> sol;
  CHECK_TRUE(rs.solve({0, 0, 0}, {0, 2, 0}, sol) == Status::Ok);
  CHECK_TRUE(sol.cusps >= 1);
  DOUBLES_EQUAL(path.length_m(), 0.0, 0.0);
}

TEST(CcReedsShepp, TimeReversalGivesTheSameLength) {
  // The reverse of a path from b to a drives from a to b: the shortest lengths agree.
  const CcLimits<double> lim{0.2, 0.05};
  CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  ztrack_test::RandomPoses poses(78, 20.0);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Pose2<double> a = poses.next();
    const Pose2<double> b = poses.next();
    CcPath<double, kCap> ab, ba;
    CHECK_TRUE(rs.plan(a, b, ab) == Status::Ok);
    CHECK_TRUE(rs.plan(b, a, ba) == Status::Ok);
    worst = std::max(worst, std::fabs(ab.length_m() - ba.length_m()));
  }
  std::printf("\n[planner_rs] time reversal: max |L(a,b) - L(b,a)| = %.3g m over 2000 pairs\n", worst);
  CHECK_TRUE(worst < 1e-9);
}

TEST(CcReedsShepp, WaypointsChainLegsWithCusps) {
  // A three-point turn then a reverse into a bay: every waypoint passed with its heading and zero
  // curvature, legs chained (each starts where the previous one ended, heading unwrapped).
  const CcLimits<double> lim{0.2, 0.05};
  CcRsPlanner<double> rs;
  CHECK_TRUE(rs.configure(lim) == Status::Ok);
  const Pose2<double> wp[4] = {{0, 0, 0}, {0, 8, M_PI}, {-12, 6, M_PI}, {-18, 12, -M_PI / 2}};
  CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan_waypoints(wp, 4, path) == Status::Ok);
  Stats st;
  // The whole route as one path: the independent integration must pass through every waypoint.
  Integrated p{wp[0].x_m, wp[0].y_m, wp[0].psi_rad};
  int reached = 1;
  for (std::size_t i = 0; i < path.size(); ++i) {
    p = integrate_segment(path[i], p);
    const Pose2<double>& w = wp[reached];
    if (reached < 4 && std::hypot(double(p.x - w.x_m), double(p.y - w.y_m)) < kPosTol_m &&
        angle_err(p.psi, w.psi_rad) < kHeadTol_rad) {
      CHECK_TRUE(std::fabs(kappa_end(path[i])) <= kKappaTol);
      ++reached;
    }
  }
  LONGS_EQUAL(4, reached);
  CHECK_TRUE(check_path(path, wp[0], wp[3], lim, st));
  CHECK_TRUE(cusp_count(path) >= 2);
  CHECK_TRUE(rs.plan_waypoints(wp, 1, path) == Status::InvalidArgument);
  LONGS_EQUAL(0, int(path.size()));
  CcPath<double, 4> small;
  CHECK_TRUE(rs.plan_waypoints(wp, 4, small) == Status::CapacityExceeded);
  LONGS_EQUAL(0, int(small.size()));
}

TEST(CcReedsShepp, ErrorsAreReported) {
  CcRsPlanner<double> rs;
  CcPath<double, kCap> path;
  CHECK_TRUE(rs.plan({0, 0, 0}, {5, 5, 1}, path) == Status::NotReady);
  CHECK_TRUE(rs.configure({0.0, 0.05}) == Status::InvalidArgument);
  CHECK_FALSE(rs.ready());
  CHECK_TRUE(rs.configure({0.2, 0.05}) == Status::Ok);
  CHECK_TRUE(rs.plan({0, 0, 0}, {std::nan(""), 5, 1}, path) == Status::InvalidArgument);
  CHECK_TRUE(rs.plan({0, 0, 0}, {1e30, 5, 1}, path) == Status::InvalidArgument);
  CcPath<double, 2> tiny;
  CHECK_TRUE(rs.plan({0, 0, 0}, {0, 2, 0}, tiny) == Status::CapacityExceeded);
  LONGS_EQUAL(0, int(tiny.size()));
}
