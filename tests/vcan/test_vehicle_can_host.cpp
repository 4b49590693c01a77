// The ECU application and the simulated CAN vehicle (sim/vehicle_can_node.*) on an
// in-memory loopback bus in virtual time: the frame path, phase lock, reference-time
// mapping, timeouts and the SIGTERM stop switch, deterministically and without a kernel.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "ecu_scenario_config.hpp"
#include "vehicle_can_node.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

// last: its memory-leak macros must not see the standard headers
#include "CppUTest/TestHarness.h"

using namespace ztrack;
using Traj = sim::SimTrajectory;
using Ctl = app::HostTrackingController<double>;
using Ecu = ecu::HostEcuApp<double>;  // compiled once in ztrack_app_instances
static_assert(sim::kPathCapacity == app::kHostPathCapacity, "the ECU uses the compiled instances");

namespace {

const std::string kPaper = std::string(ZTRACK_SOURCE_DIR) + "/scenarios/paper.json";
constexpr std::uint32_t kVehicleStateId = can::gen::VehicleState<double>::kMsg.id;

/// ECU + vehicle on a loopback link; the vehicle ticks every 1 ms, the ECU every 10 ms at
/// an unrelated phase (4.321 ms), both from one virtual clock.
struct Rig {
  sim::Scenario s;
  std::unique_ptr<Traj> traj = std::make_unique<Traj>();
  std::unique_ptr<Ctl> ctl = std::make_unique<Ctl>();
  std::unique_ptr<Ecu> ecu;
  std::unique_ptr<hal::LoopbackLink<256>> link = std::make_unique<hal::LoopbackLink<256>>();
  sim::VehicleCanNode vehicle;
  bool stopping{false};
  bool vehicle_done{false};
  std::int64_t last_state_rx_us{-1};
  std::int64_t first_safe_stop_us{-1};
  ecu::Reason first_safe_stop_reason{ecu::Reason::None};
  std::int64_t first_tracking_us{-1};
  std::int64_t tracking_again_us{-1};
  double last_tracking_error_m{-1.0};
  bool saw_init_after_stop{false};

  void setup(double duration_s, const sim::VehicleCanOptions& vo_in) {
    std::string err;
    CHECK_TEXT(sim::load_scenario(kPaper, s, err), err.c_str());
    s.duration_s = duration_s;
    CHECK_TEXT(sim::build_reference(s, *traj, err), err.c_str());
    CHECK(ctl->configure(s.app) == Status::Ok);
    ecu = std::make_unique<Ecu>(*ctl);
    CHECK(ecu->configure(platform::ecu_config_for(s, *traj, 0.0)) == Status::Ok);
    CHECK(ecu->load_trajectory(*traj, static_cast<std::int64_t>(std::llround(duration_s * 1e6))) == Status::Ok);
    sim::VehicleCanOptions vo = vo_in;
    vo.ecu_period_us = s.app.period_us;
    vo.publish_period_us = s.app.period_us;
    CHECK_TEXT(vehicle.configure(s, *traj, vo, err), err.c_str());
    CHECK(vehicle.set_filters(link->b()) == Status::Ok);
  }

  void ecu_step(std::int64_t t) {
    if (stopping && ecu->safe_stop_request() == ecu::Reason::None) {
      CHECK(ecu->request_safe_stop(ecu::Reason::Shutdown) == Status::Ok);  // as ztrack-ecu on SIGTERM
    }
    can::Frame rx[64];
    std::size_t n = 0;
    while (n < 64 && link->a().poll(rx[n])) {
      if (rx[n].id == kVehicleStateId && can::crc_ok(rx[n])) last_state_rx_us = t;
      ++n;
    }
    can::Frame tx[Ecu::kMaxTxPerStep];
    const std::size_t n_tx = ecu->step(t, rx, n, tx, Ecu::kMaxTxPerStep);
    for (std::size_t i = 0; i < n_tx; ++i) CHECK(link->a().send(tx[i]) == Status::Ok);
    const ecu::SupervisorState st = ecu->state();
    if (st == ecu::SupervisorState::Tracking) {
      if (first_tracking_us < 0) first_tracking_us = t;
      if (first_safe_stop_us >= 0 && tracking_again_us < 0) tracking_again_us = t;
      last_tracking_error_m = ecu->diagnostics().tracking_error_m;
    }
    if (st == ecu::SupervisorState::SafeStop && first_safe_stop_us < 0) {
      first_safe_stop_us = t;
      first_safe_stop_reason = ecu->reason();
    }
    if (st == ecu::SupervisorState::Init && first_safe_stop_us >= 0) saw_init_after_stop = true;
  }

  /// Runs virtual time [t_from_us, t_to_us); on_ecu(t) is called after each ECU step.
  template <class F>
  void run(std::int64_t t_from_us, std::int64_t t_to_us, F on_ecu) {
    const std::int64_t phase = 4321;
    for (std::int64_t t = t_from_us; t < t_to_us; t += 1000) {
      if (!vehicle_done) vehicle_done = !vehicle.tick(t, link->b());
      // the ECU activation falling inside (t, t + 1 ms]
      const std::int64_t k = (t + 1000 - phase) / 10000;
      const std::int64_t te = k * 10000 + phase;
      if (te > t && te <= t + 1000) {
        ecu_step(te);
        on_ecu(te);
      }
    }
  }
};

}  // namespace

TEST_GROUP(VehicleCanClosedLoop){};

TEST(VehicleCanClosedLoop, PaperScenarioConvergesBelowOneCentimetre) {
  Rig r;
  r.setup(25.0, sim::VehicleCanOptions{});
  r.run(0, 32000000, [](std::int64_t) {});
  CHECK(r.vehicle.engaged());
  CHECK(r.vehicle_done);
  STRCMP_CONTAINS("TRAJECTORY_COMPLETE", r.vehicle.end_reason().c_str());
  const sim::Summary sum = r.vehicle.summary();
  // one row per 10 ms publication while TRACKING: 25 s
  CHECK(r.vehicle.rows().size() >= 2495U && r.vehicle.rows().size() <= 2505U);
  CHECK_TEXT(sum.final_error_m < 0.01, "vehicle's final error >= 1 cm");
  CHECK_TEXT(sum.max_error_last_5s_m < 0.01, "error over the last 5 s >= 1 cm");
  CHECK(r.last_tracking_error_m >= 0.0 && r.last_tracking_error_m < 0.01);
  // the vehicle's reference-time mapping agrees with the ECU's own error figure
  DOUBLES_EQUAL(r.last_tracking_error_m, sum.final_error_m, 0.002);
  CHECK(r.first_safe_stop_reason == ecu::Reason::TrajectoryComplete);
  CHECK(r.saw_init_after_stop);
  CHECK(r.vehicle.plant_state().v_m_s <= 0.05);
  CHECK_EQUAL(0U, r.vehicle.counters().rx_bad_crc);
  CHECK_EQUAL(0U, r.vehicle.counters().stale_command_ticks);
  CHECK_EQUAL(0U, r.ecu->diagnostics().rx_rejected);
}

TEST(VehicleCanClosedLoop, StoppedStateStreamTripsWithinTimeoutPlusThreePeriods) {
  Rig r;
  sim::VehicleCanOptions vo;
  vo.stop_state_at_s = 2.0;
  vo.duration_s = 4.0;
  r.setup(25.0, vo);
  r.run(0, 6000000, [](std::int64_t) {});
  CHECK(r.vehicle.engaged());
  CHECK(r.first_safe_stop_us > 0);
  CHECK(r.first_safe_stop_reason == ecu::Reason::VehicleStateTimeout);
  const std::int64_t dt = r.first_safe_stop_us - r.last_state_rx_us;
  const std::int64_t timeout = can::gen::VehicleState<double>::kMsg.rx_timeout_us;
  CHECK_TEXT(dt >= timeout, "tripped before the receive timeout");
  CHECK_TEXT(dt <= timeout + 3 * 10000, "tripped later than timeout + 3 periods");
  CHECK(r.tracking_again_us < 0);
  // the tracking time before the stream stopped: 2 s of rows
  CHECK(r.vehicle.rows().size() >= 195U && r.vehicle.rows().size() <= 215U);
}

TEST(VehicleCanClosedLoop, StopSwitchSafeStopsAndBrakesToStandstill) {
  Rig r;
  r.setup(25.0, sim::VehicleCanOptions{});
  std::int64_t t_stop = -1;
  r.run(0, 12000000, [&](std::int64_t t) {
    if (!r.stopping && r.first_tracking_us >= 0 && t - r.first_tracking_us >= 5000000) {
      r.stopping = true;
      t_stop = t;
    }
  });
  CHECK(t_stop > 0);
  CHECK(r.first_safe_stop_us >= t_stop);
  CHECK(r.first_safe_stop_reason == ecu::Reason::Shutdown);
  // 5 m/s at 2 m/s^2: 2.5 s to standstill, then INIT; never TRACKING again
  CHECK(r.saw_init_after_stop);
  CHECK(r.tracking_again_us < 0);
  CHECK(r.vehicle.plant_state().v_m_s <= 0.05);
  CHECK(!ecu::is_fault(r.ecu->reason()));
  CHECK_EQUAL(0U, r.ecu->diagnostics().rx_rejected);
}

TEST(VehicleCanClosedLoop, VehicleGivesUpWhenNoEcuAnswers) {
  Rig r;
  sim::VehicleCanOptions vo;
  vo.engage_timeout_s = 1.0;
  r.setup(25.0, vo);
  std::int64_t t = 0;
  while (r.vehicle.tick(t, r.link->b()) && t < 5000000) t += 1000;
  CHECK(t >= 1000000 && t <= 1001000);
  CHECK_FALSE(r.vehicle.engaged());
  STRCMP_EQUAL("ECU never engaged", r.vehicle.end_reason().c_str());
  CHECK(r.vehicle.counters().publications >= 99U);  // it kept publishing meanwhile
  CHECK(r.link->a().pending() > 0U);
}

TEST(VehicleCanClosedLoop, VehicleDropsCommandsWithBadCrc) {
  Rig r;
  r.setup(25.0, sim::VehicleCanOptions{});
  can::Frame f = can::blank_frame(can::gen::SteeringCmd<double>::kMsg);
  can::encode_raw(can::gen::SteeringCmd<double>::kSteerReqActive, 1, f.data);
  can::seal(f, 3);
  f.data[0] = static_cast<std::uint8_t>(f.data[0] ^ 0x5AU);
  CHECK(r.link->a().send(f) == Status::Ok);
  CHECK(r.vehicle.tick(0, r.link->b()));
  CHECK_EQUAL(1U, r.vehicle.counters().rx_bad_crc);
}
