// The scenario the firmware's paper loop runs: what scenarios/paper.json says, in the
// core's own parameter structs. Its values come from paper_scenario_generated.hpp,
// written by platform/cortex-m/gen_paper_scenario.py from the JSON (drift test:
// fw_host.paper_scenario_in_sync), never retyped.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/math/pose.hpp"

namespace ztrack_fw {

/// Waypoints a firmware scenario may have (the simulator's limit).
constexpr std::size_t kMaxScenarioWaypoints = 16;

/// A closed-loop scenario: path (waypoints, CC limits, speed), controller, plant, start, length.
template <class S>
struct PaperScenario {
  ztrack::Pose2<S> waypoints[kMaxScenarioWaypoints]{};
  std::size_t waypoint_count{0};
  S kappa_max_per_m{};                          ///< CC limit kappa_max (NOTES erratum 5)
  S sigma_max_per_m2{};                         ///< CC sharpness per arc length (NOTES erratum 3)
  S speed_m_s{};                                ///< constant reference speed v (eq:trajectory_spacing)
  ztrack::app::ControllerParams<S> controller{};  ///< the product's variant, gains, period T, vehicle limits
  ztrack::loop::BicyclePlantParams<S> plant{};    ///< the simulated vehicle (limits, lag, RK4 sub-steps)
  ztrack::loop::BicyclePlantState<S> start{};     ///< initial plant state (rear axle, heading, speed, steering)
  std::int64_t duration_us{0};                  ///< closed-loop run length
  std::int64_t steady_window_us{5000000};       ///< "steady state": the last this-many microseconds
};

}  // namespace ztrack_fw
