// The closed loop, written once: a controller at its period against a plant between
// steps, with a logging hook. Used by ztrack-sim (run, compare, sweep), the firmware's
// paper loop on the Cortex-M4F and its host build; the CAN vehicle is to follow.
//
// Each period k = 0 .. steps-1, at t_k = t0 + k T (integer microseconds):
//   meas = sensor(plant.state());          measurement (exact, or with the host's noise)
//   out  = controller.step(t_k, meas);     any type with step(t_us, meas): the product,
//                                          a baseline, an adapter over the ECU and a bus
//   hook(k, t_k, plant.state(), out);      logging: the state the command was computed on
//   plant.advance(out.cmd, T);             the command held (ZOH) over [t_k, t_k + T)
// The plant advances after every step, so after the loop it holds the state at t0 + steps T.
//
// Freestanding like the core: no heap, no OS, no exceptions; it allocates nothing
// itself (sensor, controller and hook decide their own cost). Cost per period: one
// sensor call, one controller step, one hook call and one plant advance.
#pragma once

#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace loop {

/// When the loop runs: `steps` periods of period_us from t0_us.
struct LoopTiming {
  std::int64_t t0_us{0};
  std::int64_t period_us{10000};
  std::int64_t steps{0};
};

/// The controller's command (scalar S) as the plant's (scalar P): field by field.
template <class P, class S>
app::ActuatorCommand<P> command_as(const app::ActuatorCommand<S>& c) {
  return app::ActuatorCommand<P>{m::convert<P>(c.steer_rad), m::convert<P>(c.steer_rate_rad_s),
                                 m::convert<P>(c.accel_m_s2)};
}

/// A plant state (rear axle, heading, speed, steering angle) as the exact measurement in scalar S.
template <class S, class State>
app::Measurement<S> exact_measurement(const State& x) {
  return app::Measurement<S>{m::convert<S>(x.x_m), m::convert<S>(x.y_m), m::convert<S>(x.psi_rad),
                             m::convert<S>(x.v_m_s), m::convert<S>(x.steer_rad)};
}

/// A controller whose every step() is bracketed by probe.before_step() / probe.after_step()
/// (the firmware counts instructions there, the simulator reads the wall clock). No cost
/// besides the two calls.
template <class Controller, class Probe>
class BracketedController {
 public:
  BracketedController(Controller& c, Probe& p) : ctl_(c), probe_(p) {}
  /// The controller's step between the probe's two calls.
  template <class Meas>
  auto step(std::int64_t t_us, const Meas& meas) {
    probe_.before_step();
    const auto out = ctl_.step(t_us, meas);
    probe_.after_step();
    return out;
  }

 private:
  Controller& ctl_;
  Probe& probe_;
};

/// Runs the loop above; InvalidArgument (nothing run) if period_us <= 0 or steps < 0,
/// the plant's Status (NotFinite) if it stops being finite (the loop stops there: the
/// hook has seen steps up to that period), else Ok.
template <class Controller, class Plant, class Sensor, class Hook>
Status run_closed_loop(const LoopTiming& timing, Controller& controller, Plant& plant, Sensor&& sensor,
                       Hook&& hook) {
  if (timing.period_us <= 0 || timing.steps < 0) return Status::InvalidArgument;
  using P = decltype(plant.state().x_m);
  const P T_s = m::seconds_from_us<P>(timing.period_us);
  for (std::int64_t k = 0; k < timing.steps; ++k) {
    const std::int64_t t_us = timing.t0_us + k * timing.period_us;
    const auto meas = sensor(plant.state());
    const auto out = controller.step(t_us, meas);
    hook(k, t_us, plant.state(), out);
    const Status st = plant.advance(command_as<P>(out.cmd), T_s);
    if (st != Status::Ok) return st;
  }
  return Status::Ok;
}

}  // namespace loop
}  // namespace ztrack
