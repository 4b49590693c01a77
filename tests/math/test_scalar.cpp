// Pins the Scalar traits seam: angle wrapping and constants, for double and float.
#include "CppUTest/TestHarness.h"

#include "ztrack/math/scalar.hpp"

namespace m = ztrack::m;

TEST_GROUP(ScalarTraits){};

template <class S>
static void check_wrap(double tol) {
  DOUBLES_EQUAL(0.0, double(m::wrap_pi<S>(m::two_pi<S>())), tol);
  DOUBLES_EQUAL(-3.14159265358979, double(m::wrap_pi<S>(m::pi<S>())), tol);
  DOUBLES_EQUAL(-0.5, double(m::wrap_pi<S>(S(-0.5) + S(4) * m::pi<S>())), tol * 10);
  DOUBLES_EQUAL(1.0, double(m::wrap_2pi<S>(S(1) - m::two_pi<S>())), tol * 10);
  DOUBLES_EQUAL(2.5, double(m::clamp<S>(S(3), S(-2.5), S(2.5))), 0.0);
}

TEST(ScalarTraits, WrapDouble) { check_wrap<double>(1e-12); }
TEST(ScalarTraits, WrapFloat) { check_wrap<float>(1e-6); }
