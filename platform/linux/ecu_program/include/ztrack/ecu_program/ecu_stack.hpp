// The ECU application assembled from an ECU configuration: the route planned into the
// time-indexed CC trajectory, the product controller (app::TrackingController) and the ECU
// application step (EcuApp) configured and loaded. What ztrack-ecu and the simulator's
// SITL program run. Host code (built once at start-up).
#pragma once

#include <memory>
#include <string>
#include <type_traits>

#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/config/route.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"
#include "ztrack/hal/can_bus.hpp"

namespace ztrack {
namespace ecu_program {

using Trajectory = config::RouteTrajectory;
using Controller = app::TrackingController<double, Trajectory>;
using Ecu = ecu::EcuApp<double, Controller, Trajectory, app::Measurement<double>>;
static_assert(std::is_same<Ecu, ecu::HostEcuApp<double>>::value,
              "the ECU program uses the compiled EcuApp instance (core/instances)");

/// The ECU application and what it refers to (kept alive together, heap-allocated once).
struct EcuStack {
  std::unique_ptr<Trajectory> trajectory;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Ecu> ecu;
  ecu::EcuConfig<double> ecu_config{};
};

/// Plans the configuration's route, configures TrackingController and EcuApp and loads the
/// trajectory with route.tracking_s as tracking time (without a start-up route, routes over
/// CAN: the trajectory stays unbuilt and unloaded, the ECU waits in INIT for a route); false with a message naming the
/// problem ("ecu-config: route.waypoints cannot be connected (...)", "configuration
/// rejected: ...").
bool build_ecu_stack(const config::EcuProgramConfig& c, EcuStack& out, std::string& error);

/// Installs the receive filters of the four ids the ECU consumes (ENGAGE_REQUEST,
/// POSE_XY, POSE_HEADING, VEHICLE_STATE).
Status set_ecu_filters(hal::CanBus& bus);

}  // namespace ecu_program
}  // namespace ztrack
