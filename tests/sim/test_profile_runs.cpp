// Closed-loop figures of the speed profile (issue 10, docs/speed-profile.md) on the shipped
// profile scenarios, paper vehicle at 100 Hz, no noise or lag: from rest on the path the
// largest error over the whole run <= 5 mm and the stop <= 1 cm (along and across) and
// 0.5 deg from the final waypoint; from rest off the path (the paper's initial pose, v = 0)
// the stop within 2 cm and 1 deg; the vehicle stays stopped (no creeping), the controller
// reports the goal; the reference stays within its limits on a 1 ms grid; the baselines and
// the float application run the same profile.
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

RunResult run_profile(const Scenario& s) {
  RunResult r;
  std::string err;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  return r;
}

/// The reference within the scenario's limits (summary figures from the 1 ms grid).
void check_reference_limits(const Scenario& s, const Summary& m) {
  CHECK(m.profiled);
  CHECK(m.ref_max_accel_m_s2 <= s.profile.accel_max_m_s2 + 1e-9);
  CHECK(m.ref_min_accel_m_s2 >= -s.profile.decel_max_m_s2 - 1e-9);
  CHECK(m.ref_max_jerk_m_s3 <= s.profile.jerk_max_m_s3 + 1e-9);
  CHECK(m.ref_max_lat_accel_m_s2 <= s.profile.lat_accel_max_m_s2 + 1e-6);
}

/// At rest after the stop: the position does not change (no creeping) and standstill is held.
void check_stays_stopped(const RunResult& r) {
  const Summary& m = r.summary;
  CHECK(m.stopped_at_s.has_value());
  const LogRow* first = nullptr;
  for (const LogRow& w : r.rows) {
    if (w.t_s < *m.stopped_at_s + 0.5) continue;
    if (first == nullptr) first = &w;
    DOUBLES_EQUAL(0.0, std::hypot(w.x_m - first->x_m, w.y_m - first->y_m), 1e-9);
    DOUBLES_EQUAL(0.0, w.v_m_s, 1e-12);
    CHECK(w.goal_reached);
  }
  CHECK(first != nullptr);
}

}  // namespace

TEST_GROUP(ProfileRuns){};

TEST(ProfileRuns, PaperFromRestOnThePath) {
  const Scenario s = load("paper_profile");
  const RunResult r = run_profile(s);
  const Summary& m = r.summary;
  std::printf("\n[profile run] paper_profile: max error %.3g m, stop along %.3g lateral %.3g m heading %.3g deg, "
              "stopped at %.2f s (trajectory %.2f s)\n",
              m.max_error_m, m.stop_error_along_m, m.stop_error_lateral_m, m.stop_error_heading_rad / kDeg,
              *m.stopped_at_s, m.trajectory_duration_s);
  CHECK(m.goal_reached);
  CHECK(m.max_error_m <= 0.005);
  CHECK(std::fabs(m.stop_error_along_m) <= 0.01);
  CHECK(std::fabs(m.stop_error_lateral_m) <= 0.01);
  CHECK(std::fabs(m.stop_error_heading_rad) <= 0.5 * kDeg);
  check_reference_limits(s, m);
  check_stays_stopped(r);
}

TEST(ProfileRuns, PaperFromRestOffThePath) {
  const Scenario s = load("paper_profile_offpath");
  DOUBLES_EQUAL(0.0, s.initial.v_m_s, 0.0);
  const RunResult r = run_profile(s);
  const Summary& m = r.summary;
  std::printf("\n[profile run] paper_profile_offpath: stop along %.3g lateral %.3g m heading %.3g deg\n",
              m.stop_error_along_m, m.stop_error_lateral_m, m.stop_error_heading_rad / kDeg);
  CHECK(m.goal_reached);
  CHECK(std::hypot(m.stop_error_along_m, m.stop_error_lateral_m) <= 0.02);
  CHECK(std::fabs(m.stop_error_heading_rad) <= 1.0 * kDeg);
  check_stays_stopped(r);
}

TEST(ProfileRuns, LateralLimitAndShortRoute) {
  for (const char* name : {"lateral_profile", "short_profile"}) {
    const Scenario s = load(name);
    const RunResult r = run_profile(s);
    const Summary& m = r.summary;
    std::printf("\n[profile run] %s: max error %.3g m, stop along %.3g lateral %.3g m heading %.3g deg, lat %.3f\n",
                name, m.max_error_m, m.stop_error_along_m, m.stop_error_lateral_m, m.stop_error_heading_rad / kDeg,
                m.ref_max_lat_accel_m_s2);
    CHECK(m.goal_reached);
    CHECK(m.max_error_m <= 0.005);
    CHECK(std::fabs(m.stop_error_along_m) <= 0.01);
    CHECK(std::fabs(m.stop_error_lateral_m) <= 0.01);
    check_reference_limits(s, m);
    check_stays_stopped(r);
  }
  // The lateral limit binds on that route; the short one never reaches cruise.
  CHECK(run_profile(load("lateral_profile")).summary.ref_max_lat_accel_m_s2 > 1.99);
  const RunResult sh = run_profile(load("short_profile"));
  double vmax = 0;
  for (const LogRow& w : sh.rows) vmax = std::fmax(vmax, w.v_ref_m_s);
  CHECK(vmax < 4.0);
}

TEST(ProfileRuns, BaselinesAndFloatRunTheProfile) {
  for (app::ControllerType t : {app::ControllerType::PlainEps, app::ControllerType::PurePursuit,
                                app::ControllerType::Stanley}) {
    Scenario s = load("paper_profile");
    s.app.controller = t;
    const RunResult r = run_profile(s);
    CHECK(r.summary.stopped_at_s.has_value());
    CHECK(std::isfinite(r.summary.stop_error_along_m));
    CHECK(!r.summary.goal_reached || t == app::ControllerType::PlainEps);
  }
  Scenario f = load("paper_profile");
  f.scalar = ControllerScalar::Float;
  const Summary m = run_profile(f).summary;
  std::printf("\n[profile run] paper_profile float: max error %.3g m, stop along %.3g lateral %.3g m\n", m.max_error_m,
              m.stop_error_along_m, m.stop_error_lateral_m);
  CHECK(m.goal_reached);
  CHECK(m.max_error_m <= 0.01);
  CHECK(std::hypot(m.stop_error_along_m, m.stop_error_lateral_m) <= 0.01);
}

TEST(ProfileRuns, ConstantSpeedReferenceUnchanged) {
  const Summary m = run_profile(load("paper")).summary;
  CHECK(!m.profiled);
  CHECK(!m.goal_reached);
  DOUBLES_EQUAL(0.0, m.ref_max_accel_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, m.ref_max_jerk_m_s3, 0.0);
  DOUBLES_EQUAL(0.2 * 25.0, m.ref_max_lat_accel_m_s2, 1e-6);
}

TEST(ProfileRuns, ProfileFieldsValidated) {
  const std::string head =
      R"({"name": "p", "duration_s": 10, "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6,
          "max_steer_rate_rad_s": 2.0, "max_accel_m_s2": 4.0},
          "controller": {"type": "zero_error_eps", "eps_m": 5, "k_p": 1, "k_d": 2, "rate_hz": 100},
          "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0},
          "trajectory": {"waypoints": [[0, 0, 0], [20, 0, 0]], "speed_m_s": 5, "kappa_max_per_m": 0.2,
                         "sigma_max_per_m2": 0.05, "profile": )";
  struct Case {
    const char* profile;
    const char* message;
  };
  const Case cases[] = {
      {R"({"stop_at_end": true, "accel_max_m_s2": 1.5, "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.v_start_m_s is missing"},
      {R"({"v_start_m_s": 6, "stop_at_end": true, "accel_max_m_s2": 1.5, "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.v_start_m_s must be in [0, speed_m_s]"},
      {R"({"v_start_m_s": 0, "stop_at_end": 1, "accel_max_m_s2": 1.5, "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.stop_at_end must be true or false"},
      {R"({"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 0, "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.accel_max_m_s2 must be in (0, 20]"},
      {R"({"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 1, "decel_max_m_s2": 21, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.decel_max_m_s2 must be in (0, 20]"},
      {R"({"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 1, "decel_max_m_s2": 2, "lat_accel_max_m_s2": 2})",
       "scenario: trajectory.profile.jerk_max_m_s3 is missing"},
      {R"({"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 1, "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": -1})",
       "scenario: trajectory.profile.lat_accel_max_m_s2 must be in (0, 20]"},
  };
  for (const Case& c : cases) {
    Scenario s;
    std::string err;
    CHECK_FALSE(parse_scenario(head + c.profile + "}}", s, err));
    STRCMP_CONTAINS(c.message, err.c_str());
  }
  Scenario ok;
  std::string err;
  CHECK_TRUE_TEXT(parse_scenario(head + R"({"v_start_m_s": 0, "stop_at_end": false, "accel_max_m_s2": 1.5,
      "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2}}})", ok, err), err.c_str());
  CHECK(ok.has_profile);
  CHECK(!ok.profile.stop_at_end);
}
