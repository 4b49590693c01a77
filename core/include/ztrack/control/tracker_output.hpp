// What one step of an eps-tracker produces (eq:a_bar_control_input and its inputs).
#pragma once

#include <cstdint>

#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Output of ZeroErrorTracker / PlainEpsTracker::step. When status != Ok no valid command
/// exists and a_m_s2 = alpha_rad_s2 = 0, u_eps = 0 (the safe command).
template <class S>
struct TrackerOutput {
  S a_m_s2{};                                  ///< unicycle input a (eq:a_bar_control_input)
  S alpha_rad_s2{};                            ///< unicycle input alpha (eq:a_bar_control_input)
  Vec2<S> u_eps{Vec2<S>::Zero()};              ///< point-control input (lem:expo-point-control)
  Vec2<S> q_eps_m{Vec2<S>::Zero()};            ///< eps-point (eq:control_ref_position)
  Vec2<S> q_eps_r_m{Vec2<S>::Zero()};          ///< its reference: q_eps_r (eq:eps-trajectory) or x_r
  Vec2<S> qd_eps_r_m_s{Vec2<S>::Zero()};       ///< its velocity (eq:reference_trajectory, or dx_r/dt)
  Vec2<S> qdd_eps_r_m_s2{Vec2<S>::Zero()};     ///< its acceleration (eq:reference_trajectory, or d2x_r/dt2)
  Vec2<S> x_r_m{Vec2<S>::Zero()};              ///< reference position x_r
  S psi_r_rad{};                               ///< eq:reference_trajectory_flat_states
  S psi_eps_r_rad{};                           ///< eq:y_eps_r_heading_vel_omega_r
  S v_r_m_s{};                                 ///< eq:reference_trajectory_flat_states
  S omega_r_rad_s{};                           ///< eq:reference_trajectory_flat_states
  std::int8_t direction{1};                    ///< the reference's direction of travel (+1 / -1)
  bool in_proven_region{false};                ///< |psi_eps_r - psi| < pi/2 (thm:eps-path-tracking)
  Status status{Status::NotReady};             ///< Ok or why no valid command was computed
};

}  // namespace control
}  // namespace ztrack
