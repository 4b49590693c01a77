// Pins the analytic references: each returned derivative equals the central finite
// difference of the one below it (p -> v -> a -> j), for double, float and Fixed, plus the
// error paths (non-finite time, stationary point).
#include <cmath>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::reference;

TEST_GROUP(AnalyticReference){};

// Max over t in [0, 30] s of |FD(lower) - higher| for all three derivative levels.
template <class S, class Ref>
static double max_fd_mismatch(const Ref& r, S h) {
  double worst = 0;
  for (int i = 0; i <= 60; ++i) {
    const S t = S(0.5) * S(i);
    ReferenceDerivatives<S> dp, dm, d;
    CHECK(r.evaluate(t + h, dp) == Status::Ok);
    CHECK(r.evaluate(t - h, dm) == Status::Ok);
    CHECK(r.evaluate(t, d) == Status::Ok);
    const Vec2<S> fv = (dp.p_m - dm.p_m) / (S(2) * h);
    const Vec2<S> fa = (dp.v_m_s - dm.v_m_s) / (S(2) * h);
    const Vec2<S> fj = (dp.a_m_s2 - dm.a_m_s2) / (S(2) * h);
    worst = std::fmax(worst, ztrack_test::norm2(fv - d.v_m_s));
    worst = std::fmax(worst, ztrack_test::norm2(fa - d.a_m_s2));
    worst = std::fmax(worst, ztrack_test::norm2(fj - d.j_m_s3));
  }
  return worst;
}

template <class S>
struct Set {
  LineReference<S> line{Vec2<S>(S(1), S(2)), Vec2<S>(S(4), S(1))};
  CircleReference<S> circle{Vec2<S>(S(3), S(-1)), S(20), S(0.2), S(0.3)};
  CircleReference<S> circle_cw{Vec2<S>(S(0), S(0)), S(10), S(-0.4), S(1)};
  CosineReference<S> cosine{Vec2<S>(S(0), S(0)), S(4), S(5), S(0.4)};
  LemniscateReference<S> lemniscate{Vec2<S>(S(0), S(0)), S(25), S(0.15)};
};

TEST(AnalyticReference, DerivativesMatchFiniteDifferencesDouble) {
  const Set<double> s;
  const double h = 1e-4, tol = 1e-6;  // central-difference truncation ~ h^2 |x^(4)| < 1e-7
  DOUBLES_EQUAL(0.0, max_fd_mismatch<double>(s.line, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<double>(s.circle, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<double>(s.circle_cw, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<double>(s.cosine, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<double>(s.lemniscate, h), tol);
}

TEST(AnalyticReference, DerivativesMatchFiniteDifferencesFloat) {
  const Set<float> s;
  // Positions of ~100 m carry ~1e-5 m of rounding; h = 0.05 s keeps FD noise ~2e-4 and
  // truncation h^2/6 |x^(4)| ~ 1e-4.
  const float h = 0.05f;
  const double tol = 2e-3;
  DOUBLES_EQUAL(0.0, max_fd_mismatch<float>(s.line, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<float>(s.circle, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<float>(s.cosine, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<float>(s.lemniscate, h), tol);
}

TEST(AnalyticReference, DerivativesMatchFiniteDifferencesFixed) {
  const Set<Fixed> s;
  // Q31.32 rounds absolutely (ulp 2^-32 = 2.3e-10): a position, velocity or acceleration of
  // these references is a few products of sin/cos (<= 2 ulp each, docs/fixed-point.md) by
  // amplitudes <= 25 and frequencies <= 0.4: <= 2^7 ulp. With h = 2^-10 s (exact) the
  // central difference's noise is 2 * 2^7 ulp / (2 h) = 2^17 ulp = 3e-5, its truncation
  // h^2 / 6 |x^(4)| <= 2e-7; tol 1e-4 (float's is 2e-3, double's 1e-6). Measured: line 0,
  // circle 4.0e-6, clockwise circle 1.9e-6, cosine 7.8e-7, lemniscate 4.7e-6.
  const Fixed h = Fixed::from_raw(std::int64_t{1} << 22);
  const double tol = 1e-4;
  DOUBLES_EQUAL(0.0, max_fd_mismatch<Fixed>(s.line, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<Fixed>(s.circle, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<Fixed>(s.circle_cw, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<Fixed>(s.cosine, h), tol);
  DOUBLES_EQUAL(0.0, max_fd_mismatch<Fixed>(s.lemniscate, h), tol);
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

TEST(AnalyticReference, ClosedFormValues) {
  ReferenceDerivatives<double> d;
  const CircleReference<double> c(Vec2<double>(3, -1), 20, 0.2, 0.0);
  CHECK(c.evaluate(0.0, d) == Status::Ok);
  DOUBLES_EQUAL(23.0, d.p_m(0), 1e-12);
  DOUBLES_EQUAL(-1.0, d.p_m(1), 1e-12);
  DOUBLES_EQUAL(4.0, d.v_m_s.norm(), 1e-12);            // speed r |w|
  DOUBLES_EQUAL(0.8, d.a_m_s2.norm(), 1e-12);           // centripetal r w^2
  const LemniscateReference<double> l(Vec2<double>(0, 0), 25, 0.15);
  const double quarter = 3.14159265358979323846 / 2 / 0.15;
  CHECK(l.evaluate(quarter, d) == Status::Ok);          // tip of the right lobe
  DOUBLES_EQUAL(25.0, d.p_m(0), 1e-12);
  DOUBLES_EQUAL(0.0, d.p_m(1), 1e-12);
  DOUBLES_EQUAL(25 * 0.15, d.v_m_s.norm(), 1e-12);      // minimum speed a |w|
  const LineReference<double> ln(Vec2<double>(1, 2), Vec2<double>(4, 1));
  CHECK(ln.evaluate(2.0, d) == Status::Ok);
  DOUBLES_EQUAL(9.0, d.p_m(0), 1e-12);
  DOUBLES_EQUAL(4.0, d.p_m(1), 1e-12);
  DOUBLES_EQUAL(0.0, d.a_m_s2.norm() + d.j_m_s3.norm(), 0.0);
}

TEST(AnalyticReference, NonFiniteTimeIsRefusedWithZeroedOutput) {
  ReferenceDerivatives<double> d;
  d.p_m << 7, 7;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const CosineReference<double> c(Vec2<double>(0, 0), 4, 5, 0.4);
  CHECK(c.evaluate(nan, d) == Status::NotFinite);
  DOUBLES_EQUAL(0.0, d.p_m.norm() + d.v_m_s.norm(), 0.0);
  const LemniscateReference<float> l(Vec2<float>(0, 0), 25.f, 0.15f);
  ReferenceDerivatives<float> df;
  CHECK(l.evaluate(std::numeric_limits<float>::infinity(), df) == Status::NotFinite);
  const CircleReference<double> bad(Vec2<double>(0, 0), nan, 0.2, 0.0);
  CHECK(bad.evaluate(1.0, d) == Status::NotFinite);
}

TEST(AnalyticReference, StationaryPointHasZeroDerivatives) {
  const StationaryReference<double> s(Vec2<double>(5, -3));
  ReferenceDerivatives<double> d;
  CHECK(s.evaluate(12.0, d) == Status::Ok);
  DOUBLES_EQUAL(5.0, d.p_m(0), 0.0);
  DOUBLES_EQUAL(-3.0, d.p_m(1), 0.0);
  DOUBLES_EQUAL(0.0, d.v_m_s.norm() + d.a_m_s2.norm() + d.j_m_s3.norm(), 0.0);
}
