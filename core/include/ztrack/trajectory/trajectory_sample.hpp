// One evaluation of a time-indexed CC trajectory: the Reference derivatives plus
// the extended Dubins states (eq:extended_dubins) at that instant.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/reference/reference.hpp"

namespace ztrack {
namespace trajectory {

/// Where an evaluation time falls relative to the planned path.
enum class TrajectoryPhase : std::uint8_t {
  BeforeStart,  ///< t < 0: straight line backwards along the start heading
  OnPath,       ///< 0 <= t < duration: on segment `segment_index`
  RunOut,       ///< t >= duration: straight line forwards along the final heading
};

/// Reference derivatives and extended Dubins states at one time (eq:extended_dubins).
template <class S>
struct TrajectorySample {
  ReferenceDerivatives<S> d{};   ///< x_r and its first three time derivatives
  S psi_rad{};                   ///< heading psi
  S kappa_per_m{};               ///< signed curvature kappa (left positive)
  S sigma_per_m2{};              ///< sharpness per arc length sigma_s = dkappa/ds
  S s_m{};                       ///< arc length from the path start (negative before it)
  std::size_t segment_index{0};  ///< segment containing t (0 before start, size() in run-out)
  TrajectoryPhase phase{TrajectoryPhase::OnPath};
};

}  // namespace trajectory
}  // namespace ztrack
