// Compile-only check: the protocol and ECU headers build without exceptions and RTTI
// and the vehicle node (host: -fno-exceptions -fno-rtti; Cortex-M4F: tests/ecu/check_cortex_m_build.cmake),
// instantiated for float and double with a minimal controller.
#include <cstddef>
#include <cstdint>

#include "ztrack/can/crc8.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_check.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"

namespace zt_fw {

struct Ref {};
template <class S>
struct Meas {
  S x_m, y_m, psi_rad, v_m_s, steer_rad;
};
template <class S>
struct Out {
  struct {
    S steer_rad, steer_rate_rad_s, accel_m_s2;
  } cmd;
  ztrack::Status status;
  struct {
    S error_m;
  } diag;
};
template <class S>
struct Ctl {
  ztrack::Status start(const Ref&, std::int64_t) { return ztrack::Status::Ok; }
  Out<S> step(std::int64_t, const Meas<S>& m) {
    return Out<S>{{m.steer_rad, S(0), S(0)}, ztrack::Status::Ok, {S(0)}};
  }
};

Ctl<float> g_ctl_f;
ztrack::ecu::EcuApp<float, Ctl<float>, Ref, Meas<float>> g_app_f{g_ctl_f};

/// One ECU step in float (the Cortex-M4F instantiation).
std::size_t ecu_step_float(std::int64_t t_us, const ztrack::can::Frame* rx, std::size_t n, ztrack::can::Frame* tx) {
  return g_app_f.step(t_us, rx, n, tx, 3);
}

ztrack::vehicle::VehicleNode<float> g_vehicle_f;

/// The vehicle node in float: one publication, one received frame, the effective command.
float vehicle_float(std::int64_t t_us, const ztrack::can::Frame& rx, ztrack::can::Frame* tx) {
  g_vehicle_f.receive(rx, t_us);
  g_vehicle_f.publish(ztrack::vehicle::SensedState<float>{}, ztrack::vehicle::PublishRequest{}, tx, 4);
  return g_vehicle_f.command(t_us, 0.0f).accel_m_s2;
}

#ifndef ZT_FLOAT_ONLY
Ctl<double> g_ctl_d;
ztrack::ecu::EcuApp<double, Ctl<double>, Ref, Meas<double>> g_app_d{g_ctl_d};

/// One ECU step in double.
std::size_t ecu_step_double(std::int64_t t_us, const ztrack::can::Frame* rx, std::size_t n, ztrack::can::Frame* tx) {
  return g_app_d.step(t_us, rx, n, tx, 3);
}
#endif

}  // namespace zt_fw
