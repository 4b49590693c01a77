// Explicit instantiation definitions of the product controller over the host trajectory
// (declared extern in ztrack/app/tracking_controller_instances.hpp), double and float.
#include "ztrack/app/tracking_controller_instances.hpp"

namespace ztrack {
namespace app {

template class TrackingController<double, HostTrajectory<double>>;
template class TrackingController<float, HostTrajectory<float>>;

}  // namespace app
}  // namespace ztrack
