// Pins the eps-trajectory (eq:eps-trajectory, eq:reference_trajectory,
// eq:y_eps_r_heading_vel_omega_r) against finite differences of q_eps_r on the analytic
// references, and the pulling relation psi_r' = (v_eps_r/eps) sin(psi_eps_r - psi_r)
// of eq:trailer_dynamics.
#include <cmath>

#include "fd_stencil.hpp"
#include "scalar_testing.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;

TEST_GROUP(EpsTrajectory){};

struct Mismatch {
  double qd, qdd, omega, pull, speed;
};

template <class S, class Ref>
static Mismatch fd_mismatch(const Ref& r, S eps, S h) {
  Mismatch w{0, 0, 0, 0, 0};
  for (int i = 0; i < 40; ++i) {
    const S t = S(0.9) * S(i);
    const ztrack_test::RefStencil<S> d = ztrack_test::reference_stencil<S>(r, t, h);
    FlatStates<S> fm, f0, fp;
    EpsTrajectoryPoint<S> em, e0, ep;
    CHECK(eps_trajectory<S>(d.m, eps, S(0.1), fm, em) == Status::Ok);
    CHECK(eps_trajectory<S>(d.o, eps, S(0.1), f0, e0) == Status::Ok);
    CHECK(eps_trajectory<S>(d.p, eps, S(0.1), fp, ep) == Status::Ok);
    const S two_h = S(2) * h;
    w.qd = std::fmax(w.qd, ztrack_test::norm2((ep.q_m - em.q_m) / two_h - e0.qd_m_s));
    w.qdd = std::fmax(w.qdd, ztrack_test::norm2((ep.qd_m_s - em.qd_m_s) / two_h - e0.qdd_m_s2));
    w.omega = std::fmax(w.omega, std::fabs(ztrack_test::to_double(m::wrap_pi<S>(ep.psi_eps_r_rad - em.psi_eps_r_rad) /
                                                      two_h - e0.omega_eps_r_rad_s)));
    const S pull = e0.v_eps_r_m_s / eps * m::sin(e0.psi_eps_r_rad - f0.psi_r_rad);
    w.pull = std::fmax(w.pull, std::fabs(ztrack_test::to_double(pull - f0.omega_r_rad_s)));
    const S v2 = f0.v_r_m_s * f0.v_r_m_s + eps * eps * f0.omega_r_rad_s * f0.omega_r_rad_s;
    w.speed = std::fmax(w.speed, std::fabs(ztrack_test::to_double(e0.v_eps_r_m_s * e0.v_eps_r_m_s - v2)));
  }
  return w;
}

template <class S>
static void check_all(S eps, S h, double tol_fd, double tol_exact) {
  const reference::CircleReference<S> circle(Vec2<S>(S(0), S(0)), S(20), S(0.2), S(0));
  const reference::CosineReference<S> cosine(Vec2<S>(S(0), S(0)), S(4), S(5), S(0.4));
  const reference::LemniscateReference<S> lem(Vec2<S>(S(0), S(0)), S(25), S(0.15));
  const Mismatch ms[] = {fd_mismatch<S>(circle, eps, h), fd_mismatch<S>(cosine, eps, h),
                         fd_mismatch<S>(lem, eps, h)};
  for (const Mismatch& w : ms) {
    DOUBLES_EQUAL(0.0, w.qd, tol_fd);
    DOUBLES_EQUAL(0.0, w.qdd, tol_fd);
    DOUBLES_EQUAL(0.0, w.omega, tol_fd);
    DOUBLES_EQUAL(0.0, w.pull, tol_exact);
    DOUBLES_EQUAL(0.0, w.speed, tol_exact * 10);
  }
}

TEST(EpsTrajectory, DerivativesMatchFiniteDifferencesDouble) {
  check_all<double>(5.0, 1e-4, 1e-7, 1e-12);
  check_all<double>(1.0, 1e-4, 1e-7, 1e-12);
}

TEST(EpsTrajectory, DerivativesMatchFiniteDifferencesFloat) {
  check_all<float>(5.f, 2e-2f, 2e-3, 1e-5);
}

// Fixed, h = 1e-3 s: truncation h^2/6 |q'''| <= 1e-5 (double's 1e-7 at h = 1e-4 scaled by h^2);
// rounding: q_eps_r, its rates and psi_eps_r come out of a few dozen rounded operations on
// values <= 25 (the lemniscate), <= 64 ulp, and a central difference turns that into
// 64 ulp / h = 1.5e-5: tol_fd 2.5e-5. The identities (pull, speed) are 64 ulp times the
// factors v / eps <= 2: tol_exact 128 ulp = 3e-8 (speed: 10x, as for double and float).
TEST(EpsTrajectory, DerivativesMatchFiniteDifferencesFixed) {
  using ztrack::Fixed;
  const double ulp = ztrack_test::resolution<Fixed>();
  check_all<Fixed>(Fixed(5), Fixed(1) / Fixed(1000), 2.5e-5, 128 * ulp);
  check_all<Fixed>(Fixed(1), Fixed(1) / Fixed(1000), 2.5e-5, 128 * ulp);
  CHECK(ztrack::m::arith_status<Fixed>() == Status::Ok);
}

TEST(EpsTrajectory, LeadsTheReferenceByEps) {
  const reference::LineReference<double> line(Vec2<double>(1, 2), Vec2<double>(3, 4));
  ReferenceDerivatives<double> d;
  line.evaluate(2.0, d);
  FlatStates<double> f;
  EpsTrajectoryPoint<double> e;
  CHECK(eps_trajectory<double>(d, 5.0, 0.1, f, e) == Status::Ok);
  DOUBLES_EQUAL(7.0 + 3.0, e.q_m(0), 1e-12);   // x_r = (7, 10), 5 m along (0.6, 0.8)
  DOUBLES_EQUAL(10.0 + 4.0, e.q_m(1), 1e-12);
  DOUBLES_EQUAL(5.0, e.v_eps_r_m_s, 1e-12);
  DOUBLES_EQUAL(f.psi_r_rad, e.psi_eps_r_rad, 1e-12);
  DOUBLES_EQUAL(0.0, e.omega_eps_r_rad_s, 1e-12);
}

TEST(EpsTrajectory, InvalidEpsAndStationaryReferenceAreRefused) {
  ReferenceDerivatives<double> d;
  d.v_m_s << 1.0, 0.0;
  FlatStates<double> f;
  EpsTrajectoryPoint<double> e;
  CHECK(eps_trajectory<double>(d, 0.0, 0.1, f, e) == Status::InvalidArgument);
  CHECK(eps_trajectory<double>(d, -1.0, 0.1, f, e) == Status::InvalidArgument);
  CHECK(eps_trajectory<double>(d, std::nan(""), 0.1, f, e) == Status::InvalidArgument);
  d.v_m_s << 0.0, 0.0;
  CHECK(eps_trajectory<double>(d, 5.0, 0.1, f, e) == Status::ReferenceSpeedTooLow);
  DOUBLES_EQUAL(0.0, e.q_m.norm() + e.qd_m_s.norm() + e.qdd_m_s2.norm(), 0.0);
}
