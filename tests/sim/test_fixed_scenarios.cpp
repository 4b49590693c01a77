// The fixed-point application (controller.scalar / --scalar "fixed": TrackingController<Fixed>
// over the path converted segment by segment, the speed profile built in Fixed) against the
// double plant through the simulator's run_scenario, at 100 Hz, next to the double and float
// applications on the same scenario (issue 14): the paper scenario and the four profile
// scenarios. Pinned for each: every fixed step as Ok as double's, steady-state error (the
// largest error in the last 5 s of the run) <= 1 mm, the settle time (< 1 cm) within 5 % of
// double's; on the profile scenarios also the goal reached and the stop pose within 1 mm and
// 1e-4 rad of double's (the quantised path and the fixed profile move the goal by far less:
// Fixed's resolution is 2.3e-10, the path's segments are rounded once each, docs/fixed-point.md).
// The figures (double / float / fixed) are printed for docs/fixed-point.md.
#include <cmath>
#include <cstdio>
#include <string>

#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new
#include "shipped_scenario.hpp"  // after CppUTest: it checks with CHECK_TRUE_TEXT

using namespace ztrack;
using namespace ztrack::sim;

namespace {


Scenario load(const char* name) { return ztrack_test::shipped_scenario(name); }

Summary run_in(Scenario s, ControllerScalar k) {
  s.scalar = k;
  RunResult r;
  std::string err;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  for (const LogRow& w : r.rows) {
    CHECK_TEXT(std::isfinite(w.x_m) && std::isfinite(w.steer_rate_rad_s) && std::isfinite(w.accel_m_s2),
               to_string(k));
  }
  return r.summary;
}

void print_row(const char* name, const char* scalar, const Summary& m) {
  std::printf("\n[fixed scenarios] %-22s %-6s steady (max last 5 s) %.3e m, final %.3e m, max on path %.3e m, "
              "settle %s s, not ok %lld",
              name, scalar, m.max_error_last_5s_m, m.final_error_m, m.max_error_on_path_m,
              m.settle_time_s ? std::to_string(*m.settle_time_s).c_str() : "never",
              static_cast<long long>(m.steps_not_ok));
  if (m.profiled) {
    std::printf(", stop along %.3e lateral %.3e m heading %.3e rad, goal %s", m.stop_error_along_m,
                m.stop_error_lateral_m, m.stop_error_heading_rad, m.goal_reached ? "reached" : "NOT reached");
  }
}

/// Runs `name` in double, float and fixed and checks the fixed run against the double one.
void check_fixed_against_double(const char* name) {
  const Scenario s = load(name);
  DOUBLES_EQUAL(100.0, s.rate_hz, 1e-9);
  const Summary d = run_in(s, ControllerScalar::Double);
  const Summary f32 = run_in(s, ControllerScalar::Float);
  const Summary q = run_in(s, ControllerScalar::Fixed);
  print_row(name, "double", d);
  print_row(name, "float", f32);
  print_row(name, "fixed", q);
  CHECK(q.scalar == "fixed");
  LONGS_EQUAL(d.steps, q.steps);
  // The steps that are not Ok are those at rest on the reference (start, goal): the one whose
  // speed is on the threshold may fall either side between scalars and targets (double gives 35
  // on x86-64 and 36 on aarch64 on paper_profile_offpath), so the counts agree within one.
  CHECK_TEXT(d.steps_not_ok - q.steps_not_ok <= 1 && q.steps_not_ok - d.steps_not_ok <= 1, name);
  // The acceptance figures.
  CHECK_TEXT(q.max_error_last_5s_m <= 1e-3, name);
  CHECK_TEXT(d.settle_time_s.has_value() && q.settle_time_s.has_value(), name);
  CHECK_TEXT(std::fabs(*q.settle_time_s - *d.settle_time_s) <= 0.05 * *d.settle_time_s, name);
  if (!s.has_profile) return;
  CHECK_TEXT(q.profiled && q.goal_reached, name);
  CHECK_TEXT(q.stopped_at_s.has_value(), name);
  DOUBLES_EQUAL(d.stop_error_along_m, q.stop_error_along_m, 1e-3);
  DOUBLES_EQUAL(d.stop_error_lateral_m, q.stop_error_lateral_m, 1e-3);
  DOUBLES_EQUAL(d.stop_error_heading_rad, q.stop_error_heading_rad, 1e-4);
  DOUBLES_EQUAL(d.trajectory_duration_s, q.trajectory_duration_s, 1e-3);
}

}  // namespace

TEST_GROUP(FixedScenarios){};

TEST(FixedScenarios, Paper) { check_fixed_against_double("paper"); }
TEST(FixedScenarios, PaperProfile) { check_fixed_against_double("paper_profile"); }
TEST(FixedScenarios, LateralProfile) { check_fixed_against_double("lateral_profile"); }
TEST(FixedScenarios, ShortProfile) { check_fixed_against_double("short_profile"); }
TEST(FixedScenarios, PaperProfileOffPath) { check_fixed_against_double("paper_profile_offpath"); }
