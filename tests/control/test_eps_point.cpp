// Pins the eps-point map (eq:control_ref_position, eq:eps_matrix_definitions,
// eq:derivative_control_input, eq:a_bar_control_input) including the R_eps^-1 erratum.
#include <cmath>

#include "scalar_testing.hpp"
#include "ztrack/control/eps_point.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/unicycle.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;

TEST_GROUP(EpsPoint){};

/// Largest |entry| of a 2x2 matrix, in double (for Fixed not Eigen's norm(): its squares of
/// entries below 1.5e-5 underflow to 0).
template <class S>
static double max_abs(const Mat2<S>& M) {
  double w = 0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) w = std::fmax(w, std::fabs(ztrack_test::to_double(M(i, j))));
  }
  return w;
}

template <class S>
static void check_inverse(double tol) {
  for (int i = 0; i < 24; ++i) {
    const S psi = S(-3.1) + S(0.27) * S(i);
    for (const S eps : {S(0.2), S(1), S(5)}) {
      const Mat2<S> P = r_eps<S>(psi, eps) * r_eps_inv<S>(psi, eps);
      const Mat2<S> Q = r_eps_inv<S>(psi, eps) * r_eps<S>(psi, eps);
      DOUBLES_EQUAL(0.0, max_abs<S>(P - Mat2<S>::Identity()), tol);
      DOUBLES_EQUAL(0.0, max_abs<S>(Q - Mat2<S>::Identity()), tol);
    }
  }
}

TEST(EpsPoint, InverseIsTrueInverse) {
  check_inverse<double>(1e-14);
  check_inverse<float>(1e-6);
  // Fixed (absolute ulp 2^-32): each entry of R_eps R_eps^-1 is a sum of two products of
  // entries <= 1/eps = 5 in magnitude, each entry carrying <= 2 ulp (sin/cos, docs/fixed-point.md)
  // plus the 0.5 ulp of the product and of 1/eps: 2 (5 * 2.5 + 1 * 2.5) + 2 * 0.5 = 31 ulp; 64 ulp
  // (measured 3 ulp).
  check_inverse<Fixed>(64.0 * ztrack_test::resolution<Fixed>());
}

TEST(EpsPoint, PrintedInverseIsNotTheInverse) {
  // The paper prints [[cos, -sin/eps], [sin, cos/eps]] (NOTES erratum 1).
  const double psi = 0.7, eps = 5.0;
  Mat2<double> printed;
  printed << std::cos(psi), -std::sin(psi) / eps, std::sin(psi), std::cos(psi) / eps;
  const double off = (r_eps<double>(psi, eps) * printed - Mat2<double>::Identity()).norm();
  CHECK(off > 0.5);
}

// Unicycle driven by smooth inputs a(t) = 0.5 cos t, alpha(t) = -0.2 sin(t/2) (time carried
// as a sixth state so RK4 sees smooth inputs); returns the state at t.
static double input_a(double t) { return 0.5 * std::cos(t); }
static double input_alpha(double t) { return -0.2 * std::sin(0.5 * t); }
static VecN<double, 5> trajectory(double t) {
  VecN<double, 6> x;
  x << 1.0, -2.0, 0.4, 2.0, 0.3, 0.0;
  auto f = [](const VecN<double, 6>& z) {
    VecN<double, 6> d;
    d.head<5>() = model::unicycle_derivative<double>(VecN<double, 5>(z.head<5>()), input_a(z(5)),
                                                     input_alpha(z(5)));
    d(5) = 1.0;
    return d;
  };
  const int n = int(std::lround(t / 1e-3));
  for (int i = 0; i < n; ++i) x = model::rk4_step<double, 6>(f, x, 1e-3);
  return x.head<5>();
}

TEST(EpsPoint, VelocityAndAccelerationMatchFiniteDifferences) {
  const double eps = 2.0, h = 1e-3;
  const double t = 3.0;
  const VecN<double, 5> xm = trajectory(t - h), x0 = trajectory(t), xp = trajectory(t + h);
  auto q = [&](const VecN<double, 5>& s) { return eps_point<double>(s(0), s(1), s(2), eps); };
  const Vec2<double> fd_v = (q(xp) - q(xm)) / (2 * h);
  const Vec2<double> fd_a = (q(xp) - 2 * q(x0) + q(xm)) / (h * h);
  const Vec2<double> v = eps_point_velocity<double>(x0(2), x0(3), x0(4), eps);
  const double a = input_a(t), alpha = input_alpha(t);
  const Vec2<double> acc = eps_point_acceleration<double>(x0(2), x0(3), x0(4), a, alpha, eps);
  DOUBLES_EQUAL(0.0, (fd_v - v).norm(), 1e-5);
  DOUBLES_EQUAL(0.0, (fd_a - acc).norm(), 1e-5);  // FD truncation h^2/12 |q''''| ~ 1e-7
}

TEST(EpsPoint, MappedInputGivesCommandedAcceleration) {
  // eq:a_bar_control_input: with a = R^-1 u - omega_hat v, qdd_eps = u exactly.
  const double eps = 5.0;
  for (int i = 0; i < 10; ++i) {
    const double psi = -2.0 + 0.45 * i, v = 0.5 + 0.4 * i, w = 0.3 - 0.07 * i;
    const Vec2<double> u(0.3 * i - 1.0, 0.8 - 0.1 * i);
    const Vec2<double> a = eps_unicycle_input<double>(psi, v, w, eps, u);
    const Vec2<double> qdd = eps_point_acceleration<double>(psi, v, w, a(0), a(1), eps);
    DOUBLES_EQUAL(0.0, (qdd - u).norm(), 1e-12);
  }
  // Float instantiation.
  const Vec2<float> u(0.5f, -0.25f);
  const Vec2<float> af = eps_unicycle_input<float>(0.3f, 2.f, 0.1f, 1.f, u);
  const Vec2<float> qf = eps_point_acceleration<float>(0.3f, 2.f, 0.1f, af(0), af(1), 1.f);
  DOUBLES_EQUAL(0.0, double((qf - u).norm()), 1e-6);
  // Fixed instantiation: the round trip R^-1 u - omega_hat v -> R (a + omega_hat ...) rounds each
  // product once (0.5 ulp) and sin/cos by <= 2 ulp, on terms <= v^2 / eps = 4: 64 ulp (1.5e-8;
  // measured 0 ulp: the round trip is exact here).
  const Vec2<Fixed> uq(Fixed(0.5), Fixed(-0.25));
  const Vec2<Fixed> aq = eps_unicycle_input<Fixed>(Fixed(0.3), Fixed(2), Fixed(0.1), Fixed(1), uq);
  const Vec2<Fixed> qq = eps_point_acceleration<Fixed>(Fixed(0.3), Fixed(2), Fixed(0.1), aq(0), aq(1), Fixed(1));
  DOUBLES_EQUAL(0.0, ztrack_test::norm2(qq - uq), 64.0 * ztrack_test::resolution<Fixed>());
}

TEST(EpsPoint, PointAndMatricesClosedForm) {
  const Vec2<double> q = eps_point<double>(1.0, 2.0, 3.14159265358979323846 / 2, 5.0);
  DOUBLES_EQUAL(1.0, q(0), 1e-12);
  DOUBLES_EQUAL(7.0, q(1), 1e-12);
  const Mat2<double> W = omega_hat<double>(0.4, 5.0);
  DOUBLES_EQUAL(0.0, W(0, 0), 0.0);
  DOUBLES_EQUAL(-2.0, W(0, 1), 1e-15);
  DOUBLES_EQUAL(0.08, W(1, 0), 1e-15);
  const Mat2<double> R = r_eps<double>(0.9, 5.0);
  DOUBLES_EQUAL(5.0, R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0), 1e-12);  // det R_eps = eps
}
