// Evaluation baseline: pure pursuit on the rear axle (control/pure_pursuit.hpp, Coulter
// 1992; not in the paper) with the speed loop, through eval::GeometricController.
#pragma once

#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/eval/baseline_params.hpp"
#include "ztrack/eval/geometric_controller.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace eval {

/// Pure pursuit as the law of a GeometricController: its gains, and its control point, the rear axle.
template <class S>
struct PurePursuitLaw {
  using Steer = control::PurePursuit<S>;
  /// The pure-pursuit gains of b.
  static const control::PurePursuitParams<S>& gains(const BaselineParams<S>& b) { return b.pure_pursuit; }
  /// The point pure pursuit steers: the rear axle.
  static Vec2<S> control_point(const Steer&, const Vec2<S>& rear_m, S) { return rear_m; }
};

/// Pure pursuit with the speed loop: configure / start / step / period_us like app::TrackingController.
template <class S, class Ref>
using PurePursuitController = GeometricController<S, Ref, PurePursuitLaw<S>>;

}  // namespace eval
}  // namespace ztrack
