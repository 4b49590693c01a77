// The reference interface the tracker consumes.
//
// A Reference is any type R with
//     ztrack::Status R::evaluate(S t_s, ztrack::ReferenceDerivatives<S>& out) const;
// that fills the reference position x_r(t) and its first three time
// derivatives (needed by eq:reference_trajectory_flat_states; alpha_r uses the
// third, see NOTES.md erratum 6). Derivatives are right-continuous at joints.
// Analytic references (line, circle, cosine, lemniscate) and the CC
// trajectory both satisfy it, so the tracker takes either without adapters.
// The reference also carries its direction of travel (`direction`, +1 by default): -1 means
// the vehicle drives x_r backwards, its heading pointing against dx_r/dt (docs/controller.md,
// "Reverse"); the trackers then run the paper's construction on the mirrored vehicle.
#pragma once

#include <cstdint>

#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {

/// x_r(t) and its first three time derivatives, metres and seconds. A reference that is
/// a path x(s) driven by a speed profile s(t) (the profiled CcTrajectory) also gives the
/// path's geometry and the scalar motion along it (has_path): the flat states are then
/// taken from the path and stay defined at v = 0 (eq:reference_trajectory_flat_states,
/// docs/speed-profile.md). Analytic references leave has_path false.
template <class S>
struct ReferenceDerivatives {
  Vec2<S> p_m{Vec2<S>::Zero()};        ///< x_r
  Vec2<S> v_m_s{Vec2<S>::Zero()};      ///< dx_r/dt
  Vec2<S> a_m_s2{Vec2<S>::Zero()};     ///< d2x_r/dt2
  Vec2<S> j_m_s3{Vec2<S>::Zero()};     ///< d3x_r/dt3
  std::int8_t direction{1};            ///< +1 forward (heading along dx_r/dt), -1 reverse (against it)
  bool has_path{false};                ///< the fields below are set
  S psi_rad{};                         ///< path heading theta(s)
  S kappa_per_m{};                     ///< path curvature kappa(s)
  S sigma_per_m2{};                    ///< dkappa/ds
  S speed_m_s{};                       ///< v = ds/dt >= 0
  S accel_m_s2{};                      ///< a = d2s/dt2 (along the path)
  S jerk_m_s3{};                       ///< j = d3s/dt3
  bool at_goal{false};                 ///< at rest on the final point for good (t >= duration, stop_at_end)
};

}  // namespace ztrack
