// Pins rk4_step: exactness on polynomials of degree <= 4 and fourth-order convergence.
#include <cmath>

#include "ztrack/model/rk4.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::VecN;
using ztrack::model::rk4_step;

TEST_GROUP(Rk4){};

// xdot = -x, x(0) = 1: the error after T = 1 s shrinks by 2^4 = 16 when dt halves.
template <class S>
static S decay_error(int n) {
  VecN<S, 1> x;
  x << S(1);
  const S dt = S(1) / S(n);
  auto f = [](const VecN<S, 1>& z) { return VecN<S, 1>(-z); };
  for (int i = 0; i < n; ++i) x = rk4_step<S, 1>(f, x, dt);
  return std::fabs(x(0) - std::exp(S(-1)));
}

TEST(Rk4, FourthOrderConvergenceOnExponentialDecay) {
  const double e10 = decay_error<double>(10);
  const double e20 = decay_error<double>(20);
  DOUBLES_EQUAL(16.0, e10 / e20, 1.0);  // ratio 2^4, within 1
  CHECK(e10 < 1e-6);
}

TEST(Rk4, ExactForCubicInTime) {
  // State [t, x] with xdot = 3 t^2: x(t) = t^3 is integrated exactly by RK4.
  VecN<double, 2> z;
  z << 0.0, 0.0;
  auto f = [](const VecN<double, 2>& s) { return VecN<double, 2>(1.0, 3.0 * s(0) * s(0)); };
  for (int i = 0; i < 7; ++i) z = rk4_step<double, 2>(f, z, 0.3);
  DOUBLES_EQUAL(2.1, z(0), 1e-12);
  DOUBLES_EQUAL(2.1 * 2.1 * 2.1, z(1), 1e-12);
}

TEST(Rk4, FloatInstantiation) {
  const float e = decay_error<float>(10);
  CHECK(e < 1e-5f);
}
