// The ECU application from its configuration (see ecu_stack.hpp).
#include "ztrack/ecu_program/ecu_stack.hpp"

#include <cmath>

#include "ztrack/can/messages.hpp"

namespace ztrack {
namespace ecu_program {

namespace {

const char* stage_text(config::RouteStage s) {
  switch (s) {
    case config::RouteStage::Limits: return "route limits rejected by the planner";
    case config::RouteStage::Waypoints: return "route.waypoints cannot be connected";
    case config::RouteStage::Trajectory: return "route trajectory could not be built";
    case config::RouteStage::None: break;
  }
  return "route ok";
}

}  // namespace

bool build_ecu_stack(const config::EcuProgramConfig& c, EcuStack& out, std::string& error) {
  out.trajectory = std::make_unique<Trajectory>();  // stays unbuilt without a start-up route
  if (c.has_start_route) {
    const config::RouteResult r = config::plan_route(c.route, *out.trajectory);
    if (!r.ok()) {
      error = std::string("ecu-config: ") + stage_text(r.stage) + " (" + to_string(r.status) + ")";
      return false;
    }
  }
  out.controller = std::make_unique<Controller>();
  out.ecu = std::make_unique<Ecu>(*out.controller);
  out.ecu_config = config::ecu_app_config(c);
  Status st = out.controller->configure(c.app);
  if (st == Status::Ok) st = out.ecu->configure(out.ecu_config);
  if (st == Status::Ok && c.has_start_route) {
    st = out.ecu->load_trajectory(*out.trajectory, static_cast<std::int64_t>(std::llround(c.tracking_s * 1e6)));
  }
  if (st != Status::Ok) {
    error = std::string("configuration rejected: ") + to_string(st);
    return false;
  }
  return true;
}

Status set_ecu_filters(hal::CanBus& bus) {
  const hal::CanFilter consumed[4] = {{can::gen::EngageRequest<double>::kMsg.id, 0x7FFU},
                                      {can::gen::PoseXy<double>::kMsg.id, 0x7FFU},
                                      {can::gen::PoseHeading<double>::kMsg.id, 0x7FFU},
                                      {can::gen::VehicleState<double>::kMsg.id, 0x7FFU}};
  return bus.set_filters(consumed, 4);
}

}  // namespace ecu_program
}  // namespace ztrack
