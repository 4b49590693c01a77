// Pins eq:reference_trajectory_flat_states: exact recovery of a unicycle's states and
// inputs from its position derivatives, finite differences along a lemniscate, and the
// refusal of v_r <= v_min (NOTES erratum 7).
#include <cmath>
#include <limits>

#include "fd_stencil.hpp"
#include "scalar_testing.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;

TEST_GROUP(FlatStates){};

// Position derivatives of a unicycle in state (psi, v, omega) with inputs (a, alpha, adot):
// p' = v u, p'' = a u + v w n, p''' = (adot - v w^2) u + (2 a w + v alpha) n.
static ReferenceDerivatives<double> unicycle_derivs(double psi, double v, double w, double a,
                                                    double alpha, double adot) {
  const Vec2<double> u(std::cos(psi), std::sin(psi)), n(-std::sin(psi), std::cos(psi));
  ReferenceDerivatives<double> d;
  d.p_m << 3.0, -4.0;
  d.v_m_s = v * u;
  d.a_m_s2 = a * u + v * w * n;
  d.j_m_s3 = (adot - v * w * w) * u + (2 * a * w + v * alpha) * n;
  return d;
}

TEST(FlatStates, RecoversUnicycleStatesAndInputsExactly) {
  for (int i = 0; i < 12; ++i) {
    const double psi = -3.0 + 0.5 * i, v = 0.3 + 0.7 * i, w = 0.5 - 0.09 * i;
    const double a = 0.2 * i - 1.0, alpha = 0.05 * i - 0.3;
    FlatStates<double> f;
    CHECK(flat_states<double>(unicycle_derivs(psi, v, w, a, alpha, 0.7), 0.1, f) == Status::Ok);
    DOUBLES_EQUAL(std::remainder(psi, 2 * 3.14159265358979323846), f.psi_r_rad, 1e-12);
    DOUBLES_EQUAL(v, f.v_r_m_s, 1e-12);
    DOUBLES_EQUAL(a, f.a_r_m_s2, 1e-12);
    DOUBLES_EQUAL(w, f.omega_r_rad_s, 1e-12);
    DOUBLES_EQUAL(alpha, f.alpha_r_rad_s2, 1e-11);
  }
}

template <class S>
static double fd_mismatch(S h) {
  const reference::LemniscateReference<S> r(Vec2<S>(S(0), S(0)), S(25), S(0.15));
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    const S t = S(1.1) * S(i);
    const ztrack_test::RefStencil<S> d = ztrack_test::reference_stencil<S>(r, t, h);
    FlatStates<S> fm, f0, fp;
    CHECK(flat_states<S>(d.m, S(0.1), fm) == Status::Ok);
    CHECK(flat_states<S>(d.o, S(0.1), f0) == Status::Ok);
    CHECK(flat_states<S>(d.p, S(0.1), fp) == Status::Ok);
    const S two_h = S(2) * h;
    worst = std::fmax(worst, std::fabs(ztrack_test::to_double(m::wrap_pi<S>(fp.psi_r_rad - fm.psi_r_rad) / two_h -
                                              f0.omega_r_rad_s)));
    worst = std::fmax(worst, std::fabs(ztrack_test::to_double((fp.v_r_m_s - fm.v_r_m_s) / two_h - f0.a_r_m_s2)));
    worst = std::fmax(worst, std::fabs(ztrack_test::to_double((fp.omega_r_rad_s - fm.omega_r_rad_s) / two_h -
                                              f0.alpha_r_rad_s2)));
  }
  return worst;
}

TEST(FlatStates, DerivativesOfFlatStatesMatchFiniteDifferences) {
  DOUBLES_EQUAL(0.0, fd_mismatch<double>(1e-4), 1e-8);
  DOUBLES_EQUAL(0.0, fd_mismatch<float>(1e-2f), 5e-4);  // float: FD noise ~ 1e-7 / 1e-2
  // Fixed, h = 2^-10 s (exact in Q31.32): the flat states carry <= 16 ulp each (atan2 2 ulp,
  // v = hypot 0.5 ulp, omega and alpha quotients of products of derivatives <= 6 m/s^k), so a
  // central difference has rounding noise <= 2 * 16 ulp / (2 h) = 2^14 ulp = 3.8e-6, and the
  // truncation h^2 / 6 |d3f/dt3| <= 1.6e-7 on the lemniscate (|d3f/dt3| <= 1 there): 1e-5
  // (measured 5.2e-7).
  DOUBLES_EQUAL(0.0, fd_mismatch<Fixed>(Fixed::from_raw(std::int64_t{1} << 22)), 1e-5);
}

TEST(FlatStates, StationaryOrSlowReferenceIsRefusedWithZeros) {
  FlatStates<double> f;
  f.psi_r_rad = 9.0;
  ReferenceDerivatives<double> d;  // all zero: v_r = 0
  CHECK(flat_states<double>(d, 0.0, f) == Status::ReferenceSpeedTooLow);
  DOUBLES_EQUAL(0.0, std::fabs(f.psi_r_rad) + std::fabs(f.v_r_m_s) + std::fabs(f.a_r_m_s2) +
                         std::fabs(f.omega_r_rad_s) + std::fabs(f.alpha_r_rad_s2), 0.0);
  d.v_m_s << 0.05, 0.0;  // below the threshold
  d.a_m_s2 << 0.0, 1.0;
  CHECK(flat_states<double>(d, 0.1, f) == Status::ReferenceSpeedTooLow);
  DOUBLES_EQUAL(0.0, f.omega_r_rad_s, 0.0);
  d.v_m_s << 0.2, 0.0;  // above it
  CHECK(flat_states<double>(d, 0.1, f) == Status::Ok);
  DOUBLES_EQUAL(5.0, f.omega_r_rad_s, 1e-12);  // (xd ydd) / v^2 = 0.2 / 0.04
  ReferenceDerivatives<float> df;  // float, v = 0
  FlatStates<float> ff;
  CHECK(flat_states<float>(df, 0.f, ff) == Status::ReferenceSpeedTooLow);
  CHECK(m::isfinite(ff.alpha_r_rad_s2));
  ReferenceDerivatives<Fixed> dq;  // Fixed, v = 0: refused, no division by zero flagged
  FlatStates<Fixed> fq;
  fixed::clear_flags();
  CHECK(flat_states<Fixed>(dq, Fixed(0), fq) == Status::ReferenceSpeedTooLow);
  CHECK(m::isfinite(fq.alpha_r_rad_s2));
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

TEST(FlatStates, NonFiniteInputIsRefused) {
  ReferenceDerivatives<double> d;
  d.v_m_s << 1.0, 0.0;
  d.j_m_s3 << std::numeric_limits<double>::quiet_NaN(), 0.0;
  FlatStates<double> f;
  CHECK(flat_states<double>(d, 0.1, f) == Status::NotFinite);
  DOUBLES_EQUAL(0.0, f.v_r_m_s, 0.0);
}
