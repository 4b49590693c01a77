// The ECU application over the product controller and the CC trajectory, as the programs
// use it (ztrack-ecu, its tests): the type names, and extern template declarations of the
// double and float instances so that a translation unit including this header does not
// instantiate EcuApp<..., ControlApp<...>> (and ControlApp, CcTrajectory) itself. The one
// explicit instantiation definition is platform/linux/src/ecu_app_instances.cpp (compile
// cost only: the instances are the same code).
#pragma once

#include <cstddef>

#include "ztrack/app/control_app.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack {
namespace ecu {

/// Segment capacity of the instantiated trajectory (sim::kPathCapacity of the host programs).
constexpr std::size_t kInstancePathCapacity = 192;

/// The CC trajectory, the controller and the ECU application of the instances.
template <class S>
using InstanceTrajectory = trajectory::CcTrajectory<S, kInstancePathCapacity>;
template <class S>
using InstanceController = app::ControlApp<S, InstanceTrajectory<S>>;
template <class S>
using InstanceEcuApp = EcuApp<S, InstanceController<S>, InstanceTrajectory<S>, app::Measurement<S>>;

}  // namespace ecu

#ifndef ZTRACK_ECU_APP_INSTANTIATE
extern template class trajectory::CcTrajectory<double, ecu::kInstancePathCapacity>;
extern template class trajectory::CcTrajectory<float, ecu::kInstancePathCapacity>;
extern template class app::ControlApp<double, ecu::InstanceTrajectory<double>>;
extern template class app::ControlApp<float, ecu::InstanceTrajectory<float>>;
extern template class ecu::EcuApp<double, ecu::InstanceController<double>, ecu::InstanceTrajectory<double>,
                                  app::Measurement<double>>;
extern template class ecu::EcuApp<float, ecu::InstanceController<float>, ecu::InstanceTrajectory<float>,
                                  app::Measurement<float>>;
#endif

}  // namespace ztrack
