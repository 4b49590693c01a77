// Plain test program (CppUTest's leak detector replaces operator new, so not CppUTest):
// counts operator new and (glibc) malloc/calloc/realloc while the ECU application with
// the real TrackingController runs 5,000 periods over the loopback bus (engage, tracking,
// disengage, safe stop), double and float; fails if any allocation happens.
#include <cmath>
#include <cstdio>

#include "alloc_counter.hpp"
#include "ecu_period.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/reference/analytic.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using namespace ztrack;

template <class S>
static bool run(long& allocations) {
  using Ref = reference::CircleReference<S>;
  const Ref ref(Vec2<S>(S(0), S(0)), S(20), S(0.2), S(0));
  app::TrackingController<S, Ref> ctl;
  app::ControllerParams<S> p;
  if (ctl.configure(p) != Status::Ok) return false;
  ecu::EcuApp<S, app::TrackingController<S, Ref>, Ref, app::Measurement<S>> ecu_app(ctl);
  if (ecu_app.configure(ecu::EcuConfig<S>{}) != Status::Ok) return false;
  if (ecu_app.load_trajectory(ref, 0) != Status::Ok) return false;
  hal::LoopbackLink<64> link;
  std::uint8_t c_vs = 0, c_xy = 0, c_hd = 0, c_en = 0;
  double v = 4.0;
  bool seen_tracking = false;
  bool seen_stop = false;
  ztrack_test::alloc_counting_start();
  for (int i = 1; i <= 5000; ++i) {
    const std::int64_t t = i * 10000LL;
    const std::int64_t engage = i < 20 ? 0 : (i < 3000 ? 1 : 2);  // NONE, ENGAGE, DISENGAGE
    zc::Frame f = zc::blank_frame(g::VehicleState<double>::kMsg);
    zc::encode(g::VehicleState<double>::kVehicleSpeed, v, f.data);
    zc::seal(f, c_vs);
    c_vs = zc::next_counter(c_vs);
    link.b().send(f);
    f = zc::blank_frame(g::PoseXy<double>::kMsg);
    zc::encode(g::PoseXy<double>::kPoseX, 20.0, f.data);
    zc::seal(f, c_xy);
    c_xy = zc::next_counter(c_xy);
    link.b().send(f);
    f = zc::blank_frame(g::PoseHeading<double>::kMsg);
    zc::encode(g::PoseHeading<double>::kPoseHeading, 1.5708, f.data);
    zc::encode_raw(g::PoseHeading<double>::kPoseValid, 1, f.data);
    zc::seal(f, c_hd);
    c_hd = zc::next_counter(c_hd);
    link.b().send(f);
    if (i % 2 == 0) {
      f = zc::blank_frame(g::EngageRequest<double>::kMsg);
      zc::encode_raw(g::EngageRequest<double>::kEngageReq, engage, f.data);
      zc::seal(f, c_en);
      c_en = zc::next_counter(c_en);
      link.b().send(f);
    }
    ztrack_test::ecu_period<16, 3>(ecu_app, link, t);
    while (link.b().poll(f)) {
      if (f.id == g::AccelCmd<double>::kMsg.id &&
          zc::decode_raw(g::AccelCmd<double>::kAccelReqActive, f.data).value == 1) {
        v = std::fmax(0.0, v + 0.01 * zc::decode(g::AccelCmd<double>::kAccelReq, f.data).value);
      }
    }
    seen_tracking = seen_tracking || ecu_app.state() == ecu::SupervisorState::Tracking;
    seen_stop = seen_stop || ecu_app.state() == ecu::SupervisorState::SafeStop;
  }
  allocations += ztrack_test::alloc_counting_stop();
  return seen_tracking && seen_stop;
}

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  long allocations = 0;
  const bool ok_d = run<double>(allocations);
  const bool ok_f = run<float>(allocations);
  std::printf("ECU no-alloc: double %s, float %s, %ld allocations during 2 x 5000 periods\n",
              ok_d ? "ran" : "FAILED", ok_f ? "ran" : "FAILED", allocations);
  return (ok_d && ok_f && allocations == 0) ? 0 : 1;
}
