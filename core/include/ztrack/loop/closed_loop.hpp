// The closed loop, written once: a controller at its period against a plant between
// steps, with a logging hook. One period is loop::ClosedLoop::period(); its users:
// ztrack-sim (run, compare, sweep, through run_closed_loop), the firmware's paper loop and
// ECU loop on the Cortex-M4F and their host builds (run_closed_loop), and the CAN vehicle
// of ztrack-sim vehicle / sitl (sim/vehicle_can_node.cpp: one period per real-time tick,
// the remote ECU over the bus as its controller, its log as the hook).
//
// One period at t_k (integer microseconds, non-decreasing; the elapsed time t_k - t_{k-1}
// may vary from period to period, as a real-time tick's does):
//   plant.advance(held, ...)               the plant catches up from t_{k-1} to t_k under the
//                                          command held (ZOH) since t_{k-1}, in steps of at
//                                          most max_step_us (the loop's sub-steps)
//   meas = sensor(plant.state());          measurement (exact, or with the host's noise)
//   out  = controller.step(t_k, meas);     any type with step(t_us, meas): the product,
//                                          a baseline, an adapter over the ECU and a bus
//   hook(k, t_k, plant.state(), out);      logging: the state the command was computed on
//   held = out.cmd                         held from t_k until the next period
// run_closed_loop runs `steps` periods at t_k = t0 + k T (max step T, so one advance per
// period) and then holds the last command until t0 + steps T: the plant advances after
// every step, so after the loop it holds the state at t0 + steps T.
//
// Freestanding like the core: no heap, no OS, no exceptions; it allocates nothing
// itself (sensor, controller and hook decide their own cost). Cost per period: one
// sensor call, one controller step, one hook call and ceil(elapsed / max step) plant advances.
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

/// The controller's command (scalar S) as the plant's (scalar P): field by field, gear included.
template <class P, class S>
app::ActuatorCommand<P> command_as(const app::ActuatorCommand<S>& c) {
  return app::ActuatorCommand<P>{m::convert<P>(c.steer_rad), m::convert<P>(c.steer_rate_rad_s),
                                 m::convert<P>(c.accel_m_s2), c.gear};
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

/// The loop's state between periods: the command the plant holds (ZOH, in the plant's
/// scalar P), since when, and how many periods have run.
template <class P>
class ClosedLoop {
 public:
  /// Starts the loop at t0_us (the plant's state is the state at t0), holding `held`
  /// (default: zero steering rate and acceleration) until the first period; the plant
  /// advances in steps of at most max_step_us. InvalidArgument (nothing changed) if
  /// max_step_us <= 0.
  Status start(std::int64_t t0_us, std::int64_t max_step_us, const app::ActuatorCommand<P>& held = {}) {
    if (max_step_us <= 0) return Status::InvalidArgument;
    t_us_ = t0_us;
    max_step_us_ = max_step_us;
    held_ = held;
    k_ = 0;
    return Status::Ok;
  }

  /// Advances the plant from the last period (or start) to t_us under the held command, in
  /// steps of at most max_step_us; InvalidArgument (nothing advanced) if t_us is earlier,
  /// the plant's Status if it stops being finite (the loop's time stays at the last good
  /// step), else Ok. Cost: ceil(elapsed / max step) plant advances.
  template <class Plant>
  Status hold_until(std::int64_t t_us, Plant& plant) {
    if (t_us < t_us_) return Status::InvalidArgument;
    while (t_us_ < t_us) {
      const std::int64_t h_us = (t_us - t_us_) < max_step_us_ ? (t_us - t_us_) : max_step_us_;
      const Status st = plant.advance(held_, m::seconds_from_us<P>(h_us));
      if (st != Status::Ok) return st;
      t_us_ += h_us;
    }
    return Status::Ok;
  }

  /// One period at t_us (the header's list): the plant catches up to t_us, then sensor,
  /// controller step, hook, and the step's command is held from t_us. InvalidArgument
  /// (nothing run) if t_us is earlier than the last period, the plant's Status if it stops
  /// being finite (sensor, step and hook not run), else Ok.
  template <class Controller, class Plant, class Sensor, class Hook>
  Status period(std::int64_t t_us, Controller& controller, Plant& plant, Sensor&& sensor, Hook&& hook) {
    const Status st = hold_until(t_us, plant);
    if (st != Status::Ok) return st;
    const auto meas = sensor(plant.state());
    const auto out = controller.step(t_us, meas);
    hook(k_, t_us, plant.state(), out);
    held_ = command_as<P>(out.cmd);
    ++k_;
    return Status::Ok;
  }

  /// Periods run since start().
  std::int64_t periods() const { return k_; }
  /// The time the plant's state is at: the last period's t_us (or start's), or the end of
  /// the last hold_until().
  std::int64_t time_us() const { return t_us_; }
  /// The command held since the last period.
  const app::ActuatorCommand<P>& held() const { return held_; }

 private:
  app::ActuatorCommand<P> held_{};
  std::int64_t t_us_{0};
  std::int64_t max_step_us_{1};
  std::int64_t k_{0};
};

/// Runs `steps` periods of ClosedLoop at t_k = t0 + k T (one plant advance of T per
/// period), then holds the last command until t0 + steps T; InvalidArgument (nothing run)
/// if period_us <= 0 or steps < 0, the plant's Status (NotFinite) if it stops being finite
/// (the loop stops there: the hook has seen steps up to that period), else Ok.
template <class Controller, class Plant, class Sensor, class Hook>
Status run_closed_loop(const LoopTiming& timing, Controller& controller, Plant& plant, Sensor&& sensor,
                       Hook&& hook) {
  if (timing.period_us <= 0 || timing.steps < 0) return Status::InvalidArgument;
  using P = decltype(plant.state().x_m);
  ClosedLoop<P> cl;
  cl.start(timing.t0_us, timing.period_us);
  for (std::int64_t k = 0; k < timing.steps; ++k) {
    const Status st = cl.period(timing.t0_us + k * timing.period_us, controller, plant, sensor, hook);
    if (st != Status::Ok) return st;
  }
  return cl.hold_until(timing.t0_us + timing.steps * timing.period_us, plant);
}

}  // namespace loop
}  // namespace ztrack
