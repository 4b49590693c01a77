// Eigen smoke test of the Q31.32 Scalar (math/fixed_eigen.hpp): fixed-size vectors and matrices
// of Fixed as the core uses them (Vec2, Mat2, Vec4 and a 4x4 product, .norm(), .dot(), 2x2
// inverse and LU solve), each result within the rounding it can accumulate.
#include <Eigen/LU>

#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/math/vec.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
namespace fx = ztrack::fixed;

namespace {
constexpr double kUlp = 1.0 / 4294967296.0;
}

TEST_GROUP(FixedEigen) {
  void setup() override { fx::clear_flags(); }
};

TEST(FixedEigen, Vec2NormDotAndArithmetic) {
  const ztrack::Vec2<Fixed> a(Fixed(3), Fixed(-4));
  const ztrack::Vec2<Fixed> b(Fixed(0.5), Fixed(0.25));
  LONGS_EQUAL(5 * Fixed::kOneRaw, a.norm().raw());  // sqrt(25) exactly
  LONGS_EQUAL(Fixed(0.5).raw(), a.dot(b).raw());    // 1.5 - 1 exactly
  const ztrack::Vec2<Fixed> c = a * Fixed(2) - b;
  LONGS_EQUAL(Fixed(5.5).raw(), c(0).raw());
  LONGS_EQUAL(Fixed(-8.25).raw(), c(1).raw());
  const ztrack::Vec2<Fixed> d(Fixed(1), Fixed(1));
  DOUBLES_EQUAL(1.4142135623730951, d.norm().to_double(), 0.5 * kUlp);
  DOUBLES_EQUAL(0.7071067811865476, d.normalized()(0).to_double(), 1.0 * kUlp);
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedEigen, Mat2SolveInverseDeterminant) {
  ztrack::Mat2<Fixed> M;
  M << Fixed(2), Fixed(1), Fixed(1), Fixed(3);
  const ztrack::Vec2<Fixed> v(Fixed(1), Fixed(2));
  // Exact solution (0.2, 0.6); LU with pivoting: a few roundings of 0.5 ulp each.
  const ztrack::Vec2<Fixed> x = M.partialPivLu().solve(v);
  DOUBLES_EQUAL(0.2, x(0).to_double(), 4 * kUlp);
  DOUBLES_EQUAL(0.6, x(1).to_double(), 4 * kUlp);
  const ztrack::Mat2<Fixed> Mi = M.inverse();
  DOUBLES_EQUAL(0.6, Mi(0, 0).to_double(), 2 * kUlp);
  DOUBLES_EQUAL(-0.2, Mi(0, 1).to_double(), 2 * kUlp);
  DOUBLES_EQUAL(0.4, Mi(1, 1).to_double(), 2 * kUlp);
  LONGS_EQUAL(5 * Fixed::kOneRaw, M.determinant().raw());
  const ztrack::Mat2<Fixed> I = M * Mi;
  DOUBLES_EQUAL(1.0, I(0, 0).to_double(), 8 * kUlp);
  DOUBLES_EQUAL(0.0, I(1, 0).to_double(), 8 * kUlp);
  LONGS_EQUAL(0u, fx::flags());
}

TEST(FixedEigen, Gain4x4ProductAndOverflowReported) {
  // A - B K of the double-integrator pair with k_p = 4, k_d = 4 (the gain check's matrix shape).
  ztrack::Mat<Fixed, 4, 4> A = ztrack::Mat<Fixed, 4, 4>::Zero();
  A(0, 2) = Fixed(1);
  A(1, 3) = Fixed(1);
  ztrack::Mat<Fixed, 4, 2> B = ztrack::Mat<Fixed, 4, 2>::Zero();
  B(2, 0) = Fixed(1);
  B(3, 1) = Fixed(1);
  ztrack::Mat<Fixed, 2, 4> K = ztrack::Mat<Fixed, 2, 4>::Zero();
  K(0, 0) = Fixed(4);
  K(0, 2) = Fixed(4);
  K(1, 1) = Fixed(4);
  K(1, 3) = Fixed(4);
  const ztrack::Mat<Fixed, 4, 4> Acl = A - B * K;
  LONGS_EQUAL(Fixed(-4).raw(), Acl(2, 0).raw());
  LONGS_EQUAL(Fixed(-4).raw(), Acl(3, 3).raw());
  LONGS_EQUAL(Fixed(1).raw(), Acl(0, 2).raw());
  const ztrack::Vec4<Fixed> x(Fixed(1), Fixed(-2), Fixed(0.5), Fixed(0.25));
  const ztrack::Vec4<Fixed> dx = Acl * x;
  LONGS_EQUAL(Fixed(0.5).raw(), dx(0).raw());
  LONGS_EQUAL(Fixed(-6).raw(), dx(2).raw());
  LONGS_EQUAL(Fixed(7).raw(), dx(3).raw());
  LONGS_EQUAL(0u, fx::flags());
  // A product outside the range inside a matrix expression is saturated and reported.
  const ztrack::Vec2<Fixed> big(Fixed(60000), Fixed(60000));
  CHECK_FALSE(big.squaredNorm().finite());
  LONGS_EQUAL(fx::kOverflow, fx::flags());
  fx::clear_flags();
}
