// Closed-loop figures of the reverse manoeuvres (issue 12, docs/reverse-and-cusps.md) on the
// shipped scenarios, paper vehicle at 100 Hz, no noise or lag, starting on the path at rest:
// parallel parking into a gap 1.5 vehicle lengths long, a three-point turn in a street 2.5
// turning radii wide, reversing into a bay. Targets: the final pose within 2 cm and 1 deg, the
// largest position error while moving at most 1 cm, the stop at every cusp within the stop
// tolerance of the speed profile (1 cm along and across, 0.5 deg); the planner really produces
// cusps; the vehicle reverses where the reference does and never moves against its gear.
// Also the scenario field trajectory.planner (exact words, default cc_dubins), the per-leg
// planner (the optional 4th element of a waypoint) and their errors.
#include <cmath>
#include <string>

#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new
#include "shipped_scenario.hpp"  // after CppUTest: it checks with CHECK_TRUE_TEXT

using namespace ztrack;
using namespace ztrack::sim;

namespace {

constexpr double kDeg = M_PI / 180.0;

Scenario load(const char* name) { return ztrack_test::shipped_scenario(name); }

/// Runs the scenario and checks the issue's figures; returns the summary.
Summary check_manoeuvre(const char* name, std::int64_t min_cusps, bool use_float = false) {
  Scenario s = load(name);
  s.scalar = use_float ? ControllerScalar::Float : ControllerScalar::Double;
  CHECK_EQUAL(int(config::RoutePlanner::CcReedsShepp), int(s.planner));
  RunResult r;
  std::string err;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  const Summary& m = r.summary;
  std::printf("\n[cusp run] %s: %lld cusps, L %.2f m, T %.2f s; max error moving %.2e m; final along %.2e "
              "lateral %.2e m heading %.2e deg; cusp stops along %.2e lateral %.2e m heading %.2e deg\n",
              name, static_cast<long long>(m.cusps), m.path_length_m, m.trajectory_duration_s, m.max_error_moving_m,
              m.stop_error_along_m, m.stop_error_lateral_m, m.stop_error_heading_rad / kDeg, m.cusp_stop_max_along_m,
              m.cusp_stop_max_lateral_m, m.cusp_stop_max_heading_rad / kDeg);
  CHECK(m.cusps >= min_cusps);
  CHECK_EQUAL(static_cast<std::size_t>(m.cusps), m.cusp_poses.size());
  STRCMP_EQUAL("cc_reeds_shepp", m.planner.c_str());
  CHECK(m.goal_reached);
  CHECK(m.max_error_moving_m <= 0.01);
  CHECK(std::fabs(m.stop_error_along_m) <= 0.02);
  CHECK(std::fabs(m.stop_error_lateral_m) <= 0.02);
  CHECK(std::fabs(m.stop_error_heading_rad) <= 1.0 * kDeg);
  CHECK(m.cusp_stop_max_along_m <= 0.01);
  CHECK(m.cusp_stop_max_lateral_m <= 0.01);
  CHECK(m.cusp_stop_max_heading_rad <= 0.5 * kDeg);
  // The vehicle drives both ways, and changes its direction of motion at every cusp only.
  int sign = 0;
  std::int64_t reversals = 0;
  bool reversed = false;
  for (const LogRow& w : r.rows) {
    const int sg = w.v_m_s > 1e-6 ? 1 : (w.v_m_s < -1e-6 ? -1 : 0);
    if (sg == 0) continue;
    if (sign != 0 && sg != sign) ++reversals;
    sign = sg;
    reversed = reversed || sg < 0;
    CHECK(std::isfinite(w.steer_rate_rad_s) && std::isfinite(w.accel_m_s2));
  }
  CHECK(reversed);
  CHECK_EQUAL(m.cusps, reversals);
  return m;
}

std::string with_planner(const char* planner_field, const char* wp_extra, bool profile) {
  std::string t = std::string(R"({"name": "m", "duration_s": 12,
    "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2, "max_accel_m_s2": 4},
    "trajectory": {)") + planner_field + R"("waypoints": [[0,0,0)" + wp_extra + R"(],[-6,0,0]],
      "speed_m_s": 1.5, "kappa_max_per_m": 0.25, "sigma_max_per_m2": 0.5)";
  if (profile) {
    t += R"(, "profile": {"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 1, "decel_max_m_s2": 1,
      "jerk_max_m_s3": 1, "lat_accel_max_m_s2": 1.5})";
  }
  t += R"(},
    "controller": {"type": "zero_error_eps", "eps_m": 1, "rate_hz": 100},
    "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0}})";
  return t;
}

}  // namespace

TEST_GROUP(CuspRuns){};

TEST(CuspRuns, ParallelParking) { check_manoeuvre("parallel_parking", 2); }

TEST(CuspRuns, ThreePointTurn) { check_manoeuvre("three_point_turn", 2); }

TEST(CuspRuns, ReverseIntoBay) { check_manoeuvre("reverse_into_bay", 1); }

TEST(CuspRuns, ParallelParkingFloat) { check_manoeuvre("parallel_parking", 2, true); }

TEST(CuspRuns, PlannerFieldExactWordsDefaultAndErrors) {
  Scenario s;
  std::string err;
  // Default: CC-Dubins (a goal straight behind is a forward loop, never reversing).
  CHECK_TRUE_TEXT(parse_scenario(with_planner("", "", true), s, err), err.c_str());
  CHECK_EQUAL(int(config::RoutePlanner::CcDubins), int(s.planner));
  CHECK_TRUE(s.leg_planners.empty());
  RunResult fwd;
  CHECK_TRUE_TEXT(run_scenario(s, fwd, err), err.c_str());
  LONGS_EQUAL(0, fwd.summary.cusps);
  STRCMP_EQUAL("cc_dubins", fwd.summary.planner.c_str());
  // CC-Reeds-Shepp: the goal 6 m behind is reached backwards.
  CHECK_TRUE_TEXT(parse_scenario(with_planner(R"("planner": "cc_reeds_shepp", )", "", true), s, err), err.c_str());
  CHECK_EQUAL(int(config::RoutePlanner::CcReedsShepp), int(s.planner));
  RunResult rev;
  CHECK_TRUE_TEXT(run_scenario(s, rev, err), err.c_str());
  CHECK(rev.summary.path_length_m < fwd.summary.path_length_m);
  CHECK(rev.rows[300].v_m_s < 0.0);
  CHECK(rev.summary.goal_reached);
  CHECK(std::fabs(rev.summary.stop_error_along_m) < 0.02);
  // Per leg: the 4th element of a waypoint names the planner of the leg to the next one.
  CHECK_TRUE_TEXT(parse_scenario(with_planner("", R"(, "cc_reeds_shepp")", true), s, err), err.c_str());
  CHECK_EQUAL(int(config::RoutePlanner::CcDubins), int(s.planner));
  LONGS_EQUAL(1, s.leg_planners.size());
  CHECK_EQUAL(int(config::RoutePlanner::CcReedsShepp), int(s.leg_planners[0]));
  RunResult leg;
  CHECK_TRUE_TEXT(run_scenario(s, leg, err), err.c_str());
  DOUBLES_EQUAL(rev.summary.path_length_m, leg.summary.path_length_m, 1e-12);
  STRCMP_EQUAL("per_leg", leg.summary.planner.c_str());
  // Errors name the field.
  CHECK_FALSE(parse_scenario(with_planner(R"("planner": "reeds_shepp", )", "", true), s, err));
  STRCMP_CONTAINS("scenario: trajectory.planner must be \"cc_dubins\" or \"cc_reeds_shepp\" (got \"reeds_shepp\")",
                  err.c_str());
  CHECK_FALSE(parse_scenario(with_planner(R"("planner": "CC_REEDS_SHEPP", )", "", true), s, err));
  STRCMP_CONTAINS("trajectory.planner must be", err.c_str());
  CHECK_FALSE(parse_scenario(with_planner(R"("planner": 1, )", "", true), s, err));
  STRCMP_CONTAINS("trajectory.planner", err.c_str());
  CHECK_FALSE(parse_scenario(with_planner(R"("planner": "cc_reeds_shepp", )", "", false), s, err));
  STRCMP_CONTAINS("trajectory.planner \"cc_reeds_shepp\" needs trajectory.profile", err.c_str());
  CHECK_FALSE(parse_scenario(with_planner("", R"(, "dubins")", true), s, err));
  STRCMP_CONTAINS("trajectory.waypoints[0][3] must be \"cc_dubins\" or \"cc_reeds_shepp\"", err.c_str());
}
