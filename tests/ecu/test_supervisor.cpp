// Pins every edge of the supervisor state machine, the engage arming rule, the reason
// priority, SAFE_STOP completion (standstill, stop-time limit) and the latched FAULT.
#include "CppUTest/TestHarness.h"

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/messages_generated.hpp"
#include "ztrack/ecu/supervisor.hpp"

using namespace ztrack::ecu;

namespace {
SupervisorInputs<double> good() {
  SupervisorInputs<double> in;
  in.trajectory_loaded = true;
  in.pose_fresh = true;
  in.vehicle_state_fresh = true;
  in.engage_fresh = true;
  in.localisation_valid = true;
  in.engage_req = EngageRequest::None;
  in.v_m_s = 0.0;
  return in;
}
constexpr std::int64_t kT = 10000;
}  // namespace

TEST_GROUP(Supervisor) {
  Supervisor<double> sup;
  std::int64_t t = 0;
  SupervisorState step(const SupervisorInputs<double>& in) {
    t += kT;
    return sup.step(t, in);
  }
  void to_tracking(double v) {
    SupervisorInputs<double> in = good();
    CHECK(step(in) == SupervisorState::Ready);
    in.engage_req = EngageRequest::Engage;
    in.v_m_s = v;
    CHECK(step(in) == SupervisorState::Tracking);
    CHECK_TRUE(sup.entered_tracking());
  }
};

TEST(Supervisor, InitNeedsTrajectoryAndEveryInputFresh) {
  CHECK(sup.state() == SupervisorState::Init);
  bool SupervisorInputs<double>::*flags[] = {
      &SupervisorInputs<double>::trajectory_loaded, &SupervisorInputs<double>::pose_fresh,
      &SupervisorInputs<double>::vehicle_state_fresh, &SupervisorInputs<double>::engage_fresh,
      &SupervisorInputs<double>::localisation_valid};
  for (auto f : flags) {
    SupervisorInputs<double> in = good();
    in.*f = false;
    CHECK(step(in) == SupervisorState::Init);
  }
  SupervisorInputs<double> in = good();
  in.bus_off = true;
  CHECK(step(in) == SupervisorState::Init);
  CHECK(step(good()) == SupervisorState::Ready);
}

TEST(Supervisor, InitAndReadyGoToFaultOnInvalidConfig) {
  SupervisorInputs<double> in = good();
  in.config_valid = false;
  CHECK(step(in) == SupervisorState::Fault);
  CHECK(sup.reason() == Reason::InvalidConfig);
  CHECK_FALSE(sup.in_control());  // never had the vehicle: no brake hold
  Supervisor<double> s2;
  CHECK(s2.step(0, good()) == SupervisorState::Ready);
  in = good();
  in.config_valid = false;
  CHECK(s2.step(kT, in) == SupervisorState::Fault);
  CHECK_FALSE(s2.in_control());  // READY never had the vehicle either
  // A bad SupervisorConfig is an invalid configuration too.
  Supervisor<double> s3;
  SupervisorConfig<double> bad;
  bad.safe_stop_decel_m_s2 = -1.0;
  CHECK(s3.configure(bad) == ztrack::Status::InvalidArgument);
  CHECK(s3.step(0, good()) == SupervisorState::Fault);
}

TEST(Supervisor, ReadyFallsBackToInitWhenAnInputIsLost) {
  CHECK(step(good()) == SupervisorState::Ready);
  SupervisorInputs<double> in = good();
  in.pose_fresh = false;
  CHECK(step(in) == SupervisorState::Init);
  CHECK(sup.reason() == Reason::None);
}

TEST(Supervisor, EngageNeedsATransitionToEngageWhileReady) {
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Engage;  // held ENGAGE from before READY: not armed
  CHECK(step(in) == SupervisorState::Ready);
  CHECK(step(in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::None;  // released ...
  CHECK(step(in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::Engage;  // ... and pressed: engage
  CHECK(step(in) == SupervisorState::Tracking);
  CHECK(sup.reason() == Reason::None);
}

TEST(Supervisor, EngageChannelLossDisarms) {
  SupervisorInputs<double> in = good();
  CHECK(step(in) == SupervisorState::Ready);  // armed by NONE
  in.engage_fresh = false;
  CHECK(step(in) == SupervisorState::Init);
  in = good();
  in.engage_req = EngageRequest::Engage;  // comes back already at ENGAGE: no engage
  CHECK(step(in) == SupervisorState::Ready);
  CHECK(step(in) == SupervisorState::Ready);
}

TEST(Supervisor, TrackingToSafeStopForEachReason) {
  struct Case {
    void (*spoil)(SupervisorInputs<double>&);
    Reason reason;
  };
  const Case cases[] = {
      {[](SupervisorInputs<double>& i) { i.engage_req = EngageRequest::Disengage; }, Reason::DisengageRequest},
      {[](SupervisorInputs<double>& i) { i.pose_fresh = false; }, Reason::PoseTimeout},
      {[](SupervisorInputs<double>& i) { i.vehicle_state_fresh = false; }, Reason::VehicleStateTimeout},
      {[](SupervisorInputs<double>& i) { i.engage_fresh = false; }, Reason::EngageRequestTimeout},
      {[](SupervisorInputs<double>& i) { i.localisation_valid = false; }, Reason::LocalisationInvalid},
      {[](SupervisorInputs<double>& i) { i.engage_req = EngageRequest::Invalid; }, Reason::EngageRequestInvalid},
      {[](SupervisorInputs<double>& i) { i.bus_off = true; }, Reason::BusOff},
      {[](SupervisorInputs<double>& i) { i.trajectory_complete = true; }, Reason::TrajectoryComplete},
      {[](SupervisorInputs<double>& i) { i.config_valid = false; }, Reason::InvalidConfig},
  };
  for (const Case& c : cases) {
    Supervisor<double> s;
    SupervisorInputs<double> in = good();
    s.step(0, in);
    in.engage_req = EngageRequest::Engage;
    CHECK(s.step(kT, in) == SupervisorState::Tracking);
    in.v_m_s = 5.0;
    CHECK(s.step(2 * kT, in) == SupervisorState::Tracking);
    c.spoil(in);
    CHECK(s.step(3 * kT, in) == SupervisorState::SafeStop);
    STRCMP_EQUAL(to_string(c.reason), to_string(s.reason()));
    CHECK_TRUE(s.in_control());
  }
}

TEST(Supervisor, TripFromTrackingIsImmediate) {
  to_tracking(3.0);
  sup.trip(t, Reason::TrackerError);
  CHECK(sup.state() == SupervisorState::SafeStop);
  CHECK(sup.reason() == Reason::TrackerError);
}

TEST(Supervisor, PriorityBusOffFirstThenStaleBeforeDisengage) {
  to_tracking(3.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Disengage;
  in.pose_fresh = false;
  in.bus_off = true;
  CHECK(step(in) == SupervisorState::SafeStop);
  CHECK(sup.reason() == Reason::BusOff);
}

TEST(Supervisor, DisengageStopEndsInInitAtStandstill) {
  to_tracking(2.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Disengage;
  in.v_m_s = 2.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  in.v_m_s = 0.5;
  CHECK(step(in) == SupervisorState::SafeStop);
  CHECK_FALSE(sup.standstill_reached());
  in.v_m_s = 0.04;  // below 0.05 m/s
  CHECK(step(in) == SupervisorState::Init);
  CHECK(sup.reason() == Reason::DisengageRequest);  // kept for the status frame
  CHECK(step(in) == SupervisorState::Ready);
  // Re-engaging needs a new ENGAGE edge (DISENGAGE armed it).
  in.engage_req = EngageRequest::Engage;
  CHECK(step(in) == SupervisorState::Tracking);
  CHECK(sup.reason() == Reason::None);
}

TEST(Supervisor, FaultStopEndsInLatchedFault) {
  to_tracking(2.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Engage;
  in.v_m_s = 2.0;
  in.localisation_valid = false;
  CHECK(step(in) == SupervisorState::SafeStop);
  in.v_m_s = 0.0;
  CHECK(step(in) == SupervisorState::Fault);
  CHECK(sup.reason() == Reason::LocalisationInvalid);
  CHECK_TRUE(sup.in_control());
  // Latched: perfect inputs, engage edges, nothing leaves FAULT.
  for (int i = 0; i < 50; ++i) {
    in = good();
    in.engage_req = (i % 2) != 0 ? EngageRequest::Engage : EngageRequest::None;
    CHECK(step(in) == SupervisorState::Fault);
  }
  sup.reset();
  CHECK(sup.state() == SupervisorState::Init);
  CHECK(step(good()) == SupervisorState::Ready);
}

TEST(Supervisor, AFaultDuringADisengageStopUpgradesTheReason) {
  to_tracking(2.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Disengage;
  in.v_m_s = 2.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  sup.trip(t, Reason::CommandNotFinite);
  CHECK(sup.reason() == Reason::CommandNotFinite);
  in.v_m_s = 0.0;
  CHECK(step(in) == SupervisorState::Fault);
}

TEST(Supervisor, StopTimeLimitWithSpeedKnownGivesSafeStopTimeout) {
  SupervisorConfig<double> cfg;
  cfg.safe_stop_decel_m_s2 = 2.0;
  cfg.safe_stop_margin_us = 500000;
  CHECK(sup.configure(cfg) == ztrack::Status::Ok);
  to_tracking(4.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Disengage;
  in.v_m_s = 4.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  const std::int64_t entry = t;
  // The vehicle does not slow down: limit = 4 / 2 s + 0.5 s = 2.5 s after entry.
  while (t - entry < 2500000) {
    CHECK(step(in) == SupervisorState::SafeStop);
  }
  CHECK(step(in) == SupervisorState::Fault);
  LONGS_EQUAL(2510000, t - entry);
  CHECK(sup.reason() == Reason::SafeStopTimeout);
}

TEST(Supervisor, StopTimeLimitSaturatesForATinyDecelerationAndAHugeMargin) {
  SupervisorConfig<double> cfg;
  cfg.safe_stop_decel_m_s2 = 1e-20;  // valid (> 0): 4 m/s needs 4e20 s, beyond std::int64_t in us
  CHECK(sup.configure(cfg) == ztrack::Status::Ok);
  to_tracking(4.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Disengage;
  in.v_m_s = 4.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  for (int i = 0; i < 100; ++i) CHECK(step(in) == SupervisorState::SafeStop);  // no overflowed limit
  Supervisor<double> s2;
  cfg = SupervisorConfig<double>{};
  cfg.safe_stop_margin_us = INT64_MAX;
  CHECK(s2.configure(cfg) == ztrack::Status::Ok);
  SupervisorInputs<double> in2 = good();
  std::int64_t t2 = kT;
  CHECK(s2.step(t2, in2) == SupervisorState::Ready);
  in2.engage_req = EngageRequest::Engage;
  in2.v_m_s = 4.0;
  CHECK(s2.step(t2 += kT, in2) == SupervisorState::Tracking);
  in2.engage_req = EngageRequest::Disengage;
  CHECK(s2.step(t2 += kT, in2) == SupervisorState::SafeStop);
  for (int i = 0; i < 100; ++i) CHECK(s2.step(t2 += kT, in2) == SupervisorState::SafeStop);
}

TEST(Supervisor, StopWithSpeedUnknownFaultsAfterTheStopTime) {
  to_tracking(3.0);
  SupervisorInputs<double> in = good();
  in.v_m_s = 3.0;
  CHECK(step(in) == SupervisorState::Tracking);
  in.vehicle_state_fresh = false;
  CHECK(step(in) == SupervisorState::SafeStop);
  const std::int64_t entry = t;
  // 3 m/s at 2 m/s^2 = 1.5 s, plus the default 2 s margin.
  while (sup.state() == SupervisorState::SafeStop) step(in);
  CHECK(sup.state() == SupervisorState::Fault);
  CHECK(sup.reason() == Reason::VehicleStateTimeout);
  CHECK(t - entry > 3500000);
  CHECK(t - entry <= 3500000 + kT);
  CHECK_TRUE(sup.standstill_reached());
}

TEST(Supervisor, NamesMatchTheDbcValueTables) {
  STRCMP_EQUAL("SAFE_STOP", to_string(SupervisorState::SafeStop));
  STRCMP_EQUAL("VEHICLE_STATE_TIMEOUT", to_string(Reason::VehicleStateTimeout));
  CHECK_FALSE(is_fault(Reason::DisengageRequest));
  CHECK_FALSE(is_fault(Reason::TrajectoryComplete));
  CHECK_FALSE(is_fault(Reason::GoalReached));
  CHECK_TRUE(is_fault(Reason::BusOff));
}

namespace {
/// The DBC name of raw value v in table t, "UNKNOWN" if the table has no such value.
template <std::size_t N>
const char* dbc_name(const std::array<ztrack::can::ValueName, N>& t, int v) {
  for (const auto& e : t) {
    if (e.value == v) return e.name;
  }
  return "UNKNOWN";
}
}  // namespace

// The names the logs and the status decoder print for a raw value off the bus (any 0..255,
// also out of the enum): the DBC name, or UNKNOWN. Evaluated at run time, as a log does.
TEST(Supervisor, EveryRawValueHasItsDbcNameOrUnknown) {
  namespace gen = ztrack::can::gen;
  volatile int first = 0;  // keeps the loop a run-time one
  for (int raw = first; raw <= 255; ++raw) {
    const auto u = static_cast<std::uint8_t>(raw);
    STRCMP_EQUAL(dbc_name(gen::kSupervisorStateValueTable, raw), to_string(static_cast<SupervisorState>(u)));
    STRCMP_EQUAL(dbc_name(gen::kFaultCodeValueTable, raw), to_string(static_cast<Reason>(u)));
    STRCMP_EQUAL(dbc_name(gen::kEngageReqValueTable, raw), to_string(static_cast<EngageRequest>(u)));
  }
  STRCMP_EQUAL("UNKNOWN", to_string(static_cast<SupervisorState>(5)));
  STRCMP_EQUAL("GOAL_REACHED", to_string(static_cast<Reason>(15)));
  STRCMP_EQUAL("STEP_DEADLINE_MISSED", to_string(static_cast<Reason>(16)));
  STRCMP_EQUAL("POSE_JUMP", to_string(static_cast<Reason>(17)));
  STRCMP_EQUAL("UNKNOWN", to_string(static_cast<Reason>(18)));
  STRCMP_EQUAL("INVALID", to_string(static_cast<EngageRequest>(3)));
  STRCMP_EQUAL("UNKNOWN", to_string(static_cast<EngageRequest>(4)));
}

// ---- local safe-stop input (SupervisorInputs::local_stop, set by EcuApp::request_safe_stop)

TEST(Supervisor, LocalStopWhileTrackingStopsAndBlocksEngagementUntilCleared) {
  to_tracking(2.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Engage;  // the driver keeps asking for ENGAGE throughout
  in.local_stop = Reason::LocalStopRequest;
  in.v_m_s = 2.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  CHECK(sup.reason() == Reason::LocalStopRequest);
  CHECK_TRUE(sup.in_control());
  in.v_m_s = 0.04;
  CHECK(step(in) == SupervisorState::Init);  // not a fault: INIT at standstill
  CHECK(sup.reason() == Reason::LocalStopRequest);
  // While the request is active: perfect inputs and engage edges never give READY.
  for (int i = 0; i < 40; ++i) {
    in.engage_req = (i % 2) != 0 ? EngageRequest::Engage : EngageRequest::None;
    CHECK(step(in) == SupervisorState::Init);
    CHECK(sup.reason() == Reason::LocalStopRequest);
  }
  // Cleared with ENGAGE held from before: READY, but no engagement without a new edge.
  in.local_stop = Reason::None;
  in.engage_req = EngageRequest::Engage;
  CHECK(step(in) == SupervisorState::Ready);
  CHECK(step(in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::None;
  CHECK(step(in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::Engage;
  CHECK(step(in) == SupervisorState::Tracking);
  CHECK(sup.reason() == Reason::None);
}

TEST(Supervisor, LocalStopInReadyGoesToInitWithoutTakingControl) {
  CHECK(step(good()) == SupervisorState::Ready);
  SupervisorInputs<double> in = good();
  in.local_stop = Reason::Shutdown;
  in.v_m_s = 3.0;  // a vehicle the ECU does not control may be moving: it is not braked
  CHECK(step(in) == SupervisorState::Init);
  CHECK(sup.reason() == Reason::Shutdown);
  CHECK_FALSE(sup.in_control());
  CHECK_FALSE(sup.standstill_reached());
}

TEST(Supervisor, LocalStopInInitIsReportedAndKeepsInit) {
  SupervisorInputs<double> in = good();
  in.local_stop = Reason::LocalStopRequest;
  CHECK(step(in) == SupervisorState::Init);
  CHECK(sup.reason() == Reason::LocalStopRequest);
  in.local_stop = Reason::None;
  CHECK(step(in) == SupervisorState::Ready);
}

TEST(Supervisor, FaultsTakePriorityOverALocalStop) {
  to_tracking(2.0);
  SupervisorInputs<double> in = good();
  in.local_stop = Reason::Shutdown;
  in.pose_fresh = false;
  in.v_m_s = 2.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  CHECK(sup.reason() == Reason::PoseTimeout);
  // A local stop that arrives first is upgraded by a later fault, and the stop ends in FAULT.
  Supervisor<double> s2;
  std::int64_t t2 = 0;
  in = good();
  CHECK(s2.step(t2 += kT, in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::Engage;
  in.v_m_s = 2.0;
  CHECK(s2.step(t2 += kT, in) == SupervisorState::Tracking);
  in.local_stop = Reason::LocalStopRequest;
  CHECK(s2.step(t2 += kT, in) == SupervisorState::SafeStop);
  CHECK(s2.reason() == Reason::LocalStopRequest);
  in.localisation_valid = false;
  CHECK(s2.step(t2 += kT, in) == SupervisorState::SafeStop);
  CHECK(s2.reason() == Reason::LocalisationInvalid);
  in.v_m_s = 0.0;
  CHECK(s2.step(t2 += kT, in) == SupervisorState::Fault);
}

TEST(Supervisor, LocalStopThatNeverReachesStandstillTimesOut) {
  to_tracking(4.0);
  SupervisorInputs<double> in = good();
  in.local_stop = Reason::LocalStopRequest;
  in.v_m_s = 4.0;
  CHECK(step(in) == SupervisorState::SafeStop);
  const std::int64_t entry = t;
  // 4 m/s at the default 2 m/s^2 = 2 s, plus the default 2 s margin; the speed stays at 4 m/s.
  while (sup.state() == SupervisorState::SafeStop) step(in);
  LONGS_EQUAL(4010000, t - entry);
  CHECK(sup.state() == SupervisorState::Fault);
  CHECK(sup.reason() == Reason::SafeStopTimeout);
}

TEST(Supervisor, LocalStopReasonsAreNotFaultsAndNamedAsInTheDbc) {
  STRCMP_EQUAL("LOCAL_STOP_REQUEST", to_string(Reason::LocalStopRequest));
  STRCMP_EQUAL("SHUTDOWN", to_string(Reason::Shutdown));
  CHECK_FALSE(is_fault(Reason::LocalStopRequest));
  CHECK_FALSE(is_fault(Reason::Shutdown));
  CHECK_TRUE(is_local_stop(Reason::Shutdown));
  CHECK_FALSE(is_local_stop(Reason::DisengageRequest));
  CHECK_FALSE(is_local_stop(Reason::None));
}

// Issue 10: SAFE_STOP(GOAL_REACHED) at standstill holds (standstill_reached, no INIT, no
// FAULT however long) while ENGAGE is held, and goes to INIT once the request is released;
// a fault in the hold still ends in FAULT.
TEST(Supervisor, GoalReachedHoldsStandstillUntilTheEngageIsReleased) {
  to_tracking(0.0);
  sup.trip(t, Reason::GoalReached);
  CHECK(sup.state() == SupervisorState::SafeStop);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Engage;
  for (int i = 0; i < 1000; ++i) CHECK(step(in) == SupervisorState::SafeStop);  // 10 s, beyond any stop time
  CHECK(sup.standstill_reached());
  CHECK(sup.reason() == Reason::GoalReached);
  in.engage_req = EngageRequest::None;
  CHECK(step(in) == SupervisorState::Init);
  CHECK(sup.reason() == Reason::GoalReached);
  // A stale input during the hold: FAULT (in control).
  sup.reset();
  to_tracking(0.0);
  sup.trip(t, Reason::GoalReached);
  in = good();
  in.engage_req = EngageRequest::Engage;
  CHECK(step(in) == SupervisorState::SafeStop);
  in.pose_fresh = false;
  CHECK(step(in) == SupervisorState::Fault);
  CHECK(sup.reason() == Reason::PoseTimeout);
}

// Mutation survivors (docs/mutation-testing.md): the inputs' and the configuration's defaults.
TEST(Supervisor, DefaultInputsAreNotFreshAndTheDefaultMarginIsTwoSeconds) {
  SupervisorInputs<double> in;  // every freshness flag at its default
  in.trajectory_loaded = true;
  in.vehicle_state_fresh = true;
  in.engage_fresh = true;
  in.localisation_valid = true;
  CHECK(step(in) == SupervisorState::Init);  // pose_fresh defaults to false
  CHECK_TRUE(in.config_valid);
  CHECK_FALSE(in.bus_off);
  const SupervisorConfig<double> c;
  CHECK_EQUAL(2000000, c.safe_stop_margin_us);
}
