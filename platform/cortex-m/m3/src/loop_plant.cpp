// Plant translation unit of the Cortex-M3 closed loop (include/ztrack_fw_m3/loop.hpp): the
// kinematic bicycle of eq:ackermann_dynamic_state_equations (model/bicycle.hpp) in double,
// RK4 at 1 kHz, wheelbase 2.5 m. Soft-float on the M3 (this object is not nm-checked). Its
// sin, cos and tan are the fixed-point primitives of the rounded argument, so that every IEEE
// double target computes the same bits (libm's last bits differ between glibc and newlib).
#include <cstdint>

#include "ztrack/math/fixed.hpp"
#include "ztrack_fw_m3/loop.hpp"

namespace ztrack_fw_m3 {
namespace {

struct State {
  double x, y, psi, v, phi;
};
State g_x;
constexpr double kWheelbase = 2.5;
constexpr double kMaxSteer = 0.6;

double fsin(double a) { return ztrack::fixed::sin(ztrack::Fixed(a)).to_double(); }
double fcos(double a) { return ztrack::fixed::cos(ztrack::Fixed(a)).to_double(); }
double ftan(double a) { return ztrack::fixed::tan(ztrack::Fixed(a)).to_double(); }

State deriv(const State& s, double a, double xi) {
  return State{s.v * fcos(s.psi), s.v * fsin(s.psi), s.v / kWheelbase * ftan(s.phi), a, xi};
}
State axpy(const State& s, double h, const State& d) {
  return State{s.x + h * d.x, s.y + h * d.y, s.psi + h * d.psi, s.v + h * d.v, s.phi + h * d.phi};
}
std::int64_t raw_of(double v) { return ztrack::Fixed(v).raw(); }
bool finite(double v) { return v == v && v - v == 0.0; }

}  // namespace

void plant_reset() { g_x = State{-5.0, -8.0, 0.3, 1.0, 0.0}; }

LoopMeasurement plant_measure() {
  return LoopMeasurement{raw_of(g_x.x), raw_of(g_x.y), raw_of(g_x.psi), raw_of(g_x.v), raw_of(g_x.phi)};
}

bool plant_advance(const LoopCommand& cmd) {
  const double a = ztrack::Fixed::from_raw(cmd.accel_raw).to_double();
  const double xi = ztrack::Fixed::from_raw(cmd.steer_rate_raw).to_double();
  const double h = 0.001;
  for (int i = 0; i < 10; ++i) {
    const State k1 = deriv(g_x, a, xi);
    const State k2 = deriv(axpy(g_x, 0.5 * h, k1), a, xi);
    const State k3 = deriv(axpy(g_x, 0.5 * h, k2), a, xi);
    const State k4 = deriv(axpy(g_x, h, k3), a, xi);
    const double w = h / 6.0;
    g_x.x += w * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
    g_x.y += w * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y);
    g_x.psi += w * (k1.psi + 2.0 * k2.psi + 2.0 * k3.psi + k4.psi);
    g_x.v += w * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    g_x.phi += w * (k1.phi + 2.0 * k2.phi + 2.0 * k3.phi + k4.phi);
    g_x.phi = g_x.phi < -kMaxSteer ? -kMaxSteer : (g_x.phi > kMaxSteer ? kMaxSteer : g_x.phi);
  }
  return finite(g_x.x) && finite(g_x.y) && finite(g_x.psi) && finite(g_x.v);
}

}  // namespace ztrack_fw_m3
