// Fresnel integrals against an independent long-double quadrature and tabulated values.
#include "test_scale.hpp"
#include "CppUTest/TestHarness.h"

#include <cmath>
#include <limits>

#include "quadrature.hpp"
#include "ztrack/planner/fresnel.hpp"

namespace zp = ztrack::planner;

namespace {
const long double kPi = 3.141592653589793238462643383279502884L;

long double ref_c(long double x) {
  const int panels = 20 + static_cast<int>(std::fabs(x) * std::fabs(x) * 4.0L);
  return ztrack_test::integrate([](long double t) { return std::cos(kPi * t * t / 2.0L); }, 0.0L, x,
                                panels);
}
long double ref_s(long double x) {
  const int panels = 20 + static_cast<int>(std::fabs(x) * std::fabs(x) * 4.0L);
  return ztrack_test::integrate([](long double t) { return std::sin(kPi * t * t / 2.0L); }, 0.0L, x,
                                panels);
}
}  // namespace

TEST_GROUP(Fresnel){};

TEST(Fresnel, TabulatedValues) {
  double c = 0.0;
  double s = 0.0;
  zp::fresnel(1.0, c, s);
  DOUBLES_EQUAL(0.7798934003768228, c, 1e-15);
  DOUBLES_EQUAL(0.4382591473903548, s, 1e-15);
  zp::fresnel(0.0, c, s);
  DOUBLES_EQUAL(0.0, c, 0.0);
  DOUBLES_EQUAL(0.0, s, 0.0);
}

TEST(Fresnel, QuadratureSweepUpToTwelveAbsErrorBelow1e12) {
  // 0.013 steps (not a multiple of anything special) over [0, 12] plus the switch point.
  double worst = 0.0;
  for (int i = 0; i <= 923; ++i) {
    if (!ztrack_test::keep_sample(i)) continue;
    const long double x = 0.013L * static_cast<long double>(i);
    double c = 0.0;
    double s = 0.0;
    zp::fresnel(static_cast<double>(x), c, s);
    const long double xd = static_cast<long double>(static_cast<double>(x));
    worst = std::fmax(worst, static_cast<double>(std::fabs(static_cast<long double>(c) - ref_c(xd))));
    worst = std::fmax(worst, static_cast<double>(std::fabs(static_cast<long double>(s) - ref_s(xd))));
  }
  CHECK_TRUE(worst < 1e-12);
  // Documented figure: the measured worst case is well below the requirement.
  CHECK_TRUE(worst < 5e-15);
}

TEST(Fresnel, AroundSeriesContinuedFractionSwitch) {
  for (double x : {1.4999999, 1.5, 1.5000001, 1.49, 1.51}) {
    double c = 0.0;
    double s = 0.0;
    zp::fresnel(x, c, s);
    DOUBLES_EQUAL(static_cast<double>(ref_c(static_cast<long double>(x))), c, 1e-14);
    DOUBLES_EQUAL(static_cast<double>(ref_s(static_cast<long double>(x))), s, 1e-14);
  }
}

TEST(Fresnel, OddSymmetry) {
  for (double x : {0.3, 1.2, 2.7, 9.9}) {
    double cp = 0.0, sp = 0.0, cn = 0.0, sn = 0.0;
    zp::fresnel(x, cp, sp);
    zp::fresnel(-x, cn, sn);
    DOUBLES_EQUAL(-cp, cn, 0.0);
    DOUBLES_EQUAL(-sp, sn, 0.0);
  }
}

TEST(Fresnel, LimitsAtInfinityAndLargeArguments) {
  double c = 0.0;
  double s = 0.0;
  zp::fresnel(HUGE_VAL, c, s);
  DOUBLES_EQUAL(0.5, c, 0.0);
  DOUBLES_EQUAL(0.5, s, 0.0);
  zp::fresnel(-HUGE_VAL, c, s);
  DOUBLES_EQUAL(-0.5, c, 0.0);
  // Asymptotics: C(x) = 0.5 + sin(pi x^2/2)/(pi x) + O(x^-3), S(x) = 0.5 - cos(pi x^2/2)/(pi x) + ...
  for (double x : {50.0, 123.4, 1000.5}) {
    zp::fresnel(x, c, s);
    const double ph = std::fmod(x * x, 4.0) * M_PI / 2.0;
    DOUBLES_EQUAL(0.5 + std::sin(ph) / (M_PI * x), c, 1.0 / (x * x * x));
    DOUBLES_EQUAL(0.5 - std::cos(ph) / (M_PI * x), s, 1.0 / (x * x * x));
  }
}

// Beyond 1/eps, x^2 has no digits left (and overflows from ~1e154 in double, 1.8e19 in float):
// F = (1+i)/2 and g = i/(pi x) + 1/(pi^2 x^3) to rounding, never NaN.
TEST(Fresnel, HugeFiniteArgumentsStayFinite) {
  for (double x : {1e16, 1e100, 1e200, 1e300}) {
    double c = 0.0, s = 0.0, gr = 1.0, gi = 1.0;
    zp::fresnel(x, c, s);
    DOUBLES_EQUAL(0.5, c, 0.0);
    DOUBLES_EQUAL(0.5, s, 0.0);
    zp::fresnel(-x, c, s);
    DOUBLES_EQUAL(-0.5, c, 0.0);
    DOUBLES_EQUAL(-0.5, s, 0.0);
    zp::fresnel_aux(x, gr, gi);
    CHECK_TRUE(std::isfinite(gr) && std::isfinite(gi));
    DOUBLES_EQUAL(1.0, gi * M_PI * x, 1e-15);
    CHECK_TRUE(gr >= 0.0 && gr <= gi);
  }
  // Continuous with the continued fraction at the switch to the asymptotic terms.
  double g1r = 0.0, g1i = 0.0, g2r = 0.0, g2i = 0.0;
  const double xs = 1.0 / std::numeric_limits<double>::epsilon();
  zp::fresnel_aux(xs, g1r, g1i);
  zp::fresnel_aux(xs * 1.0000001, g2r, g2i);
  DOUBLES_EQUAL(1.0, g2i / g1i * 1.0000001, 1e-12);
  for (float x : {1e8f, 1e20f, 1e30f, 3e38f}) {
    float c = 0.0f, s = 0.0f, gr = 1.0f, gi = 1.0f;
    zp::fresnel(x, c, s);
    DOUBLES_EQUAL(0.5, double(c), 0.0);
    DOUBLES_EQUAL(0.5, double(s), 0.0);
    zp::fresnel_aux(x, gr, gi);
    CHECK_TRUE(std::isfinite(gr) && std::isfinite(gi));
    DOUBLES_EQUAL(1.0, double(gi) * M_PI * double(x), 1e-6);
  }
}

TEST(Fresnel, NanPropagates) {
  double c = 0.0;
  double s = 0.0;
  zp::fresnel(std::nan(""), c, s);
  CHECK_TRUE(std::isnan(c));
  CHECK_TRUE(std::isnan(s));
}

TEST(Fresnel, AuxiliaryFunctionDefinition) {
  // g(x) = ((1+i)/2 - F(x)) e^{-i pi x^2/2}, continuous across the switch, ~ i/(pi x) for large x.
  for (double x : {0.0, 0.7, 1.5, 1.5000001, 3.0, 8.0}) {
    double gr = 0.0, gi = 0.0, c = 0.0, s = 0.0;
    zp::fresnel_aux(x, gr, gi);
    zp::fresnel(x, c, s);
    const double ph = M_PI * x * x / 2.0;
    const double ar = 0.5 - c;
    const double ai = 0.5 - s;
    DOUBLES_EQUAL(ar * std::cos(ph) + ai * std::sin(ph), gr, 1e-14);
    DOUBLES_EQUAL(ai * std::cos(ph) - ar * std::sin(ph), gi, 1e-14);
  }
  double gr = 0.0, gi = 0.0;
  zp::fresnel_aux(200.0, gr, gi);
  DOUBLES_EQUAL(0.0, gr, 1e-6);
  DOUBLES_EQUAL(1.0 / (M_PI * 200.0), gi, 1e-7);
}

TEST(Fresnel, FloatInstantiation) {
  for (float x : {0.25f, 1.0f, 1.5f, 2.0f, 4.5f, 10.0f}) {
    float c = 0.0f;
    float s = 0.0f;
    zp::fresnel(x, c, s);
    const long double xd = static_cast<long double>(x);
    DOUBLES_EQUAL(static_cast<double>(ref_c(xd)), static_cast<double>(c), 2e-6);
    DOUBLES_EQUAL(static_cast<double>(ref_s(xd)), static_cast<double>(s), 2e-6);
  }
}
