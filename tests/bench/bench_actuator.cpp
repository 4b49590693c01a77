// Google Benchmark: the extra cost of actuator compensation (docs/actuator-dynamics.md). One
// closed-loop period (the product controller's step plus one plant advance) on the analytic
// cosine x_r = (5 t, 5 cos(0.5 t)) at 100 Hz, the plant with Autoware's actuator dynamics
// (0.24 s / 0.3 s steering, 0.17 s / 0.2 s acceleration), the controller uncompensated and
// compensated with the exact model, and the plant advance alone: the controller's extra
// cost per step is the difference of the first two.
#include <benchmark/benchmark.h>

#include <cmath>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/reference/analytic.hpp"

namespace {

using Ref = ztrack::reference::CosineReference<double>;
using Plant = ztrack::loop::BicyclePlant<double, 1024>;

ztrack::loop::BicyclePlantParams<double> plant_params() {
  ztrack::loop::BicyclePlantParams<double> p;
  p.delay_steer_s = 0.24;
  p.tau_steer_s = 0.3;
  p.delay_accel_s = 0.17;
  p.tau_accel_s = 0.2;
  return p;
}

/// Closed loop started on the reference; each iteration one period (step + advance).
void closed_loop(benchmark::State& state, bool compensate, bool controller) {
  const Ref ref(ztrack::Vec2<double>(0, 0), 5.0, 5.0, 0.5);
  ztrack::app::ControllerParams<double> cp;
  cp.eps.k_p = 1.0;
  cp.eps.k_d = 2.0;
  cp.compensate_actuators = compensate;
  cp.actuator = ztrack::app::ActuatorModel<double>{0.24, 0.3, 0.17, 0.2};
  ztrack::app::TrackingController<double, Ref> ctl;
  Plant plant;
  if (ctl.configure(cp) != ztrack::Status::Ok || plant.configure(plant_params()) != ztrack::Status::Ok) {
    state.SkipWithError("configure failed");
    return;
  }
  ztrack::ReferenceDerivatives<double> d;
  ref.evaluate(0.0, d);
  ztrack::loop::BicyclePlantState<double> x0;
  x0.x_m = d.p_m.x();
  x0.y_m = d.p_m.y();
  x0.psi_rad = std::atan2(d.v_m_s.y(), d.v_m_s.x());
  x0.v_m_s = d.v_m_s.norm();
  plant.reset(x0);
  ctl.start(ref, 0);
  std::int64_t t_us = 0;
  ztrack::app::ActuatorCommand<double> held{};
  double worst = 0.0;
  for (auto _ : state) {
    if (controller) {
      const auto out = ctl.step(t_us, ztrack::loop::exact_measurement<double>(plant.state()));
      held = out.cmd;
      worst = std::fmax(worst, double(out.diag.error_m));
    }
    plant.advance(held, 0.01);
    t_us += 10000;
    if (t_us >= 60000000) {  // restart every 60 s of simulated time
      state.PauseTiming();
      plant.reset(x0);
      ctl.start(ref, 0);
      t_us = 0;
      state.ResumeTiming();
    }
  }
  state.counters["max_error_m"] = worst;
}

void BM_PeriodUncompensated(benchmark::State& state) { closed_loop(state, false, true); }
void BM_PeriodCompensated(benchmark::State& state) { closed_loop(state, true, true); }
void BM_PlantAdvanceOnly(benchmark::State& state) { closed_loop(state, false, false); }

}  // namespace

BENCHMARK(BM_PeriodUncompensated);
BENCHMARK(BM_PeriodCompensated);
BENCHMARK(BM_PlantAdvanceOnly);
