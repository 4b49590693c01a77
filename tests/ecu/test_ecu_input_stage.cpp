// Pins the units of the ECU's input and output stages: the freshness rule and the
// receive time (can/rx_check.hpp), the receive table (can/rx_table.hpp with the ECU's
// rows), pose pairing (the pair is as old as its older frame), the full-table DBC enum
// check, the output judgement and the command encoder (counters, CRCs, saturations).
#include "CppUTest/TestHarness.h"

#include <array>
#include <cstdint>
#include <limits>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_table.hpp"
#include "ztrack/ecu/command_encoder.hpp"
#include "ztrack/ecu/dbc_enums.hpp"
#include "ztrack/ecu/ecu_inputs.hpp"
#include "ztrack/ecu/output_judge.hpp"
#include "ztrack/ecu/pose_pairing.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using ztrack::Status;
using namespace ztrack::ecu;

namespace {
using PX = g::PoseXy<double>;
using PH = g::PoseHeading<double>;
using VS = g::VehicleState<double>;

zc::Frame pose_xy(std::uint8_t ctr, std::uint8_t epoch, double x, double y, std::int64_t stamp_us) {
  zc::Frame f = zc::blank_frame(PX::kMsg);
  zc::encode_raw(PX::kPoseEpoch, epoch, f.data);
  zc::encode(PX::kPoseX, x, f.data);
  zc::encode(PX::kPoseY, y, f.data);
  zc::seal(f, ctr);
  f.timestamp_us = stamp_us;
  return f;
}

zc::Frame vehicle_state(std::uint8_t ctr, double v, double steer, std::int64_t stamp_us = zc::kNoTimestamp) {
  zc::Frame f = zc::blank_frame(VS::kMsg);
  zc::encode(VS::kVehicleSpeed, v, f.data);
  zc::encode(VS::kSteerAngle, steer, f.data);
  zc::seal(f, ctr);
  f.timestamp_us = stamp_us;
  return f;
}

// A value table that differs from the supervisor's Reason in one entry, one with an extra entry.
constexpr std::array<zc::ValueName, 2> kWrongName{{{0, "INIT"}, {1, "READY_"}}};
constexpr std::array<zc::ValueName, 6> kExtraEntry{
    {{0, "INIT"}, {1, "READY"}, {2, "TRACKING"}, {3, "SAFE_STOP"}, {4, "FAULT"}, {5, "LIMP"}}};
constexpr std::array<zc::ValueName, 4> kMissingEntry{{{0, "INIT"}, {1, "READY"}, {2, "TRACKING"}, {3, "SAFE_STOP"}}};
// Every value present, one name differing only after its first letter.
constexpr std::array<zc::ValueName, 5> kLateDifference{
    {{0, "INIT"}, {1, "READY"}, {2, "TRACKING"}, {3, "SAFE_STOP"}, {4, "FAULX"}}};
}  // namespace

TEST_GROUP(Freshness){};

TEST(Freshness, WithinTimeoutIsTheOneRule) {
  CHECK_FALSE(zc::within_timeout(false, 0, 0, 50000));  // never happened
  CHECK_TRUE(zc::within_timeout(true, 100, 100, 50000));
  CHECK_TRUE(zc::within_timeout(true, 100, 50100, 50000));   // exactly the timeout: fresh
  CHECK_FALSE(zc::within_timeout(true, 100, 50101, 50000));  // one microsecond more: stale
  CHECK_FALSE(zc::within_timeout(true, 200, 100, 50000));    // stamped in the future
}

TEST(Freshness, ReceiveTimeIsTheStampWhenPlausible) {
  zc::Frame f;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));  // not stamped: the step time
  f.timestamp_us = 4200;
  LONGS_EQUAL(4200, zc::receive_time_us(f, 5000));
  f.timestamp_us = 5000;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
  f.timestamp_us = 5001;  // in the future of the step: the step time
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
  f.timestamp_us = -7;
  LONGS_EQUAL(5000, zc::receive_time_us(f, 5000));
}

TEST_GROUP(EcuRxTable) {
  EcuRxTable<double> rx;
  void setup() override { rx.configure(3, 2); }
};

TEST(EcuRxTable, RowsComeFromTheGeneratedTables) {
  LONGS_EQUAL(4, EcuRxTable<double>::kRows);
  LONGS_EQUAL(VS::kMsg.rx_timeout_us, rx.checker(kRxVehicleState).config().timeout_us);
  CHECK_EQUAL(VS::kMsg.id, rx.checker(kRxVehicleState).config().id);
  CHECK_EQUAL(PX::kMsg.id, rx.checker(kRxPoseXy).config().id);
  CHECK_EQUAL(PH::kMsg.id, rx.checker(kRxPoseHeading).config().id);
  CHECK_EQUAL(g::EngageRequest<double>::kMsg.id, rx.checker(kRxEngageRequest).config().id);
}

TEST(EcuRxTable, DecodedFrameRefreshesItsRowFromItsReceiveTime) {
  CHECK_FALSE(rx.fresh(kRxVehicleState, 0));
  LONGS_EQUAL(kRxVehicleState, rx.consume(vehicle_state(0, 3.5, 0.1, 20000), 30000));
  DOUBLES_EQUAL(3.5, rx.values().vehicle.v_m_s, 1e-9);
  DOUBLES_EQUAL(0.1, rx.values().vehicle.steer_rad, 1e-9);
  LONGS_EQUAL(20000, rx.received_us(kRxVehicleState));
  // Ages from its stamp (20 ms), not from the step (30 ms): stale 50 ms after the stamp.
  CHECK_TRUE(rx.fresh(kRxVehicleState, 70000));
  CHECK_FALSE(rx.fresh(kRxVehicleState, 70001));
  // An unstamped frame is judged at the step time.
  LONGS_EQUAL(kRxVehicleState, rx.consume(vehicle_state(1, 3.6, 0.1), 80000));
  LONGS_EQUAL(80000, rx.received_us(kRxVehicleState));
  LONGS_EQUAL(2, rx.counters().frames);
}

TEST(EcuRxTable, RejectedUndecodableAndUnknownFramesAreCountedAndNotUsed) {
  rx.consume(vehicle_state(0, 2.0, 0.0), 0);
  zc::Frame bad = vehicle_state(1, 9.0, 0.0);
  bad.data[3] = static_cast<std::uint8_t>(bad.data[3] ^ 0x10);  // CRC no longer matches
  LONGS_EQUAL(EcuRxTable<double>::kNone, rx.consume(bad, 10000));
  zc::Frame range = zc::blank_frame(VS::kMsg);
  zc::put_raw(VS::kSteerAngle, 200000, range.data);  // 2 rad > the DBC's 1 rad
  zc::seal(range, 1);
  LONGS_EQUAL(EcuRxTable<double>::kNone, rx.consume(range, 20000));
  zc::Frame other = zc::blank_frame(g::SteeringCmd<double>::kMsg);  // the ECU's own output id
  LONGS_EQUAL(EcuRxTable<double>::kNone, rx.consume(other, 20000));
  zc::Frame ext = vehicle_state(2, 1.0, 0.0);
  ext.extended = true;
  LONGS_EQUAL(EcuRxTable<double>::kNone, rx.consume(ext, 20000));
  DOUBLES_EQUAL(2.0, rx.values().vehicle.v_m_s, 1e-9);
  LONGS_EQUAL(0, rx.received_us(kRxVehicleState));
  LONGS_EQUAL(1, rx.counters().rejected);
  LONGS_EQUAL(1, rx.counters().decode_errors);
  LONGS_EQUAL(2, rx.counters().unknown);
  // Fresh only from the last decoded frame: stale 50 ms after t = 0.
  CHECK_FALSE(rx.fresh(kRxVehicleState, 50001));
}

TEST(EcuRxTable, OverriddenTimeoutAppliesToEveryRow) {
  EcuRxTable<double> t;
  t.configure(3, 2, 120000);
  LONGS_EQUAL(120000, t.checker(kRxPoseXy).config().timeout_us);
  LONGS_EQUAL(120000, t.checker(kRxEngageRequest).config().timeout_us);
}

TEST(EcuRxTable, UnconfiguredTableRejectsEverything) {
  EcuRxTable<double> t;
  LONGS_EQUAL(EcuRxTable<double>::kNone, t.consume(vehicle_state(0, 1.0, 0.0), 0));
  LONGS_EQUAL(1, t.counters().rejected);
}

TEST_GROUP(PosePairing){};

TEST(PosePairing, PairIsAsOldAsItsOlderFrame) {
  PosePairing<double> p;
  CHECK_FALSE(p.fresh(0, 50000, true));
  p.update(true, PoseXyValues<double>{1.0, 2.0, 7}, 12000, true, PoseHeadingValues<double>{0.5, 7, true}, 10000);
  DOUBLES_EQUAL(1.0, p.x_m(), 0);
  DOUBLES_EQUAL(2.0, p.y_m(), 0);
  DOUBLES_EQUAL(0.5, p.psi_rad(), 0);
  CHECK_TRUE(p.localisation_valid());
  LONGS_EQUAL(10000, p.paired_us());
  CHECK_TRUE(p.fresh(60000, 50000, true));
  CHECK_FALSE(p.fresh(60001, 50000, true));
  CHECK_FALSE(p.fresh(20000, 50000, false));  // an invalidated stream
}

TEST(PosePairing, MismatchedEpochsOrStaleFramesKeepTheOldPair) {
  PosePairing<double> p;
  p.update(true, PoseXyValues<double>{1.0, 2.0, 3}, 0, true, PoseHeadingValues<double>{0.5, 3, true}, 0);
  p.update(true, PoseXyValues<double>{9.0, 9.0, 4}, 10000, true, PoseHeadingValues<double>{0.9, 5, false}, 10000);
  DOUBLES_EQUAL(1.0, p.x_m(), 0);
  LONGS_EQUAL(0, p.paired_us());
  p.update(false, PoseXyValues<double>{9.0, 9.0, 6}, 20000, true, PoseHeadingValues<double>{0.9, 6, false}, 20000);
  DOUBLES_EQUAL(1.0, p.x_m(), 0);
  p.update(true, PoseXyValues<double>{9.0, 8.0, 6}, 20000, true, PoseHeadingValues<double>{0.9, 6, false}, 20000);
  DOUBLES_EQUAL(9.0, p.x_m(), 0);
  CHECK_FALSE(p.localisation_valid());
  // Unset epochs (-1 and -2 by default) never pair.
  PosePairing<double> q;
  q.update(true, PoseXyValues<double>{}, 0, true, PoseHeadingValues<double>{}, 0);
  CHECK_FALSE(q.fresh(0, 50000, true));
}

TEST(EcuRxTable, PoseRowsFeedThePairingWithTheirStamps) {
  zc::Frame h = zc::blank_frame(PH::kMsg);
  zc::encode_raw(PH::kPoseEpoch, 2, h.data);
  zc::encode(PH::kPoseHeading, -1.0, h.data);
  zc::encode_raw(PH::kPoseValid, 1, h.data);
  zc::seal(h, 0);
  h.timestamp_us = 9000;
  rx.consume(pose_xy(0, 2, 10.0, -3.0, 9500), 10000);
  rx.consume(h, 10000);
  PosePairing<double> p;
  p.update(rx.fresh(kRxPoseXy, 10000), rx.values().pose_xy, rx.received_us(kRxPoseXy),
           rx.fresh(kRxPoseHeading, 10000), rx.values().pose_heading, rx.received_us(kRxPoseHeading));
  LONGS_EQUAL(9000, p.paired_us());
  DOUBLES_EQUAL(10.0, p.x_m(), 1e-9);
  DOUBLES_EQUAL(-3.0, p.y_m(), 1e-9);
  DOUBLES_EQUAL(-1.0, p.psi_rad(), 1e-9);
}

TEST_GROUP(DbcEnums){};

TEST(DbcEnums, FullTablesAreCompared) {
  CHECK_TRUE(detail::enum_matches_value_table<SupervisorState>(g::kSupervisorStateValueTable));
  CHECK_TRUE(detail::enum_matches_value_table<Reason>(g::kFaultCodeValueTable));
  CHECK_TRUE(detail::enum_matches_value_table<EngageRequest>(g::kEngageReqValueTable));
  LONGS_EQUAL(5, g::kSupervisorStateValueCount);
  LONGS_EQUAL(18, g::kFaultCodeValueCount);
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(kWrongName));
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(kExtraEntry));    // DBC has a value the enum lacks
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(kMissingEntry));  // enum has a value the DBC lacks
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(kLateDifference));  // names compared to the end
  CHECK_FALSE(detail::same_name("FAULT", "FAULTY"));
  CHECK_FALSE(detail::same_name("FAULTY", "FAULT"));
  CHECK_TRUE(detail::same_name("", ""));
  CHECK_FALSE(detail::enum_matches_value_table<EngageRequest>(g::kSupervisorStateValueTable));
}

TEST_GROUP(OutputJudge){};

TEST(OutputJudge, ReasonsToStop) {
  OutputJudge<double> j;
  j.configure(2.0, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(j.judge(Status::Ok, 0.1, 0.0, 1.0, 0.5) == Reason::None);
  CHECK(j.judge(Status::SpeedTooLowForSteering, 0.1, 0.0, 1.0, 0.5) == Reason::None);
  CHECK(j.judge(Status::Ok, nan, 0.0, 1.0, 0.5) == Reason::CommandNotFinite);
  CHECK(j.judge(Status::Ok, 0.1, 0.0, 1.0, 2.5) == Reason::TrackerError);
  CHECK(j.judge(Status::Ok, 0.1, 0.0, 1.0, nan) == Reason::TrackerError);
  CHECK(j.judge(Status::NotFinite, 0.1, 0.0, 1.0, 0.5) == Reason::TrackerError);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.1, 0.0, 1.0, 0.5) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.1, 0.0, 1.0, 0.5) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.1, 0.0, 1.0, 0.5) == Reason::TrackerError);  // the third in a row
  j.reset();
  CHECK(j.judge(Status::OutsideProvenRegion, 0.1, 0.0, 1.0, 0.5) == Reason::None);
}

TEST_GROUP(CommandEncoder){};

TEST(CommandEncoder, FramesCarryCountersCrcsAndTheCommand) {
  CommandEncoder<double> e;
  LimitedCommand<double> c;
  c.steer_rad = 0.25;
  c.steer_rate_rad_s = -0.5;
  c.accel_m_s2 = -1.5;
  for (int i = 0; i < 20; ++i) {
    const zc::Frame s = e.steering(c, true);
    const zc::Frame a = e.accel(c, true, i == 19);
    CHECK_TRUE(zc::crc_ok(s));
    CHECK_TRUE(zc::crc_ok(a));
    LONGS_EQUAL(i % 16, zc::alive_counter(s));
    LONGS_EQUAL(i % 16, zc::alive_counter(a));
    using ST = g::SteeringCmd<double>;
    using AC = g::AccelCmd<double>;
    DOUBLES_EQUAL(0.25, zc::decode(ST::kSteerAngleCmd, s.data).value, 1e-9);
    DOUBLES_EQUAL(-0.5, zc::decode(ST::kSteerRateCmd, s.data).value, 1e-9);
    LONGS_EQUAL(1, zc::decode_raw(ST::kSteerReqActive, s.data).value);
    DOUBLES_EQUAL(-1.5, zc::decode(AC::kAccelReq, a.data).value, 1e-9);
    LONGS_EQUAL(i == 19 ? 1 : 0, zc::decode_raw(AC::kStandstillReq, a.data).value);
  }
  LONGS_EQUAL(0, e.saturations());
  c.steer_rad = 5.0;  // beyond the DBC's 1 rad: saturated and counted
  e.steering(c, true);
  LONGS_EQUAL(1, e.saturations());
}

TEST(CommandEncoder, StatusFrameReportsAndClampsTheTrackingError) {
  using CS = g::ControllerStatus<double>;
  CommandEncoder<double> e;
  StatusReport<double> r;
  r.state = SupervisorState::SafeStop;
  r.reason = Reason::PoseTimeout;
  r.tracking_error_m = 1e6;  // documented clamp at 65.535 m, not counted
  r.overruns = 3;
  r.vehicle_state_ok = true;
  const zc::Frame f = e.status(r);
  CHECK_TRUE(zc::crc_ok(f));
  LONGS_EQUAL(3, zc::decode_raw(CS::kSupervisorState, f.data).value);
  LONGS_EQUAL(2, zc::decode_raw(CS::kFaultCode, f.data).value);
  DOUBLES_EQUAL(65.535, zc::decode(CS::kTrackingError, f.data).value, 1e-9);
  LONGS_EQUAL(3, zc::decode_raw(CS::kOverrunCount, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kPoseOk, f.data).value);
  LONGS_EQUAL(1, zc::decode_raw(CS::kVehicleStateOk, f.data).value);
  LONGS_EQUAL(0, e.saturations());
}

// Mutation survivor (docs/mutation-testing.md): a default report is INIT, NONE, no error, no
// overruns, no input flags.
TEST(CommandEncoder, DefaultStatusReportEncodesAllZero) {
  using CS = g::ControllerStatus<double>;
  CommandEncoder<double> e;
  const zc::Frame f = e.status(StatusReport<double>{});
  CHECK_TRUE(zc::crc_ok(f));
  LONGS_EQUAL(0, zc::decode_raw(CS::kSupervisorState, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kFaultCode, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kOverrunCount, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kPoseOk, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kVehicleStateOk, f.data).value);
  LONGS_EQUAL(0, zc::decode_raw(CS::kEngageRequestOk, f.data).value);
  DOUBLES_EQUAL(0.0, zc::decode(CS::kTrackingError, f.data).value, 0.0);
}
