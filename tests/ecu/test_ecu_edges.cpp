// Edge cases of ecu/ecu_app.hpp, supervisor.hpp, actuator_limiter.hpp, ecu_inputs.hpp and
// output_judge.hpp: every refusal of a bad configuration field, the rare state edges of the
// supervisor, the non-finite inputs of the limiter and the judge, a counter-invalidated pose
// stream, out-of-range decodes, a Fixed arithmetic error in the controller step and the status
// frame of an app whose reconfiguration failed. Time is explicit integer microseconds.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "scalar_testing.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"
#include "ztrack/ecu/command_encoder.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/ecu/ecu_inputs.hpp"
#include "ztrack/ecu/output_judge.hpp"
#include "ztrack/ecu/supervisor.hpp"

#include "CppUTest/TestHarness.h"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using ztrack::Status;
using namespace ztrack::ecu;

namespace {

constexpr std::int64_t kT = 10000;  // control period, 10 ms
constexpr std::int64_t kNoRaw = std::numeric_limits<std::int64_t>::min();

using VS = g::VehicleState<double>;
using PX = g::PoseXy<double>;
using PH = g::PoseHeading<double>;
using EN = g::EngageRequest<double>;
using ST = g::SteeringCmd<double>;
using AC = g::AccelCmd<double>;
using CS = g::ControllerStatus<double>;

struct Ref {};  // the fake controller ignores the reference

template <class S>
struct Meas {
  S x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
};

template <class S>
struct FakeOut {
  struct {
    S steer_rad{}, steer_rate_rad_s{}, accel_m_s2{};
    std::int8_t gear{1};
  } cmd;
  Status status{Status::Ok};
  struct {
    S error_m{};
    bool goal_reached{false};
  } diag;
};

/// Commands a fixed steering angle/rate, acceleration and gear (test_ecu_app.cpp's fake), plus an
/// injectable fixed-point overflow inside its step (a finite command with the sticky flag raised).
template <class S>
struct FakeController {
  S steer{S(0.1)}, rate{S(0.2)}, accel{S(1.0)}, error{S(0.05)};
  std::int8_t gear{1};
  Status status{Status::Ok};
  bool overflow{false};
  int starts{0};
  int steps{0};
  Status start(const Ref&, std::int64_t) {
    ++starts;
    return Status::Ok;
  }
  FakeOut<S> step(std::int64_t, const Meas<S>&) {
    ++steps;
    if (overflow) {
      const S big = S(3000000.0);  // above sqrt(2^31): the product saturates and raises kOverflow
      const S sq = big * big;
      CHECK_FALSE(ztrack::m::isfinite(sq));
    }
    FakeOut<S> o;
    o.cmd.steer_rad = steer;
    o.cmd.steer_rate_rad_s = rate;
    o.cmd.accel_m_s2 = accel;
    o.cmd.gear = gear;
    o.status = status;
    o.diag.error_m = error;
    return o;
  }
};

/// The vehicle/localisation side without a bus: builds the input frames of each period (vehicle
/// moving on a straight line at v along psi = 0, so the pose check's prediction is exact), steps
/// the app and decodes what it sent.
template <class S, class Ctl = FakeController<S>>
struct Bench {
  Ctl ctl;
  EcuApp<S, Ctl, Ref, Meas<S>> app{ctl};
  Ref ref;
  std::int64_t t{0};
  double v{0}, steer{0}, x{0}, y{0};
  g::EngageReqValue engage{g::EngageReqValue::kNone};
  bool send_vs{true};
  bool repeat_xy_counter{false}, repeat_hd_counter{false};  // resend the previous alive counter
  std::int64_t speed_raw{kNoRaw}, heading_raw{kNoRaw};        // raw override of the next frame
  std::uint8_t c_vs{0}, c_en{0}, epoch{0};
  std::uint8_t sent_xy{15}, sent_hd{15};  // counter last sent (15: the first frame carries 0)
  bool null_tx{false};
  std::size_t n_tx{0};
  int n_status{0}, state{-1}, reason{-1};
  bool pose_ok{false}, steer_active{false}, accel_active{false}, standstill_req{false};
  int gear_req{-1};  // ACCEL_CMD.GEAR_REQ last sent (0 FORWARD, 1 REVERSE; -1 none yet)
  long overruns{-1};  // CONTROLLER_STATUS.OVERRUN_COUNT last sent (-1 none yet)
  double steer_cmd{0}, accel_cmd{0}, tracking_error_m{-1};

  explicit Bench(bool configure = true) {
    if (configure) {
      CHECK(app.configure(EcuConfig<S>{}) == Status::Ok);
      CHECK(app.load_trajectory(ref, 0) == Status::Ok);
    }
  }

  std::size_t inputs(zc::Frame* rx) {
    std::size_t n = 0;
    if (send_vs) {
      zc::Frame f = zc::blank_frame(VS::kMsg);
      zc::encode(VS::kVehicleSpeed, v, f.data);
      zc::encode(VS::kSteerAngle, steer, f.data);
      if (speed_raw != kNoRaw) zc::put_raw(VS::kVehicleSpeed, speed_raw, f.data);
      speed_raw = kNoRaw;
      zc::seal(f, c_vs);
      c_vs = zc::next_counter(c_vs);
      rx[n++] = f;
    }
    zc::Frame p = zc::blank_frame(PX::kMsg);
    zc::encode_raw(PX::kPoseEpoch, epoch, p.data);
    zc::encode(PX::kPoseX, x, p.data);
    zc::encode(PX::kPoseY, y, p.data);
    if (!repeat_xy_counter) sent_xy = zc::next_counter(sent_xy);
    zc::seal(p, sent_xy);
    rx[n++] = p;
    zc::Frame h = zc::blank_frame(PH::kMsg);
    zc::encode_raw(PH::kPoseEpoch, epoch, h.data);
    zc::encode(PH::kPoseHeading, 0.0, h.data);
    if (heading_raw != kNoRaw) zc::put_raw(PH::kPoseHeading, heading_raw, h.data);
    heading_raw = kNoRaw;
    zc::encode_raw(PH::kPoseValid, 1, h.data);
    if (!repeat_hd_counter) sent_hd = zc::next_counter(sent_hd);
    zc::seal(h, sent_hd);
    rx[n++] = h;
    epoch = static_cast<std::uint8_t>((epoch + 1) % 16);
    zc::Frame e = zc::blank_frame(EN::kMsg);
    zc::encode_raw(EN::kEngageReq, static_cast<std::int64_t>(engage), e.data);
    zc::seal(e, c_en);
    c_en = zc::next_counter(c_en);
    rx[n++] = e;
    return n;
  }

  void decode(const zc::Frame* tx, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      const zc::Frame& f = tx[k];
      CHECK_TRUE(zc::crc_ok(f));
      if (f.id == ST::kMsg.id) {
        steer_active = zc::decode_raw(ST::kSteerReqActive, f.data).value == 1;
        steer_cmd = zc::decode(ST::kSteerAngleCmd, f.data).value;
      } else if (f.id == AC::kMsg.id) {
        accel_active = zc::decode_raw(AC::kAccelReqActive, f.data).value == 1;
        standstill_req = zc::decode_raw(AC::kStandstillReq, f.data).value == 1;
        gear_req = static_cast<int>(zc::decode_raw(AC::kGearReq, f.data).value);
        accel_cmd = zc::decode(AC::kAccelReq, f.data).value;
      } else if (f.id == CS::kMsg.id) {
        ++n_status;
        state = static_cast<int>(zc::decode_raw(CS::kSupervisorState, f.data).value);
        reason = static_cast<int>(zc::decode_raw(CS::kFaultCode, f.data).value);
        pose_ok = zc::decode_raw(CS::kPoseOk, f.data).value == 1;
        tracking_error_m = zc::decode(CS::kTrackingError, f.data).value;
        overruns = static_cast<long>(zc::decode_raw(CS::kOverrunCount, f.data).value);
      } else {
        FAIL("unexpected frame id");
      }
    }
  }

  void period() {
    t += kT;
    x += v * 1e-6 * static_cast<double>(kT);
    zc::Frame rx[8];
    const std::size_t n = inputs(rx);
    zc::Frame tx[8];
    n_tx = app.step(t, rx, n, null_tx ? nullptr : tx, 8);
    if (!null_tx) decode(tx, n_tx);
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) period();
  }
  /// INIT -> READY (armed by NONE) -> TRACKING on the ENGAGE edge, at v_m_s.
  void engage_at(double v_m_s) {
    v = v_m_s;
    run(3);
    CHECK(app.state() == SupervisorState::Ready);
    engage = g::EngageReqValue::kEngage;
    period();
    CHECK(app.state() == SupervisorState::Tracking);
  }
};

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

/// A supervisor driven to TRACKING at v (READY at 10 ms, TRACKING at 20 ms).
void to_tracking(Supervisor<double>& s, double v) {
  SupervisorInputs<double> in = good();
  CHECK(s.step(kT, in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::Engage;
  in.v_m_s = v;
  CHECK(s.step(2 * kT, in) == SupervisorState::Tracking);
}

/// TRACKING at 5 m/s, then DISENGAGE at 3 kT, still at 5 m/s: SAFE_STOP; the inputs of that step.
SupervisorInputs<double> to_safe_stop(Supervisor<double>& s) {
  to_tracking(s, 5.0);
  SupervisorInputs<double> in = good();
  in.v_m_s = 5.0;
  in.engage_req = EngageRequest::Disengage;
  CHECK(s.step(3 * kT, in) == SupervisorState::SafeStop);
  return in;
}

}  // namespace

// ---------------------------------------------------------------- ActuatorLimiter

TEST_GROUP(EdgeLimiter){};

// validate(ActuatorLimits) refuses each field non-finite and each bound crossed by one step,
// and accepts each closed bound (1 rad, 2 rad/s, 5 m/s^2, -10 m/s^2) exactly.
template <class S>
static void limiter_validate_each_field() {
  using L = ActuatorLimits<S>;
  const S nf = ztrack_test::not_finite<S>();
  const std::vector<std::function<void(L&)>> bad = {
      [&](L& l) { l.max_steer_rad = nf; },        [&](L& l) { l.max_steer_rate_rad_s = nf; },
      [&](L& l) { l.max_accel_m_s2 = nf; },       [&](L& l) { l.min_accel_m_s2 = nf; },
      [&](L& l) { l.max_jerk_m_s3 = nf; },        [](L& l) { l.max_steer_rad = S(0); },
      [](L& l) { l.max_steer_rad = S(1.01); },    [](L& l) { l.max_steer_rate_rad_s = S(0); },
      [](L& l) { l.max_steer_rate_rad_s = S(2.01); }, [](L& l) { l.max_accel_m_s2 = S(-1); },
      [](L& l) { l.max_accel_m_s2 = S(5.01); },   [](L& l) { l.min_accel_m_s2 = S(0); },
      [](L& l) { l.min_accel_m_s2 = S(-10.01); }, [](L& l) { l.max_jerk_m_s3 = S(0); },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    L l;
    bad[i](l);
    CHECK_FALSE_TEXT(validate(l), StringFromFormat("case %u", static_cast<unsigned>(i)).asCharString());
  }
  L edge;
  edge.max_steer_rad = S(1);
  edge.max_steer_rate_rad_s = S(2);
  edge.max_accel_m_s2 = S(5);
  edge.min_accel_m_s2 = S(-10);
  CHECK_TRUE(validate(edge));
  CHECK_TRUE(validate(L{}));
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeLimiter, ValidateEachFieldDouble) { limiter_validate_each_field<double>(); }
TEST(EdgeLimiter, ValidateEachFieldFloat) { limiter_validate_each_field<float>(); }
TEST(EdgeLimiter, ValidateEachFieldFixed) { limiter_validate_each_field<ztrack::Fixed>(); }

// reset() clamps the held output into the limits and replaces a non-finite one by 0; apply()
// replaces each non-finite input alone (held angle, zero rate, held accel) and freezes the
// output for a non-finite, zero or negative period.
template <class S>
static void limiter_non_finite_inputs(double tol) {
  ActuatorLimiter<S> lim;
  lim.configure(ActuatorLimits<S>{});  // 0.6 rad, 1 rad/s, [-6, 2] m/s^2, 10 m/s^3
  const S nf = ztrack_test::not_finite<S>();
  lim.reset(S(0.9), S(-8));  // beyond both limits: clamped
  DOUBLES_EQUAL(0.6, ztrack_test::to_double(lim.last_steer_rad()), tol);
  DOUBLES_EQUAL(-6.0, ztrack_test::to_double(lim.last_accel_m_s2()), tol);
  lim.reset(S(-0.9), S(3));
  DOUBLES_EQUAL(-0.6, ztrack_test::to_double(lim.last_steer_rad()), tol);
  DOUBLES_EQUAL(2.0, ztrack_test::to_double(lim.last_accel_m_s2()), tol);
  lim.reset(nf, nf);
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(lim.last_steer_rad()), 0.0);
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(lim.last_accel_m_s2()), 0.0);

  const S dt = S(0.01);
  lim.reset(S(0.2), S(1));
  // Non-finite steering alone: the held 0.2 rad; the rate and accel pass (inside every limit).
  LimitedCommand<S> o = lim.apply(nf, S(0.3), S(1), dt);
  CHECK_TRUE(o.not_finite);
  DOUBLES_EQUAL(0.2, ztrack_test::to_double(o.steer_rad), tol);
  DOUBLES_EQUAL(0.3, ztrack_test::to_double(o.steer_rate_rad_s), tol);
  DOUBLES_EQUAL(1.0, ztrack_test::to_double(o.accel_m_s2), tol);
  CHECK_FALSE(o.limited);
  // Non-finite rate alone: 0 rad/s.
  o = lim.apply(S(0.2), nf, S(1), dt);
  CHECK_TRUE(o.not_finite);
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(o.steer_rate_rad_s), 0.0);
  DOUBLES_EQUAL(0.2, ztrack_test::to_double(o.steer_rad), tol);
  // Non-finite accel alone: the held 1 m/s^2.
  o = lim.apply(S(0.2), S(0), nf, dt);
  CHECK_TRUE(o.not_finite);
  DOUBLES_EQUAL(1.0, ztrack_test::to_double(o.accel_m_s2), tol);
  // All finite: not flagged.
  o = lim.apply(S(0.2), S(0), S(1), dt);
  CHECK_FALSE(o.not_finite);
  // A zero, negative or non-finite period allows no change at all: output frozen at (0.2, 1).
  const S periods[] = {S(0), S(-0.01), nf};
  for (const S p : periods) {
    o = lim.apply(S(-0.5), S(0), S(-5), p);
    DOUBLES_EQUAL(0.2, ztrack_test::to_double(o.steer_rad), tol);
    DOUBLES_EQUAL(1.0, ztrack_test::to_double(o.accel_m_s2), tol);
    CHECK_TRUE(o.limited);
    CHECK_FALSE(o.not_finite);
  }
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeLimiter, NonFiniteInputsAndPeriodsDouble) { limiter_non_finite_inputs<double>(1e-12); }
TEST(EdgeLimiter, NonFiniteInputsAndPeriodsFloat) { limiter_non_finite_inputs<float>(1e-6); }
// Fixed: the decimal constants are 0.5 ulp off, a few sums: 4 ulp.
TEST(EdgeLimiter, NonFiniteInputsAndPeriodsFixed) {
  limiter_non_finite_inputs<ztrack::Fixed>(4 * ztrack_test::resolution<ztrack::Fixed>());
}

// ---------------------------------------------------------------- OutputJudge

TEST_GROUP(EdgeJudge){};

// reset() (at engagement) restarts the OUTSIDE_PROVEN_REGION run from 0: after two such steps and a
// reset, three more are tolerated at max = 3 and the fourth is TRACKER_ERROR (killed mutant
// output_judge.hpp:26 `outside_steps_ = 0` -> 1).
TEST(EdgeJudge, ResetRestartsTheOutsideRun) {
  OutputJudge<double> j;
  j.configure(2.0, 3);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::None);
  j.reset();
  for (int k = 0; k < 3; ++k) CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::TrackerError);
}

// Each command component non-finite alone is COMMAND_NOT_FINITE; OUTSIDE_PROVEN_REGION is
// tolerated for exactly max steps in a row and any other status resets the run; a non-finite
// error or one above the limit is TRACKER_ERROR, one equal to the limit is not.
template <class S>
static void judge_edges() {
  OutputJudge<S> j;
  j.configure(S(1.5), 2);
  const S nf = ztrack_test::not_finite<S>();
  const S e = S(0.1);
  CHECK(j.judge(Status::Ok, nf, S(0), S(0), e) == Reason::CommandNotFinite);
  CHECK(j.judge(Status::Ok, S(0), nf, S(0), e) == Reason::CommandNotFinite);
  CHECK(j.judge(Status::Ok, S(0), S(0), nf, e) == Reason::CommandNotFinite);
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::TrackerError);  // 3rd in a row
  CHECK(j.judge(Status::SpeedTooLowForSteering, S(0), S(0), S(0), e) == Reason::None);  // resets the run
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::None);
  j.reset();
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), e) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, S(0), S(0), S(0), nf) == Reason::TrackerError);  // within the run, bad error
  CHECK(j.judge(Status::NotReady, S(0), S(0), S(0), e) == Reason::TrackerError);
  CHECK(j.judge(Status::Ok, S(0), S(0), S(0), nf) == Reason::TrackerError);
  CHECK(j.judge(Status::Ok, S(0), S(0), S(0), S(1.5)) == Reason::None);
  CHECK(j.judge(Status::Ok, S(0), S(0), S(0), S(1.5) + ztrack_test::spacing_above(S(1.5))) == Reason::TrackerError);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeJudge, EveryRefusalDouble) { judge_edges<double>(); }
TEST(EdgeJudge, EveryRefusalFloat) { judge_edges<float>(); }
TEST(EdgeJudge, EveryRefusalFixed) { judge_edges<ztrack::Fixed>(); }

// ---------------------------------------------------------------- EcuRxSpec decoders

TEST_GROUP(EdgeInputs){};

// A VEHICLE_SPEED or STEER_ANGLE raw beyond its DBC range (+-100000) and a POSE_HEADING raw
// beyond +-31416 fail their decoder and leave the stored values untouched; the range ends decode.
// steer_raw: the good frame's STEER_ANGLE raw, -100000 (-1 rad) in every Scalar. Found by this
// test: Fixed decoded the 1e-5 factor as raw / 99999 (fixed::reciprocal_count took n = 99999,
// whose 1/n rounds to the same Q32 as 1e-5), so -100000 read -1.0000100001.
template <class S>
static void decoders_refuse_out_of_range(double tol, std::int64_t steer_raw) {
  using Spec = EcuRxSpec<S>;
  const double steer = static_cast<double>(steer_raw) * 1e-5;
  EcuRxValues<S> v;
  std::array<std::uint8_t, 8> d{};
  zc::put_raw(VS::kVehicleSpeed, 100000, d);
  zc::put_raw(VS::kSteerAngle, steer_raw, d);
  CHECK_TRUE(Spec::decode_vehicle_state(d, v));
  DOUBLES_EQUAL(100.0, ztrack_test::to_double(v.vehicle.v_m_s), tol * 100);
  DOUBLES_EQUAL(steer, ztrack_test::to_double(v.vehicle.steer_rad), tol);
  const std::int64_t bad_speed[] = {100001, -100001};
  for (const std::int64_t raw : bad_speed) {
    zc::put_raw(VS::kVehicleSpeed, raw, d);
    zc::put_raw(VS::kSteerAngle, 0, d);
    CHECK_FALSE(Spec::decode_vehicle_state(d, v));
    DOUBLES_EQUAL(100.0, ztrack_test::to_double(v.vehicle.v_m_s), tol * 100);
    DOUBLES_EQUAL(steer, ztrack_test::to_double(v.vehicle.steer_rad), tol);
  }
  zc::put_raw(VS::kVehicleSpeed, 0, d);
  zc::put_raw(VS::kSteerAngle, 100001, d);
  CHECK_FALSE(Spec::decode_vehicle_state(d, v));
  DOUBLES_EQUAL(100.0, ztrack_test::to_double(v.vehicle.v_m_s), tol * 100);

  std::array<std::uint8_t, 8> h{};
  zc::put_raw(PH::kPoseHeading, -31416, h);
  zc::put_raw(PH::kPoseEpoch, 7, h);
  zc::put_raw(PH::kPoseValid, 1, h);
  CHECK_TRUE(Spec::decode_pose_heading(h, v));
  DOUBLES_EQUAL(-3.1416, ztrack_test::to_double(v.pose_heading.psi_rad), tol * 4);
  CHECK_EQUAL(7, v.pose_heading.epoch);
  CHECK_TRUE(v.pose_heading.valid);
  zc::put_raw(PH::kPoseHeading, 31417, h);
  zc::put_raw(PH::kPoseEpoch, 8, h);
  zc::put_raw(PH::kPoseValid, 0, h);
  CHECK_FALSE(Spec::decode_pose_heading(h, v));
  CHECK_EQUAL(7, v.pose_heading.epoch);
  CHECK_TRUE(v.pose_heading.valid);
  DOUBLES_EQUAL(-3.1416, ztrack_test::to_double(v.pose_heading.psi_rad), tol * 4);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeInputs, DecodersRefuseOutOfRangeDouble) { decoders_refuse_out_of_range<double>(1e-12, -100000); }
TEST(EdgeInputs, DecodersRefuseOutOfRangeFloat) { decoders_refuse_out_of_range<float>(1e-6, -100000); }
TEST(EdgeInputs, DecodersRefuseOutOfRangeFixed) { decoders_refuse_out_of_range<ztrack::Fixed>(1e-9, -100000); }

// ---------------------------------------------------------------- Supervisor

TEST_GROUP(EdgeSupervisor){};

// validate(SupervisorConfig) refuses each field non-finite or not positive; configure() with
// any of them reports InvalidArgument and the next step goes to FAULT(INVALID_CONFIG).
template <class S>
static void supervisor_validate_each_field() {
  using C = SupervisorConfig<S>;
  const S nf = ztrack_test::not_finite<S>();
  const std::vector<std::function<void(C&)>> bad = {
      [&](C& c) { c.safe_stop_decel_m_s2 = nf; }, [&](C& c) { c.standstill_speed_m_s = nf; },
      [](C& c) { c.safe_stop_decel_m_s2 = S(0); }, [](C& c) { c.standstill_speed_m_s = S(0); },
      [](C& c) { c.standstill_speed_m_s = S(-0.1); }, [](C& c) { c.safe_stop_margin_us = 0; },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    C c;
    bad[i](c);
    CHECK_FALSE_TEXT(validate(c), StringFromFormat("case %u", static_cast<unsigned>(i)).asCharString());
    Supervisor<S> s;
    CHECK(s.configure(c) == Status::InvalidArgument);
    SupervisorInputs<S> in;
    in.trajectory_loaded = in.pose_fresh = in.vehicle_state_fresh = in.engage_fresh = in.localisation_valid = true;
    CHECK(s.step(kT, in) == SupervisorState::Fault);
    CHECK(s.reason() == Reason::InvalidConfig);
  }
  C ok;
  ok.safe_stop_margin_us = 1;
  CHECK_TRUE(validate(ok));
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeSupervisor, ValidateEachFieldDouble) { supervisor_validate_each_field<double>(); }
TEST(EdgeSupervisor, ValidateEachFieldFloat) { supervisor_validate_each_field<float>(); }
TEST(EdgeSupervisor, ValidateEachFieldFixed) { supervisor_validate_each_field<ztrack::Fixed>(); }

// READY without a loaded trajectory (every input fresh) falls back to INIT with no reason.
TEST(EdgeSupervisor, ReadyWithoutTrajectoryFallsBackToInit) {
  Supervisor<double> s;
  CHECK(s.step(kT, good()) == SupervisorState::Ready);
  SupervisorInputs<double> in = good();
  in.trajectory_loaded = false;
  CHECK(s.step(2 * kT, in) == SupervisorState::Init);
  CHECK(s.reason() == Reason::None);
  CHECK(s.step(3 * kT, in) == SupervisorState::Init);  // and stays there without one
}

// trip() in SAFE_STOP only replaces a non-fault reason by a fault one: a non-fault trip
// (GOAL_REACHED) keeps DISENGAGE_REQUEST, a second fault keeps the first; outside
// TRACKING/SAFE_STOP trip() changes nothing.
TEST(EdgeSupervisor, TripInSafeStopOnlyUpgradesANonFaultReason) {
  Supervisor<double> s;
  s.trip(0, Reason::TrackerError);  // INIT: nothing
  CHECK(s.state() == SupervisorState::Init);
  CHECK(s.reason() == Reason::None);
  (void)to_safe_stop(s);
  CHECK(s.reason() == Reason::DisengageRequest);
  s.trip(3 * kT, Reason::GoalReached);  // not a fault
  CHECK(s.reason() == Reason::DisengageRequest);
  s.trip(3 * kT, Reason::LocalStopRequest);  // not a fault either
  CHECK(s.reason() == Reason::DisengageRequest);
  s.trip(3 * kT, Reason::TrackerError);
  CHECK(s.reason() == Reason::TrackerError);
  s.trip(3 * kT, Reason::PoseJump);  // a second fault: the first is kept
  CHECK(s.reason() == Reason::TrackerError);
  CHECK(s.state() == SupervisorState::SafeStop);
}

// A fresh VEHICLE_STATE with a NaN speed is an unknown speed: it neither replaces the last
// finite speed (the stop time is computed from 5 m/s: 5 / 2 s + 2 s margin = 4.5 s) nor counts
// as standstill; so SAFE_STOP lasts exactly 4.5 s and then faults with SAFE_STOP_TIMEOUT.
TEST(EdgeSupervisor, NanSpeedIsUnknownNotStandstillAndKeepsTheLastFiniteSpeed) {
  Supervisor<double> s;
  CHECK(s.configure(SupervisorConfig<double>{}) == Status::Ok);
  to_tracking(s, 5.0);
  SupervisorInputs<double> in = good();
  in.v_m_s = std::nan("");
  CHECK(s.step(3 * kT, in) == SupervisorState::Tracking);  // the speed alone is no reason to stop
  in.engage_req = EngageRequest::Disengage;
  const std::int64_t t_entry = 4 * kT;
  CHECK(s.step(t_entry, in) == SupervisorState::SafeStop);
  CHECK(s.step(t_entry + kT, in) == SupervisorState::SafeStop);  // |NaN| <= 0.05 is false: no standstill
  CHECK_FALSE(s.standstill_reached());
  CHECK(s.step(t_entry + 4500000, in) == SupervisorState::SafeStop);  // exactly the limit
  CHECK(s.step(t_entry + 4500001, in) == SupervisorState::Fault);
  CHECK(s.reason() == Reason::SafeStopTimeout);
  CHECK_TRUE(s.standstill_reached());  // assumed: keep holding the brake
  CHECK_TRUE(s.in_control());
}

// SAFE_STOP(GOAL_REACHED) at standstill holds while ENGAGE is held; losing the engage channel
// there is a fault (ENGAGE_REQUEST_TIMEOUT overrides the non-fault reason) and latches FAULT,
// releasing the request (NONE) goes to INIT with GOAL_REACHED still reported.
TEST(EdgeSupervisor, GoalReachedHoldEndsInFaultOnEngageLossAndInInitOnRelease) {
  for (int release = 0; release < 2; ++release) {
    Supervisor<double> s;
    to_tracking(s, 0.0);
    s.trip(2 * kT, Reason::GoalReached);
    SupervisorInputs<double> in = good();
    in.engage_req = EngageRequest::Engage;
    CHECK(s.step(3 * kT, in) == SupervisorState::SafeStop);  // standstill, ENGAGE held: hold
    CHECK_TRUE(s.standstill_reached());
    if (release == 1) {
      in.engage_req = EngageRequest::None;
      CHECK(s.step(4 * kT, in) == SupervisorState::Init);
      CHECK(s.reason() == Reason::GoalReached);
    } else {
      in.engage_fresh = false;
      CHECK(s.step(4 * kT, in) == SupervisorState::Fault);
      CHECK(s.reason() == Reason::EngageRequestTimeout);
    }
  }
}

// The standstill test is |v| <= standstill_speed_m_s, inclusive: a speed of exactly the
// threshold (0.05 m/s, either sign) ends SAFE_STOP in INIT; the next double above it does not
// (killed mutant supervisor.hpp:279 `<=` -> `<`).
TEST(EdgeSupervisor, StandstillThresholdIsInclusive) {
  const double v0 = SupervisorConfig<double>{}.standstill_speed_m_s;
  for (const double v : {v0, -v0, std::nextafter(v0, 1.0)}) {
    Supervisor<double> s;
    CHECK(s.configure(SupervisorConfig<double>{}) == Status::Ok);
    SupervisorInputs<double> in = to_safe_stop(s);
    in.v_m_s = v;
    const bool at_rest = std::fabs(v) <= v0;
    CHECK(s.step(4 * kT, in) == (at_rest ? SupervisorState::Init : SupervisorState::SafeStop));
    CHECK(s.standstill_reached() == at_rest);
  }
}

// A stale VEHICLE_STATE is an unknown speed in SAFE_STOP even when its last value was 0: no
// standstill (the brake stays requested, no INIT) until a fresh speed says so (killed mutant
// supervisor.hpp:278 `vehicle_state_fresh &&` -> `||`).
TEST(EdgeSupervisor, StaleZeroSpeedIsNoStandstill) {
  Supervisor<double> s;
  CHECK(s.configure(SupervisorConfig<double>{}) == Status::Ok);
  SupervisorInputs<double> in = to_safe_stop(s);
  in.vehicle_state_fresh = false;
  in.v_m_s = 0.0;
  s.step(4 * kT, in);
  CHECK_FALSE(s.standstill_reached());
  CHECK(s.state() != SupervisorState::Init);
  CHECK(s.in_control());
}

// The default SupervisorInputs are the safe ones: no input fresh, no trajectory, localisation
// not valid, no bus-off, no engage request; a supervisor stepped with them stays in INIT
// (mutants supervisor.hpp:133/134 vehicle_state_fresh / engage_fresh {false} -> {true}).
TEST(EdgeSupervisor, DefaultInputsAreNothingFresh) {
  const SupervisorInputs<double> in{};
  CHECK_TRUE(in.config_valid);
  CHECK_FALSE(in.trajectory_loaded || in.pose_fresh || in.vehicle_state_fresh || in.engage_fresh ||
              in.localisation_valid || in.bus_off || in.trajectory_complete);
  CHECK(in.engage_req == EngageRequest::None);
  CHECK(in.local_stop == Reason::None);
  Supervisor<double> s;
  CHECK(s.configure(SupervisorConfig<double>{}) == Status::Ok);
  CHECK(s.step(kT, in) == SupervisorState::Init);
  CHECK(s.step(2 * kT, in) == SupervisorState::Init);
}

// ---------------------------------------------------------------- EcuApp

TEST_GROUP(EdgeEcuApp){};

// configure() refuses every field of EcuConfig out of range (period, limits, supervisor, error
// limit, status period, resync, braking beyond the limiter, step gap, each pose-check field),
// and an app left unconfigured by it reports FAULT(INVALID_CONFIG) in every status frame.
template <class S>
static void configure_refuses_each_field() {
  using C = EcuConfig<S>;
  const S nf = ztrack_test::not_finite<S>();
  const std::vector<std::function<void(C&)>> bad = {
      [](C& c) { c.period_us = 0; },
      [](C& c) { c.period_us = kMaxPeriodUs + 1; },
      [](C& c) { c.limits.max_steer_rad = S(0); },
      [&](C& c) { c.supervisor.safe_stop_decel_m_s2 = nf; },
      [&](C& c) { c.supervisor.standstill_speed_m_s = nf; },
      [](C& c) { c.supervisor.standstill_speed_m_s = S(0); },
      [](C& c) { c.supervisor.safe_stop_margin_us = 0; },
      [&](C& c) { c.tracking_error_limit_m = nf; },
      [](C& c) { c.tracking_error_limit_m = S(0); },
      [](C& c) { c.tracking_error_limit_m = S(-1); },
      [](C& c) { c.status_every_n_steps = 0; },
      [](C& c) { c.resync_frames = 0; },
      [](C& c) { c.supervisor.safe_stop_decel_m_s2 = S(6.5); },  // beyond min_accel -6
      [](C& c) { c.max_step_gap_us = c.period_us; },
      [](C& c) { c.max_step_gap_us = 0; },
      [&](C& c) { c.pose_check.max_position_dev_m = nf; },
      [](C& c) { c.pose_check.max_position_dev_m = S(0); },
      [](C& c) { c.pose_check.max_position_dev_m = S(-0.5); },
      [&](C& c) { c.pose_check.max_heading_dev_rad = nf; },
      [](C& c) { c.pose_check.max_heading_dev_rad = S(0); },
      [&](C& c) { c.pose_check.wheelbase_m = nf; },
      [](C& c) { c.pose_check.wheelbase_m = S(0); },
      [](C& c) { c.pose_check.max_interval_us = 0; },
      [](C& c) { c.pose_check.max_interval_us = -1; },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Bench<S> b(false);
    C c;
    bad[i](c);
    CHECK_TRUE_TEXT(b.app.configure(c) == Status::InvalidArgument,
                    StringFromFormat("case %u", static_cast<unsigned>(i)).asCharString());
    b.period();
    CHECK_EQUAL(3U, b.n_tx);
    CHECK_EQUAL(4, b.state);    // FAULT
    CHECK_EQUAL(10, b.reason);  // INVALID_CONFIG
    CHECK_FALSE(b.steer_active);
    CHECK_FALSE(b.accel_active);
  }
  Bench<S> ok(false);
  CHECK(ok.app.configure(C{}) == Status::Ok);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeEcuApp, ConfigureRefusesEachFieldDouble) { configure_refuses_each_field<double>(); }
TEST(EdgeEcuApp, ConfigureRefusesEachFieldFloat) { configure_refuses_each_field<float>(); }
TEST(EdgeEcuApp, ConfigureRefusesEachFieldFixed) { configure_refuses_each_field<ztrack::Fixed>(); }

// With a status period of 5 steps the status frame comes every 5th step; after a refused
// reconfiguration (the stored period is still 5) it comes in every step, reporting
// FAULT(INVALID_CONFIG), and the actuator requests stay inactive.
TEST(EdgeEcuApp, RefusedReconfigurationReportsTheFaultInEveryStep) {
  Bench<double> b(false);
  EcuConfig<double> cfg;
  cfg.status_every_n_steps = 5;
  CHECK(b.app.configure(cfg) == Status::Ok);
  CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
  for (int i = 1; i <= 10; ++i) {
    b.period();
    CHECK_EQUAL(i % 5 == 0 ? 3U : 2U, b.n_tx);
  }
  CHECK_EQUAL(2, b.n_status);
  CHECK_EQUAL(1, b.state);  // READY
  cfg.tracking_error_limit_m = -1.0;
  CHECK(b.app.configure(cfg) == Status::InvalidArgument);
  for (int i = 0; i < 4; ++i) {
    b.period();
    CHECK_EQUAL(3U, b.n_tx);
    CHECK_EQUAL(4, b.state);
    CHECK_EQUAL(10, b.reason);
    CHECK_FALSE(b.steer_active);
    CHECK_FALSE(b.accel_active);
  }
  CHECK_EQUAL(6, b.n_status);
  CHECK(b.app.state() == SupervisorState::Fault);
  CHECK(b.app.reason() == Reason::InvalidConfig);
}

// The diagnostics read before the first step (a start-up log) are all zero; encode_saturations
// is then the encoder's own count after every step (killed mutant ecu_app.hpp:109 0 -> 1).
TEST(EdgeEcuApp, DiagnosticsStartAtZero) {
  Bench<double> b;
  const auto& d = b.app.diagnostics();
  CHECK_EQUAL(0U, d.steps + d.rx_frames + d.rx_rejected + d.rx_decode_errors + d.rx_unknown + d.tx_dropped +
                      d.encode_saturations + d.controller_steps + d.gear_interlocks);
  CHECK_FALSE(d.pose_fresh || d.vehicle_state_fresh || d.engage_fresh || d.steer_active || d.accel_active ||
              d.standstill_req);
  b.period();
  CHECK_EQUAL(1U, b.app.diagnostics().steps);
  CHECK_EQUAL(0U, b.app.diagnostics().encode_saturations);
}

// diagnostics().controller_steps counts the controller's steps, one per TRACKING period (killed
// mutant ecu_app.hpp:382 `++` -> `--`).
TEST(EdgeEcuApp, ControllerStepsCountOnePerTrackingPeriod) {
  Bench<double> b;
  b.engage_at(2.0);
  CHECK_EQUAL(static_cast<unsigned>(b.ctl.steps), b.app.diagnostics().controller_steps);
  CHECK(b.ctl.steps >= 1);
  const unsigned before = b.app.diagnostics().controller_steps;
  b.run(5);
  CHECK_EQUAL(before + 5U, b.app.diagnostics().controller_steps);
  CHECK_EQUAL(static_cast<unsigned>(b.ctl.steps), b.app.diagnostics().controller_steps);
}

// Entering TRACKING resets the held acceleration to 0 (ecu_app.hpp, the reset before
// ctl_.start), so the first TRACKING command (the fake asks 1 m/s^2) is slewed from 0 by
// max_jerk dt = 10 x 0.01 = 0.1 m/s^2, whatever READY held.
TEST(EdgeEcuApp, FirstTrackingAccelIsSlewedFromZero) {
  Bench<double> b;
  b.engage_at(2.0);
  CHECK_TRUE(b.accel_active);
  DOUBLES_EQUAL(0.1, b.accel_cmd, 1e-3);  // ACCEL_REQ resolution 1e-3
  b.period();
  DOUBLES_EQUAL(0.2, b.accel_cmd, 1e-3);
}

// No STANDSTILL_REQ while SAFE_STOP still brakes a moving vehicle (2 m/s): the brake request is
// active, the standstill request is 0 (killed mutant ecu_app.hpp:412 `state() == Fault` -> `!=`).
TEST(EdgeEcuApp, NoStandstillRequestWhileBraking) {
  Bench<double> b;
  b.engage_at(2.0);
  b.engage = g::EngageReqValue::kDisengage;
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK_TRUE(b.accel_active);
  CHECK_FALSE(b.standstill_req);
  b.period();
  CHECK_FALSE(b.standstill_req);
  DOUBLES_EQUAL(-0.1, b.accel_cmd, 1e-3);  // braking: 0.1 -> 0.0 -> -0.1 (slewed by 0.1 per period, jerk limit)
}

// A null tx buffer with capacity writes nothing and counts all three frames as dropped.
TEST(EdgeEcuApp, NullTxBufferDropsEveryFrame) {
  Bench<double> b;
  b.null_tx = true;
  b.period();
  CHECK_EQUAL(0U, b.n_tx);
  CHECK_EQUAL(3U, b.app.diagnostics().tx_dropped);
  b.period();
  CHECK_EQUAL(6U, b.app.diagnostics().tx_dropped);
  CHECK(b.app.state() == SupervisorState::Ready);  // the step itself ran
}

// load_trajectory() and join_trajectory() are refused in SAFE_STOP (vehicle still moving): the
// reference is kept; after the stop completes (INIT) a new one loads.
TEST(EdgeEcuApp, TrajectoryIsNotReplacedInSafeStop) {
  Bench<double> b;
  b.engage_at(2.0);
  b.run(5);
  b.engage = g::EngageReqValue::kDisengage;
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::DisengageRequest);
  Ref other;
  CHECK(b.app.load_trajectory(other, 0) == Status::NotReady);
  CHECK(b.app.join_trajectory(other, b.t, 0) == Status::NotReady);
  CHECK(b.app.trajectory() == &b.ref);
  b.v = 0.0;
  b.period();
  CHECK(b.app.state() == SupervisorState::Init);
  CHECK(b.app.load_trajectory(other, 0) == Status::Ok);
  CHECK(b.app.trajectory() == &other);
}

// A non-finite tracking error from the controller is TRACKER_ERROR in that step, and the
// reported tracking error is 0 (never a NaN/inf), in the diagnostics and the status frame.
template <class S>
static void non_finite_tracking_error_is_a_tracker_error() {
  Bench<S> b;
  b.engage_at(1.0);
  b.run(3);
  DOUBLES_EQUAL(0.05, ztrack_test::to_double(b.app.diagnostics().tracking_error_m), 1e-6);
  b.ctl.error = ztrack_test::not_finite<S>();
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::TrackerError);
  CHECK_EQUAL(6, b.reason);
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(b.app.diagnostics().tracking_error_m), 0.0);
  DOUBLES_EQUAL(0.0, b.tracking_error_m, 0.0);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeEcuApp, NonFiniteTrackingErrorDouble) { non_finite_tracking_error_is_a_tracker_error<double>(); }
TEST(EdgeEcuApp, NonFiniteTrackingErrorFloat) { non_finite_tracking_error_is_a_tracker_error<float>(); }
TEST(EdgeEcuApp, NonFiniteTrackingErrorFixed) { non_finite_tracking_error_is_a_tracker_error<ztrack::Fixed>(); }

// Fixed: an overflow inside the controller's step (finite command, sticky flag raised) makes the
// command unusable: TRACKING -> SAFE_STOP(COMMAND_NOT_FINITE) in that step.
TEST(EdgeEcuApp, FixedOverflowInTheControllerStepIsCommandNotFinite) {
  Bench<ztrack::Fixed> b;
  b.engage_at(1.0);
  b.run(3);
  CHECK(b.app.state() == SupervisorState::Tracking);
  b.ctl.overflow = true;
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::CommandNotFinite);
  CHECK_EQUAL(3, b.state);
  CHECK_EQUAL(7, b.reason);
  ztrack::m::clear_arith_status<ztrack::Fixed>();
}

// A POSE_XY (or POSE_HEADING) stream whose alive counter repeats: 3 wrong counters in a row are
// tolerated, the 4th invalidates the stream and the pose is stale in that very step (the last
// pair is only 10 ms old): TRACKING -> SAFE_STOP(POSE_TIMEOUT), POSE_OK = 0.
static void repeated_pose_counter_is_a_pose_timeout(bool heading) {
  Bench<double> b;
  b.engage_at(1.0);
  b.run(5);
  (heading ? b.repeat_hd_counter : b.repeat_xy_counter) = true;
  for (int i = 0; i < 3; ++i) {
    b.period();
    CHECK(b.app.state() == SupervisorState::Tracking);
    CHECK_TRUE(b.pose_ok);
  }
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::PoseTimeout);
  CHECK_FALSE(b.pose_ok);
  CHECK_EQUAL(2, b.reason);
  CHECK_FALSE((heading ? b.app.rx_pose_heading() : b.app.rx_pose_xy()).stream_valid());
  CHECK_TRUE((heading ? b.app.rx_pose_xy() : b.app.rx_pose_heading()).stream_valid());
}
TEST(EdgeEcuApp, RepeatedPoseXyCounterIsAPoseTimeout) { repeated_pose_counter_is_a_pose_timeout(false); }
TEST(EdgeEcuApp, RepeatedPoseHeadingCounterIsAPoseTimeout) { repeated_pose_counter_is_a_pose_timeout(true); }

// An out-of-range VEHICLE_SPEED or POSE_HEADING passes the checks but fails the decoder: one
// decode error each, and the measurement keeps the last good value.
TEST(EdgeEcuApp, OutOfRangeSpeedAndHeadingAreDecodeErrors) {
  Bench<double> b;
  b.v = 1.5;
  b.run(2);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_decode_errors);
  DOUBLES_EQUAL(1.5, b.app.measurement().v_m_s, 1e-9);
  b.speed_raw = 100001;  // 100.001 m/s > 100
  b.period();
  CHECK_EQUAL(1U, b.app.diagnostics().rx_decode_errors);
  DOUBLES_EQUAL(1.5, b.app.measurement().v_m_s, 1e-9);
  b.heading_raw = -31417;  // below -3.1416 rad
  b.period();
  CHECK_EQUAL(2U, b.app.diagnostics().rx_decode_errors);
  DOUBLES_EQUAL(0.0, b.app.measurement().psi_rad, 0.0);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_rejected);
}

// Outside control the steering request follows the measured steering angle while VEHICLE_STATE is
// fresh and falls back to 0 once it is stale (50 ms).
TEST(EdgeEcuApp, IdleSteeringFollowsTheMeasurementAndZeroWhenStale) {
  Bench<double> b;
  b.steer = 0.3;
  b.run(3);
  CHECK(b.app.state() == SupervisorState::Ready);
  DOUBLES_EQUAL(0.3, b.steer_cmd, 1e-4);
  CHECK_FALSE(b.steer_active);
  b.send_vs = false;
  b.run(5);  // 50 ms after the last frame: still fresh
  DOUBLES_EQUAL(0.3, b.steer_cmd, 1e-4);
  b.period();
  CHECK(b.app.state() == SupervisorState::Init);
  DOUBLES_EQUAL(0.0, b.steer_cmd, 0.0);
  CHECK_FALSE(b.steer_active);
}

// A supervisor that has not stepped yet reports no engagement: entered_tracking() is false before
// the first step (EcuApp starts the controller only when it is true), and stays false in a step
// that does not engage (INIT -> READY) (mutant supervisor.hpp:307 entered_tracking_ {false} -> {true}).
TEST(EdgeSupervisor, NoEngagementBeforeTheFirstStep) {
  Supervisor<double> s;
  CHECK_FALSE(s.entered_tracking());
  CHECK(s.state() == SupervisorState::Init);
  CHECK_FALSE(s.in_control());
  CHECK(s.step(kT, good()) == SupervisorState::Ready);
  CHECK_FALSE(s.entered_tracking());
}

// The control period's lower bound is period_us > 0: 1 us is accepted (and the upper bound
// kMaxPeriodUs too, with a step gap above it); the app then reaches READY, not
// FAULT(INVALID_CONFIG) (mutant ecu_app.hpp:143 `period_us > 0` -> `> 1`).
TEST(EdgeEcuApp, ConfigureAcceptsBothPeriodBounds) {
  for (const std::int64_t p : {std::int64_t{1}, kMaxPeriodUs}) {
    Bench<double> b(false);
    EcuConfig<double> cfg;
    cfg.period_us = p;
    cfg.max_step_gap_us = kMaxPeriodUs + 1;  // > period_us for both
    CHECK(b.app.configure(cfg) == Status::Ok);
    CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
    b.run(3);
    CHECK_EQUAL(1, b.state);  // READY
    CHECK_EQUAL(0, b.reason);
  }
}

// configure() is refused while the app is in control, and that includes FAULT entered from
// SAFE_STOP: the app still brakes there, holding the limiter's last steering angle, which a
// reconfiguration would reset to 0 (and the braking request to 0, slewing back at the jerk limit).
// TRACKING at 1 m/s (the fake's 0.1 rad slewed by 1 rad/s x 10 ms = 0.01 rad per step: 0.01 at
// engagement, 0.06 five steps later), a tracking error of 3 m > 2 m is SAFE_STOP(TRACKER_ERROR)
// holding 0.06 rad, standstill (v = 0) latches FAULT in control, still 0.06 rad; configure() is
// NotReady there and the next frames still carry 0.06 rad and the brake request.
TEST(EdgeEcuApp, ReconfigurationIsRefusedInAFaultThatStillBrakes) {
  Bench<double> b;
  b.engage_at(1.0);
  b.run(5);
  DOUBLES_EQUAL(0.06, b.steer_cmd, 1e-5);  // STEER_ANGLE_CMD resolution 1e-5 rad
  b.ctl.error = 3.0;
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::TrackerError);
  DOUBLES_EQUAL(0.06, b.steer_cmd, 1e-5);
  b.v = 0.0;
  b.period();
  CHECK(b.app.state() == SupervisorState::Fault);
  CHECK(b.app.reason() == Reason::TrackerError);
  DOUBLES_EQUAL(0.06, b.steer_cmd, 1e-5);
  CHECK(b.app.configure(EcuConfig<double>{}) == Status::NotReady);
  b.period();
  CHECK(b.app.state() == SupervisorState::Fault);
  CHECK(b.app.reason() == Reason::TrackerError);
  CHECK_TRUE(b.accel_active);  // still braking: in control
  DOUBLES_EQUAL(0.06, b.steer_cmd, 1e-5);
  DOUBLES_EQUAL(0.06, ztrack_test::to_double(b.app.diagnostics().cmd.steer_rad), 1e-12);
}

// The position half of the pose check is inclusive: dev_m <= max_position_dev_m (0.5 m). At
// v = 0 the prediction is the previous pose exactly (yaw rate v tan(delta) / L = 0, advance
// v cos(psi) dt = 0), so a pose 0.5 m ahead (raw 500 x 0.001 rounds to 0.5 exactly in double
// and float, and is exact in Q32) deviates by hypot(0.5, 0) = 0.5 m exactly, the limit itself:
// TRACKING goes on. The next 1 mm step (1.001 - 0.5 = 0.501 m) is POSE_JUMP, a fault latched at
// once in FAULT since the vehicle stands (mutant ecu_app.hpp:304 `dev_m <=` -> `<`).
template <class S>
static void pose_deviation_equal_to_the_limit_is_no_jump() {
  Bench<S> b;
  b.engage_at(0.0);
  b.run(2);
  CHECK(b.app.state() == SupervisorState::Tracking);
  b.x = 0.5;
  b.period();
  CHECK(b.app.state() == SupervisorState::Tracking);
  DOUBLES_EQUAL(0.5, ztrack_test::to_double(b.app.measurement().x_m), 0.0);
  b.x = 1.001;
  b.period();
  CHECK(b.app.state() == SupervisorState::Fault);  // SAFE_STOP at standstill: FAULT in the same step
  CHECK(b.app.reason() == Reason::PoseJump);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeEcuApp, PoseDeviationEqualToTheLimitIsNoJumpDouble) { pose_deviation_equal_to_the_limit_is_no_jump<double>(); }
TEST(EdgeEcuApp, PoseDeviationEqualToTheLimitIsNoJumpFloat) { pose_deviation_equal_to_the_limit_is_no_jump<float>(); }
TEST(EdgeEcuApp, PoseDeviationEqualToTheLimitIsNoJumpFixed) {
  pose_deviation_equal_to_the_limit_is_no_jump<ztrack::Fixed>();
}

// The heading half is inclusive too: |dpsi| <= max_heading_dev_rad. At v = 0 the predicted
// heading is the previous one (yaw rate 0), so a heading of raw 5000 x 1e-4 = 0.5 rad (exact in
// double, float and Q32 after the decode's rounding, checked below) against a configured limit of
// 0.5 rad is a deviation equal to the limit: TRACKING goes on. A heading of raw -1 (-0.0001 rad)
// next deviates by 0.5001 rad from that 0.5: POSE_JUMP, latched at once in FAULT at standstill
// (mutant ecu_app.hpp:304:65 `<= max_heading_dev_rad` -> `<`).
template <class S>
static void heading_deviation_equal_to_the_limit_is_no_jump() {
  Bench<S> b(false);
  EcuConfig<S> cfg;
  cfg.pose_check.max_heading_dev_rad = S(0.5);
  CHECK(b.app.configure(cfg) == Status::Ok);
  CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
  b.engage_at(0.0);
  b.run(2);
  CHECK(b.app.state() == SupervisorState::Tracking);
  b.heading_raw = 5000;
  b.period();
  CHECK(b.app.state() == SupervisorState::Tracking);
  CHECK(b.app.measurement().psi_rad == S(0.5));
  b.heading_raw = -1;  // -0.0001 rad: 0.5001 rad from the previous 0.5
  b.period();
  CHECK(b.app.state() == SupervisorState::Fault);
  CHECK(b.app.reason() == Reason::PoseJump);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeEcuApp, HeadingDeviationEqualToTheLimitIsNoJumpDouble) { heading_deviation_equal_to_the_limit_is_no_jump<double>(); }
TEST(EdgeEcuApp, HeadingDeviationEqualToTheLimitIsNoJumpFloat) { heading_deviation_equal_to_the_limit_is_no_jump<float>(); }
TEST(EdgeEcuApp, HeadingDeviationEqualToTheLimitIsNoJumpFixed) {
  heading_deviation_equal_to_the_limit_is_no_jump<ztrack::Fixed>();
}

// The "no epoch yet" values of the decoded pose frames are the documented sentinels
// (pose_pairing.hpp): POSE_XY -1, POSE_HEADING -2, both outside the 4-bit POSE_EPOCH range 0..15
// and different from each other, so two unset frames never pair. A heading frame refused by its
// decoder (raw 31417 > 31416, its epoch 3 not stored) leaves the sentinel -2 in place, and a
// pairing of that unset heading with the unset XY (-1) or any decodable XY epoch (0..15) keeps no
// pose (mutant pose_pairing.hpp:26 `epoch{-2}` -> `{-3}`, seen only through this public default).
TEST(EdgeInputs, UnsetEpochsAreTheDocumentedSentinels) {
  EcuRxValues<double> v;
  CHECK_EQUAL(-1, v.pose_xy.epoch);
  CHECK_EQUAL(-2, v.pose_heading.epoch);
  CHECK_EQUAL(-2, PoseHeadingValues<double>{}.epoch);
  std::array<std::uint8_t, 8> h{};
  zc::put_raw(PH::kPoseHeading, 31417, h);
  zc::put_raw(PH::kPoseEpoch, 3, h);
  CHECK_FALSE(EcuRxSpec<double>::decode_pose_heading(h, v));
  CHECK_EQUAL(-2, v.pose_heading.epoch);
  for (std::int64_t e = -1; e <= 15; ++e) {
    PosePairing<double> p;
    p.update(true, PoseXyValues<double>{1.0, 2.0, e}, kT, true, v.pose_heading, kT);
    CHECK_FALSE(p.has_pair());
  }
}

// The tracking-error limit's only lower bound is > 0: a limit of 0.5 m, below 1 m, is accepted
// (READY, not FAULT(INVALID_CONFIG)) and is the one the output judge applies: TRACKING at 1 m/s
// with the fake's error 0.4 m goes on, an error of 0.6 m > 0.5 m is SAFE_STOP(TRACKER_ERROR)
// (the default 2 m would not trip) (mutant ecu_app.hpp:145:51 `tracking_error_limit_m > S(0)` ->
// `> S(1)`, which refuses every limit up to 1 m).
template <class S>
static void tracking_error_limit_below_one_metre_is_accepted() {
  Bench<S> b(false);
  EcuConfig<S> cfg;
  cfg.tracking_error_limit_m = S(0.5);
  CHECK(b.app.configure(cfg) == Status::Ok);
  CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
  b.ctl.error = S(0.4);
  b.engage_at(1.0);
  b.run(2);
  CHECK(b.app.state() == SupervisorState::Tracking);
  b.ctl.error = S(0.6);
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  CHECK(b.app.reason() == Reason::TrackerError);
  ztrack::m::clear_arith_status<S>();
}
TEST(EdgeEcuApp, TrackingErrorLimitBelowOneMetreIsAcceptedDouble) {
  tracking_error_limit_below_one_metre_is_accepted<double>();
}
TEST(EdgeEcuApp, TrackingErrorLimitBelowOneMetreIsAcceptedFloat) {
  tracking_error_limit_below_one_metre_is_accepted<float>();
}
TEST(EdgeEcuApp, TrackingErrorLimitBelowOneMetreIsAcceptedFixed) {
  tracking_error_limit_below_one_metre_is_accepted<ztrack::Fixed>();
}

// The pose check compares two pairs up to max_interval_us apart, the bound included. The Bench's
// frames carry no timestamp, so each pair is received at its step time: consecutive pairs are
// exactly kT = 10 ms apart. With max_interval_us = kT each pair is compared with the previous one,
// and a 1 m step at v = 0 (prediction: the previous pose; 1 m > 0.5 m) is POSE_JUMP, latched at
// once in FAULT at standstill; with max_interval_us = kT - 1 every pair only re-seeds the
// prediction and the same step leaves TRACKING untouched (mutant ecu_app.hpp:295:47
// `dt_us <= pc.max_interval_us` -> `<`).
TEST(EdgeEcuApp, PosePairsExactlyTheMaxIntervalApartAreCompared) {
  for (const std::int64_t interval : {kT, kT - 1}) {
    Bench<double> b(false);
    EcuConfig<double> cfg;
    cfg.pose_check.max_interval_us = interval;
    CHECK(b.app.configure(cfg) == Status::Ok);
    CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
    b.engage_at(0.0);
    b.run(2);
    CHECK(b.app.state() == SupervisorState::Tracking);
    b.x = 1.0;
    b.period();
    if (interval == kT) {
      CHECK(b.app.state() == SupervisorState::Fault);
      CHECK(b.app.reason() == Reason::PoseJump);
    } else {
      CHECK(b.app.state() == SupervisorState::Tracking);
      DOUBLES_EQUAL(1.0, b.app.measurement().x_m, 0.0);
    }
  }
}

// trajectory_t0_us() before the first engagement: no trajectory has started, it reads 0, also
// with a trajectory loaded and READY (3 steps); the engaging step (the 4th, at 40 ms) sets it to
// that step's time (mutant ecu_app.hpp:470 `t0_us_{0}` -> `{1}`).
TEST(EdgeEcuApp, TrajectoryTimeIsZeroBeforeTheFirstEngagement) {
  Bench<double> b;
  CHECK_EQUAL(std::int64_t{0}, b.app.trajectory_t0_us());
  b.run(3);
  CHECK(b.app.state() == SupervisorState::Ready);
  CHECK_EQUAL(std::int64_t{0}, b.app.trajectory_t0_us());
  b.engage = g::EngageReqValue::kEngage;
  b.period();
  CHECK(b.app.state() == SupervisorState::Tracking);
  CHECK_EQUAL(4 * kT, b.app.trajectory_t0_us());
}

// An unset POSE_HEADING is no valid localisation: the default PoseHeadingValues (alone and in
// EcuRxValues) has valid = false, and a heading frame refused by its decoder (raw 31417 > 31416,
// POSE_VALID = 1 not stored) leaves it false. PosePairing takes the values it is given: paired
// with an XY value carrying the same sentinel epoch -2 (built by hand; no decoded frame has it),
// the default heading gives a pose whose localisation_valid() is false (mutant
// pose_pairing.hpp:27 `valid{false}` -> `{true}`, seen only through this public default).
TEST(EdgeInputs, UnsetHeadingIsNoValidLocalisation) {
  CHECK_FALSE(PoseHeadingValues<double>{}.valid);
  EcuRxValues<double> v;
  CHECK_FALSE(v.pose_heading.valid);
  std::array<std::uint8_t, 8> h{};
  zc::put_raw(PH::kPoseHeading, 31417, h);
  zc::put_raw(PH::kPoseEpoch, 3, h);
  zc::put_raw(PH::kPoseValid, 1, h);
  CHECK_FALSE(EcuRxSpec<double>::decode_pose_heading(h, v));
  CHECK_FALSE(v.pose_heading.valid);
  PosePairing<double> p;
  p.update(true, PoseXyValues<double>{1.0, 2.0, -2}, kT, true, v.pose_heading, kT);
  CHECK_TRUE(p.has_pair());
  CHECK_FALSE(p.localisation_valid());
}

// A judge used before configure() (OutputJudge is public) judges like the one EcuApp configures
// from a default EcuConfig: max_outside_region_steps 100 and tracking_error_limit_m 2 m. So 100
// OUTSIDE_PROVEN_REGION steps in a row are tolerated and the 101st is TRACKER_ERROR, and on a
// second unconfigured judge an error of exactly 2 m is usable, the next double above it is not
// (mutant output_judge.hpp:42 `max_outside_{100}` -> `{99}`: the 100th step would stop).
TEST(EdgeJudge, UnconfiguredJudgeIsTheDefaultConfigOne) {
  const EcuConfig<double> cfg;
  CHECK_EQUAL(100, cfg.max_outside_region_steps);
  CHECK_EQUAL(2.0, cfg.tracking_error_limit_m);
  OutputJudge<double> j;
  for (int k = 0; k < 100; ++k) CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::None);
  CHECK(j.judge(Status::OutsideProvenRegion, 0.0, 0.0, 0.0, 0.1) == Reason::TrackerError);
  OutputJudge<double> k;
  CHECK(k.judge(Status::Ok, 0.0, 0.0, 0.0, 2.0) == Reason::None);
  CHECK(k.judge(Status::Ok, 0.0, 0.0, 0.0, ztrack_test::spacing_above(2.0) + 2.0) == Reason::TrackerError);
}

// ---------------------------------------------------------------- dbc_enums.hpp

TEST_GROUP(EdgeDbcEnums){};

// The enum/DBC comparison covers every raw value 0..255, 255 included: the DBC table of
// SUPERVISOR_STATE with one more entry at 255 (which SupervisorState lacks: to_string gives
// "UNKNOWN" there) does not match, nor does one with the extra entry at 254; the table itself
// matches (mutants dbc_enums.hpp:35 `raw <= 255` -> `raw < 255` and `255` -> `254`, which stop
// before 255 and accept the table with the entry at 255).
TEST(EdgeDbcEnums, TheHighestRawValueIsCompared) {
  const auto& t = g::kSupervisorStateValueTable;
  const std::array<zc::ValueName, 6> at255{{t[0], t[1], t[2], t[3], t[4], {255, "SATURATED"}}};
  const std::array<zc::ValueName, 6> at254{{t[0], t[1], t[2], t[3], t[4], {254, "SATURATED"}}};
  LONGS_EQUAL(5, t.size());
  CHECK_TRUE(detail::enum_matches_value_table<SupervisorState>(t));
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(at255));
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(at254));
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

namespace {

/// A controller output without cmd.gear and without diag.goal_reached (the older
/// app::ControllerOutput shape that EcuApp still accepts, ecu_app.hpp:13-14).
template <class S>
struct GearlessOut {
  struct {
    S steer_rad{}, steer_rate_rad_s{}, accel_m_s2{};
  } cmd;
  Status status{Status::Ok};
  struct {
    S error_m{};
  } diag;
};

/// FakeController's fixed command, in a GearlessOut.
template <class S>
struct GearlessController {
  S steer{S(0.1)}, rate{S(0.2)}, accel{S(1.0)}, error{S(0.05)};
  Status start(const Ref&, std::int64_t) { return Status::Ok; }
  GearlessOut<S> step(std::int64_t, const Meas<S>&) {
    GearlessOut<S> o;
    o.cmd.steer_rad = steer;
    o.cmd.steer_rate_rad_s = rate;
    o.cmd.accel_m_s2 = accel;
    o.diag.error_m = error;
    return o;
  }
};

}  // namespace

// diagnostics().gear_interlocks counts one per ACCEL_CMD whose gear the interlock changed, exactly.
// At 2 m/s forward: the 3 idle periods (gear +1) and the engaging one (the fake's gear +1) need no
// intervention, 0. Then the fake asks REVERSE (-1) while the vehicle moves forward (2 > 1e-3 m/s):
// each of 4 TRACKING periods keeps FORWARD (GEAR_REQ 0) and cuts the limiter's positive
// acceleration to 0 (gear_interlock.hpp:27-30), 4 interventions; back to +1, 3 more periods add
// none. (test_ecu_app.cpp only checks > 0 and "unchanged", which a counter decremented from 0,
// wrapping to 2^32 - 1, passes too: mutant ecu_app.hpp:421 `++diag_.gear_interlocks` -> `--`.)
TEST(EdgeEcuApp, GearInterlocksCountEveryChangedCommandExactly) {
  Bench<double> b;
  b.engage_at(2.0);
  CHECK_EQUAL(0U, b.app.diagnostics().gear_interlocks);
  LONGS_EQUAL(0, b.gear_req);
  b.ctl.gear = -1;
  b.run(4);
  CHECK(b.app.state() == SupervisorState::Tracking);
  CHECK_EQUAL(4U, b.app.diagnostics().gear_interlocks);
  LONGS_EQUAL(0, b.gear_req);  // FORWARD kept
  LONGS_EQUAL(1, b.app.diagnostics().cmd.gear);
  DOUBLES_EQUAL(0.0, b.app.diagnostics().cmd.accel_m_s2, 0.0);
  DOUBLES_EQUAL(0.0, b.accel_cmd, 1e-3);
  b.ctl.gear = 1;
  b.run(3);
  CHECK_EQUAL(4U, b.app.diagnostics().gear_interlocks);
  CHECK(b.accel_cmd > 0.0);
}

// gear_of()'s fallback for an output without cmd.gear is FORWARD, +1 exactly as its comment says
// (and goal_reached_of()'s is false); an output with cmd.gear gives its own (-1 here). EcuApp
// accepts such a controller: at 2 m/s it tracks with GEAR_REQ FORWARD, and the interlock has
// nothing to change. (Through EcuApp the value cannot be seen: gear_interlock maps every gear
// >= 0 to +1 first; the direct call sees it: mutant ecu_app.hpp:57 `return 1` -> `return 0`.)
TEST(EdgeEcuApp, OutputWithoutAGearIsForward) {
  const GearlessOut<double> o;
  LONGS_EQUAL(1, detail::gear_of(o, 0));
  CHECK_FALSE(detail::goal_reached_of(o, 0));
  FakeOut<double> f;
  f.cmd.gear = -1;
  LONGS_EQUAL(-1, detail::gear_of(f, 0));
  Bench<double, GearlessController<double>> b;
  b.engage_at(2.0);
  b.run(2);
  CHECK(b.app.state() == SupervisorState::Tracking);
  LONGS_EQUAL(0, b.gear_req);
  LONGS_EQUAL(1, b.app.diagnostics().cmd.gear);
  CHECK_EQUAL(0U, b.app.diagnostics().gear_interlocks);
  CHECK_EQUAL(3U, b.app.diagnostics().controller_steps);
}

// reset() disarms: an ENGAGE held through a latched FAULT and the service reset does not engage
// again; a released request (NONE) must come first. TRACKING at 20 ms (to_tracking disarms on the
// engagement), ENGAGE held: no localisation at 30 ms (SAFE_STOP) and standstill at 40 ms, FAULT
// (LOCALISATION_INVALID). reset(): INIT, then READY at 50 ms, and READY however long ENGAGE is
// held; NONE arms it, the next ENGAGE engages (mutant supervisor.hpp:227 `armed_ = false` -> `true`
// engages at 60 ms).
TEST(EdgeSupervisor, ResetDisarmsAHeldEngageRequest) {
  Supervisor<double> s;
  to_tracking(s, 0.0);
  SupervisorInputs<double> in = good();
  in.engage_req = EngageRequest::Engage;
  in.localisation_valid = false;
  CHECK(s.step(3 * kT, in) == SupervisorState::SafeStop);
  CHECK(s.step(4 * kT, in) == SupervisorState::Fault);
  CHECK(s.reason() == Reason::LocalisationInvalid);
  s.reset();
  CHECK(s.state() == SupervisorState::Init);
  CHECK(s.reason() == Reason::None);
  in = good();
  in.engage_req = EngageRequest::Engage;
  CHECK(s.step(5 * kT, in) == SupervisorState::Ready);
  for (std::int64_t k = 6; k < 10; ++k) {
    CHECK(s.step(k * kT, in) == SupervisorState::Ready);
    CHECK_FALSE(s.entered_tracking());
  }
  in.engage_req = EngageRequest::None;
  CHECK(s.step(10 * kT, in) == SupervisorState::Ready);
  in.engage_req = EngageRequest::Engage;
  CHECK(s.step(11 * kT, in) == SupervisorState::Tracking);
  CHECK_TRUE(s.entered_tracking());
}

// The range guard admits raw 255 (e.value > 255 refuses, 255 does not): SUPERVISOR_STATE's table
// plus {255, "UNKNOWN"} matches SupervisorState, whose to_string(255) is "UNKNOWN" too (the same
// name on both sides, so the value loop accepts it); the same for Reason. Entries at 256 and -1 are
// refused by the guard (the value loop 0..255 would never see them). (Mutant dbc_enums.hpp:33
// `e.value > 255` -> `>= 255` refuses the entry at 255.)
TEST(EdgeDbcEnums, AnEntryAt255NamedLikeTheEnumMatches) {
  const auto& t = g::kSupervisorStateValueTable;
  STRCMP_EQUAL("UNKNOWN", to_string(static_cast<SupervisorState>(255)));
  const std::array<zc::ValueName, 6> at255{{t[0], t[1], t[2], t[3], t[4], {255, "UNKNOWN"}}};
  const std::array<zc::ValueName, 6> at256{{t[0], t[1], t[2], t[3], t[4], {256, "UNKNOWN"}}};
  const std::array<zc::ValueName, 6> at_minus1{{t[0], t[1], t[2], t[3], t[4], {-1, "UNKNOWN"}}};
  CHECK_TRUE(detail::enum_matches_value_table<SupervisorState>(at255));
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(at256));
  CHECK_FALSE(detail::enum_matches_value_table<SupervisorState>(at_minus1));
  const auto& r = g::kFaultCodeValueTable;
  std::array<zc::ValueName, g::kFaultCodeValueCount + 1> reasons{};
  for (std::size_t i = 0; i < r.size(); ++i) reasons[i] = r[i];
  reasons[r.size()] = {255, "UNKNOWN"};
  CHECK_TRUE(detail::enum_matches_value_table<Reason>(r));
  CHECK_TRUE(detail::enum_matches_value_table<Reason>(reasons));
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// POSE_VALID before any pair is false, as documented ("false before any", pose_pairing.hpp): a new
// PosePairing reports localisation_valid() false, and so does one whose updates formed no pair, a
// heading with POSE_VALID = 1 but epoch 4 against XY epoch 3 and a stale heading (hd_fresh false)
// with the matching epoch 3: update() returns before it assigns valid_ (line 38). A matched, fresh
// pair (epoch 3 on both) then reports the heading's true, so the accessor is not constant. (Mutant
// pose_pairing.hpp:65 `valid_{false}` -> `{true}`; EcuApp reads it only with a fresh pair, so only
// this public accessor shows it.)
template <class S>
static void no_pair_is_no_valid_localisation() {
  PosePairing<S> p;
  CHECK_FALSE(p.has_pair());
  CHECK_FALSE(p.localisation_valid());
  p.update(true, PoseXyValues<S>{S(1), S(2), 3}, kT, true, PoseHeadingValues<S>{S(0.5), 4, true}, kT);
  CHECK_FALSE(p.has_pair());
  CHECK_FALSE(p.localisation_valid());
  p.update(true, PoseXyValues<S>{S(1), S(2), 3}, 2 * kT, false, PoseHeadingValues<S>{S(0.5), 3, true}, 2 * kT);
  CHECK_FALSE(p.has_pair());
  CHECK_FALSE(p.localisation_valid());
  p.update(true, PoseXyValues<S>{S(1), S(2), 3}, 3 * kT, true, PoseHeadingValues<S>{S(0.5), 3, true}, 3 * kT);
  CHECK_TRUE(p.has_pair());
  CHECK_TRUE(p.localisation_valid());
}
TEST(EdgeInputs, NoPairIsNoValidLocalisationDouble) { no_pair_is_no_valid_localisation<double>(); }
TEST(EdgeInputs, NoPairIsNoValidLocalisationFloat) { no_pair_is_no_valid_localisation<float>(); }
TEST(EdgeInputs, NoPairIsNoValidLocalisationFixed) { no_pair_is_no_valid_localisation<ztrack::Fixed>(); }

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// step() consumes exactly rx[0..n_rx), even from an array with room for more. Each Bench period
// passes its 4 input frames (VEHICLE_STATE, POSE_XY, POSE_HEADING, ENGAGE_REQUEST) in an array
// of 8 whose rx[4] is a default frame (id 0, unknown): 4 frames, none unknown. Then the next
// period's 4 frames with n_rx = 3 (ENGAGE_REQUEST, rx[3], not given): 4 + 3 = 7 frames; then
// n_rx = 0 with the same array: still 7. (Mutant ecu_app.hpp:317 `i < n_rx` -> `<=` consumes
// rx[n_rx] too: 5 frames and 1 unknown, then 9, then 10.)
TEST(EdgeEcuApp, OnlyTheGivenFramesAreConsumed) {
  Bench<double> b;
  b.period();
  CHECK_EQUAL(4U, b.app.diagnostics().rx_frames);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_unknown);
  zc::Frame rx[4];
  const std::size_t n = b.inputs(rx);
  CHECK_EQUAL(4U, n);
  zc::Frame tx[8];
  b.t += kT;
  CHECK_EQUAL(3U, b.app.step(b.t, rx, n - 1U, tx, 8));
  CHECK_EQUAL(7U, b.app.diagnostics().rx_frames);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_unknown);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_rejected);
  b.t += kT;
  CHECK_EQUAL(3U, b.app.step(b.t, rx, 0, tx, 8));
  CHECK_EQUAL(7U, b.app.diagnostics().rx_frames);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_unknown);
}

// Out of control the acceleration request is 0 (ACCEL_REQ raw 0, factor 0.001, offset 0: exactly
// 0.0), inactive, in the diagnostics too: in FAULT(INVALID_CONFIG) of an unconfigured app, in
// READY, and in INIT after a SAFE_STOP that braked (DISENGAGE at 1 m/s, then v = 0: standstill
// -> INIT), whose braking request is not held. (Mutant ecu_app.hpp:417 `accel_m_s2 = S(0)` ->
// `S(1)` requests 1 m/s^2; the gear interlock passes it at v = 0, gear forward.)
TEST(EdgeEcuApp, IdleAccelerationRequestIsZero) {
  Bench<double> u(false);
  u.period();
  CHECK(u.app.state() == SupervisorState::Fault);
  CHECK_FALSE(u.accel_active);
  DOUBLES_EQUAL(0.0, u.accel_cmd, 0.0);
  DOUBLES_EQUAL(0.0, u.app.diagnostics().cmd.accel_m_s2, 0.0);
  Bench<double> b;
  b.run(3);
  CHECK(b.app.state() == SupervisorState::Ready);
  CHECK_FALSE(b.accel_active);
  DOUBLES_EQUAL(0.0, b.accel_cmd, 0.0);
  DOUBLES_EQUAL(0.0, b.app.diagnostics().cmd.accel_m_s2, 0.0);
  b.engage_at(1.0);
  b.engage = g::EngageReqValue::kDisengage;
  b.period();
  CHECK(b.app.state() == SupervisorState::SafeStop);
  b.period();
  CHECK_TRUE(b.accel_active);
  CHECK(b.accel_cmd < 0.0);  // braking: 0.1 -> 0.0 -> -0.1 (jerk limit, as NoStandstillRequestWhileBraking)
  b.v = 0.0;
  b.period();
  CHECK(b.app.state() == SupervisorState::Init);
  CHECK_FALSE(b.accel_active);
  DOUBLES_EQUAL(0.0, b.accel_cmd, 0.0);
  DOUBLES_EQUAL(0.0, b.app.diagnostics().cmd.accel_m_s2, 0.0);
  CHECK_EQUAL(0, b.gear_req);  // FORWARD
}

// CONTROLLER_STATUS's alive counter starts at 0 like STEERING_CMD's and ACCEL_CMD's
// (CommandEncoder.FramesCarryCountersCrcsAndTheCommand) and counts mod 16: frames 0..19 carry
// i % 16, each with a valid CRC. (Mutant command_encoder.hpp:91 `ctr_status_{0}` -> `{1}`: the
// first status frame carries 1.)
TEST(EdgeEcuApp, StatusFrameCounterStartsAtZero) {
  CommandEncoder<double> e;
  StatusReport<double> r;
  for (int i = 0; i < 20; ++i) {
    const zc::Frame f = e.status(r);
    CHECK_TRUE(zc::crc_ok(f));
    LONGS_EQUAL(i % 16, zc::alive_counter(f));
  }
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// A trajectory duration of 1 us, the smallest positive one, is a duration, not open-ended: the
// engaging step (the 4th, at 40 ms) sets t0 = 40 ms; the next step, at 50 ms, is 10000 us >= 1 us
// after it: SAFE_STOP(TRAJECTORY_COMPLETE) (at 1 m/s, so it stays there, no fault). With
// duration 0 (open-ended) the same steps stay TRACKING. (Mutant ecu_app.hpp:364 `duration_us_ > 0`
// -> `> 1` treats a duration of 1 us as open-ended: TRACKING goes on.)
TEST(EdgeEcuApp, OneMicrosecondTrajectoryEndsAtTheFirstTrackingStep) {
  for (const std::int64_t duration : {std::int64_t{1}, std::int64_t{0}}) {
    Bench<double> b;
    CHECK(b.app.load_trajectory(b.ref, duration) == Status::Ok);
    b.engage_at(1.0);
    CHECK_EQUAL(4 * kT, b.app.trajectory_t0_us());
    b.period();
    if (duration == 1) {
      CHECK(b.app.state() == SupervisorState::SafeStop);
      CHECK(b.app.reason() == Reason::TrajectoryComplete);
    } else {
      b.run(3);
      CHECK(b.app.state() == SupervisorState::Tracking);
      CHECK(b.app.reason() == Reason::None);
    }
  }
}

// A POSE_XY frame that repeats the epoch of the last pair while POSE_HEADING is not resent pairs
// with the heading frame of the previous step: the pair is as old as its older frame, that
// heading, so its time is the previous pair's time and the check does not run on it again ("no
// further pair"), even with a new position. TRACKING at v = 0, such an XY at x = 1 m (heading
// 10 ms old, fresh) moves the measurement to 1 m and TRACKING goes on; the next full pair (new
// epoch, both frames at the step time, x = 1 m) is compared with the last checked pair (x = 0,
// 20 ms before, within max_interval_us = 100 ms; prediction at v = 0: x = 0): 1 m > 0.5 m:
// POSE_JUMP, latched at once in FAULT at standstill. (Mutant ecu_app.hpp:291 `||` -> `&&`
// re-runs the check on the same pair time: dt 0, prediction the previous pose x = 0, 1 m away:
// POSE_JUMP one step early.)
TEST(EdgeEcuApp, PoseXyResentInTheSameEpochIsCheckedWithTheNextPair) {
  Bench<double> b;
  b.engage_at(0.0);
  b.run(2);
  CHECK(b.app.state() == SupervisorState::Tracking);
  const std::uint8_t hd_sent = b.sent_hd;
  b.epoch = static_cast<std::uint8_t>((b.epoch + 15) % 16);  // the last pair's epoch again
  b.x = 1.0;
  zc::Frame rx[4];
  CHECK_EQUAL(4U, b.inputs(rx));
  b.sent_hd = hd_sent;  // POSE_HEADING (rx[2]) is not sent: its counter stays unused
  rx[2] = rx[3];        // ENGAGE_REQUEST in its place
  zc::Frame tx[8];
  b.t += kT;
  b.decode(tx, b.app.step(b.t, rx, 3, tx, 8));
  CHECK(b.app.state() == SupervisorState::Tracking);
  CHECK_TRUE(b.pose_ok);
  DOUBLES_EQUAL(1.0, b.app.measurement().x_m, 1e-12);
  CHECK_EQUAL(0U, b.app.diagnostics().rx_rejected);
  b.period();
  CHECK(b.app.state() == SupervisorState::Fault);
  CHECK(b.app.reason() == Reason::PoseJump);
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// The SAFE_STOP brake command of a reversing vehicle asks REVERSE itself (ecu_app.hpp:409: gear
// -1), so the output-stage interlock has nothing to change. Fake gear -1, accel 0, at -1 m/s
// (psi = 0, x decreasing by 1 cm a period: the pose check's prediction is exact). The 3 idle
// periods command gear +1 against the reverse motion (-1 < -1e-3 m/s): gear_interlock.hpp:32-35
// turns each to -1, 3 interventions; the engaging TRACKING period (fake gear -1) none. DISENGAGE:
// SAFE_STOP for 3 periods, braking against the motion: a > 0 slewed from the tracking 0 by the
// jerk limit 10 m/s^3 * 10 ms = 0.1 a period (0.1, 0.2, 0.3), GEAR_REQ 1 (REVERSE), cmd.gear -1,
// still 3 interventions and no saturated encode (GEAR_REQ raw 1 is in [0, 1]). (Mutant 409:44
// `-1` -> `-0`: gear 0, which the interlock maps to +1 and then back to -1, one intervention per
// SAFE_STOP period: 6.)
TEST(EdgeEcuApp, SafeStopOfAReversingVehicleAsksReverseItself) {
  Bench<double> b;
  b.ctl.gear = -1;
  b.ctl.accel = 0.0;
  b.engage_at(-1.0);
  CHECK_EQUAL(3U, b.app.diagnostics().gear_interlocks);
  LONGS_EQUAL(1, b.gear_req);
  b.engage = g::EngageReqValue::kDisengage;
  for (int i = 1; i <= 3; ++i) {
    b.period();
    CHECK(b.app.state() == SupervisorState::SafeStop);
    CHECK_TRUE(b.accel_active);
    LONGS_EQUAL(1, b.gear_req);
    LONGS_EQUAL(-1, b.app.diagnostics().cmd.gear);
    DOUBLES_EQUAL(0.1 * i, b.accel_cmd, 1e-3);
  }
  CHECK_EQUAL(3U, b.app.diagnostics().gear_interlocks);
  CHECK_EQUAL(0U, b.app.diagnostics().encode_saturations);
}

// ACCEL_CMD's GEAR_REQ is 0 (FORWARD) for gear +1 and 1 (REVERSE) for gear -1, both inside the
// signal's range [0, 1], so neither encode saturates: saturations() stays 0 (command_encoder.hpp:56;
// mutant `1` -> `2` writes raw 2, which encode_raw saturates to 1 and reports OutOfRange: the frame
// is the same but saturations() counts 1).
TEST(EdgeEcuApp, ReverseGearRequestIsEncodedWithoutSaturation) {
  CommandEncoder<double> e;
  LimitedCommand<double> c;
  c.gear = -1;
  zc::Frame f = e.accel(c, true, false);
  CHECK(zc::decode_raw(AC::kGearReq, f.data).ok());
  LONGS_EQUAL(1, zc::decode_raw(AC::kGearReq, f.data).value);
  LONGS_EQUAL(0, e.saturations());
  c.gear = 1;
  f = e.accel(c, true, false);
  LONGS_EQUAL(0, zc::decode_raw(AC::kGearReq, f.data).value);
  LONGS_EQUAL(0, e.saturations());
}

// PosePairing::paired_us() before any pair is 0, like x_m()/y_m()/psi_rad() ("zero before any"):
// t_us_ is assigned only when a pair forms (pose_pairing.hpp:43), and fresh() reads it only behind
// have_ (within_timeout), so the public accessor is the only reader of the default. A new pairing,
// and one whose update formed no pair (epochs 3 and 4), report 0; the first pair (XY at 12 ms,
// heading at 9 ms) reports the older, 9000. (Mutant pose_pairing.hpp:67 `t_us_{0}` -> `{1}`.)
TEST(EdgeInputs, NoPairTimeBeforeTheFirstPair) {
  PosePairing<double> p;
  LONGS_EQUAL(0, p.paired_us());
  p.update(true, PoseXyValues<double>{1.0, 2.0, 3}, 5000, true, PoseHeadingValues<double>{0.5, 4, true}, 5000);
  CHECK_FALSE(p.has_pair());
  LONGS_EQUAL(0, p.paired_us());
  p.update(true, PoseXyValues<double>{1.0, 2.0, 4}, 12000, true, PoseHeadingValues<double>{0.5, 4, true}, 9000);
  CHECK_TRUE(p.has_pair());
  LONGS_EQUAL(9000, p.paired_us());
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// ACCEL_CMD's GEAR_REQ is REVERSE (1) only for a negative gear: a gear of 0, which is not -1, is
// FORWARD (0), the convention of app::gear_interlock ("a gear other than -1 is +1"), so
// CommandEncoder used directly agrees with the output stage; gear 0, +1 and 5 encode 0, -1 and -2
// encode 1, none saturated (raw 0 and 1 lie in [0, 1]). (Mutant command_encoder.hpp:56
// `c.gear < 0` -> `<= 0` sends REVERSE for gear 0; EcuApp's interlock maps gear to +-1 before the
// encoder, so only the encoder's own interface shows it.)
TEST(EdgeEcuApp, GearZeroIsEncodedForward) {
  CommandEncoder<double> e;
  LimitedCommand<double> c;
  const std::int8_t gears[] = {0, 1, 5, -1, -2};
  const std::int64_t reqs[] = {0, 0, 0, 1, 1};
  for (std::size_t i = 0; i < 5; ++i) {
    c.gear = gears[i];
    const zc::Frame f = e.accel(c, true, false);
    CHECK(zc::decode_raw(AC::kGearReq, f.data).ok());
    LONGS_EQUAL(reqs[i], zc::decode_raw(AC::kGearReq, f.data).value);
  }
  LONGS_EQUAL(0, e.saturations());
}

// The pose check's position prediction advances along the mid-interval heading
// psi_mid = psi + yaw_rate dt / 2, i.e. a left turn (steer > 0) bends the path to +y. TRACKING
// straight at v = 20 m/s (steer 0: the prediction is x + v dt, the Bench's own motion, dev ~0),
// max_position_dev_m = 4 mm; then one period with STEER_ANGLE 0.5 rad (raw 50000):
// yaw_rate = 20 tan(0.5) / 2.5 = 4.37042 rad/s, dt = 0.01 s, psi_mid = 0.0218521 rad, predicted
// advance (0.2 cos psi_mid, 0.2 sin psi_mid) = (0.2 - 4.8e-5, +0.0043701) m; the heading sent stays
// 0: |dpsi| = 0.0437 rad < 0.1. A pose 4 mm to the left (y = +0.004) deviates by
// hypot(4.8e-5, 0.00037) = 0.00037 m: TRACKING; one 4 mm to the right (y = -0.004) by
// hypot(4.8e-5, 0.0083701) = 0.00837 m > 4 mm: POSE_JUMP (SAFE_STOP: the vehicle moves). (Mutant
// ecu_app.hpp:299 `psi + 0.5 yaw_rate dt` -> `psi - ...` predicts y = -0.0043701: the right pose
// passes (0.00037 m) and the left one jumps (0.00837 m).)
TEST(EdgeEcuApp, PosePredictionTurnsTowardsTheSteering) {
  for (const double y : {0.004, -0.004}) {
    Bench<double> b(false);
    EcuConfig<double> cfg;
    cfg.pose_check.max_position_dev_m = 0.004;
    CHECK(b.app.configure(cfg) == Status::Ok);
    CHECK(b.app.load_trajectory(b.ref, 0) == Status::Ok);
    b.engage_at(20.0);
    b.run(2);
    CHECK(b.app.state() == SupervisorState::Tracking);
    b.steer = 0.5;
    b.y = y;
    b.period();
    DOUBLES_EQUAL(y, b.app.measurement().y_m, 1e-12);
    if (y > 0) {
      CHECK(b.app.state() == SupervisorState::Tracking);
    } else {
      CHECK(b.app.state() == SupervisorState::SafeStop);
      CHECK(b.app.reason() == Reason::PoseJump);
    }
  }
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// The first pose pair seeds the pose check even when it is received at step time 0: the check has
// no previous pair then, so nothing is compared with the default (0, 0, 0). The Bench starts one
// period early (first step at t = 0) with the vehicle standing at x = 1 m: the pair at 0 (epoch 0)
// with ENGAGE_REQUEST NONE makes READY (armed); at 10 ms only VEHICLE_STATE and ENGAGE gives
// TRACKING on the pose pair 10 ms old (fresh: rx timeout 50 ms; the pose counters and epoch
// restored as unsent); at 20 ms the next pair (epoch 1, still x = 1 m) is compared with the pair at
// 0 (dt 20 ms <= max_interval_us 100 ms, v = 0: prediction x = 1 m, deviation 0): TRACKING goes
// on. (Mutant ecu_app.hpp:479 `have_prev_pose_{false}` -> `{true}`: the pair at 0 has the default
// prev_pose_us_ 0 as its "previous pair time" and is skipped unseeded, so the pair at 20 ms is
// compared with (0, 0, 0) at 0: 1 m > 0.5 m, POSE_JUMP, latched in FAULT at standstill.)
TEST(EdgeEcuApp, FirstPosePairAtTimeZeroSeedsThePoseCheck) {
  Bench<double> b;
  b.t = -kT;
  b.x = 1.0;
  b.period();  // t = 0: the first pair
  CHECK_EQUAL(std::int64_t{0}, b.t);
  CHECK(b.app.state() == SupervisorState::Ready);
  DOUBLES_EQUAL(1.0, b.app.measurement().x_m, 0.0);
  b.engage = g::EngageReqValue::kEngage;
  const std::uint8_t xy_sent = b.sent_xy;
  const std::uint8_t hd_sent = b.sent_hd;
  const std::uint8_t epoch = b.epoch;
  zc::Frame rx[4];
  CHECK_EQUAL(4U, b.inputs(rx));
  b.sent_xy = xy_sent;  // POSE_XY and POSE_HEADING (rx[1], rx[2]) are not sent
  b.sent_hd = hd_sent;
  b.epoch = epoch;
  rx[1] = rx[3];  // ENGAGE_REQUEST after VEHICLE_STATE
  zc::Frame tx[8];
  b.t += kT;
  b.decode(tx, b.app.step(b.t, rx, 2, tx, 8));
  CHECK(b.app.state() == SupervisorState::Tracking);
  b.period();  // t = 20 ms: the second pair
  CHECK(b.app.state() == SupervisorState::Tracking);
  CHECK(b.app.reason() == Reason::None);
  DOUBLES_EQUAL(1.0, b.app.measurement().x_m, 0.0);
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// CONTROLLER_STATUS.OVERRUN_COUNT is 0 until the platform reports a missed deadline: the app's
// count starts at 0, so the first status frames (one per step, status_every_n_steps 1) carry 0;
// after set_overrun_count(1) the next one carries 1, and 0 again after set_overrun_count(0).
// (Mutant ecu_app.hpp:475 `overruns_{0}` -> `{1}`: the status frames before any
// set_overrun_count() report 1 overrun.)
TEST(EdgeEcuApp, OverrunCountIsZeroUntilThePlatformReportsOne) {
  Bench<double> b;
  b.period();
  CHECK_EQUAL(1, b.n_status);
  CHECK_EQUAL(0L, b.overruns);
  b.period();
  CHECK_EQUAL(2, b.n_status);
  CHECK_EQUAL(0L, b.overruns);
  b.app.set_overrun_count(1);
  b.period();
  CHECK_EQUAL(3, b.n_status);
  CHECK_EQUAL(1L, b.overruns);
  b.app.set_overrun_count(0);
  b.period();
  CHECK_EQUAL(0L, b.overruns);
}
