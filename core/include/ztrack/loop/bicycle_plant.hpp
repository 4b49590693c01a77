// The simulated vehicle every closed loop drives (ztrack-sim, the CAN vehicle, the
// firmware's paper loop): the kinematic bicycle of eq:ackermann_dynamic_state_equations
// on the rear axle with steering-angle end stops, steering-rate and acceleration limits,
// an optional first-order lag on the steering-rate and acceleration actuators, and a gear:
// in gear +1 (forward, the default) the speed stays >= 0 (a braking vehicle stops at v = 0),
// in gear -1 (reverse) it stays <= 0 (a = dv/dt signed: a > 0 brakes a reversing vehicle);
// the gear asked for by ActuatorCommand::gear is engaged only at standstill (v == 0), as a
// transmission interlock would; integrated by classical RK4 (model::rk4_step)
// in `substeps` equal steps of the held (ZOH) command. Freestanding and allocation-free,
// Scalar-templated: the host runs it in double, the firmware in double (soft-float) or float.
#pragma once

#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace loop {

/// Vehicle limits and actuator dynamics of the plant.
template <class S>
struct BicyclePlantParams {
  S wheelbase_m{c<S>(2.5)};            ///< L of eq:ackermann_dynamic_state_equations
  S max_steer_rad{c<S>(0.6)};          ///< steering end stops +-max_steer
  S max_steer_rate_rad_s{c<S>(2.0)};   ///< |xi| limit of the steering actuator
  S max_accel_m_s2{c<S>(4.0)};         ///< |a| limit of the drive/brake actuator
  S tau_steer_s{S(0)};                 ///< first-order lag of the steering-rate actuator, 0 = none
  S tau_accel_s{S(0)};                 ///< first-order lag of the acceleration actuator, 0 = none
  int substeps{10};                    ///< RK4 steps per advance()
};

/// True plant state: rear axle, heading, speed (>= 0 in gear +1, <= 0 in gear -1), steering
/// angle, the actuators' actual outputs (after the lag) and the engaged gear.
template <class S>
struct BicyclePlantState {
  S x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
  S steer_rate_rad_s{};  ///< actual steering rate (after the lag)
  S accel_m_s2{};        ///< actual acceleration (after the lag)
  std::int8_t gear{1};   ///< engaged gear: +1 forward, -1 reverse
};

/// Kinematic bicycle with limits, actuator lag and RK4 sub-steps.
template <class S>
class BicyclePlant {
 public:
  /// Stores the parameters; InvalidArgument (previous parameters kept) if any is out of
  /// range: non-positive wheelbase or limits, max_steer >= 1.57 rad, negative lag,
  /// substeps outside [1, 1000], or a non-finite value.
  Status configure(const BicyclePlantParams<S>& p) {
    const bool ok = p.wheelbase_m > S(0) && p.max_steer_rad > S(0) && p.max_steer_rad < c<S>(1.57) &&
                    p.max_steer_rate_rad_s > S(0) && p.max_accel_m_s2 > S(0) && p.tau_steer_s >= S(0) &&
                    p.tau_accel_s >= S(0) && p.substeps >= 1 && p.substeps <= 1000 &&
                    m::isfinite(p.wheelbase_m + p.max_steer_rad + p.max_steer_rate_rad_s + p.max_accel_m_s2 +
                                p.tau_steer_s + p.tau_accel_s);
    if (!ok) return Status::InvalidArgument;
    p_ = p;
    return Status::Ok;
  }

  /// Sets the state (steering angle clipped to its end stops, speed to >= 0 in gear +1 and to
  /// <= 0 in gear -1; any gear other than -1 is +1).
  void reset(const BicyclePlantState<S>& s) {
    s_ = s;
    s_.steer_rad = m::clamp(s.steer_rad, -p_.max_steer_rad, p_.max_steer_rad);
    s_.gear = s.gear < 0 ? std::int8_t(-1) : std::int8_t(1);
    s_.v_m_s = s_.gear > 0 ? m::max(s.v_m_s, S(0)) : m::min(s.v_m_s, S(0));
  }

  /// Integrates over dt_s with cmd held (ZOH): `substeps` RK4 steps of
  /// eq:ackermann_dynamic_state_equations (plus the lag states), the commanded rate and
  /// acceleration clipped to the actuator limits; a non-finite command is treated as the
  /// safe one (zero steering rate, full braking toward standstill). cmd.gear is engaged first if
  /// the vehicle stands still (v == 0), else the engaged gear is kept. NotFinite if the state is no longer
  /// finite afterwards, else Ok. Cost: 4 substeps derivative evaluations (sin, cos, tan each).
  Status advance(const app::ActuatorCommand<S>& cmd, S dt_s) {
    if (s_.v_m_s == S(0)) s_.gear = cmd.gear < 0 ? std::int8_t(-1) : std::int8_t(1);
    const bool fwd = s_.gear > 0;
    const S xi_cmd = m::isfinite(cmd.steer_rate_rad_s) ? cmd.steer_rate_rad_s : S(0);
    const S brake = fwd ? -p_.max_accel_m_s2 : p_.max_accel_m_s2;
    const S a_cmd = m::isfinite(cmd.accel_m_s2) ? cmd.accel_m_s2 : brake;
    X x;
    x << s_.x_m, s_.y_m, s_.psi_rad, s_.v_m_s, s_.steer_rad, s_.steer_rate_rad_s, s_.accel_m_s2;
    const S h = dt_s / static_cast<S>(p_.substeps);
    const Derivative f{&p_, xi_cmd, a_cmd, fwd};
    for (int i = 0; i < p_.substeps; ++i) {
      x = model::rk4_step<S, 7>(f, x, h);
      x[3] = fwd ? m::max(x[3], S(0)) : m::min(x[3], S(0));
      x[4] = m::clamp(x[4], -p_.max_steer_rad, p_.max_steer_rad);
    }
    s_.x_m = x[0];
    s_.y_m = x[1];
    s_.psi_rad = x[2];
    s_.v_m_s = x[3];
    s_.steer_rad = x[4];
    s_.steer_rate_rad_s =
        p_.tau_steer_s > S(0) ? x[5] : m::clamp(xi_cmd, -p_.max_steer_rate_rad_s, p_.max_steer_rate_rad_s);
    s_.accel_m_s2 = p_.tau_accel_s > S(0) ? x[6] : m::clamp(a_cmd, -p_.max_accel_m_s2, p_.max_accel_m_s2);
    const bool finite = m::isfinite(s_.x_m) && m::isfinite(s_.y_m) && m::isfinite(s_.psi_rad) &&
                        m::isfinite(s_.v_m_s) && m::isfinite(s_.steer_rad);
    return finite ? Status::Ok : Status::NotFinite;
  }

  /// The current state.
  const BicyclePlantState<S>& state() const { return s_; }
  /// The parameters in use.
  const BicyclePlantParams<S>& params() const { return p_; }

 private:
  /// State [x, y, psi, v, phi, xi_act, a_act].
  using X = VecN<S, 7>;

  /// xdot of the plant for the held commands: eq:ackermann_dynamic_state_equations at the
  /// clipped steering angle and speed, end stops, the gear's sign of speed, and the actuator lags.
  struct Derivative {
    const BicyclePlantParams<S>* p;
    S xi_cmd;
    S a_cmd;
    bool fwd;  ///< gear +1 (speed >= 0), else gear -1 (speed <= 0)
    X operator()(const X& x) const {
      const S xi_c = m::clamp(xi_cmd, -p->max_steer_rate_rad_s, p->max_steer_rate_rad_s);
      const S a_c = m::clamp(a_cmd, -p->max_accel_m_s2, p->max_accel_m_s2);
      const S xi = p->tau_steer_s > S(0) ? x[5] : xi_c;
      const S a = p->tau_accel_s > S(0) ? x[6] : a_c;
      model::BicycleStateVec<S> b = x.template head<5>();
      b[3] = fwd ? m::max(x[3], S(0)) : m::min(x[3], S(0));
      b[4] = m::clamp(x[4], -p->max_steer_rad, p->max_steer_rad);
      X d;
      d.template head<5>() = model::bicycle_derivative<S>(b, p->wheelbase_m, a, xi);
      // A stopped vehicle does not roll against its gear under braking.
      if (fwd && x[3] <= S(0) && a < S(0)) d[3] = S(0);
      if (!fwd && x[3] >= S(0) && a > S(0)) d[3] = S(0);
      // The steering stops at its end stops.
      if ((x[4] >= p->max_steer_rad && xi > S(0)) || (x[4] <= -p->max_steer_rad && xi < S(0))) d[4] = S(0);
      d[5] = p->tau_steer_s > S(0) ? (xi_c - x[5]) / p->tau_steer_s : S(0);
      d[6] = p->tau_accel_s > S(0) ? (a_c - x[6]) / p->tau_accel_s : S(0);
      return d;
    }
  };

  BicyclePlantParams<S> p_{};
  BicyclePlantState<S> s_{};
};

}  // namespace loop
}  // namespace ztrack
