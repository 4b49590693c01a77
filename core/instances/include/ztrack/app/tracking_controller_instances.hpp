// The product controller over the host programs' trajectory, compiled once: explicit
// instantiations of app::TrackingController<S, CcTrajectory<S, kHostPathCapacity>> for
// double and float live in the ztrack_app_instances library (tracking_controller_instances.cpp);
// a translation unit that includes this header (and links that library) instantiates
// none of the controller's member functions itself. Freestanding like the core; only
// host targets link the library (the firmware instantiates its own 64-segment controller).
#pragma once

#include <cstddef>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack {
namespace app {

/// Segment capacity of the host programs' trajectory (the simulator's sim::kPathCapacity,
/// which the ECU plans its route with; checked equal where both are visible).
constexpr std::size_t kHostPathCapacity = 192;

/// The host programs' trajectory in scalar S.
template <class S>
using HostTrajectory = trajectory::CcTrajectory<S, kHostPathCapacity, trajectory::profile_capacity(kHostPathCapacity)>;

/// The product controller over it (instantiated once, in ztrack_app_instances).
template <class S>
using HostTrackingController = TrackingController<S, HostTrajectory<S>>;

extern template class TrackingController<double, HostTrajectory<double>>;
extern template class TrackingController<float, HostTrajectory<float>>;

}  // namespace app
}  // namespace ztrack
