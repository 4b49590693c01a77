// Pins the float trigonometry of the Scalar seam (math/float_trig.hpp through ScalarTraits<float>):
// worst error against the double libm result, in ulps of the float result, over dense grids;
// sincos equals sin and cos bit for bit; special values go to libm; double is libm itself.
#include <cmath>
#include <cstdint>

#include "CppUTest/TestHarness.h"

#include "ztrack/math/scalar.hpp"

namespace m = ztrack::m;

namespace {

/// |got - ref| in ulps of float at |ref| (at least the ulp at `floor`, for results near zero).
double ulps(float got, double ref, double floor = 0.0) {
  const float a = static_cast<float>(std::fmax(std::fabs(ref), floor));
  const double u = a > 0.0f ? double(std::nextafter(a, INFINITY) - a) : 1.4e-45;
  return std::fabs(double(got) - ref) / u;
}

}  // namespace

TEST_GROUP(FloatTrig){};

TEST(FloatTrig, SinCosWithinOneAndAHalfUlp) {
  double es = 0.0, ec = 0.0;
  for (double xd = -100.0; xd <= 100.0; xd += 3.1e-5) {
    const float x = static_cast<float>(xd);
    es = std::fmax(es, ulps(m::sin(x), std::sin(double(x))));
    ec = std::fmax(ec, ulps(m::cos(x), std::cos(double(x))));
  }
  CHECK(es <= 1.3);
  CHECK(ec <= 1.3);
  // Up to the reduction limit: results below 1e-3 judged at the ulp of 1e-3.
  double el = 0.0;
  for (double xd = -512.0; xd <= 512.0; xd += 1.7e-3) {
    const float x = static_cast<float>(xd);
    el = std::fmax(el, ulps(m::sin(x), std::sin(double(x)), 1e-3));
    el = std::fmax(el, ulps(m::cos(x), std::cos(double(x)), 1e-3));
  }
  CHECK(el <= 1.5);
}

TEST(FloatTrig, SincosIsSinAndCos) {
  for (double xd = -600.0; xd <= 600.0; xd += 1.3e-2) {
    const float x = static_cast<float>(xd);
    float s = 0.0f, c = 0.0f;
    m::sincos(x, s, c);
    CHECK(s == m::sin(x));
    CHECK(c == m::cos(x));
  }
  double sd = 0.0, cd = 0.0;
  m::sincos(0.7, sd, cd);
  CHECK(sd == std::sin(0.7));
  CHECK(cd == std::cos(0.7));
}

TEST(FloatTrig, TanWithinFourUlp) {
  double e = 0.0;
  for (double xd = -20.0; xd <= 20.0; xd += 1.1e-5) {
    const float x = static_cast<float>(xd);
    const double ref = std::tan(double(x));
    if (std::fabs(ref) < 1e4) e = std::fmax(e, ulps(m::tan(x), ref));
  }
  CHECK(e <= 4.0);
}

TEST(FloatTrig, Atan2WithinTwoAndAHalfUlp) {
  double e = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double th = -3.14159265358979 + 6.28318530717959 * i / 400000.0;
    for (double r : {1e-3, 0.7, 5.0, 300.0}) {
      const float y = static_cast<float>(r * std::sin(th));
      const float x = static_cast<float>(r * std::cos(th));
      e = std::fmax(e, ulps(m::atan2(y, x), std::atan2(double(y), double(x))));
    }
  }
  CHECK(e <= 2.5);
}

TEST(FloatTrig, SpecialValuesAsLibm) {
  const float inf = INFINITY;
  CHECK(std::isnan(m::sin(inf)));
  CHECK(std::isnan(m::cos(std::nanf(""))));
  DOUBLES_EQUAL(double(std::sin(1000.0f)), double(m::sin(1000.0f)), 0.0);  // beyond the reduction
  CHECK(m::atan2(0.0f, -1.0f) == std::atan2(0.0f, -1.0f));
  CHECK(m::atan2(-0.0f, 1.0f) == 0.0f && std::signbit(m::atan2(-0.0f, 1.0f)));
  CHECK(m::atan2(1.0f, 0.0f) == std::atan2(1.0f, 0.0f));
  CHECK(m::atan2(inf, inf) == std::atan2(inf, inf));
  DOUBLES_EQUAL(0.0, double(m::sin(0.0f)), 0.0);
  DOUBLES_EQUAL(1.0, double(m::cos(0.0f)), 0.0);
}
