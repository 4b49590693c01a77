// The ECU application with the real TrackingController (zero-error eps tracker, midpoint) in
// closed loop over the loopback CAN bus with a kinematic bicycle: the vehicle stands at
// the circle's start reporting the reference speed, the driver engages, the vehicle
// drives the circle for 30 s, and the tracking error reported in
// CONTROLLER_STATUS stays at the level the CAN quantisation allows (measured 2.2 mm
// worst, double and float; it was 17 mm with a 1e-4 rad steering resolution).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "ecu_period.hpp"
#include "scalar_testing.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/reference/analytic.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using namespace ztrack;

namespace {

constexpr std::int64_t kT = 10000;
constexpr double kL = 2.5;

/// Kinematic bicycle that obeys STEERING_CMD / ACCEL_CMD and reports its state, pose and the engage switch.
struct Plant {
  double x, y, psi, v, phi;
  std::uint8_t c_vs{0}, c_xy{0}, c_hd{0}, c_en{0}, epoch{0};
  g::EngageReqValue engage{g::EngageReqValue::kNone};
  double steer_cmd{0}, accel_cmd{0};
  bool steer_active{false}, accel_active{false}, standstill_req{false};
  int gear{1};       // engaged gear (+1 forward: v >= 0; -1 reverse: v <= 0), changed at standstill only
  int gear_req{1};   // GEAR_REQ as received
  int gear_req_against_motion{0};  // REVERSE received while v > 1.5 mm/s, or FORWARD while v < -1.5 mm/s
  int status_state{-1};
  int status_reason{-1};
  double status_error_m{0};

  void send(hal::CanBus& bus, std::int64_t t_us) {
    zc::Frame f = zc::blank_frame(g::VehicleState<double>::kMsg);
    zc::encode(g::VehicleState<double>::kVehicleSpeed, v, f.data);
    zc::encode(g::VehicleState<double>::kSteerAngle, phi, f.data);
    zc::seal(f, c_vs);
    c_vs = zc::next_counter(c_vs);
    bus.send(f);
    f = zc::blank_frame(g::PoseXy<double>::kMsg);
    zc::encode_raw(g::PoseXy<double>::kPoseEpoch, epoch, f.data);
    zc::encode(g::PoseXy<double>::kPoseX, x, f.data);
    zc::encode(g::PoseXy<double>::kPoseY, y, f.data);
    zc::seal(f, c_xy);
    c_xy = zc::next_counter(c_xy);
    bus.send(f);
    f = zc::blank_frame(g::PoseHeading<double>::kMsg);
    zc::encode_raw(g::PoseHeading<double>::kPoseEpoch, epoch, f.data);
    zc::encode(g::PoseHeading<double>::kPoseHeading, m::wrap_pi(psi), f.data);
    zc::encode_raw(g::PoseHeading<double>::kPoseValid, 1, f.data);
    zc::seal(f, c_hd);
    c_hd = zc::next_counter(c_hd);
    bus.send(f);
    epoch = static_cast<std::uint8_t>((epoch + 1) % 16);
    if (t_us % (2 * kT) == 0) {
      f = zc::blank_frame(g::EngageRequest<double>::kMsg);
      zc::encode_raw(g::EngageRequest<double>::kEngageReq, static_cast<std::int64_t>(engage), f.data);
      zc::seal(f, c_en);
      c_en = zc::next_counter(c_en);
      bus.send(f);
    }
  }

  void receive(hal::CanBus& bus) {
    zc::Frame f{};
    while (bus.poll(f)) {
      CHECK(zc::crc_ok(f));
      if (f.id == g::SteeringCmd<double>::kMsg.id) {
        steer_active = zc::decode_raw(g::SteeringCmd<double>::kSteerReqActive, f.data).value == 1;
        steer_cmd = zc::decode(g::SteeringCmd<double>::kSteerAngleCmd, f.data).value;
      } else if (f.id == g::AccelCmd<double>::kMsg.id) {
        accel_active = zc::decode_raw(g::AccelCmd<double>::kAccelReqActive, f.data).value == 1;
        accel_cmd = zc::decode(g::AccelCmd<double>::kAccelReq, f.data).value;
        standstill_req = zc::decode_raw(g::AccelCmd<double>::kStandstillReq, f.data).value == 1;
        gear_req = zc::decode_raw(g::AccelCmd<double>::kGearReq, f.data).value == 1 ? -1 : 1;
        // Beyond the interlock's 1 mm/s plus half the 1 mm/s VEHICLE_SPEED resolution.
        if ((gear_req < 0 && v > 1.5e-3) || (gear_req > 0 && v < -1.5e-3)) ++gear_req_against_motion;
      } else if (f.id == g::ControllerStatus<double>::kMsg.id) {
        status_state = static_cast<int>(zc::decode_raw(g::ControllerStatus<double>::kSupervisorState, f.data).value);
        status_error_m = zc::decode(g::ControllerStatus<double>::kTrackingError, f.data).value;
        status_reason = static_cast<int>(zc::decode_raw(g::ControllerStatus<double>::kFaultCode, f.data).value);
      }
    }
  }

  /// One period at 1 ms midpoint (RK2) substeps; the steering slews linearly to the commanded angle.
  void move() {
    const double phi0 = phi;
    const double phi1 = steer_active ? steer_cmd : phi;
    const double a = accel_active ? accel_cmd : 0.0;
    const double h = 1e-3;
    if (v == 0.0) gear = gear_req;  // the transmission engages the requested gear at rest only
    // The gear's sign of speed: a braking vehicle stops at v = 0 (the brake holds at rest).
    const auto in_gear = [this](double s) { return gear > 0 ? std::max(0.0, s) : std::min(0.0, s); };
    for (int k = 0; k < 10; ++k) {
      const double phim = phi0 + (phi1 - phi0) * ((k + 0.5) / 10.0);
      const double vm = in_gear(v + 0.5 * h * a);
      const double psim = psi + 0.5 * h * v * std::tan(phi) / kL;
      x += h * vm * std::cos(psim);
      y += h * vm * std::sin(psim);
      psi += h * vm * std::tan(phim) / kL;
      v = in_gear(v + h * a);
      phi = phi0 + (phi1 - phi0) * ((k + 1) / 10.0);
    }
  }
};

template <class S>
void closed_loop_on_circle(double max_error_m, double* measured_max) {
  using Ref = reference::CircleReference<S>;
  const S R = S(20), w = S(0.2);  // 20 m radius at 4 m/s
  const Ref ref(Vec2<S>(S(0), S(0)), R, w, S(0));
  app::TrackingController<S, Ref> ctl;
  app::ControllerParams<S> p;
  p.period_us = kT;
  CHECK(ctl.configure(p) == Status::Ok);
  ecu::EcuApp<S, app::TrackingController<S, Ref>, Ref, app::Measurement<S>> ecu_app(ctl);
  ecu::EcuConfig<S> cfg;
  CHECK(ecu_app.configure(cfg) == Status::Ok);
  CHECK(ecu_app.load_trajectory(ref, 0) == Status::Ok);
  hal::LoopbackLink<64> link;
  // The vehicle is on the circle's start, heading tangent, at speed, steady-state steering.
  Plant plant{20.0, 0.0, 0.5 * 3.14159265358979, 4.0, std::atan(kL / 20.0)};
  std::int64_t t = 0;
  double worst = 0.0;
  double worst_late = 0.0;  // after 10 s of tracking
  int tracking_steps = 0;
  std::int64_t t_engage = -1;
  for (int i = 0; i < 3000; ++i) {
    t += kT;
    if (i == 20) plant.engage = g::EngageReqValue::kEngage;
    plant.send(link.b(), t);
    ztrack_test::ecu_period<64, 3>(ecu_app, link, t);
    plant.receive(link.b());
    if (ecu_app.state() == ecu::SupervisorState::Tracking) {
      if (t_engage < 0) t_engage = t;
      ++tracking_steps;
      const double e = ztrack_test::to_double(ecu_app.diagnostics().tracking_error_m);
      if (e > worst) worst = e;
      if (tracking_steps > 1000 && e > worst_late) worst_late = e;
    }
    // The reference starts at engagement (phase 0 at t0): until then the vehicle waits at
    // the start pose with the reference speed reported, then it drives.
    if (t_engage >= 0) plant.move();
  }
  UT_PRINT(StringFromFormat("worst tracking error %.6f m, after 10 s %.6f m, final %.6f m, %d steps", worst,
                            worst_late, ztrack_test::to_double(ecu_app.diagnostics().tracking_error_m),
                            tracking_steps).asCharString());
  CHECK_EQUAL(2, plant.status_state);
  CHECK(tracking_steps > 2900);
  CHECK(worst < max_error_m);
  DOUBLES_EQUAL(ztrack_test::to_double(ecu_app.diagnostics().tracking_error_m), plant.status_error_m, 0.5e-3 + 1e-9);
  *measured_max = worst;
}

}  // namespace

TEST_GROUP(EcuClosedLoop){};

TEST(EcuClosedLoop, ZeroErrorTrackerThroughCanDouble) {
  double worst = 0;
  closed_loop_on_circle<double>(0.005, &worst);
}

TEST(EcuClosedLoop, ZeroErrorTrackerThroughCanFloat) {
  double worst = 0;
  closed_loop_on_circle<float>(0.005, &worst);
}

// The whole ECU step in Q31.32: codec (decode/encode of Fixed), pose pairing, supervisor,
// TrackingController<Fixed>, limiter, with no fixed-point error in any step (a saturated
// value would trip CommandNotFinite and the tracking would end: tracking_steps > 2900 fails).
// The error is the CAN quantisation's (1 mm position, 1e-5 rad steering), like double's:
// Fixed's own resolution (2.3e-10) is 7 orders below it.
TEST(EcuClosedLoop, ZeroErrorTrackerThroughCanFixed) {
  double worst = 0;
  closed_loop_on_circle<Fixed>(0.005, &worst);
  double worst_double = 0;
  closed_loop_on_circle<double>(0.005, &worst_double);
  // Same loop up to the controller's arithmetic: the worst errors agree to 0.1 mm.
  DOUBLES_EQUAL(worst_double, worst, 1e-4);
}

// Issue 10: the ECU on a profiled route (the paper's waypoints, from rest to rest): the
// vehicle starts at rest on the path start, the driver engages, the ECU tracks the profile and
// ends in SAFE_STOP(GOAL_REACHED) with STANDSTILL_REQ held on the goal, not braking past it.
TEST(EcuClosedLoop, ProfiledRouteStopsAndHoldsOnTheGoal) {
  using Trj = trajectory::CcTrajectory<double, 64, trajectory::profile_capacity(64)>;
  planner::CcPlanner<double> pl;
  CHECK(pl.configure({0.2, 0.05}) == Status::Ok);
  const Pose2<double> wp[3] = {{0, 0, 0}, {30, 5, 3.92699}, {50, 0, 0.785398}};
  planner::CcPath<double, 64> path;
  CHECK(pl.plan_waypoints(wp, 3, path) == Status::Ok);
  trajectory::ProfileLimits<double> lim;  // the example limits, cruise 5 m/s
  Trj ref;
  CHECK(ref.build(path, lim) == Status::Ok);
  app::TrackingController<double, Trj> ctl;
  app::ControllerParams<double> p;
  p.period_us = kT;
  CHECK(ctl.configure(p) == Status::Ok);
  ecu::EcuApp<double, app::TrackingController<double, Trj>, Trj, app::Measurement<double>> ecu_app(ctl);
  CHECK(ecu_app.configure(ecu::EcuConfig<double>{}) == Status::Ok);
  CHECK(ecu_app.load_trajectory(ref, 0) == Status::Ok);
  hal::LoopbackLink<64> link;
  Plant plant{0.0, 0.0, 0.0, 0.0, 0.0};
  std::int64_t t = 0;
  std::int64_t t_engage = -1;
  double worst = 0.0;
  int hold_steps = 0;
  for (int i = 0; i < 3300; ++i) {
    t += kT;
    if (i == 20) plant.engage = g::EngageReqValue::kEngage;
    plant.send(link.b(), t);
    ztrack_test::ecu_period<64, 3>(ecu_app, link, t);
    plant.receive(link.b());
    if (ecu_app.state() == ecu::SupervisorState::Tracking) {
      if (t_engage < 0) t_engage = t;
      worst = std::fmax(worst, static_cast<double>(ecu_app.diagnostics().tracking_error_m));
    }
    if (ecu_app.state() == ecu::SupervisorState::SafeStop && ecu_app.reason() == ecu::Reason::GoalReached) {
      if (hold_steps == 0 && std::getenv("ZT_DEBUG")) {
        std::printf("latch at t %.3f s (T %.3f): x %.4f y %.4f v %.4f err %.4f\n", 1e-6 * double(t - t_engage),
                    ref.duration_s(), plant.x, plant.y, plant.v, double(ecu_app.diagnostics().tracking_error_m));
      }
      ++hold_steps;
    }
    if (t_engage >= 0) plant.move();
  }
  const Pose2<double> g_end = planner::end_pose(path[path.size() - 1]);
  const double c = std::cos(g_end.psi_rad), sn = std::sin(g_end.psi_rad);
  const double along = c * (plant.x - g_end.x_m) + sn * (plant.y - g_end.y_m);
  const double lateral = -sn * (plant.x - g_end.x_m) + c * (plant.y - g_end.y_m);
  UT_PRINT(StringFromFormat("profiled route through the ECU: worst tracking error %.6f m, stop along %.6f m, "
                            "lateral %.6f m, heading %.5f rad, %d steps held", worst, along, lateral,
                            m::wrap_pi(plant.psi - g_end.psi_rad), hold_steps).asCharString());
  CHECK(ecu_app.state() == ecu::SupervisorState::SafeStop);
  CHECK(ecu_app.reason() == ecu::Reason::GoalReached);
  CHECK_EQUAL(15, plant.status_reason);
  CHECK(plant.standstill_req);
  CHECK(hold_steps > 500);
  DOUBLES_EQUAL(0.0, plant.v, 0.0);
  CHECK(std::fabs(along) < 0.01);
  CHECK(std::fabs(lateral) < 0.01);
  CHECK(std::fabs(m::wrap_pi(plant.psi - g_end.psi_rad)) < 0.5 * 3.14159265358979 / 180.0);
  CHECK(worst < 0.01);
}

// Issue 12: the ECU on a CC-Reeds-Shepp route with cusps (a 2 m sideways shift: two cusps),
// the vehicle's transmission engaging GEAR_REQ at rest: the ECU reverses where the route does,
// never sends a gear against the motion, stops at every cusp and on the goal (GOAL_REACHED).
TEST(EcuClosedLoop, CuspRouteThroughCanWithTheGear) {
  using Trj = trajectory::CcTrajectory<double, 64, trajectory::profile_capacity(64)>;
  planner::CcRsPlanner<double> pl;
  CHECK(pl.configure({0.25, 0.5}) == Status::Ok);
  const Pose2<double> wp[2] = {{0, 0, 0}, {0, 2, 0}};
  planner::CcPath<double, 64> path;
  CHECK(pl.plan_waypoints(wp, 2, path) == Status::Ok);
  trajectory::ProfileLimits<double> lim;
  lim.speed_m_s = 1.5;
  lim.accel_max_m_s2 = lim.decel_max_m_s2 = lim.jerk_max_m_s3 = 1.0;
  lim.lat_accel_max_m_s2 = 1.5;
  Trj ref;
  CHECK(ref.build(path, lim) == Status::Ok);
  CHECK(ref.cusps() >= 2);
  app::TrackingController<double, Trj> ctl;
  app::ControllerParams<double> p;
  p.period_us = kT;
  p.eps.eps_m = 1.0;
  CHECK(ctl.configure(p) == Status::Ok);
  ecu::EcuApp<double, app::TrackingController<double, Trj>, Trj, app::Measurement<double>> ecu_app(ctl);
  ecu::EcuConfig<double> cfg;
  cfg.limits.max_steer_rate_rad_s = p.vehicle.max_steer_rate_rad_s;  // the vehicle's 2 rad/s (parking sharpness)
  CHECK(ecu_app.configure(cfg) == Status::Ok);
  CHECK(ecu_app.load_trajectory(ref, 0) == Status::Ok);
  hal::LoopbackLink<64> link;
  Plant plant{0.0, 0.0, 0.0, 0.0, 0.0};
  std::int64_t t = 0;
  bool engaged = false;
  double worst = 0.0;
  int gear_changes = 0, last_gear = plant.gear;
  const int n = static_cast<int>((ref.duration_s() + 3.0) / 0.01) + 30;
  for (int i = 0; i < n; ++i) {
    t += kT;
    if (i == 20) plant.engage = g::EngageReqValue::kEngage;
    plant.send(link.b(), t);
    ztrack_test::ecu_period<64, 3>(ecu_app, link, t);
    plant.receive(link.b());
    if (ecu_app.state() == ecu::SupervisorState::Tracking) {
      engaged = true;
      worst = std::fmax(worst, static_cast<double>(ecu_app.diagnostics().tracking_error_m));
    }
    if (engaged) plant.move();
    if (plant.gear != last_gear) {
      ++gear_changes;
      last_gear = plant.gear;
    }
  }
  double along = 0, lateral = 0;
  along = plant.x - 0.0;
  lateral = plant.y - 2.0;
  UT_PRINT(StringFromFormat("cusp route through the ECU: %zu cusps, %d gear changes, worst tracking error %.6f m, "
                            "stop along %.6f m, lateral %.6f m, heading %.5f rad, %u interlocks",
                            ref.cusps(), gear_changes, worst, along, lateral, m::wrap_pi(plant.psi),
                            ecu_app.diagnostics().gear_interlocks).asCharString());
  CHECK(ecu_app.state() == ecu::SupervisorState::SafeStop);
  CHECK(ecu_app.reason() == ecu::Reason::GoalReached);
  CHECK(gear_changes >= static_cast<int>(ref.cusps()));
  CHECK_EQUAL(0, plant.gear_req_against_motion);
  CHECK(std::fabs(along) < 0.02);
  CHECK(std::fabs(lateral) < 0.02);
  CHECK(std::fabs(m::wrap_pi(plant.psi)) < 3.14159265358979 / 180.0);
  CHECK(worst < 0.02);  // measured 1.0e-2 m: the CAN quantisation (1 mm, 1e-4 rad, 1 mm/s) on a 4 m radius
}
