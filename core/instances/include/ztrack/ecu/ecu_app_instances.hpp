// The ECU application over the product controller and the host programs' trajectory,
// compiled once: explicit instantiations of ecu::EcuApp<S, HostTrackingController<S>, ...>
// for double and float live in the ztrack_app_instances library (ecu_app_instances.cpp); a
// translation unit that includes this header (and links that library) instantiates none of
// EcuApp's member functions itself (nor, through them, the controller's).
#pragma once

#include "ztrack/app/control_types.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/ecu/ecu_app.hpp"

namespace ztrack {
namespace ecu {

/// The ECU application of the host programs (ztrack-ecu, its tests) in scalar S.
template <class S>
using HostEcuApp = EcuApp<S, app::HostTrackingController<S>, app::HostTrajectory<S>, app::Measurement<S>>;

extern template class EcuApp<double, app::HostTrackingController<double>, app::HostTrajectory<double>,
                             app::Measurement<double>>;
extern template class EcuApp<float, app::HostTrackingController<float>, app::HostTrajectory<float>,
                             app::Measurement<float>>;

}  // namespace ecu
}  // namespace ztrack
