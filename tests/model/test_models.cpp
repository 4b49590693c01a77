// Pins the model derivatives (eq:unicycle_dynamics, eq:ackermann_dynamic_state_equations,
// eq:extended_dubins, eq:trailer_equations) against closed-form solutions integrated by
// rk4_step, and each derivative against a central finite difference of that solution.
#include <cmath>

#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/extended_dubins.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/trailer.hpp"
#include "ztrack/model/unicycle.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::model;

TEST_GROUP(Models){};

// Closed-form unicycle with constant v, omega (alpha = a = 0): a circular arc.
static VecN<double, 5> unicycle_arc(double t, double v, double w) {
  const double psi0 = 0.3, x0 = 1.0, y0 = -2.0;
  VecN<double, 5> x;
  x << x0 + v / w * (std::sin(psi0 + w * t) - std::sin(psi0)),
      y0 - v / w * (std::cos(psi0 + w * t) - std::cos(psi0)), psi0 + w * t, v, w;
  return x;
}

TEST(Models, UnicycleDerivativeMatchesFiniteDifferenceOfArc) {
  const double v = 3.0, w = 0.4, t = 2.0, h = 1e-5;
  const VecN<double, 5> fd = (unicycle_arc(t + h, v, w) - unicycle_arc(t - h, v, w)) / (2 * h);
  const VecN<double, 5> xd = unicycle_derivative<double>(unicycle_arc(t, v, w), 0.0, 0.0);
  for (int i = 0; i < 5; ++i) DOUBLES_EQUAL(fd(i), xd(i), 1e-8);
}

TEST(Models, UnicycleRk4FollowsArcAndAcceleration) {
  VecN<double, 5> x = unicycle_arc(0.0, 3.0, 0.4);
  const UnicycleModel<double> f{0.0, 0.0};
  for (int i = 0; i < 500; ++i) x = rk4_step<double, 5>(f, x, 0.01);
  const VecN<double, 5> ref = unicycle_arc(5.0, 3.0, 0.4);
  for (int i = 0; i < 5; ++i) DOUBLES_EQUAL(ref(i), x(i), 1e-9);
  // Straight line with constant a and alpha: v = v0 + a t, psi = psi0 + alpha t^2 / 2.
  VecN<double, 5> y;
  y << 0, 0, 0.5, 1.0, 0.0;
  const UnicycleModel<double> g{0.5, 0.2};
  for (int i = 0; i < 200; ++i) y = rk4_step<double, 5>(g, y, 0.01);
  DOUBLES_EQUAL(1.0 + 0.5 * 2.0, y(UnicycleIndex::v_m_s), 1e-12);
  DOUBLES_EQUAL(0.2 * 2.0, y(UnicycleIndex::omega_rad_s), 1e-12);
  DOUBLES_EQUAL(0.5 + 0.1 * 4.0, y(UnicycleIndex::psi_rad), 1e-12);
}

TEST(Models, BicycleConstantSteeringDrivesCircleOfRadiusLOverTanPhi) {
  const double L = 2.5, phi = 0.2, v = 4.0;
  VecN<double, 5> x;
  x << 0, 0, 0, v, phi;
  const BicycleModel<double> f{L, 0.0, 0.0};
  const double R = L / std::tan(phi);
  const double T = 3.0;
  for (int i = 0; i < 300; ++i) x = rk4_step<double, 5>(f, x, 0.01);
  const double th = v * T / R;
  DOUBLES_EQUAL(R * std::sin(th), x(BicycleIndex::x_m), 1e-9);
  DOUBLES_EQUAL(R * (1 - std::cos(th)), x(BicycleIndex::y_m), 1e-9);
  DOUBLES_EQUAL(th, x(BicycleIndex::psi_rad), 1e-12);
  // Steering-rate input integrates into phi; psi_dot = v tan(phi) / L at every state.
  const VecN<double, 5> xd = bicycle_derivative<double>(x, L, 0.3, -0.1);
  DOUBLES_EQUAL(v * std::tan(phi) / L, xd(BicycleIndex::psi_rad), 1e-12);
  DOUBLES_EQUAL(-0.1, xd(BicycleIndex::phi_rad), 0.0);
  DOUBLES_EQUAL(0.3, xd(BicycleIndex::v_m_s), 0.0);
}

TEST(Models, ExtendedDubinsClothoidHeadingAndCurvature) {
  // kappa(t) = sigma_t t, psi(t) = v sigma_t t^2 / 2 from kappa = 0 (eq:extended_dubins).
  const double v = 5.0, sigma_t = 0.05;
  VecN<double, 4> x = VecN<double, 4>::Zero();
  const ExtendedDubinsModel<double> f{v, sigma_t};
  for (int i = 0; i < 400; ++i) x = rk4_step<double, 4>(f, x, 0.01);
  const double T = 4.0;
  DOUBLES_EQUAL(sigma_t * T, x(ExtendedDubinsIndex::kappa_per_m), 1e-12);
  DOUBLES_EQUAL(v * sigma_t * T * T / 2, x(ExtendedDubinsIndex::psi_rad), 1e-12);
  // Independent check values (NOTES.md, Fraichard & Scheuer): the clothoid from kappa 0 to 1
  // with sharpness 1 per m^2 gives a CC circle of radius 1.153333 m and mu = 0.444424 rad.
  // At v = 5 m/s the time rate is sigma_t = v sigma_s = 5 (NOTES erratum 3), for 0.2 s.
  VecN<double, 4> c = VecN<double, 4>::Zero();
  const ExtendedDubinsModel<double> fc{5.0, 5.0};
  for (int i = 0; i < 200; ++i) c = rk4_step<double, 4>(fc, c, 0.001);
  DOUBLES_EQUAL(1.0, c(ExtendedDubinsIndex::kappa_per_m), 1e-12);
  DOUBLES_EQUAL(0.5, c(ExtendedDubinsIndex::psi_rad), 1e-12);
  const double xc = c(0) - std::sin(c(2)), yc = c(1) + std::cos(c(2));
  DOUBLES_EQUAL(1.153333, std::hypot(xc, yc), 1e-6);
  DOUBLES_EQUAL(0.444424, std::atan(xc / yc), 1e-6);
  // Derivative against a central difference of the integrated clothoid.
  const double h = 1e-3;
  VecN<double, 4> xp = rk4_step<double, 4>(f, x, h), xm = rk4_step<double, 4>(f, x, -h);
  const VecN<double, 4> fd = (xp - xm) / (2 * h);
  const VecN<double, 4> xd = extended_dubins_derivative<double>(x, v, sigma_t);
  for (int i = 0; i < 4; ++i) DOUBLES_EQUAL(fd(i), xd(i), 1e-5);  // O(h^2) truncation ~1e-6
}

TEST(Models, TrailerHitchAngleDecaysInClosedForm) {
  // Straight driving (omega = 0): e = psi - psi_t obeys de/dt = -(v/d) sin e, so
  // tan(e/2) = tan(e0/2) exp(-v t / d) (eq:trailer_equations).
  const double d = 5.0, v = 2.0, e0 = 1.2, T = 6.0;
  VecN<double, 6> x;
  x << 0, 0, 0, -e0, v, 0;
  const TrailerModel<double> f{d, 0.0, 0.0};
  for (int i = 0; i < 600; ++i) x = rk4_step<double, 6>(f, x, 0.01);
  const double e = 2 * std::atan(std::tan(e0 / 2) * std::exp(-v * T / d));
  DOUBLES_EQUAL(e, x(TrailerIndex::psi_rad) - x(TrailerIndex::psi_t_rad), 1e-10);
  DOUBLES_EQUAL(v * T, x(TrailerIndex::x_m), 1e-12);
  const Vec2<double> pt = trailer_position<double>(x, d);
  DOUBLES_EQUAL(d, std::hypot(x(0) - pt(0), x(1) - pt(1)), 1e-12);
}

TEST(Models, FloatInstantiationMatchesDouble) {
  VecN<float, 5> xf;
  xf << 1.f, -2.f, 0.3f, 3.f, 0.4f;
  VecN<double, 5> xd = xf.cast<double>();
  for (int i = 0; i < 100; ++i) {
    xf = rk4_step<float, 5>(UnicycleModel<float>{0.1f, -0.05f}, xf, 0.01f);
    xd = rk4_step<double, 5>(UnicycleModel<double>{0.1, -0.05}, xd, 0.01);
  }
  for (int i = 0; i < 5; ++i) DOUBLES_EQUAL(xd(i), double(xf(i)), 1e-5);
  const VecN<float, 5> bf = bicycle_derivative<float>(xf, 2.5f, 0.f, 0.f);
  DOUBLES_EQUAL(double(xf(3)) * std::tan(double(xf(4))) / 2.5, double(bf(2)), 1e-5);
}
