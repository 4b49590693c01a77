// Pins loop::run_closed_loop: what it calls, in which order, at which t_k, with which
// state; that it stops on a non-finite plant and refuses a bad timing; loop::ClosedLoop's
// periods of varying length (the CAN vehicle's real-time ticks); and
// loop::BracketedController.
#include <cstdint>
#include <vector>

#include "ztrack/app/control_types.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;

namespace {

/// A plant whose x_m counts the advances; advance number fail_at reports NotFinite.
struct CountingPlant {
  loop::BicyclePlantState<double> s{};
  std::vector<double> dt_s;
  std::vector<double> steer_rate_cmd;
  int fail_at{-1};
  const loop::BicyclePlantState<double>& state() const { return s; }
  Status advance(const app::ActuatorCommand<double>& cmd, double dt) {
    dt_s.push_back(dt);
    steer_rate_cmd.push_back(cmd.steer_rate_rad_s);
    s.x_m += 1.0;
    return static_cast<int>(dt_s.size()) == fail_at ? Status::NotFinite : Status::Ok;
  }
};

/// A float controller that commands steer rate = measured x and records its calls.
struct EchoController {
  std::vector<std::int64_t> t_us;
  std::vector<float> x_m;
  app::ControllerOutput<float> step(std::int64_t t, const app::Measurement<float>& m) {
    t_us.push_back(t);
    x_m.push_back(m.x_m);
    app::ControllerOutput<float> o;
    o.cmd.steer_rate_rad_s = m.x_m;
    o.status = Status::Ok;
    return o;
  }
};

struct Probe {
  int before{0}, after{0};
  void before_step() { ++before; }
  void after_step() { ++after; }
};

}  // namespace

TEST_GROUP(ClosedLoop){};

// t_k = t0 + k T; the sensor sees the state before the k-th advance, the hook sees that
// same state and the step's output, then the plant advances by T with the command.
TEST(ClosedLoop, OrderTimingAndState) {
  CountingPlant plant;
  EchoController ctl;
  std::vector<std::int64_t> hook_k, hook_t;
  std::vector<double> hook_x;
  const auto sensor = [](const loop::BicyclePlantState<double>& x) { return loop::exact_measurement<float>(x); };
  const auto hook = [&](std::int64_t k, std::int64_t t, const loop::BicyclePlantState<double>& x,
                        const app::ControllerOutput<float>& o) {
    hook_k.push_back(k);
    hook_t.push_back(t);
    hook_x.push_back(x.x_m);
    DOUBLES_EQUAL(x.x_m, double(o.cmd.steer_rate_rad_s), 0.0);  // the command computed on this state
  };
  const Status st = loop::run_closed_loop(loop::LoopTiming{500, 20000, 4}, ctl, plant, sensor, hook);
  CHECK_EQUAL(int(Status::Ok), int(st));
  CHECK_EQUAL(4u, ctl.t_us.size());
  CHECK_EQUAL(4u, hook_k.size());
  CHECK_EQUAL(4u, plant.dt_s.size());  // advanced after every step, the last one too
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK_EQUAL(std::int64_t(k), hook_k[k]);
    CHECK_EQUAL(std::int64_t(500 + 20000 * std::int64_t(k)), ctl.t_us[k]);
    CHECK_EQUAL(ctl.t_us[k], hook_t[k]);
    DOUBLES_EQUAL(double(k), double(ctl.x_m[k]), 0.0);
    DOUBLES_EQUAL(double(k), hook_x[k], 0.0);
    DOUBLES_EQUAL(0.02, plant.dt_s[k], 0.0);
    DOUBLES_EQUAL(double(k), plant.steer_rate_cmd[k], 0.0);
  }
  DOUBLES_EQUAL(4.0, plant.state().x_m, 0.0);
}

TEST(ClosedLoop, StopsWhenThePlantIsNoLongerFinite) {
  CountingPlant plant;
  plant.fail_at = 3;
  EchoController ctl;
  int hooks = 0;
  const auto sensor = [](const loop::BicyclePlantState<double>& x) { return loop::exact_measurement<float>(x); };
  const auto hook = [&](std::int64_t, std::int64_t, const loop::BicyclePlantState<double>&,
                        const app::ControllerOutput<float>&) { ++hooks; };
  CHECK_EQUAL(int(Status::NotFinite),
              int(loop::run_closed_loop(loop::LoopTiming{0, 10000, 10}, ctl, plant, sensor, hook)));
  CHECK_EQUAL(3, hooks);
  CHECK_EQUAL(3u, ctl.t_us.size());
}

TEST(ClosedLoop, RefusesABadTimingWithoutRunning) {
  CountingPlant plant;
  EchoController ctl;
  const auto sensor = [](const loop::BicyclePlantState<double>& x) { return loop::exact_measurement<float>(x); };
  const auto hook = [](std::int64_t, std::int64_t, const loop::BicyclePlantState<double>&,
                       const app::ControllerOutput<float>&) {};
  CHECK_EQUAL(int(Status::InvalidArgument),
              int(loop::run_closed_loop(loop::LoopTiming{0, 0, 10}, ctl, plant, sensor, hook)));
  CHECK_EQUAL(int(Status::InvalidArgument),
              int(loop::run_closed_loop(loop::LoopTiming{0, 10000, -1}, ctl, plant, sensor, hook)));
  CHECK_EQUAL(int(Status::Ok), int(loop::run_closed_loop(loop::LoopTiming{0, 10000, 0}, ctl, plant, sensor, hook)));
  CHECK(ctl.t_us.empty());
  CHECK(plant.dt_s.empty());
}

TEST(ClosedLoop, BracketedControllerCallsTheProbeAroundEveryStep) {
  CountingPlant plant;
  EchoController ctl;
  Probe probe;
  loop::BracketedController<EchoController, Probe> counted(ctl, probe);
  const auto sensor = [](const loop::BicyclePlantState<double>& x) { return loop::exact_measurement<float>(x); };
  const auto hook = [&](std::int64_t k, std::int64_t, const loop::BicyclePlantState<double>&,
                        const app::ControllerOutput<float>&) {
    CHECK_EQUAL(int(k) + 1, probe.before);  // the step of period k is already bracketed
    CHECK_EQUAL(int(k) + 1, probe.after);
  };
  CHECK_EQUAL(int(Status::Ok), int(loop::run_closed_loop(loop::LoopTiming{0, 10000, 7}, counted, plant, sensor, hook)));
  CHECK_EQUAL(7, probe.before);
  CHECK_EQUAL(7, probe.after);
  CHECK_EQUAL(7u, ctl.t_us.size());
}

// Periods of varying length, as real-time ticks: each period first catches the plant up
// to its time under the command held since the last one, in steps of at most the max
// step; a period earlier than the last is refused without running anything.
TEST(ClosedLoop, PeriodsOfVaryingLengthHoldTheCommandInMaxSteps) {
  CountingPlant plant;
  EchoController ctl;
  std::vector<std::int64_t> hook_k;
  const auto sensor = [](const loop::BicyclePlantState<double>& x) { return loop::exact_measurement<float>(x); };
  const auto hook = [&](std::int64_t k, std::int64_t, const loop::BicyclePlantState<double>&,
                        const app::ControllerOutput<float>&) { hook_k.push_back(k); };
  loop::ClosedLoop<double> cl;
  CHECK_EQUAL(int(Status::InvalidArgument), int(cl.start(0, 0)));
  app::ActuatorCommand<double> coast;
  coast.steer_rate_rad_s = -7.0;
  CHECK_EQUAL(int(Status::Ok), int(cl.start(100, 1000, coast)));
  // first period 2500 us after start: 1000 + 1000 + 500 under the start's command
  CHECK_EQUAL(int(Status::Ok), int(cl.period(2600, ctl, plant, sensor, hook)));
  CHECK_EQUAL(3u, plant.dt_s.size());
  DOUBLES_EQUAL(0.001, plant.dt_s[0], 0.0);
  DOUBLES_EQUAL(0.001, plant.dt_s[1], 0.0);
  DOUBLES_EQUAL(0.0005, plant.dt_s[2], 0.0);
  DOUBLES_EQUAL(-7.0, plant.steer_rate_cmd[2], 0.0);
  CHECK_EQUAL(std::int64_t(2600), ctl.t_us[0]);
  DOUBLES_EQUAL(3.0, double(ctl.x_m[0]), 0.0);  // the sensor saw the state after the catch-up
  // zero elapsed: no advance, the step still runs
  CHECK_EQUAL(int(Status::Ok), int(cl.period(2600, ctl, plant, sensor, hook)));
  CHECK_EQUAL(3u, plant.dt_s.size());
  // 300 us later: one advance under the command of the last period (steer rate = x = 3)
  CHECK_EQUAL(int(Status::Ok), int(cl.period(2900, ctl, plant, sensor, hook)));
  CHECK_EQUAL(4u, plant.dt_s.size());
  DOUBLES_EQUAL(0.0003, plant.dt_s[3], 1e-18);
  DOUBLES_EQUAL(3.0, plant.steer_rate_cmd[3], 0.0);
  CHECK_EQUAL(int(Status::InvalidArgument), int(cl.period(2899, ctl, plant, sensor, hook)));
  CHECK_EQUAL(3u, ctl.t_us.size());
  CHECK_EQUAL(4u, plant.dt_s.size());
  CHECK_EQUAL(std::int64_t(3), cl.periods());
  CHECK_EQUAL(std::int64_t(2900), cl.time_us());
  CHECK_EQUAL(3u, hook_k.size());
  CHECK_EQUAL(std::int64_t(2), hook_k[2]);
  // hold_until: the end of the last period
  CHECK_EQUAL(int(Status::Ok), int(cl.hold_until(4000, plant)));
  CHECK_EQUAL(6u, plant.dt_s.size());
  CHECK_EQUAL(std::int64_t(4000), cl.time_us());
  DOUBLES_EQUAL(4.0, plant.steer_rate_cmd[5], 0.0);
}
