// Planar pose (position and heading).
#pragma once

namespace ztrack {

/// Oriented point in the plane: metres and radians (heading from +x, counter-clockwise).
template <class S>
struct Pose2 {
  S x_m{};
  S y_m{};
  S psi_rad{};
};

}  // namespace ztrack
