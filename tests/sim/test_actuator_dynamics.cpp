// Actuator dynamics (docs/actuator-dynamics.md, issue 11): the scenario and configuration
// fields, and the targets of the compensation on the paper's route at 100 Hz, started on
// the reference: exact model <= 1 cm; >= 20x better than uncompensated; a model off by 30 %
// stays stable. Each run is a full 60 s scenario (about 0.2 s of wall time).
#include <string>

#include "ztrack/sim/identify.hpp"
#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new
#include "shipped_scenario.hpp"

using namespace ztrack;
using namespace ztrack::sim;

static const std::string kSrc = ZTRACK_SOURCE_DIR;

TEST_GROUP(ActuatorDynamics){};

namespace {

Scenario paper_actuators() {
  Scenario s;
  std::string err;
  CHECK_TRUE_TEXT(load_scenario(kSrc + "/scenarios/paper_actuators.json", s, err), err.c_str());
  s.start_on_reference = true;
  return s;
}

/// Plant dead times and lags (steer, accel) of s.
void set_plant(Scenario& s, double ds, double ts, double da, double ta) {
  s.plant.delay_steer_s = ds;
  s.plant.tau_steer_s = ts;
  s.plant.delay_accel_s = da;
  s.plant.tau_accel_s = ta;
}

/// The controller's actuator model of s.
void set_model(Scenario& s, double ds, double ts, double da, double ta) {
  s.app.compensate_actuators = true;
  s.app.actuator = app::ActuatorModel<double>{ds, ts, da, ta};
}

Summary run_summary(const Scenario& s) {
  RunResult r;
  std::string err;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  return r.summary;
}

}  // namespace

TEST(ActuatorDynamics, ScenarioAndModelFieldsParse) {
  const Scenario s = paper_actuators();
  DOUBLES_EQUAL(0.24, s.plant.delay_steer_s, 0.0);
  DOUBLES_EQUAL(0.3, s.plant.tau_steer_s, 0.0);
  DOUBLES_EQUAL(0.17, s.plant.delay_accel_s, 0.0);
  DOUBLES_EQUAL(0.2, s.plant.tau_accel_s, 0.0);
  CHECK_TRUE(s.app.compensate_actuators);
  DOUBLES_EQUAL(0.24, s.app.actuator.delay_steer_s, 0.0);
  DOUBLES_EQUAL(0.2, s.app.actuator.tau_accel_s, 0.0);
  Scenario p;
  std::string err;
  CHECK_TRUE(load_scenario(kSrc + "/scenarios/paper.json", p, err));
  CHECK_FALSE(p.app.compensate_actuators);  // absent: nothing compensated
  DOUBLES_EQUAL(0.0, p.plant.delay_steer_s, 0.0);
  std::string text = R"({"name": "m", "duration_s": 5,
    "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2, "max_accel_m_s2": 4, "delay_steer_s": 1.5},
    "trajectory": {"waypoints": [[0,0,0],[10,0,0]], "speed_m_s": 2, "kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05},
    "controller": {"type": "zero_error_eps", "rate_hz": 50},
    "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0}})";
  CHECK_FALSE(parse_scenario(text, p, err));
  STRCMP_CONTAINS("vehicle.delay_steer_s must be in [0, 1]", err.c_str());
  const std::string bad_model = R"({"name": "m", "duration_s": 5,
    "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2, "max_accel_m_s2": 4},
    "trajectory": {"waypoints": [[0,0,0],[10,0,0]], "speed_m_s": 2, "kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05},
    "controller": {"type": "zero_error_eps", "rate_hz": 50, "actuator_model": {"tau_steer_s": -0.1}},
    "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0}})";
  CHECK_FALSE(parse_scenario(bad_model, p, err));
  STRCMP_CONTAINS("controller.actuator_model.tau_steer_s must be in [0, 1]", err.c_str());
  // A dead time longer than the command history (125 periods: 0.208 s at 600 Hz) names the
  // longer of the two dead times as the field (found by fuzz_scenario: the message had a colon
  // after the section name, not the "<field> must ..." form).
  const std::string long_delay = R"({"name": "m", "duration_s": 5,
    "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2, "max_accel_m_s2": 4},
    "trajectory": {"waypoints": [[0,0,0],[10,0,0]], "speed_m_s": 2, "kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05},
    "controller": {"type": "zero_error_eps", "rate_hz": 600, "actuator_model": {"delay_steer_s": 0.1, "delay_accel_s": 0.9}},
    "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0}})";
  CHECK_FALSE(parse_scenario(long_delay, p, err));
  STRCMP_CONTAINS("scenario: controller.actuator_model.delay_accel_s must be at most 125 control periods", err.c_str());
}

// Steering 0.24 s + 0.3 s, acceleration 0.17 s + 0.2 s, model exact: measured 3.2e-4 m
// (the lag-free loop: 2.6e-4 m); uncompensated the same plant leaves 26 m.
TEST(ActuatorDynamics, ExactModelUnderOneCentimetreOnThePaperRoute) {
  Scenario s = paper_actuators();
  const double comp = run_summary(s).max_error_on_path_m;
  CHECK_TEXT(comp <= 0.01, std::to_string(comp).c_str());
  s.app.compensate_actuators = false;
  const double unc = run_summary(s).max_error_on_path_m;
  CHECK_TEXT(unc >= 20.0 * comp, std::to_string(unc).c_str());
}

// A few points of the tau x delay grid (both channels equal), exact model: >= 20x better.
TEST(ActuatorDynamics, TwentyTimesBetterThanUncompensatedOnTheGrid) {
  const double cases[][2] = {{0.05, 0.0}, {0.1, 0.1}, {0.3, 0.24}};
  for (const auto& c : cases) {
    Scenario s = paper_actuators();
    set_plant(s, c[1], c[0], c[1], c[0]);
    set_model(s, c[1], c[0], c[1], c[0]);
    const double comp = run_summary(s).max_error_on_path_m;
    s.app.compensate_actuators = false;
    const double unc = run_summary(s).max_error_on_path_m;
    CHECK_TEXT(comp <= 0.01 && unc >= 20.0 * comp,
               (std::to_string(c[0]) + " " + std::to_string(c[1]) + ": " + std::to_string(comp) + " vs " +
                std::to_string(unc))
                   .c_str());
  }
}

// The model off by +30 % in dead time and -30 % in lag, and the reverse: stable (the error
// at the end of the path back to the lag-free level) and bounded. Measured 0.154 m and
// 0.147 m: the issue's 5 cm is not met, and no feed-forward from the model alone can meet it
// for both signs of the error (docs/actuator-dynamics.md, "Model error", the moment argument).
TEST(ActuatorDynamics, MismatchedModelStaysStable) {
  const double f[][2] = {{1.3, 0.7}, {0.7, 1.3}};
  for (const auto& k : f) {
    Scenario s = paper_actuators();
    set_model(s, 0.24 * k[0], 0.3 * k[1], 0.17 * k[0], 0.2 * k[1]);
    const Summary sum = run_summary(s);
    CHECK_TEXT(sum.max_error_on_path_m <= 0.17, std::to_string(sum.max_error_on_path_m).c_str());
    CHECK_TEXT(sum.max_error_last_5s_m <= 1e-6, std::to_string(sum.max_error_last_5s_m).c_str());
  }
}

// Which channel: the same mismatches in the acceleration channel alone leave the paper route
// at the exact model's level (measured 3.5e-4 m and 2.9e-4 m: the speed is constant), in the
// steering channel alone they give the whole error (0.155 m and 0.144 m).
TEST(ActuatorDynamics, MismatchErrorIsTheSteeringChannels) {
  const double f[][2] = {{1.3, 0.7}, {0.7, 1.3}};
  for (const auto& k : f) {
    Scenario s = paper_actuators();
    set_model(s, 0.24, 0.3, 0.17 * k[0], 0.2 * k[1]);
    const double accel_only = run_summary(s).max_error_on_path_m;
    CHECK_TEXT(accel_only <= 1e-3, std::to_string(accel_only).c_str());
    set_model(s, 0.24 * k[0], 0.3 * k[1], 0.17, 0.2);
    const double steer_only = run_summary(s).max_error_on_path_m;
    CHECK_TEXT(steer_only >= 0.1 && steer_only <= 0.17, std::to_string(steer_only).c_str());
  }
}

// The mismatch error is linear in the model error (docs/actuator-dynamics.md, "Model error"):
// the same pattern at 5 % (+5 % dead times, -5 % lags, and the reverse) leaves about a sixth
// of the 30 % figures (measured 0.0249 m and 0.0249 m; 10 %: 0.050 m and 0.049 m). So 5 cm
// needs the model within about 10 %, the accuracy an identification has to deliver.
TEST(ActuatorDynamics, MismatchErrorLinearInTheModelError) {
  const double f[][2] = {{1.05, 0.95}, {0.95, 1.05}};
  for (const auto& k : f) {
    Scenario s = paper_actuators();
    set_model(s, 0.24 * k[0], 0.3 * k[1], 0.17 * k[0], 0.2 * k[1]);
    const double e = run_summary(s).max_error_on_path_m;
    CHECK_TEXT(e >= 0.015 && e <= 0.035, std::to_string(e).c_str());
  }
}

// No reshaping of the feed-forward from the model helps both mismatches (docs: the moment
// argument): the lag-inversion step shrunk or enlarged by alpha, the rest of the lag moved into
// the prediction horizon (model dead time d + (1 - alpha) tau, lag alpha tau: the same d + tau)
// moves the error area of both cases the same way, so one improves and the other worsens
// (measured alpha 0.9: 0.185 m and 0.087 m; 1.1: 0.122 m and 0.229 m; today 0.154 m and
// 0.147 m), and costs the exact model 0.049 m at alpha 0.9 (its area tau^2 (1 - alpha^2) / 2).
TEST(ActuatorDynamics, ReshapedFeedForwardHelpsOneMismatchOnly) {
  const double f[][2] = {{1.3, 0.7}, {0.7, 1.3}};
  for (double alpha : {0.9, 1.1}) {
    double worst = 0.0, best = 1e9;
    for (const auto& k : f) {
      Scenario s = paper_actuators();
      const double d = 0.24 * k[0], tau = 0.3 * k[1];
      set_model(s, d + (1.0 - alpha) * tau, alpha * tau, 0.17 * k[0], 0.2 * k[1]);
      const double e = run_summary(s).max_error_on_path_m;
      worst = e > worst ? e : worst;
      best = e < best ? e : best;
    }
    CHECK_TEXT(worst >= 0.17 && best <= 0.13, (std::to_string(worst) + " " + std::to_string(best)).c_str());
  }
  Scenario s = paper_actuators();
  set_model(s, 0.24 + 0.1 * 0.3, 0.9 * 0.3, 0.17, 0.2);
  const double exact_reshaped = run_summary(s).max_error_on_path_m;
  CHECK_TEXT(exact_reshaped >= 0.03 && exact_reshaped <= 0.07, std::to_string(exact_reshaped).c_str());
}

// With a speed profile (scenarios/paper_profile.json: from rest to rest on the paper's
// waypoints) on the same plant: exact model <= 1 cm (measured 1.1e-4 m); the model off by
// +-30 % stays stable, the vehicle stops on the goal, and the error on the path stays
// bounded (measured 0.054 m both ways: the 5 cm target is not met).
TEST(ActuatorDynamics, MismatchedModelOnTheSpeedProfile) {
  Scenario s = ztrack_test::shipped_scenario("paper_profile");
  s.start_on_reference = true;
  set_plant(s, 0.24, 0.3, 0.17, 0.2);
  set_model(s, 0.24, 0.3, 0.17, 0.2);
  const double exact = run_summary(s).max_error_on_path_m;
  CHECK_TEXT(exact <= 0.01, std::to_string(exact).c_str());
  const double f[][2] = {{1.3, 0.7}, {0.7, 1.3}};
  for (const auto& k : f) {
    set_model(s, 0.24 * k[0], 0.3 * k[1], 0.17 * k[0], 0.2 * k[1]);
    const Summary sum = run_summary(s);
    CHECK_TEXT(sum.max_error_on_path_m <= 0.07, std::to_string(sum.max_error_on_path_m).c_str());
    CHECK_TEXT(sum.max_error_last_5s_m <= 0.05, std::to_string(sum.max_error_last_5s_m).c_str());
    CHECK_TRUE(sum.goal_reached);
  }
}

// Identification (ztrack-sim identify): the step-test scenario (pure pursuit on the plant
// with Autoware's actuator dynamics and the scenario's measurement noise) gives back each
// channel's dead time and lag within 10 %. Measured: steering 0.235 s / 0.313 s, acceleration
// 0.170 s / 0.200 s.
TEST(ActuatorDynamics, IdentificationWithinTenPercentOnTheStepTest) {
  Scenario s;
  std::string err;
  CHECK_TRUE_TEXT(load_scenario(kSrc + "/scenarios/step_test.json", s, err), err.c_str());
  RunResult r;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  ChannelLog steer, accel;
  for (const LogRow& row : r.rows) {
    steer.t_s.push_back(row.t_s);
    steer.u.push_back(row.steer_rate_rad_s);
    steer.y.push_back(row.steer_rad);
    accel.t_s.push_back(row.t_s);
    accel.u.push_back(row.accel_m_s2);
    accel.y.push_back(row.v_m_s);
  }
  steer.use.assign(steer.t_s.size(), true);
  accel.use.assign(accel.t_s.size(), true);
  for (std::size_t k = 0; k + 1 < accel.y.size(); ++k) accel.use[k] = accel.y[k] > 0.01 && accel.y[k + 1] > 0.01;
  const ChannelFit fs = fit_channel(steer, servo_cost);
  const ChannelFit fa = fit_channel(accel, increment_cost);
  CHECK_TRUE(fs.ok && fa.ok);
  DOUBLES_EQUAL(s.plant.delay_steer_s, fs.delay_s, 0.1 * s.plant.delay_steer_s);
  DOUBLES_EQUAL(s.plant.tau_steer_s, fs.tau_s, 0.1 * s.plant.tau_steer_s);
  DOUBLES_EQUAL(s.plant.delay_accel_s, fa.delay_s, 0.1 * s.plant.delay_accel_s);
  DOUBLES_EQUAL(s.plant.tau_accel_s, fa.tau_s, 0.1 * s.plant.tau_accel_s);
}
