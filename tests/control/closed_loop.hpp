// Closed-loop simulation harness for the tracker tests: a double-precision RK4 plant
// (unicycle or bicycle) driven by a tracker of Scalar S, either at a fixed control rate
// with zero-order hold between steps (the command converted to double by m::convert, so
// Fixed works too), or "continuously" (the tracker evaluated inside
// every RK4 stage, time carried as an extra state). Errors are measured in double
// against a double-precision copy of the reference.
#pragma once

#include <cmath>
#include <cstdio>

#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/unicycle.hpp"

namespace cl {

using ztrack::Status;
using ztrack::VecN;
namespace ctl = ztrack::control;
namespace mdl = ztrack::model;

enum class Plant { Unicycle, Bicycle };

/// How the loop is closed and for how long.
struct Scenario {
  Plant plant{Plant::Unicycle};
  bool continuous{false};  ///< tracker inside each RK4 stage (no ZOH)
  double t_end_s{100.0};
  double dt_ctrl_s{0.01};  ///< control period (continuous: RK4 step)
  int substeps{10};        ///< plant RK4 steps per control period (ZOH only)
  double tail_from_s{90.0};
  double wheelbase_m{2.5};
  double v_min_steer_m_s{0.5};
  double max_steer_rad{0.7};
  double max_steer_rate_rad_s{2.0};
};

/// Initial plant state; phi is used by the bicycle, omega by the unicycle.
struct Initial {
  double x_m, y_m, psi_rad, v_m_s, omega_rad_s, phi_rad;
};

/// Measured figures of one run.
struct Figures {
  double err_final_m{0};      ///< |x - x_r| at t_end
  double err_tail_max_m{0};   ///< max |x - x_r| over [tail_from, t_end]
  double err_max_m{0};        ///< max |x - x_r| over the run
  double eps_dev_tail_max_m{0};  ///< max ||x - x_r| - eps| over the tail (plain tracker)
  long not_ok_steps{0};       ///< tracker status != Ok
  long low_speed_steps{0};    ///< bicycle map in its low-speed mode
  long outside_region_steps{0};
  bool finite{true};
};

template <class S>
ctl::VehicleState<S> to_vehicle(const VecN<double, 6>& X, const Scenario& sc) {
  if (sc.plant == Plant::Unicycle) {
    return ctl::VehicleState<S>{S(X(0)), S(X(1)), S(X(2)), S(X(3)), S(X(4)), S(0)};
  }
  const double omega = X(3) * std::tan(X(4)) / sc.wheelbase_m;
  return ctl::VehicleState<S>{S(X(0)), S(X(1)), S(X(2)), S(X(3)), S(omega), S(X(4))};
}

/// Plant input (a, alpha) or (a, xi) for the tracker output; counts statuses into f.
template <class S>
void plant_input(const ctl::TrackerOutput<S>& o, const ctl::VehicleState<S>& xs, const Scenario& sc,
                 double& u0, double& u1, Figures* f) {
  if (sc.plant == Plant::Unicycle) {
    u0 = ztrack::m::convert<double>(o.a_m_s2);
    u1 = ztrack::m::convert<double>(o.alpha_rad_s2);
    if (f && o.status != Status::Ok) ++f->not_ok_steps;
  } else {
    const ctl::BicycleParams<S> bp{S(sc.wheelbase_m), S(sc.v_min_steer_m_s), S(sc.max_steer_rad),
                                   S(sc.max_steer_rate_rad_s)};
    const ctl::BicycleCommand<S> b = ctl::map_to_bicycle<S>(o, xs, bp);
    u0 = ztrack::m::convert<double>(b.a_m_s2);
    u1 = ztrack::m::convert<double>(b.xi_rad_s);
    if (f && b.status == Status::SpeedTooLowForSteering) ++f->low_speed_steps;
    if (f && b.status != Status::Ok && b.status != Status::SpeedTooLowForSteering) ++f->not_ok_steps;
  }
  if (f && !o.in_proven_region) ++f->outside_region_steps;
}

/// Plant state derivative (5 states) for input (u0, u1).
inline VecN<double, 5> plant_xdot(const VecN<double, 5>& x, double u0, double u1, const Scenario& sc) {
  if (sc.plant == Plant::Unicycle) return mdl::unicycle_derivative<double>(x, u0, u1);
  return mdl::bicycle_derivative<double>(x, sc.wheelbase_m, u0, u1);
}

/// Runs the closed loop and returns the figures. eps_m is used for eps_dev (plain tracker).
template <class S, class Tracker, class RefS, class RefD>
Figures run(const Tracker& trk, const RefS& ref_s, const RefD& ref_d, const Initial& x0,
            const Scenario& sc, double eps_m) {
  Figures f;
  VecN<double, 6> X;
  X << x0.x_m, x0.y_m, x0.psi_rad, x0.v_m_s,
      (sc.plant == Plant::Unicycle ? x0.omega_rad_s : x0.phi_rad), 0.0;
  const long steps = std::lround(sc.t_end_s / sc.dt_ctrl_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = double(k) * sc.dt_ctrl_s;
    ztrack::ReferenceDerivatives<double> d;
    ref_d.evaluate(t, d);
    const double err = std::hypot(X(0) - d.p_m(0), X(1) - d.p_m(1));
    if (!std::isfinite(err) || !X.allFinite()) {
      f.finite = false;
      break;
    }
    if (err > f.err_max_m) f.err_max_m = err;
    if (t >= sc.tail_from_s - 1e-9) {
      if (err > f.err_tail_max_m) f.err_tail_max_m = err;
      const double dev = std::fabs(err - eps_m);
      if (dev > f.eps_dev_tail_max_m) f.eps_dev_tail_max_m = dev;
    }
    f.err_final_m = err;
    if (k == steps) break;
    // Statuses are counted once per control period, from the state at its start.
    const ctl::VehicleState<S> xs = to_vehicle<S>(X, sc);
    const ctl::TrackerOutput<S> o = trk.step(ref_s, S(t), xs);
    double u0 = 0, u1 = 0;
    plant_input<S>(o, xs, sc, u0, u1, &f);
    if (sc.continuous) {
      auto fcl = [&](const VecN<double, 6>& Z) {
        const ctl::VehicleState<S> zs = to_vehicle<S>(Z, sc);
        const ctl::TrackerOutput<S> oz = trk.step(ref_s, S(Z(5)), zs);
        double v0 = 0, v1 = 0;
        plant_input<S>(oz, zs, sc, v0, v1, nullptr);
        VecN<double, 6> Zd;
        Zd.head<5>() = plant_xdot(VecN<double, 5>(Z.head<5>()), v0, v1, sc);
        Zd(5) = 1.0;
        return Zd;
      };
      X = mdl::rk4_step<double, 6>(fcl, X, sc.dt_ctrl_s);
    } else {
      const double h = sc.dt_ctrl_s / double(sc.substeps);
      auto fzoh = [&](const VecN<double, 5>& Z) { return plant_xdot(Z, u0, u1, sc); };
      VecN<double, 5> x5 = X.head<5>();
      for (int i = 0; i < sc.substeps; ++i) x5 = mdl::rk4_step<double, 5>(fzoh, x5, h);
      X.head<5>() = x5;
    }
    X(5) = double(k + 1) * sc.dt_ctrl_s;
  }
  return f;
}

/// One line of figures for the test log (the numbers quoted in docs/controller.md).
inline void print(const char* name, const Figures& f) {
  std::printf("\n  [fig] %-44s final %.3e m, tail max %.3e m, max %.2f m, |e|-eps tail %.3e m, "
              "not_ok %ld, low_speed %ld, outside_region %ld%s",
              name, f.err_final_m, f.err_tail_max_m, f.err_max_m, f.eps_dev_tail_max_m,
              f.not_ok_steps, f.low_speed_steps, f.outside_region_steps, f.finite ? "" : " NOT FINITE");
}

}  // namespace cl
