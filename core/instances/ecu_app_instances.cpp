// Explicit instantiation definitions of the host programs' ECU application (declared extern
// in ztrack/ecu/ecu_app_instances.hpp), double and float.
#include "ztrack/ecu/ecu_app_instances.hpp"

namespace ztrack {
namespace ecu {

template class EcuApp<double, app::HostTrackingController<double>, app::HostTrajectory<double>,
                      app::Measurement<double>>;
template class EcuApp<float, app::HostTrackingController<float>, app::HostTrajectory<float>,
                      app::Measurement<float>>;

}  // namespace ecu
}  // namespace ztrack
