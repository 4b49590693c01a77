// The app tests' references: the core's analytic line and circle with fixed parameters
// (default-constructible, so a test can write `LineRef<S> ref;`).
#pragma once

#include "ztrack/math/vec.hpp"
#include "ztrack/reference/analytic.hpp"

namespace zt_test {

/// Line through the origin along +x at 5 m/s: x_r(t) = (5 t, 0).
template <class S>
struct LineRef : ztrack::reference::LineReference<S> {
  LineRef() : ztrack::reference::LineReference<S>(ztrack::Vec2<S>(S(0), S(0)), ztrack::Vec2<S>(S(5), S(0))) {}
};

/// Counter-clockwise circle of radius 10 m about the origin at 5 m/s (0.5 rad/s), starting at (10, 0).
template <class S>
struct CircleRef : ztrack::reference::CircleReference<S> {
  CircleRef() : ztrack::reference::CircleReference<S>(ztrack::Vec2<S>(S(0), S(0)), S(10), S(0.5), S(0)) {}
};

}  // namespace zt_test
