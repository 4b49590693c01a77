// ztrack-fw-actuator-bench: the cost of the actuator compensation (docs/actuator-dynamics.md)
// per control step on the Cortex-M4F, in instructions (SysTick under -icount shift=10,
// ztrack_fw/systick.hpp), read right before and after every TrackingController::step as
// ztrack-fw-paper does. One image, three closed loops of the paper's route (the scenario of
// ztrack-fw-paper, float controller, double plant), each started on the reference:
//   off      the plant without actuator dynamics, no actuator model (the lag-free loop);
//   on       the plant with Autoware's actuator values (steering 0.24 s dead time + 0.3 s lag,
//            acceleration 0.17 s + 0.2 s; scenarios/paper_actuators.json) and the exact model
//            (ZTRACK_ACTUATOR_COMPENSATION=1, the default), engaged on the reference's
//            lead-in (the longest dead time plus two periods, as sim::lead_in_us);
//   off_act  that plant, no model (the uncompensated loop users would run on it).
// Reports median and max instructions per step of each loop, the difference on - off, and
// the max error on the path (t >= 0). actuator_bench=PASS when every step of "off" and "on"
// gave a usable command, both stay within 1 cm of the path (the target for the exact
// model) and the compensated step costs more than the plain one (the code path ran).
// The image is not size-budgeted (the compensation does not fit ztrack-fw-paper's 64 KiB).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/trajectory_sample.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/paper_loop.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

namespace {

namespace sh = ztrack_fw::semihosting;
namespace systick = ztrack_fw::systick;
using ztrack::Status;

/// Steps recorded per loop: 60 s at 100 Hz plus the lead-in.
constexpr std::size_t kMaxSteps = 6200;

/// Instruction counts of every control step of one loop.
struct StepCounter {
  std::uint32_t t0{0};
  std::size_t n{0};
  std::uint32_t samples[kMaxSteps]{};
  void before_step() { t0 = systick::now(); }
  void after_step() {
    const std::uint32_t instr = systick::to_instructions(systick::elapsed(t0, systick::now()));
    if (n < kMaxSteps) samples[n++] = instr;
  }
};

/// What one loop measured.
struct LoopFigures {
  Status status{Status::NotReady};
  std::uint32_t median{0};
  std::uint32_t max{0};
  std::int64_t steps{0};
  std::int64_t steps_failed{0};  ///< steps whose command was the safe command
  double max_error_m{0.0};      ///< max |x - x_r| at t >= 0
};

using Workspace = ztrack_fw::PaperWorkspace<float, ztrack_fw::kPaperSegments>;
using Plant = ztrack::loop::BicyclePlant<double, 64>;  // 64 entries: 0.64 s of commands at 100 Hz
alignas(Workspace) unsigned char g_ws_storage[sizeof(Workspace)];
alignas(Plant) unsigned char g_plant_storage[sizeof(Plant)];
StepCounter g_counter;

/// Autoware's default actuator values (scenarios/paper_actuators.json).
ztrack::app::ActuatorModel<float> autoware_actuators() { return {0.24f, 0.3f, 0.17f, 0.2f}; }

/// One closed loop of the paper's route started on the reference: plant with or without the
/// actuator dynamics, controller with or without the exact model; figures into f.
void run_loop(const ztrack_fw::PaperScenario<float>& sc, Workspace& ws, Plant& plant, bool actuated_plant,
              bool compensate, LoopFigures& f) {
  namespace m = ztrack::m;
  f = LoopFigures{};
  g_counter.n = 0;
  ztrack::app::ControllerParams<float> p = sc.controller;
  p.compensate_actuators = compensate;
  if (compensate) p.actuator = autoware_actuators();
  const std::int64_t T_us = p.period_us;
  // The lead-in of a compensating controller: whole periods over the longest dead time, plus two.
  const std::int64_t lead_us = compensate ? ((240000 + T_us - 1) / T_us + 2) * T_us : 0;
  Status st = ws.app.configure(p);
  if (st == Status::Ok) st = ws.app.start(ws.trajectory, 0, lead_us);
  ztrack::loop::BicyclePlantParams<double> pp = ztrack_fw::plant_params_as<double>(sc.plant);
  if (actuated_plant) {
    const ztrack::app::ActuatorModel<float> a = autoware_actuators();
    pp.delay_steer_s = static_cast<double>(a.delay_steer_s);
    pp.tau_steer_s = static_cast<double>(a.tau_steer_s);
    pp.delay_accel_s = static_cast<double>(a.delay_accel_s);
    pp.tau_accel_s = static_cast<double>(a.tau_accel_s);
  }
  if (st == Status::Ok) st = plant.configure(pp);
  ztrack::trajectory::TrajectorySample<float> smp;
  if (st == Status::Ok) st = ws.trajectory.sample(-static_cast<float>(lead_us) * 1e-6f, smp);
  if (st != Status::Ok) {
    f.status = st;
    return;
  }
  ztrack::loop::BicyclePlantState<double> x0{};
  x0.x_m = static_cast<double>(smp.d.p_m.x());
  x0.y_m = static_cast<double>(smp.d.p_m.y());
  x0.psi_rad = static_cast<double>(smp.psi_rad);
  x0.v_m_s = static_cast<double>(sc.speed_m_s);
  x0.steer_rad = m::atan(pp.wheelbase_m * static_cast<double>(smp.kappa_per_m));
  plant.reset(x0);
  const ztrack::loop::LoopTiming timing{-lead_us, T_us, (sc.duration_us + lead_us + T_us - 1) / T_us};
  using Ctl = ztrack::app::TrackingController<float, ztrack::trajectory::CcTrajectory<float, ztrack_fw::kPaperSegments>>;
  ztrack::loop::BracketedController<Ctl, StepCounter> counted(ws.app, g_counter);
  const auto sensor = [](const ztrack::loop::BicyclePlantState<double>& x) {
    return ztrack::loop::exact_measurement<float>(x);
  };
  const auto hook = [&](std::int64_t, std::int64_t t_us, const ztrack::loop::BicyclePlantState<double>&,
                        const ztrack::app::ControllerOutput<float>& out) {
    ++f.steps;
    const bool usable = out.status == Status::Ok || out.status == Status::OutsideProvenRegion ||
                        out.status == Status::SpeedTooLowForSteering;
    if (!usable) ++f.steps_failed;
    if (t_us >= 0) f.max_error_m = m::max(f.max_error_m, static_cast<double>(out.diag.error_m));
  };
  f.status = ztrack::loop::run_closed_loop(timing, counted, plant, sensor, hook);
  if (g_counter.n == 0) return;
  std::uint32_t* b = g_counter.samples;
  std::uint32_t* e = b + g_counter.n;
  f.max = *std::max_element(b, e);
  std::uint32_t* mid = b + (g_counter.n - 1) / 2;  // the ceil(n/2)-th smallest, as ztrack-fw-paper
  std::nth_element(b, mid, e);
  f.median = *mid;
}

void print(const char* name, const LoopFigures& f) {
  ztrack_fw::TextBuffer<160> t;
  t.str("loop_").str(name).str(": status=").str(ztrack::to_string(f.status)).str(" steps=").i64(f.steps)
      .str(" steps_failed=").i64(f.steps_failed).ch('\n');
  sh::write0(t.c_str());
  t.clear();
  t.str("instr_step_").str(name).str("_median=").u64(f.median).str(" instr_step_").str(name).str("_max=")
      .u64(f.max).ch('\n');
  sh::write0(t.c_str());
  t.clear();
  t.str("max_error_on_path_").str(name).str("_m=").fixed(f.max_error_m, 6).ch('\n');
  sh::write0(t.c_str());
}

}  // namespace

extern "C" int ztrack_fw_main() {
  sh::write0("ztrack-fw-actuator-bench: actuator compensation cost per control step, Cortex-M4F (mps2-an386)\n");
  const ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  Workspace& ws = *new (g_ws_storage) Workspace{};
  Plant& plant = *new (g_plant_storage) Plant{};
  systick::start();
  ztrack::planner::CcLimits<float> lim{};
  lim.kappa_max_per_m = sc.kappa_max_per_m;
  lim.sigma_max_per_m2 = sc.sigma_max_per_m2;
  if (ws.planner.configure(lim) != Status::Ok || ws.planner.plan_waypoints(sc.waypoints, sc.waypoint_count, ws.path) != Status::Ok ||
      ws.trajectory.build(ws.path, sc.speed_m_s) != Status::Ok) {
    sh::write0("planning failed\n");
    return 1;
  }
  LoopFigures off, on, off_act;
  run_loop(sc, ws, plant, false, false, off);
  print("off", off);
  run_loop(sc, ws, plant, true, true, on);
  print("on", on);
  run_loop(sc, ws, plant, true, false, off_act);
  print("off_act", off_act);
  ztrack_fw::TextBuffer<160> t;
  t.str("instr_compensation_extra_median=").i64(static_cast<std::int64_t>(on.median) - static_cast<std::int64_t>(off.median))
      .str(" instr_compensation_extra_max=").i64(static_cast<std::int64_t>(on.max) - static_cast<std::int64_t>(off.max))
      .ch('\n');
  sh::write0(t.c_str());
  t.clear();
  t.str("stack_used_bytes=").u64(ztrack_fw::stack_used_bytes()).str(" of ").u64(ztrack_fw::stack_size_bytes()).ch('\n');
  sh::write0(t.c_str());
  const bool pass = off.status == Status::Ok && on.status == Status::Ok && off.steps_failed == 0 &&
                    on.steps_failed == 0 && off.max_error_m <= 0.01 && on.max_error_m <= 0.01 && on.median > off.median;
  sh::write0(pass ? "actuator_bench=PASS\n" : "actuator_bench=FAIL\n");
  return pass ? 0 : 1;
}
