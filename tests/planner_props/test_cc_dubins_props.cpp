// Property tests of the CC-Dubins planner over 10,000 seeded random queries per
// limit pair: goal reached (checked by an independent RK4 integration of
// eq:extended_dubins and by the closed-form end poses), curvature continuity at
// joints, |kappa| <= kappa_max, |sigma| <= sigma_max, length >= the G1 Dubins length,
// and convergence to the Dubins length as sigma_max grows.
#include <cmath>
#include <cstdio>

#include "dubins_g1.hpp"
#include "extended_dubins_rk4.hpp"
#include "pose_helpers.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/segment_eval.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "test_scale.hpp"
#include "CppUTest/TestHarness.h"

using ztrack::Pose2;
using ztrack::Status;
using ztrack::planner::CcLimits;
using ztrack::planner::CcPath;
using ztrack::planner::CcPlanner;
using ztrack::planner::Segment;
using ztrack::planner::SegmentType;

namespace {

constexpr std::size_t kCap = 32;
constexpr double kPosTol_m = 1e-9;
constexpr double kHeadTol_rad = 1e-9;
constexpr double kKappaJointTol = 1e-12;

struct PropStats {
  int queries = 0;
  int plan_failures = 0;
  int violations = 0;
  double max_rk4_pos_err_m = 0;
  double max_rk4_head_err_rad = 0;
  double max_cf_pos_err_m = 0;
  double max_cf_head_err_rad = 0;
  double max_kappa_jump = 0;
  double max_kappa_ratio = 0;  // max |kappa| / kappa_max
  double max_sigma_ratio = 0;  // max |sigma| / sigma_max
  double min_len_ratio = 1e300;  // CC length / Dubins length
  double max_len_ratio = 0;
  double sum_len_ratio = 0;
  int len_ratio_count = 0;
  int max_segments = 0;
};

/// Checks one planned path against every property; counts violations into st.
void check_path(const CcPath<double, kCap>& path, const Pose2<double>& a, const Pose2<double>& b,
                const CcLimits<double>& lim, PropStats& st) {
  const std::size_t n = path.size();
  st.max_segments = std::max(st.max_segments, int(n));
  bool bad = false;
  if (n == 0) {
    // only a coincident start and goal may give an empty path
    if (std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > kPosTol_m || ztrack_test::heading_diff_rad(a.psi_rad, b.psi_rad) > kHeadTol_rad)
      bad = true;
    if (bad) ++st.violations;
    return;
  }
  // starts at the start pose with zero curvature, ends with zero curvature
  if (std::hypot(path[0].start.x_m - a.x_m, path[0].start.y_m - a.y_m) > kPosTol_m ||
      ztrack_test::heading_diff_rad(path[0].start.psi_rad, a.psi_rad) > kHeadTol_rad)
    bad = true;
  if (std::fabs(path[0].kappa_start_per_m) > kKappaJointTol) bad = true;
  double kappa_ratio = 0.0;  // this path's max |kappa| / kappa_max and |sigma| / sigma_max
  double sigma_ratio = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Segment<double>& s = path[i];
    if (!(s.length_m >= 0.0) || !std::isfinite(s.length_m)) bad = true;
    if (s.type == SegmentType::Line && (s.kappa_start_per_m != 0.0 || s.sigma_per_m2 != 0.0)) bad = true;
    if (s.type == SegmentType::Arc && s.sigma_per_m2 != 0.0) bad = true;
    if (s.type == SegmentType::Clothoid && s.sigma_per_m2 == 0.0) bad = true;
    const double k0 = s.kappa_start_per_m;
    const double k1 = s.kappa_start_per_m + s.sigma_per_m2 * s.length_m;
    kappa_ratio = std::max(kappa_ratio, std::max(std::fabs(k0), std::fabs(k1)) / lim.kappa_max_per_m);
    sigma_ratio = std::max(sigma_ratio, std::fabs(s.sigma_per_m2) / lim.sigma_max_per_m2);
    // a single segment never loops (a full circle is never part of a shortest path)
    const double turn = std::fabs(k0 * s.length_m + 0.5 * s.sigma_per_m2 * s.length_m * s.length_m);
    if (turn >= 2.0 * M_PI) bad = true;

    // independent RK4 integration of the extended Dubins model over the segment
    const int steps = ztrack_test::rk4_steps(s.length_m, k0, s.sigma_per_m2, 200);
    const ztrack_test::DubinsState q = ztrack_test::rk4_segment(s.start, k0, s.sigma_per_m2, s.length_m, steps);
    const Pose2<double> cf = ztrack::planner::end_pose(s);
    Pose2<double> next;
    double next_kappa = 0.0;
    if (i + 1 < n) {
      next = path[i + 1].start;
      next_kappa = path[i + 1].kappa_start_per_m;
    } else {
      next = b;
      next_kappa = 0.0;
    }
    const double rk_pos = std::hypot(q.x - next.x_m, q.y - next.y_m);
    const double rk_head = ztrack_test::heading_diff_rad(q.psi, next.psi_rad);
    const double cf_pos = std::hypot(cf.x_m - next.x_m, cf.y_m - next.y_m);
    const double cf_head = ztrack_test::heading_diff_rad(cf.psi_rad, next.psi_rad);
    const double kjump = std::fabs(k1 - next_kappa);
    st.max_rk4_pos_err_m = std::max(st.max_rk4_pos_err_m, rk_pos);
    st.max_rk4_head_err_rad = std::max(st.max_rk4_head_err_rad, rk_head);
    st.max_cf_pos_err_m = std::max(st.max_cf_pos_err_m, cf_pos);
    st.max_cf_head_err_rad = std::max(st.max_cf_head_err_rad, cf_head);
    st.max_kappa_jump = std::max(st.max_kappa_jump, kjump);
    if (rk_pos > kPosTol_m || rk_head > kHeadTol_rad || cf_pos > kPosTol_m || cf_head > kHeadTol_rad) bad = true;
    if (kjump > kKappaJointTol) bad = true;
  }
  st.max_kappa_ratio = std::max(st.max_kappa_ratio, kappa_ratio);
  st.max_sigma_ratio = std::max(st.max_sigma_ratio, sigma_ratio);
  if (kappa_ratio > 1.0 + 1e-12 || sigma_ratio > 1.0 + 1e-12) bad = true;
  // never shorter than the G1 Dubins path with the same curvature bound
  const double dub = ztrack_test::dubins_g1_length(a, b, lim.kappa_max_per_m);
  const double len = path.length_m();
  if (!(len >= dub - 1e-9)) bad = true;
  if (dub > 1e-6) {
    const double r = len / dub;
    st.min_len_ratio = std::min(st.min_len_ratio, r);
    st.max_len_ratio = std::max(st.max_len_ratio, r);
    st.sum_len_ratio += r;
    ++st.len_ratio_count;
  }
  if (bad) ++st.violations;
}

PropStats run_random_queries(double kappa_max, double sigma_max, int count, std::uint64_t seed) {
  CcPlanner<double> planner;
  const CcLimits<double> lim{kappa_max, sigma_max};
  CHECK_EQUAL(int(Status::Ok), int(planner.configure(lim)));
  ztrack_test::RandomPoses poses(seed, 4.0 / kappa_max);  // +-4 turning radii
  PropStats st;
  CcPath<double, kCap> path;
  for (int k = 0; k < count; ++k) {
    const Pose2<double> a = poses.next();
    const Pose2<double> b = poses.next();
    path.clear();
    ++st.queries;
    if (planner.plan(a, b, path) != Status::Ok) {
      ++st.plan_failures;
      continue;
    }
    check_path(path, a, b, lim, st);
  }
  return st;
}

void report(const char* name, const PropStats& st) {
  std::printf(
      "\n[planner_props] %s: %d queries, %d plan failures, %d violating paths, <= %d segments\n"
      "  RK4 end error max %.3g m / %.3g rad; closed-form end error max %.3g m / %.3g rad\n"
      "  max kappa jump %.3g 1/m; max |kappa|/kappa_max %.15g; max |sigma|/sigma_max %.15g\n"
      "  CC/Dubins length ratio min %.6f mean %.6f max %.6f\n",
      name, st.queries, st.plan_failures, st.violations, st.max_segments, st.max_rk4_pos_err_m,
      st.max_rk4_head_err_rad, st.max_cf_pos_err_m, st.max_cf_head_err_rad, st.max_kappa_jump, st.max_kappa_ratio,
      st.max_sigma_ratio, st.min_len_ratio, st.sum_len_ratio / std::max(1, st.len_ratio_count), st.max_len_ratio);
}

void check_stats(const PropStats& st) {
  CHECK_EQUAL(0, st.plan_failures);
  CHECK_EQUAL(0, st.violations);
  DOUBLES_EQUAL(0.0, st.max_rk4_pos_err_m, kPosTol_m);
  DOUBLES_EQUAL(0.0, st.max_rk4_head_err_rad, kHeadTol_rad);
  DOUBLES_EQUAL(0.0, st.max_cf_pos_err_m, kPosTol_m);
  DOUBLES_EQUAL(0.0, st.max_cf_head_err_rad, kHeadTol_rad);
  DOUBLES_EQUAL(0.0, st.max_kappa_jump, kKappaJointTol);
  CHECK(st.max_kappa_ratio <= 1.0 + 1e-12);
  CHECK(st.max_sigma_ratio <= 1.0 + 1e-12);
  CHECK(st.min_len_ratio >= 1.0 - 1e-12);
}

}  // namespace

TEST_GROUP(CcDubinsProps){};

TEST(CcDubinsProps, RandomQueriesKappa02Sigma005) {
  const PropStats st = run_random_queries(0.2, 0.05, ztrack_test::scaled_count(10000), 0x5eed0001u);
  report("kappa_max 0.2, sigma_max 0.05", st);
  check_stats(st);
}

TEST(CcDubinsProps, RandomQueriesKappa1Sigma1) {
  const PropStats st = run_random_queries(1.0, 1.0, ztrack_test::scaled_count(10000), 0x5eed0002u);
  report("kappa_max 1, sigma_max 1", st);
  check_stats(st);
}

// As sigma_max grows the clothoids shrink (length kappa/sigma) and the CC circles tend
// to the Dubins circles, so the CC-Dubins length tends to the G1 Dubins length.
TEST(CcDubinsProps, LengthConvergesToDubinsAsSigmaGrows) {
  const double kappa = 0.2;
  const double factors[4] = {1.0, 10.0, 100.0, 1000.0};
  double mean_ratio[4] = {0, 0, 0, 0};
  double max_ratio[4] = {0, 0, 0, 0};
  for (int f = 0; f < 4; ++f) {
    const PropStats st = run_random_queries(kappa, factors[f] * kappa * kappa, ztrack_test::scaled_count(1000), 0x5eed0003u);
    char name[64];
    std::snprintf(name, sizeof name, "kappa_max 0.2, sigma_max %g kappa^2", factors[f]);
    report(name, st);
    check_stats(st);
    mean_ratio[f] = st.sum_len_ratio / std::max(1, st.len_ratio_count);
    max_ratio[f] = st.max_len_ratio;
  }
  for (int f = 1; f < 4; ++f) CHECK(mean_ratio[f] < mean_ratio[f - 1]);
  CHECK(mean_ratio[3] < 1.001);
  CHECK(max_ratio[3] < 1.01);
}

// Fraichard & Scheuer: U-turns must not grow extra loops; very close start and goal
// must not fail.
TEST(CcDubinsProps, UTurnsHaveNoExtraLoop) {
  CcPlanner<double> planner;
  const CcLimits<double> lim{0.2, 0.05};
  CHECK_EQUAL(int(Status::Ok), int(planner.configure(lim)));
  PropStats st;
  for (double lateral : {2.0, 5.0, 10.0, 11.0, 20.0, -10.0, -11.0}) {
    const Pose2<double> a{0, 0, 0};
    const Pose2<double> b{0, lateral, M_PI};
    CcPath<double, kCap> path;
    CHECK_EQUAL(int(Status::Ok), int(planner.plan(a, b, path)));
    check_path(path, a, b, lim, st);
    double total_turn = 0;
    for (const auto& s : path) {
      total_turn += std::fabs(s.kappa_start_per_m * s.length_m + 0.5 * s.sigma_per_m2 * s.length_m * s.length_m);
    }
    CHECK(total_turn < 2.0 * M_PI + M_PI / 2);  // a loop would add 2 pi on top of the pi needed
    CHECK(path.length_m() < 2.0 * ztrack_test::dubins_g1_length(a, b, lim.kappa_max_per_m));
  }
  CHECK_EQUAL(0, st.violations);
}

TEST(CcDubinsProps, CloseStartAndGoal) {
  CcPlanner<double> planner;
  const CcLimits<double> lim{1.0, 1.0};
  CHECK_EQUAL(int(Status::Ok), int(planner.configure(lim)));
  PropStats st;
  const Pose2<double> a{1.0, -2.0, 0.7};
  for (double d : {0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.1}) {
    for (double dpsi : {0.0, 1e-9, 1e-3, -0.5, 3.0}) {
      const Pose2<double> b{a.x_m + d * std::cos(0.3), a.y_m + d * std::sin(0.3), a.psi_rad + dpsi};
      CcPath<double, kCap> path;
      CHECK_EQUAL(int(Status::Ok), int(planner.plan(a, b, path)));
      check_path(path, a, b, lim, st);
    }
  }
  CHECK_EQUAL(0, st.violations);
}

// The float instantiation: 2,000 random queries planned in float, replayed in double by the
// RK4 integrator from the float segments' own start poses; the goal and every joint are met
// to float precision (tolerance 2e-4 m / 2e-5 rad over a 40 m box; measured 2.2e-5 m /
// 1.2e-6 rad), sharpness and curvature limits hold to float rounding.
TEST(CcDubinsProps, RandomQueriesFloat) {
  CcPlanner<float> planner;
  CHECK_EQUAL(int(Status::Ok), int(planner.configure({0.2f, 0.05f})));
  ztrack_test::RandomPoses poses(0x5eed0004u, 20.0);
  int failures = 0, violations = 0;
  double max_pos = 0, max_head = 0, max_kappa = 0, max_sigma = 0;
  CcPath<float, kCap> path;
  for (int k = 0; k < 2000; ++k) {
    const Pose2<float> a = poses.next<float>();
    const Pose2<float> b = poses.next<float>();
    path.clear();
    if (planner.plan(a, b, path) != Status::Ok) {
      ++failures;
      continue;
    }
    for (std::size_t i = 0; i < path.size(); ++i) {
      const Segment<float>& s = path[i];
      const Pose2<double> s0{double(s.start.x_m), double(s.start.y_m), double(s.start.psi_rad)};
      const double k0 = double(s.kappa_start_per_m), sg = double(s.sigma_per_m2), len = double(s.length_m);
      const ztrack_test::DubinsState q =
          ztrack_test::rk4_segment(s0, k0, sg, len, ztrack_test::rk4_steps(len, k0, sg, 200));
      const Pose2<float>& nf = (i + 1 < path.size()) ? path[i + 1].start : b;
      max_pos = std::max(max_pos, std::hypot(q.x - double(nf.x_m), q.y - double(nf.y_m)));
      max_head = std::max(max_head, ztrack_test::heading_diff_rad(q.psi, double(nf.psi_rad)));
      max_kappa = std::max(max_kappa, std::max(std::fabs(k0), std::fabs(k0 + sg * len)));
      max_sigma = std::max(max_sigma, std::fabs(sg));
    }
    if (max_pos > 2e-4 || max_head > 2e-5) ++violations;
  }
  std::printf("\n[planner_props] float: 2000 queries, %d failures, max joint/goal error %.3g m / %.3g rad, "
              "max |kappa| %.9g, max |sigma| %.9g\n",
              failures, max_pos, max_head, max_kappa, max_sigma);
  CHECK_EQUAL(0, failures);
  CHECK_EQUAL(0, violations);
  DOUBLES_EQUAL(0.0, max_pos, 2e-4);
  DOUBLES_EQUAL(0.0, max_head, 2e-5);
  CHECK(max_kappa <= 0.2 * (1.0 + 1e-6));
  CHECK(max_sigma <= 0.05 * (1.0 + 1e-6));
}
