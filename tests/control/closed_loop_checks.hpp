// Shared closed-loop assertions for the double and float test files.
#pragma once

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

}  // namespace cl
