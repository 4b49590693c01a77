// Reverse tracking (docs/controller.md, "Reverse"): references driven backwards (direction -1)
// are tracked by the mirrored vehicle (heading + pi, speed -v, steering -phi), the eps-point on
// the side of travel (eps behind the rear axle). Pinned here:
//   the mirror identity: the reverse step equals the forward step on the mirrored state with
//     a -> -a (alpha unchanged), and the eps-point lies behind the vehicle;
//   zero steady-state error on an analytic reverse line and reverse circle: the continuous-time
//     loop (tracker in every RK4 stage) below 1e-6 m, 100 Hz ZOH below 1 mm, unicycle and bicycle,
//     the vehicle reversing throughout (v < 0);
//   the product controller (app::TrackingController, midpoint discretisation) with the plant in
//     reverse gear (loop::BicyclePlant, gear -1 from the command) at 100 Hz below 1 mm.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "closed_loop.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using cl::Figures;
using cl::Initial;
using cl::Plant;
using cl::Scenario;
using ztrack::Status;
using ztrack::Vec2;
namespace ctl = ztrack::control;
namespace ref = ztrack::reference;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Line driven backwards at 3 m/s towards -x (vehicle heading +x), circle r = 15 m driven
// backwards counter-clockwise at 3 m/s (vehicle heading against the tangent).
template <class S>
ref::ReverseLineReference<S> rev_line() {
  return ref::ReverseLineReference<S>(ref::LineReference<S>(Vec2<S>(S(0), S(0)), Vec2<S>(S(-3), S(0))));
}
template <class S>
ref::ReverseCircleReference<S> rev_circle() {
  return ref::ReverseCircleReference<S>(ref::CircleReference<S>(Vec2<S>(S(0), S(0)), S(15), S(0.2), S(0)));
}

// A start off the reference: offset (dx, dy), heading against dx_r/dt plus dpsi, reversing at
// v_scale |v_r|.
template <class R>
Initial reverse_start(const R& r, double dx, double dy, double dpsi, double v_scale) {
  ztrack::ReferenceDerivatives<double> d;
  r.evaluate(0.0, d);
  const double psi = std::atan2(d.v_m_s(1), d.v_m_s(0)) + kPi + dpsi;
  return Initial{d.p_m(0) + dx, d.p_m(1) + dy, psi, -v_scale * d.v_m_s.norm(), 0.0, 0.0};
}

Scenario scenario(Plant p, bool continuous) {
  Scenario sc;
  sc.plant = p;
  sc.continuous = continuous;
  sc.t_end_s = 60.0;
  sc.tail_from_s = 50.0;
  sc.dt_ctrl_s = continuous ? 0.005 : 0.01;
  sc.max_steer_rad = 0.7;
  sc.max_steer_rate_rad_s = 2.0;
  return sc;
}

template <class R>
Figures run_reverse(const R& rs, const Initial& x0, const Scenario& sc) {
  ctl::ZeroErrorTracker<double> trk;
  CHECK_TRUE(trk.configure(ctl::EpsTrackerParams<double>{1.0, 4.0, 4.0, 0.1}) == Status::Ok);
  return cl::run<double>(trk, rs, rs, x0, sc, 1.0);
}

void check_figures(const char* name, const Figures& f, double tol_m) {
  cl::print(name, f);
  CHECK_TRUE(f.finite);
  CHECK_EQUAL(0L, f.not_ok_steps);
  CHECK_TRUE(f.err_tail_max_m < tol_m);
}

}  // namespace

TEST_GROUP(ReverseTracking){};

TEST(ReverseTracking, MirrorIdentityAndEpsPointBehind) {
  ctl::ZeroErrorTracker<double> trk;
  CHECK_TRUE(trk.configure(ctl::EpsTrackerParams<double>{1.5, 4.0, 4.0, 0.1}) == Status::Ok);
  const ref::CircleReference<double> fwd(Vec2<double>(1, 2), 12.0, 0.25, 0.3);
  const ref::ReverseCircleReference<double> rev(fwd);
  const ctl::VehicleState<double> x = ctl::bicycle_vehicle_state<double>(11.0, 6.0, 2.0, -2.5, 0.1, 2.5);
  const ctl::TrackerOutput<double> o = trk.step(rev, 1.3, x);
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  LONGS_EQUAL(-1, int(o.direction));
  // The forward vehicle that moves as the reversing one: heading + pi, speed -v, steering -phi.
  const ctl::VehicleState<double> xm{x.x_m, x.y_m, x.psi_rad + kPi, -x.v_m_s, x.omega_rad_s, -x.phi_rad};
  const ctl::TrackerOutput<double> of = trk.step(fwd, 1.3, xm);
  CHECK_EQUAL(int(Status::Ok), int(of.status));
  LONGS_EQUAL(1, int(of.direction));
  DOUBLES_EQUAL(-of.a_m_s2, o.a_m_s2, 1e-12);
  DOUBLES_EQUAL(of.alpha_rad_s2, o.alpha_rad_s2, 1e-12);
  // eps-point eps behind the rear axle (on the side of travel).
  DOUBLES_EQUAL(x.x_m - 1.5 * std::cos(x.psi_rad), o.q_eps_m(0), 1e-12);
  DOUBLES_EQUAL(x.y_m - 1.5 * std::sin(x.psi_rad), o.q_eps_m(1), 1e-12);
  // Reported reference heading: the vehicle's (against dx_r/dt), speed negative.
  ztrack::ReferenceDerivatives<double> d;
  fwd.evaluate(1.3, d);
  DOUBLES_EQUAL(0.0, std::remainder(o.psi_r_rad - std::atan2(d.v_m_s(1), d.v_m_s(0)) - kPi, 2 * kPi), 1e-12);
  DOUBLES_EQUAL(-d.v_m_s.norm(), o.v_r_m_s, 1e-12);
  // The same vehicle on the forward reference is tracked forward (the eps-point ahead).
  const ctl::TrackerOutput<double> ofx = trk.step(fwd, 1.3, x);
  DOUBLES_EQUAL(x.x_m + 1.5 * std::cos(x.psi_rad), ofx.q_eps_m(0), 1e-12);
}

TEST(ReverseTracking, LineContinuousUnicycleAndBicycle) {
  const auto r = rev_line<double>();
  const Initial x0 = reverse_start(r, 1.0, -1.5, 0.3, 0.5);
  check_figures("reverse line, unicycle, continuous", run_reverse(r, x0, scenario(Plant::Unicycle, true)), 1e-6);
  check_figures("reverse line, bicycle, continuous", run_reverse(r, x0, scenario(Plant::Bicycle, true)), 1e-6);
}

TEST(ReverseTracking, CircleContinuousUnicycleAndBicycle) {
  const auto r = rev_circle<double>();
  const Initial x0 = reverse_start(r, -1.0, 1.0, -0.3, 0.5);
  check_figures("reverse circle, unicycle, continuous", run_reverse(r, x0, scenario(Plant::Unicycle, true)), 1e-6);
  check_figures("reverse circle, bicycle, continuous", run_reverse(r, x0, scenario(Plant::Bicycle, true)), 1e-6);
}

TEST(ReverseTracking, LineAndCircle100HzZoh) {
  const auto rl = rev_line<double>();
  const auto rc = rev_circle<double>();
  check_figures("reverse line, bicycle, 100 Hz ZOH",
                run_reverse(rl, reverse_start(rl, 1.0, -1.5, 0.3, 0.5), scenario(Plant::Bicycle, false)), 1e-3);
  check_figures("reverse circle, bicycle, 100 Hz ZOH",
                run_reverse(rc, reverse_start(rc, -1.0, 1.0, -0.3, 0.5), scenario(Plant::Bicycle, false)), 1e-3);
  check_figures("reverse circle, unicycle, 100 Hz ZOH",
                run_reverse(rc, reverse_start(rc, -1.0, 1.0, -0.3, 0.5), scenario(Plant::Unicycle, false)), 1e-3);
}

namespace {

// The product controller on the plant in reverse gear at 100 Hz: largest error over the tail.
template <class R>
double product_tail_error(const R& r, const Initial& x0, ztrack::app::Discretisation disc, int& not_reverse) {
  ztrack::app::ControllerParams<double> p;
  p.discretisation = disc;
  p.eps.eps_m = 1.0;
  p.eps.k_p = 4.0;
  p.eps.k_d = 4.0;
  ztrack::app::TrackingController<double, R> ctl_app;
  CHECK_TRUE(ctl_app.configure(p) == Status::Ok);
  CHECK_TRUE(ctl_app.start(r, 0) == Status::Ok);
  ztrack::loop::BicyclePlant<double> plant;
  CHECK_TRUE(plant.configure(ztrack::loop::BicyclePlantParams<double>{}) == Status::Ok);
  ztrack::loop::BicyclePlantState<double> s0;
  s0.x_m = x0.x_m;
  s0.y_m = x0.y_m;
  s0.psi_rad = x0.psi_rad;
  s0.v_m_s = x0.v_m_s;
  s0.gear = -1;
  plant.reset(s0);
  double tail = 0.0;
  not_reverse = 0;
  for (long k = 0; k <= 6000; ++k) {
    const auto& s = plant.state();
    ztrack::ReferenceDerivatives<double> d;
    r.evaluate(double(k) * 0.01, d);
    if (k >= 5000) tail = std::max(tail, std::hypot(s.x_m - d.p_m(0), s.y_m - d.p_m(1)));
    if (!(s.v_m_s < 0.0) || s.gear != -1) ++not_reverse;
    const ztrack::app::Measurement<double> meas{s.x_m, s.y_m, s.psi_rad, s.v_m_s, s.steer_rad};
    const ztrack::app::ControllerOutput<double> o = ctl_app.step(k * 10000, meas);
    CHECK_TRUE(o.status == Status::Ok || o.status == Status::SpeedTooLowForSteering);
    LONGS_EQUAL(-1, int(o.cmd.gear));
    CHECK_TRUE(plant.advance(o.cmd, 0.01) == Status::Ok);
  }
  return tail;
}

}  // namespace

TEST(ReverseTracking, ProductControllerReverseGear100Hz) {
  const auto rl = rev_line<double>();
  const auto rc = rev_circle<double>();
  int nr = 0;
  const double el = product_tail_error(rl, reverse_start(rl, 0.5, -0.5, 0.1, 0.8), ztrack::app::Discretisation::Midpoint, nr);
  LONGS_EQUAL(0, nr);
  const double ec = product_tail_error(rc, reverse_start(rc, -0.5, 0.5, -0.1, 0.8), ztrack::app::Discretisation::Midpoint, nr);
  LONGS_EQUAL(0, nr);
  const double ecz = product_tail_error(rc, reverse_start(rc, -0.5, 0.5, -0.1, 0.8), ztrack::app::Discretisation::Zoh, nr);
  std::printf("\n  [fig] product controller, reverse gear, 100 Hz: line %.3e m, circle %.3e m (midpoint), "
              "circle %.3e m (zoh)", el, ec, ecz);
  CHECK_TRUE(el < 1e-3);
  CHECK_TRUE(ec < 1e-3);
  CHECK_TRUE(ecz < 1e-3);
}
