// Gains of the evaluation baselines (eval::PurePursuitController, eval::StanleyController):
// the geometric steering laws and the speed loop the product does not have. Kept out of
// app::ControllerParams so the product controller neither needs nor ships them.
#pragma once

#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/stanley.hpp"
#include "ztrack/math/scalar.hpp"

namespace ztrack {
namespace eval {

/// Speed loop of the geometric trackers: a = a_r + k_v (v_r + k_s e_along - v).
template <class S>
struct SpeedLoopParams {
  S k_v_per_s{c<S>(1.0)};   ///< P gain on the speed error
  S k_s_per_s{c<S>(0.5)};   ///< along-track position error to speed correction
};

/// Everything a baseline is configured with besides app::ControllerParams (period, vehicle).
template <class S>
struct BaselineParams {
  control::PurePursuitParams<S> pure_pursuit{};
  control::StanleyParams<S> stanley{};
  SpeedLoopParams<S> speed{};
};

}  // namespace eval
}  // namespace ztrack
