// Pins lem:expo-point-control: gain design from poles, the Hurwitz test of A - B K
// (characteristic polynomial + Routh-Hurwitz), invalid gains, and the closed-loop
// error decay of the double integrator at the designed rate.
#include <cmath>
#include <limits>

#include "ztrack/control/point_control.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/model/rk4.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;

TEST_GROUP(PointControl){};

TEST(PointControl, GainsFromRealPoles) {
  const Result<PointControlGains<double>> r = gains_from_real_poles<double>(-1.0, -3.0);
  CHECK(r.ok());
  DOUBLES_EQUAL(3.0, r.value.k_p, 1e-15);
  DOUBLES_EQUAL(4.0, r.value.k_d, 1e-15);
  const Result<PointControlGains<float>> c = gains_from_real_poles<float>(-2.f, -2.f);
  CHECK(c.ok());
  DOUBLES_EQUAL(4.0, double(c.value.k_p), 0.0);
  DOUBLES_EQUAL(4.0, double(c.value.k_d), 0.0);
  const Result<PointControlGains<Fixed>> q = gains_from_real_poles<Fixed>(Fixed(-2), Fixed(-2));
  CHECK(q.ok());  // integer poles: exact in Q31.32
  DOUBLES_EQUAL(4.0, q.value.k_p.to_double(), 0.0);
  DOUBLES_EQUAL(4.0, q.value.k_d.to_double(), 0.0);
  CHECK(gains_from_real_poles<Fixed>(Fixed(0.5), Fixed(-1)).status == Status::InvalidArgument);
  CHECK(gains_from_real_poles<Fixed>(Fixed::inf(), Fixed(-1)).status == Status::InvalidArgument);
  CHECK(gains_from_real_poles<double>(0.5, -1.0).status == Status::InvalidArgument);
  CHECK(gains_from_real_poles<double>(0.0, -1.0).status == Status::InvalidArgument);
  CHECK(gains_from_real_poles<double>(std::nan(""), -1.0).status == Status::InvalidArgument);
}

TEST(PointControl, GainsFromNaturalFrequencyAndDamping) {
  const Result<PointControlGains<double>> r = gains_from_wn_zeta<double>(2.0, 1.0);
  CHECK(r.ok());
  DOUBLES_EQUAL(4.0, r.value.k_p, 1e-15);
  DOUBLES_EQUAL(4.0, r.value.k_d, 1e-15);
  const Result<PointControlGains<double>> u = gains_from_wn_zeta<double>(1.5, 0.3);
  CHECK(u.ok());
  DOUBLES_EQUAL(2.25, u.value.k_p, 1e-15);
  DOUBLES_EQUAL(0.9, u.value.k_d, 1e-15);
  CHECK(gains_from_wn_zeta<double>(-1.0, 1.0).status == Status::InvalidArgument);
  CHECK(gains_from_wn_zeta<double>(1.0, 0.0).status == Status::InvalidArgument);
  CHECK(gains_from_wn_zeta<float>(1.f, -0.5f).status == Status::InvalidArgument);
}

TEST(PointControl, CharacteristicPolynomialOfClosedLoop) {
  // det(sI - (A - B K)) = (s^2 + k_d s + k_p)^2.
  const PointControlGains<double> g{3.0, 4.0};
  const Vec4<double> c = characteristic_polynomial<double>(point_closed_loop<double>(g));
  DOUBLES_EQUAL(2 * 4.0, c(0), 1e-12);
  DOUBLES_EQUAL(4.0 * 4.0 + 2 * 3.0, c(1), 1e-12);
  DOUBLES_EQUAL(2 * 4.0 * 3.0, c(2), 1e-12);
  DOUBLES_EQUAL(3.0 * 3.0, c(3), 1e-12);
}

TEST(PointControl, HurwitzTestOnGeneralMatrices) {
  // Upper-triangular matrices: eigenvalues are the diagonal.
  Mat<double, 4, 4> M;
  M << -1, 2, 0, 5,  //
      0, -0.1, 3, 0,  //
      0, 0, -2, 1,    //
      0, 0, 0, -4;
  CHECK(is_hurwitz<double>(M));
  M(1, 1) = 0.05;  // one unstable eigenvalue
  CHECK_FALSE(is_hurwitz<double>(M));
  M(1, 1) = 0.0;  // marginal: not Hurwitz
  CHECK_FALSE(is_hurwitz<double>(M));
  // A lightly damped oscillatory pair (-0.01 +- 3i) with two stable real poles.
  Mat<double, 4, 4> R = Mat<double, 4, 4>::Zero();
  R << -0.01, -3, 0, 0,  //
      3, -0.01, 0, 0,     //
      0, 0, -1, 0,        //
      0, 0, 0, -2;
  CHECK(is_hurwitz<double>(R));
  R(0, 0) = R(1, 1) = 0.01;
  CHECK_FALSE(is_hurwitz<double>(R));
}

TEST(PointControl, ValidateGains) {
  CHECK(validate_gains<double>({1.0, 2.0}) == Status::Ok);
  CHECK(validate_gains<float>({4.f, 4.f}) == Status::Ok);
  CHECK(validate_gains<Fixed>({Fixed(4), Fixed(4)}) == Status::Ok);
  CHECK(validate_gains<Fixed>({Fixed(0), Fixed(2)}) == Status::InvalidArgument);
  CHECK(validate_gains<Fixed>({Fixed::inf(), Fixed(2)}) == Status::InvalidArgument);
  CHECK(validate_gains<double>({0.0, 2.0}) == Status::InvalidArgument);
  CHECK(validate_gains<double>({1.0, 0.0}) == Status::InvalidArgument);   // undamped
  CHECK(validate_gains<double>({-1.0, 2.0}) == Status::InvalidArgument);
  CHECK(validate_gains<double>({1.0, -2.0}) == Status::InvalidArgument);
  CHECK(validate_gains<double>({std::numeric_limits<double>::infinity(), 2.0}) ==
        Status::InvalidArgument);
}

TEST(PointControl, ValidateGainsAcceptsWidelySpreadHurwitzGains) {
  // (s^2 + k_d s + k_p)^2 is Hurwitz for every k_p, k_d > 0, however far apart they are.
  CHECK(validate_gains<double>({1e-6, 100.0}) == Status::Ok);
  CHECK(validate_gains<double>({1e6, 1e-3}) == Status::Ok);
  CHECK(validate_gains<float>({1e4f, 0.01f}) == Status::Ok);
  CHECK(validate_gains<float>({1e6f, 0.1f}) == Status::Ok);
  CHECK(validate_gains<float>({1e-6f, 1e3f}) == Status::Ok);
  CHECK(validate_gains<float>({1e6f, 0.0f}) == Status::InvalidArgument);
  // Fixed over its documented gain range 1e-3 .. 1e4 (docs/fixed-point.md).
  CHECK(validate_gains<Fixed>({Fixed(1e4), Fixed(1e-3)}) == Status::Ok);
  CHECK(validate_gains<Fixed>({Fixed(1e-3), Fixed(1e4)}) == Status::Ok);
  CHECK(validate_gains<Fixed>({Fixed(1e4), Fixed(0)}) == Status::InvalidArgument);
}

TEST(PointControl, DoubleIntegratorErrorDecaysAtPoleRate) {
  // Poles at -1, -3: from z(0) = [1, 0] the error of each axis is 1.5 e^-t - 0.5 e^-3t.
  const PointControlGains<double> g = gains_from_real_poles<double>(-1.0, -3.0).value;
  VecN<double, 5> s;  // [t, qx, qy, qdx, qdy]
  s << 0, 1.0 + 3.0, 2.0 + 1.0, 0, 0;
  auto f = [&](const VecN<double, 5>& z) {
    const double t = z(0);
    const Vec2<double> q_r(3.0 + std::sin(t), 2.0 - t * t / 2);  // reference
    const Vec2<double> qd_r(std::cos(t), -t), qdd_r(-std::sin(t), -1.0);
    // Shift so that the initial error is [1, 1] in position and [-1, 0] in velocity.
    const Vec2<double> u = point_control_input<double>(g, z.segment<2>(1), z.segment<2>(3), q_r, qd_r,
                                                       qdd_r);
    VecN<double, 5> d;
    d << 1.0, z(3), z(4), u(0), u(1);
    return d;
  };
  for (int i = 0; i < 500; ++i) s = model::rk4_step<double, 5>(f, s, 0.01);
  const double t = 5.0;
  // Axis x: e(0) = 1, ed(0) = 0 - cos(0) = -1 -> e(t) = e^-t (poles -1, -3: A e^-t + B e^-3t,
  // A + B = 1, -A - 3B = -1 -> A = 1, B = 0).
  DOUBLES_EQUAL(std::exp(-t), s(1) - (3.0 + std::sin(t)), 1e-9);
  // Axis y: e(0) = 1, ed(0) = 0 -> A = 1.5, B = -0.5.
  DOUBLES_EQUAL(1.5 * std::exp(-t) - 0.5 * std::exp(-3 * t), s(2) - (2.0 - t * t / 2), 1e-9);
}
