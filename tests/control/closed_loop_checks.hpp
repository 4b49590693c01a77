// Shared closed-loop assertions for the double and float test files.
#pragma once

#include <cstddef>
#include <cstdio>

#include "closed_loop_cases.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

namespace cl {

/// Gains from the double pole at -2 (critically damped): k_p = 4, k_d = 4.
constexpr double kKp = 4.0;
constexpr double kKd = 4.0;

inline Scenario scenario(Plant p, bool continuous) {
  Scenario sc;
  sc.plant = p;
  sc.continuous = continuous;
  sc.t_end_s = 100.0;
  sc.tail_from_s = 90.0;
  sc.dt_ctrl_s = 1e-2;  // continuous: closed-loop RK4 step; ZOH: 100 Hz control rate
  sc.substeps = 2;      // ZOH: plant RK4 steps of 5 ms per control period
  return sc;
}

/// Zero-error tracking of reference k: tail error (last 10 s of 100 s) below tol_cont with the
/// tracker inside the integrator and below tol_zoh at 100 Hz zero-order hold.
template <class S>
void check_zero_error(RefKind k, Plant p, double eps_m, double tol_cont, double tol_zoh,
                      const char* scalar_name) {
  char label[96];
  const char* plant = p == Plant::Unicycle ? "unicycle" : "bicycle";
  const Figures fc = run_case<S, ctl::ZeroErrorTracker>(k, scenario(p, true), eps_m, kKp, kKd);
  std::snprintf(label, sizeof label, "zero-error %s %s eps=%g %s continuous", name(k), plant, eps_m,
                scalar_name);
  print(label, fc);
  const Figures fz = run_case<S, ctl::ZeroErrorTracker>(k, scenario(p, false), eps_m, kKp, kKd);
  std::snprintf(label, sizeof label, "zero-error %s %s eps=%g %s 100Hz-ZOH", name(k), plant, eps_m,
                scalar_name);
  print(label, fz);
  CHECK(fc.finite);
  CHECK(fz.finite);
  CHECK(fc.err_max_m > 4.0);  // it really started several metres off
  DOUBLES_EQUAL(0.0, fc.err_tail_max_m, tol_cont);
  DOUBLES_EQUAL(0.0, fz.err_tail_max_m, tol_zoh);
  LONGS_EQUAL(0, fc.not_ok_steps);
  LONGS_EQUAL(0, fz.not_ok_steps);
}

/// Plain eps-tracking (lem:converge_unicycle): | |x - x_r| - eps | below tol over the tail.
template <class S>
void check_plain(RefKind k, double eps_m, double tol, const char* scalar_name) {
  char label[96];
  const Figures f = run_case<S, ctl::PlainEpsTracker>(k, scenario(Plant::Unicycle, false), eps_m,
                                                      kKp, kKd);
  std::snprintf(label, sizeof label, "plain %s unicycle eps=%g %s 100Hz-ZOH", name(k), eps_m,
                scalar_name);
  print(label, f);
  CHECK(f.finite);
  DOUBLES_EQUAL(eps_m, f.err_final_m, tol);
  DOUBLES_EQUAL(0.0, f.eps_dev_tail_max_m, tol);
}

/// Bicycle starting at rest (v = 0, phi = 0), 5 m off, heading error 60..80 degrees: passes
/// through the low-speed mode and converges.
template <class S>
void check_bicycle_from_rest(RefKind k, double eps_m, double tol_cont, double tol_zoh,
                             const char* scalar_name) {
  char label[96];
  for (int cont = 1; cont >= 0; --cont) {
    const Scenario sc = scenario(Plant::Bicycle, cont == 1);
    const Figures f = with_reference<double>(k, [&](const auto&, const auto& rd) {
      Initial x0 = standard_start(k, rd);
      x0.v_m_s = 0.0;
      return run_case<S, ctl::ZeroErrorTracker>(k, sc, eps_m, kKp, kKd, &x0);
    });
    std::snprintf(label, sizeof label, "bicycle from rest %s eps=%g %s %s", name(k), eps_m,
                  scalar_name, cont ? "continuous" : "100Hz-ZOH");
    print(label, f);
    CHECK(f.finite);
    CHECK(f.low_speed_steps > 0);  // the low-speed mode was used
    DOUBLES_EQUAL(0.0, f.err_tail_max_m, cont ? tol_cont : tol_zoh);
  }
}

/// Bicycle at rest 5 m off at (-3, 4) m with +80 and -80 degrees of heading error: both turn
/// directions of the low-speed mode (the -80 degree start on the circle did not converge when
/// the low-speed steering target ignored the tracker's alpha).
template <class S>
void check_bicycle_from_rest_both_turns(RefKind k, double eps_m, double tol_cont, double tol_zoh,
                                        const char* scalar_name) {
  char label[96];
  for (const double dpsi_deg : {80.0, -80.0}) {
    for (int cont = 1; cont >= 0; --cont) {
      const Scenario sc = scenario(Plant::Bicycle, cont == 1);
      const Figures f = with_reference<double>(k, [&](const auto&, const auto& rd) {
        const Initial x0 = offset_start(rd, -3.0, 4.0, deg(dpsi_deg), 0.0);
        return run_case<S, ctl::ZeroErrorTracker>(k, sc, eps_m, kKp, kKd, &x0);
      });
      std::snprintf(label, sizeof label, "bicycle from rest %s %+g deg eps=%g %s %s", name(k),
                    dpsi_deg, eps_m, scalar_name, cont ? "continuous" : "100Hz-ZOH");
      print(label, f);
      CHECK(f.finite);
      CHECK(f.low_speed_steps > 0);
      DOUBLES_EQUAL(0.0, f.err_tail_max_m, cont ? tol_cont : tol_zoh);
    }
  }
}

/// Tolerances and log name of one Scalar's closed-loop suite.
struct Suite {
  double tol_cont_m;        ///< tail error bound with the tracker inside the integrator
  double tol_zoh_m;         ///< tail error bound at 100 Hz zero-order hold
  const char* scalar_name;  ///< "double" or "float" in the [fig] lines
};

/// check_zero_error at eps = 5 m and at eps = 1 m.
template <class S>
void check_zero_error_both_eps(const Suite& s, RefKind k, Plant p) {
  check_zero_error<S>(k, p, 5.0, s.tol_cont_m, s.tol_zoh_m, s.scalar_name);
  check_zero_error<S>(k, p, 1.0, s.tol_cont_m, s.tol_zoh_m, s.scalar_name);
}

/// check_plain on each of the four references, for each eps of eps_m in turn, within tol_m.
template <class S, std::size_t N>
void check_plain_all_references(const Suite& s, const double (&eps_m)[N], double tol_m) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) {
    for (const double e : eps_m) check_plain<S>(k, e, tol_m, s.scalar_name);
  }
}

}  // namespace cl

/// TEST(GROUP, ZeroError<PLANT><REF>): zero-error tracking at eps = 5 m and 1 m in Scalar S.
#define ZT_CL_ZERO_ERROR_TEST(GROUP, S, SUITE, PLANT, REF)                                         \
  TEST(GROUP, ZeroError##PLANT##REF) {                                                             \
    cl::check_zero_error_both_eps<S>(SUITE, cl::RefKind::REF, cl::Plant::PLANT);                   \
  }

/// The four zero-error TESTs of one plant (line, circle, cosine, lemniscate).
#define ZT_CL_ZERO_ERROR_TESTS(GROUP, S, SUITE, PLANT)                                             \
  ZT_CL_ZERO_ERROR_TEST(GROUP, S, SUITE, PLANT, Line)                                              \
  ZT_CL_ZERO_ERROR_TEST(GROUP, S, SUITE, PLANT, Circle)                                            \
  ZT_CL_ZERO_ERROR_TEST(GROUP, S, SUITE, PLANT, Cosine)                                            \
  ZT_CL_ZERO_ERROR_TEST(GROUP, S, SUITE, PLANT, Lemniscate)

/// TEST(GROUP, BicycleStartingAtRestConverges<REF>): check_bicycle_from_rest at eps = 5 m.
#define ZT_CL_FROM_REST_TEST(GROUP, S, SUITE, REF)                                                 \
  TEST(GROUP, BicycleStartingAtRestConverges##REF) {                                               \
    cl::check_bicycle_from_rest<S>(cl::RefKind::REF, 5.0, (SUITE).tol_cont_m, (SUITE).tol_zoh_m,   \
                                   (SUITE).scalar_name);                                           \
  }

/// The four from-rest TESTs (line, circle, cosine, lemniscate).
#define ZT_CL_FROM_REST_TESTS(GROUP, S, SUITE)                                                     \
  ZT_CL_FROM_REST_TEST(GROUP, S, SUITE, Line)                                                      \
  ZT_CL_FROM_REST_TEST(GROUP, S, SUITE, Circle)                                                    \
  ZT_CL_FROM_REST_TEST(GROUP, S, SUITE, Cosine)                                                    \
  ZT_CL_FROM_REST_TEST(GROUP, S, SUITE, Lemniscate)

/// TEST(GROUP, BicycleFromRestBothTurnDirections<REF>): +80 and -80 degrees at eps = 5 m.
#define ZT_CL_BOTH_TURNS_TEST(GROUP, S, SUITE, REF)                                                \
  TEST(GROUP, BicycleFromRestBothTurnDirections##REF) {                                            \
    cl::check_bicycle_from_rest_both_turns<S>(cl::RefKind::REF, 5.0, (SUITE).tol_cont_m,           \
                                              (SUITE).tol_zoh_m, (SUITE).scalar_name);             \
  }
