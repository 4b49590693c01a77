// Pins the simulated vehicle: exact kinematics on a line and a circle, every limit,
// the actuator lag, no reverse under braking, and the seeded noise.
#include <cmath>

#include "ztrack/sim/plant.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::sim;

TEST_GROUP(Plant){};

static Plant make(PlantParams p = PlantParams{}) {
  Plant pl;
  CHECK(pl.configure(p));
  return pl;
}

TEST(Plant, StraightLineIsExact) {
  Plant pl = make();
  pl.reset(PlantState{0, 0, 0.3, 5, 0});
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, 0}, 0.01);
  DOUBLES_EQUAL(5 * std::cos(0.3), pl.state().x_m, 1e-12);
  DOUBLES_EQUAL(5 * std::sin(0.3), pl.state().y_m, 1e-12);
  DOUBLES_EQUAL(5.0, pl.state().v_m_s, 1e-12);
}

// Constant steering atan(L/R) drives a circle of radius R: half a turn ends at (0, 2R).
TEST(Plant, CircleWithRk4SubSteps) {
  Plant pl = make();
  const double R = 10, v = 5;
  pl.reset(PlantState{0, 0, 0, v, std::atan(2.5 / R)});
  const int n = static_cast<int>(std::lround(M_PI * R / v / 0.01));
  for (int i = 0; i < n; ++i) pl.advance(app::ActuatorCommand<double>{std::atan(2.5 / R), 0, 0}, 0.01);
  // n * 0.01 = 6.28 s vs pi R / v = 6.2832 s: compare with the exact circle at that time.
  const double th = v / R * n * 0.01;
  DOUBLES_EQUAL(R * std::sin(th), pl.state().x_m, 1e-9);
  DOUBLES_EQUAL(R * (1 - std::cos(th)), pl.state().y_m, 1e-9);
  DOUBLES_EQUAL(th, pl.state().psi_rad, 1e-9);
}

TEST(Plant, SteeringRateAndAngleLimits) {
  Plant pl = make();
  pl.reset(PlantState{0, 0, 0, 5, 0});
  pl.advance(app::ActuatorCommand<double>{0, 10.0, 0}, 0.1);  // rate limited to 2 rad/s
  DOUBLES_EQUAL(0.2, pl.state().steer_rad, 1e-12);
  DOUBLES_EQUAL(2.0, pl.state().steer_rate_rad_s, 0.0);
  for (int i = 0; i < 10; ++i) pl.advance(app::ActuatorCommand<double>{0, 2.0, 0}, 0.1);
  DOUBLES_EQUAL(0.6, pl.state().steer_rad, 1e-12);  // end stop
  pl.reset(PlantState{0, 0, 0, 5, 3.0});
  DOUBLES_EQUAL(0.6, pl.state().steer_rad, 0.0);  // reset clips too
}

TEST(Plant, AccelLimitAndNoReverse) {
  Plant pl = make();
  pl.reset(PlantState{0, 0, 0, 1, 0});
  pl.advance(app::ActuatorCommand<double>{0, 0, 100.0}, 0.5);  // limited to 4 m/s^2
  DOUBLES_EQUAL(3.0, pl.state().v_m_s, 1e-12);
  DOUBLES_EQUAL(0.5 + 0.5 * 4 * 0.25, pl.state().x_m, 1e-12);
  pl.reset(PlantState{0, 0, 0, 1, 0});
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, -4.0}, 0.01);
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
  DOUBLES_EQUAL(0.125, pl.state().x_m, 1e-3);  // v^2 / (2 a), sub-step resolution
  CHECK(pl.state().x_m > 0.12);
}

// First-order lag: a step of 1 m/s^2 reaches 1 - e^-1 after one time constant.
TEST(Plant, ActuatorLag) {
  PlantParams p;
  p.tau_accel_s = 0.1;
  p.tau_steer_s = 0.1;
  Plant pl = make(p);
  pl.reset(PlantState{0, 0, 0, 5, 0});
  for (int i = 0; i < 10; ++i) pl.advance(app::ActuatorCommand<double>{0, 1.0, 1.0}, 0.01);
  DOUBLES_EQUAL(1 - std::exp(-1.0), pl.state().accel_m_s2, 1e-8);
  DOUBLES_EQUAL(1 - std::exp(-1.0), pl.state().steer_rate_rad_s, 1e-8);
  // v - 5 = integral of (1 - e^{-t/tau}) = 0.1 - 0.1 (1 - e^-1)
  DOUBLES_EQUAL(0.1 * std::exp(-1.0), pl.state().v_m_s - 5.0, 1e-8);
}

TEST(Plant, RejectsBadParameters) {
  Plant pl;
  PlantParams p;
  p.wheelbase_m = 0;
  CHECK_FALSE(pl.configure(p));
  p = PlantParams{};
  p.substeps = 0;
  CHECK_FALSE(pl.configure(p));
  p = PlantParams{};
  p.tau_steer_s = -1;
  CHECK_FALSE(pl.configure(p));
}

TEST(Plant, NonFiniteCommandBrakes) {
  Plant pl = make();
  pl.reset(PlantState{0, 0, 0, 2, 0.1});
  pl.advance(app::ActuatorCommand<double>{0, std::nan(""), std::nan("")}, 0.1);
  DOUBLES_EQUAL(0.1, pl.state().steer_rad, 1e-12);
  DOUBLES_EQUAL(1.6, pl.state().v_m_s, 1e-12);
}

TEST_GROUP(Noise){};

TEST(Noise, SameSeedSameSequenceAndUnitVariance) {
  GaussianNoise a(42), b(42), c(43);
  bool differs = false;
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    DOUBLES_EQUAL(x, b.normal(), 0.0);
    differs = differs || (x != c.normal());
    sum += x;
    sq += x * x;
  }
  CHECK(differs);
  DOUBLES_EQUAL(0.0, sum / n, 0.01);
  DOUBLES_EQUAL(1.0, sq / n, 0.01);
}

TEST(Noise, MeasurementExactWithoutNoiseAndPerturbedWithIt) {
  GaussianNoise g(1);
  const PlantState s{1, 2, 0.5, 3, 0.1};
  NoiseParams none;
  const app::Measurement<double> m0 = measure(s, none, g);
  DOUBLES_EQUAL(1.0, m0.x_m, 0.0);
  DOUBLES_EQUAL(0.1, m0.steer_rad, 0.0);
  NoiseParams n;
  n.pos_m = 0.1;
  const app::Measurement<double> m1 = measure(s, n, g);
  CHECK(m1.x_m != 1.0);
  DOUBLES_EQUAL(0.5, m1.psi_rad, 0.0);  // only position noise configured
  CHECK(std::fabs(m1.x_m - 1.0) < 1.0);  // 10 sigma
}
