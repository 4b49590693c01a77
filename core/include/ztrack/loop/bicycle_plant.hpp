// The simulated vehicle every closed loop drives (ztrack-sim, the CAN vehicle, the
// firmware's paper loop): the kinematic bicycle of eq:ackermann_dynamic_state_equations
// on the rear axle with steering-angle end stops, steering-rate and acceleration limits,
// optional actuator dynamics (docs/actuator-dynamics.md) and a gear. Steering: the servo's
// angle setpoint phi_c integrates the commanded rate (ActuatorCommand::steer_rate_rad_s,
// the rate interface of the bus) and the angle follows it through a dead time and a
// first-order lag, phi(s)/phi_c(s) = e^(-d s)/(tau s + 1), its rate |dphi/dt| limited to
// max_steer_rate, phi_c within +-(max_steer + tau max_steer_rate) (with tau = 0 the angle
// integrates the delayed, rate-limited command);
// acceleration: a(s)/a_cmd(s) = e^(-d s)/(tau s + 1) of the command clipped to max_accel.
// The dead times run on a fixed-capacity delay line of the commands (DelayCapacity
// entries, one per advance() whose command changed; 0: no dead time supported). Gear:
// in gear +1 (forward, the default) the speed stays >= 0 (a braking vehicle stops at v = 0),
// in gear -1 (reverse) it stays <= 0 (a = dv/dt signed: a > 0 brakes a reversing vehicle);
// the gear asked for by ActuatorCommand::gear is engaged only at standstill (v == 0), as a
// transmission interlock would; integrated by classical RK4 (model::rk4_step)
// in `substeps` equal steps of the held (ZOH) command. Freestanding and allocation-free,
// Scalar-templated: the host runs it in double, the firmware in double (soft-float) or float.
#pragma once

#include <cstddef>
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
  S max_steer_rate_rad_s{c<S>(2.0)};   ///< |dphi/dt| limit of the steering actuator
  S max_accel_m_s2{c<S>(4.0)};         ///< |a| limit of the drive/brake actuator
  S tau_steer_s{S(0)};                 ///< first-order lag of the steering angle behind its setpoint, 0 = none
  S tau_accel_s{S(0)};                 ///< first-order lag of the acceleration actuator, 0 = none
  S delay_steer_s{S(0)};               ///< dead time of the steering command, 0 = none
  S delay_accel_s{S(0)};               ///< dead time of the acceleration command, 0 = none
  int substeps{10};                    ///< RK4 steps per advance()
};

/// True plant state: rear axle, heading, speed (>= 0 in gear +1, <= 0 in gear -1), steering
/// angle, the actuators' actual outputs (after dead time and lag) and the engaged gear.
template <class S>
struct BicyclePlantState {
  S x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
  S steer_rate_rad_s{};  ///< actual steering rate (after the lag)
  S accel_m_s2{};        ///< actual acceleration (after the lag)
  std::int8_t gear{1};   ///< engaged gear: +1 forward, -1 reverse
};

/// Kinematic bicycle with limits, actuator dead time and lag, RK4 sub-steps. DelayCapacity:
/// entries of the command delay line (0: dead times refused by configure()).
template <class S, std::size_t DelayCapacity = 0>
class BicyclePlant {
 public:
  /// Stores the parameters; InvalidArgument (previous parameters kept) if any is out of
  /// range: non-positive wheelbase or limits, max_steer >= 1.57 rad, a lag or dead time
  /// outside [0, 1] s, substeps outside [1, 1000], or a non-finite value; CapacityExceeded
  /// (previous kept) for a dead time on a plant without a delay line (DelayCapacity < 2).
  Status configure(const BicyclePlantParams<S>& p) {
    const bool ok = p.wheelbase_m > S(0) && p.max_steer_rad > S(0) && p.max_steer_rad < c<S>(1.57) &&
                    p.max_steer_rate_rad_s > S(0) && p.max_accel_m_s2 > S(0) && p.tau_steer_s >= S(0) &&
                    p.tau_accel_s >= S(0) && p.tau_steer_s <= S(1) && p.tau_accel_s <= S(1) &&
                    p.delay_steer_s >= S(0) && p.delay_accel_s >= S(0) && p.delay_steer_s <= S(1) &&
                    p.delay_accel_s <= S(1) && p.substeps >= 1 && p.substeps <= 1000 &&
                    m::isfinite(p.wheelbase_m + p.max_steer_rad + p.max_steer_rate_rad_s + p.max_accel_m_s2 +
                                p.tau_steer_s + p.tau_accel_s + p.delay_steer_s + p.delay_accel_s);
    if (!ok) return Status::InvalidArgument;
    if ((p.delay_steer_s > S(0) || p.delay_accel_s > S(0)) && DelayCapacity < 2) return Status::CapacityExceeded;
    p_ = p;
    clear_delay_line();
    return Status::Ok;
  }

  /// Sets the state (steering angle clipped to its end stops, speed to >= 0 in gear +1 and to
  /// <= 0 in gear -1; any gear other than -1 is +1). The actuators start in steady state with
  /// their actual outputs: the steering setpoint at phi + tau_steer steer_rate, and the commands
  /// before the reset (seen through the dead times) were zero rate and zero acceleration.
  void reset(const BicyclePlantState<S>& s) {
    s_ = s;
    s_.steer_rad = m::clamp(s.steer_rad, -p_.max_steer_rad, p_.max_steer_rad);
    s_.gear = s.gear < 0 ? std::int8_t(-1) : std::int8_t(1);
    s_.v_m_s = s_.gear > 0 ? m::max(s.v_m_s, S(0)) : m::min(s.v_m_s, S(0));
    steer_set_rad_ = m::clamp(s_.steer_rad + p_.tau_steer_s * s.steer_rate_rad_s, -setpoint_limit(), setpoint_limit());
    clear_delay_line();
  }

  /// Integrates over dt_s with cmd held (ZOH) from the plant's time on: `substeps` RK4 steps of
  /// eq:ackermann_dynamic_state_equations plus the actuator states, each channel driven by
  /// the command sent delay_*_s earlier (sub-steps split where a delayed command changes); a
  /// non-finite command is treated as the safe one (zero steering rate, full braking toward
  /// standstill). cmd.gear is engaged first if the vehicle stands still (v == 0), else the
  /// engaged gear is kept. CapacityExceeded (nothing advanced) if the delay line is full,
  /// NotFinite if the state is no longer finite afterwards, else Ok. Cost: 4 substeps
  /// derivative evaluations (sin, cos, tan each), plus one per change of a delayed command.
  Status advance(const app::ActuatorCommand<S>& cmd, S dt_s) {
    if (s_.v_m_s == S(0)) s_.gear = cmd.gear < 0 ? std::int8_t(-1) : std::int8_t(1);
    const bool fwd = s_.gear > 0;
    const S xi_cmd = m::isfinite(cmd.steer_rate_rad_s) ? cmd.steer_rate_rad_s : S(0);
    const S brake = fwd ? -p_.max_accel_m_s2 : p_.max_accel_m_s2;
    const S a_cmd = m::isfinite(cmd.accel_m_s2) ? cmd.accel_m_s2 : brake;
    X x;
    x << s_.x_m, s_.y_m, s_.psi_rad, s_.v_m_s, s_.steer_rad, steer_set_rad_, s_.accel_m_s2;
    if (p_.tau_steer_s <= S(0)) x[5] = s_.steer_rate_rad_s;
    const S h = dt_s / static_cast<S>(p_.substeps);
    S xi_now = xi_cmd, a_now = a_cmd;
    if (delayed()) {
      if (!push_command(xi_cmd, a_cmd)) return Status::CapacityExceeded;
    }
    for (int i = 0; i < p_.substeps; ++i) {
      const S s0 = t_s_ + static_cast<S>(i) * h;
      const S s1 = i + 1 == p_.substeps ? t_s_ + dt_s : s0 + h;
      if (!delayed()) {
        x = sub_step(x, Derivative{&p_, xi_cmd, a_cmd, fwd}, h, fwd);
        continue;
      }
      // Split the sub-step where a delayed command changes.
      S a = s0;
      const S tol = c<S>(1e-6) * h;
      while (a < s1 - tol) {
        S b = s1;
        const S bs = next_switch(a + tol, p_.delay_steer_s);
        const S ba = next_switch(a + tol, p_.delay_accel_s);
        if (bs < b - tol) b = bs;
        if (ba < b - tol) b = ba;
        xi_now = command_at(a + tol, p_.delay_steer_s).xi;
        a_now = command_at(a + tol, p_.delay_accel_s).a;
        x = sub_step(x, Derivative{&p_, xi_now, a_now, fwd}, b - a, fwd);
        a = b;
      }
    }
    t_s_ += dt_s;
    if (delayed()) prune();
    s_.x_m = x[0];
    s_.y_m = x[1];
    s_.psi_rad = x[2];
    s_.v_m_s = x[3];
    s_.steer_rad = x[4];
    if (p_.tau_steer_s > S(0)) {
      steer_set_rad_ = x[5];
      s_.steer_rate_rad_s =
          m::clamp((x[5] - x[4]) / p_.tau_steer_s, -p_.max_steer_rate_rad_s, p_.max_steer_rate_rad_s);
    } else {
      steer_set_rad_ = x[4];
      s_.steer_rate_rad_s = m::clamp(xi_now, -p_.max_steer_rate_rad_s, p_.max_steer_rate_rad_s);
    }
    s_.accel_m_s2 = p_.tau_accel_s > S(0) ? x[6] : m::clamp(a_now, -p_.max_accel_m_s2, p_.max_accel_m_s2);
    const bool finite = m::isfinite(s_.x_m) && m::isfinite(s_.y_m) && m::isfinite(s_.psi_rad) &&
                        m::isfinite(s_.v_m_s) && m::isfinite(s_.steer_rad);
    return finite ? Status::Ok : Status::NotFinite;
  }

  /// The current state.
  const BicyclePlantState<S>& state() const { return s_; }
  /// The parameters in use.
  const BicyclePlantParams<S>& params() const { return p_; }
  /// The steering servo's angle setpoint phi_c (the steering angle itself when tau_steer = 0).
  S steer_setpoint_rad() const { return p_.tau_steer_s > S(0) ? steer_set_rad_ : s_.steer_rad; }
  /// Commands held in the delay line (at most DelayCapacity).
  std::size_t delay_line_size() const { return n_; }

 private:
  /// State [x, y, psi, v, phi, phi_c (steering setpoint; unused without lag), a_act].
  using X = VecN<S, 7>;

  /// One command of the delay line: sent at t_s (plant time), held until the next one.
  struct Sent {
    S t_s{};
    S xi{};
    S a{};
  };

  /// xdot of the plant for the held (delayed) commands: eq:ackermann_dynamic_state_equations
  /// at the clipped steering angle and speed, end stops, the gear's sign of speed, the
  /// steering servo (phi' = clip((phi_c - phi) / tau), phi_c' = xi) and the acceleration lag.
  struct Derivative {
    const BicyclePlantParams<S>* p;
    S xi_cmd;
    S a_cmd;
    bool fwd;  ///< gear +1 (speed >= 0), else gear -1 (speed <= 0)
    X operator()(const X& x) const {
      const S rate = p->max_steer_rate_rad_s;
      const bool servo = p->tau_steer_s > S(0);
      const S xi = servo ? m::clamp((x[5] - x[4]) / p->tau_steer_s, -rate, rate) : m::clamp(xi_cmd, -rate, rate);
      const S a_c = m::clamp(a_cmd, -p->max_accel_m_s2, p->max_accel_m_s2);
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
      d[5] = S(0);
      if (servo) {
        // The setpoint integrates the commanded rate, within +-(max_steer + tau max_rate): the
        // range in which the servo can still drive the angle to its end stop at the full rate.
        const S lim = p->max_steer_rad + p->tau_steer_s * rate;
        const bool stop = (x[5] >= lim && xi_cmd > S(0)) || (x[5] <= -lim && xi_cmd < S(0));
        d[5] = stop ? S(0) : xi_cmd;
      }
      d[6] = p->tau_accel_s > S(0) ? (a_c - x[6]) / p->tau_accel_s : S(0);
      return d;
    }
  };

  /// One RK4 step of f over h with the speed's gear sign and the end stops enforced.
  X sub_step(const X& x0, const Derivative& f, S h, bool fwd) const {
    X x = model::rk4_step<S, 7>(f, x0, h);
    x[3] = fwd ? m::max(x[3], S(0)) : m::min(x[3], S(0));
    x[4] = m::clamp(x[4], -p_.max_steer_rad, p_.max_steer_rad);
    if (p_.tau_steer_s > S(0)) x[5] = m::clamp(x[5], -setpoint_limit(), setpoint_limit());
    return x;
  }

  /// Range of the steering setpoint: +-(max_steer + tau_steer max_steer_rate).
  S setpoint_limit() const { return p_.max_steer_rad + p_.tau_steer_s * p_.max_steer_rate_rad_s; }

  /// True if a channel has a dead time (the delay line is in use).
  bool delayed() const { return p_.delay_steer_s > S(0) || p_.delay_accel_s > S(0); }

  /// Empties the delay line and restarts the plant's clock (commands before: zero).
  void clear_delay_line() {
    head_ = 0;
    n_ = 0;
    t_s_ = S(0);
  }

  /// The i-th oldest command of the delay line.
  const Sent& at(std::size_t i) const { return line_[(head_ + i) % Cap]; }

  /// Appends the command sent now unless it equals the newest; false if the line is full.
  bool push_command(S xi, S a) {
    if (n_ > 0) {
      const Sent& last = at(n_ - 1);
      if (last.xi == xi && last.a == a) return true;
    }
    if (n_ >= DelayCapacity) return false;
    line_[(head_ + n_) % Cap] = Sent{t_s_, xi, a};
    ++n_;
    return true;
  }

  /// The command in effect at plant time s through dead time d (zero before the first).
  Sent command_at(S s, S d) const {
    const S q = s - d;
    for (std::size_t i = n_; i > 0; --i) {
      if (at(i - 1).t_s <= q) return at(i - 1);
    }
    return Sent{};
  }

  /// The first time after s at which the command seen through dead time d changes (or a large value).
  S next_switch(S s, S d) const {
    const S q = s - d;
    S next = c<S>(1e30);
    for (std::size_t i = n_; i > 0; --i) {
      if (at(i - 1).t_s <= q) break;
      next = at(i - 1).t_s + d;
    }
    return next;
  }

  /// Drops the commands no channel can see any more (superseded before now - max delay).
  void prune() {
    const S q = t_s_ - m::max(p_.delay_steer_s, p_.delay_accel_s);
    while (n_ >= 2 && at(1).t_s <= q) {
      head_ = (head_ + 1) % Cap;
      --n_;
    }
  }

  static constexpr std::size_t Cap = DelayCapacity > 0 ? DelayCapacity : 1;

  BicyclePlantParams<S> p_{};
  BicyclePlantState<S> s_{};
  S steer_set_rad_{};  ///< steering servo setpoint phi_c
  S t_s_{};            ///< plant time since reset (the delay line's clock)
  Sent line_[Cap]{};
  std::size_t head_{0};
  std::size_t n_{0};
};

}  // namespace loop
}  // namespace ztrack
