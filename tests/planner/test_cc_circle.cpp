// CC circle parameters: NOTES check values and an independent quadrature of the clothoid.
#include "CppUTest/TestHarness.h"

#include <cmath>

#include "quadrature.hpp"
#include "ztrack/planner/cc_circle.hpp"

namespace zp = ztrack::planner;
using ztrack::Status;

namespace {
struct Ref {
  long double r, mu;
};
// Clothoid end point by Gauss-Legendre quadrature of psi(u) = sigma u^2 / 2, then the circle.
Ref reference(long double k, long double sg) {
  const long double len = k / sg;
  auto fx = [sg](long double u) { return std::cos(0.5L * sg * u * u); };
  auto fy = [sg](long double u) { return std::sin(0.5L * sg * u * u); };
  const long double xi = ztrack_test::integrate(fx, 0.0L, len, 400);
  const long double yi = ztrack_test::integrate(fy, 0.0L, len, 400);
  const long double th = k * k / (2.0L * sg);
  const long double xc = xi - std::sin(th) / k;
  const long double yc = yi + std::cos(th) / k;
  return Ref{std::sqrt(xc * xc + yc * yc), std::atan(xc / yc)};
}
}  // namespace

TEST_GROUP(CcCircle){};

TEST(CcCircle, NotesCheckValues) {
  const double lim[3][4] = {{1.0, 1.0, 1.153333, 0.444424},
                            {0.2, 0.05, 5.504630, 0.369770},
                            {0.1, 0.02, 10.407378, 0.242072}};
  for (const auto& l : lim) {
    zp::CcCircle<double> cc;
    CHECK_TRUE(zp::make_cc_circle(l[0], l[1], cc) == Status::Ok);
    DOUBLES_EQUAL(l[2], cc.r_m, 1e-6);
    DOUBLES_EQUAL(l[3], cc.mu_rad, 1e-6);
    DOUBLES_EQUAL(l[0] * l[0] / l[1], cc.delta_min_rad, 1e-15);
    DOUBLES_EQUAL(l[0] / l[1], cc.clothoid_length_m, 1e-15);
    DOUBLES_EQUAL(l[0] * l[0] / (2.0 * l[1]), cc.clothoid_end.psi_rad, 1e-15);
    DOUBLES_EQUAL(std::sin(cc.mu_rad), cc.sin_mu, 1e-15);
    DOUBLES_EQUAL(std::cos(cc.mu_rad), cc.cos_mu, 1e-15);
  }
}

TEST(CcCircle, AgreesWithIndependentQuadrature) {
  const double lim[6][2] = {{1.0, 1.0}, {0.2, 0.05}, {0.1, 0.02}, {0.5, 2.0}, {0.25, 0.01}, {2.0, 10.0}};
  for (const auto& l : lim) {
    zp::CcCircle<double> cc;
    CHECK_TRUE(zp::make_cc_circle(l[0], l[1], cc) == Status::Ok);
    const Ref ref = reference(l[0], l[1]);
    DOUBLES_EQUAL(static_cast<double>(ref.r), cc.r_m, 1e-9);
    DOUBLES_EQUAL(static_cast<double>(ref.mu), cc.mu_rad, 1e-9);
    // Measured agreement is at rounding level; keep a tight second bound.
    DOUBLES_EQUAL(static_cast<double>(ref.r), cc.r_m, 1e-12 * cc.r_m);
    DOUBLES_EQUAL(static_cast<double>(ref.mu), cc.mu_rad, 1e-13);
  }
}

TEST(CcCircle, InvalidLimits) {
  const double bad[6][2] = {{0.0, 1.0}, {1.0, 0.0}, {-0.2, 0.05}, {0.2, -0.05}, {std::nan(""), 0.05}, {0.2, HUGE_VAL}};
  for (const auto& l : bad) {
    zp::CcCircle<double> cc;
    cc.r_m = 7.0;
    CHECK_TRUE(zp::make_cc_circle(l[0], l[1], cc) == Status::InvalidArgument);
    DOUBLES_EQUAL(0.0, cc.r_m, 0.0);
    DOUBLES_EQUAL(0.0, cc.mu_rad, 0.0);
  }
}

TEST(CcCircle, FloatInstantiation) {
  zp::CcCircle<float> cc;
  CHECK_TRUE(zp::make_cc_circle(0.2f, 0.05f, cc) == Status::Ok);
  DOUBLES_EQUAL(5.504630, static_cast<double>(cc.r_m), 1e-5);
  DOUBLES_EQUAL(0.369770, static_cast<double>(cc.mu_rad), 1e-5);
  CHECK_TRUE(zp::make_cc_circle(-1.0f, 0.05f, cc) == Status::InvalidArgument);
}
