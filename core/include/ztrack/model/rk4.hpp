// Generic fixed-size fourth-order Runge-Kutta step for any state-derivative functor.
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace model {

/// One classical RK4 step x(t+dt) of xdot = f(x); f captures the (held) inputs and
/// returns VecN<S,N> (integrates eq:unicycle_dynamics, eq:ackermann_dynamic_state_equations, ...).
template <class S, int N, class F>
VecN<S, N> rk4_step(F f, const VecN<S, N>& x, S dt_s) {
  const S half = c<S>(0.5) * dt_s;
  const VecN<S, N> k1 = f(x);
  const VecN<S, N> k2 = f(VecN<S, N>(x + half * k1));
  const VecN<S, N> k3 = f(VecN<S, N>(x + half * k2));
  const VecN<S, N> k4 = f(VecN<S, N>(x + dt_s * k3));
  return x + (dt_s / c<S>(6)) * (k1 + c<S>(2) * k2 + c<S>(2) * k3 + k4);
}

}  // namespace model
}  // namespace ztrack
