// Evaluation baseline: Stanley on the front axle (control/stanley.hpp, Hoffmann et al.
// 2007; not in the paper) with the speed loop, through eval::GeometricController.
#pragma once

#include "ztrack/control/stanley.hpp"
#include "ztrack/eval/baseline_params.hpp"
#include "ztrack/eval/geometric_controller.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace eval {

/// Stanley as the law of a GeometricController: its gains, and its control point, the front axle.
template <class S>
struct StanleyLaw {
  using Steer = control::Stanley<S>;
  /// The Stanley gains of b.
  static const control::StanleyParams<S>& gains(const BaselineParams<S>& b) { return b.stanley; }
  /// The point Stanley steers: the front axle, L ahead of the rear axle along psi.
  static Vec2<S> control_point(const Steer& law, const Vec2<S>& rear_m, S psi_rad) {
    return law.front_axle_m(rear_m, psi_rad);
  }
};

/// Stanley with the speed loop: configure / start / step / period_us like app::TrackingController.
template <class S, class Ref>
using StanleyController = GeometricController<S, Ref, StanleyLaw<S>>;

}  // namespace eval
}  // namespace ztrack
