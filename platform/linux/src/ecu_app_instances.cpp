// The explicit instantiations declared extern in ztrack/ecu/ecu_app_instances.hpp: the ECU
// application (and its controller and trajectory) in double and float, compiled once.
#define ZTRACK_ECU_APP_INSTANTIATE
#include "ztrack/ecu/ecu_app_instances.hpp"

namespace ztrack {
template class trajectory::CcTrajectory<double, ecu::kInstancePathCapacity>;
template class trajectory::CcTrajectory<float, ecu::kInstancePathCapacity>;
template class app::ControlApp<double, ecu::InstanceTrajectory<double>>;
template class app::ControlApp<float, ecu::InstanceTrajectory<float>>;
template class ecu::EcuApp<double, ecu::InstanceController<double>, ecu::InstanceTrajectory<double>,
                           app::Measurement<double>>;
template class ecu::EcuApp<float, ecu::InstanceController<float>, ecu::InstanceTrajectory<float>,
                           app::Measurement<float>>;
}  // namespace ztrack
