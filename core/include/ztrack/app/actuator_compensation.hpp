// Compensation of the actuators' dead time and lag (docs/actuator-dynamics.md): the parts
// app::TrackingController uses when its ControllerParams carry an actuator model.
//
// The vehicle's channels (loop/bicycle_plant.hpp): the steering servo's setpoint phi_c
// integrates the commanded rate xi_c sent d_s earlier and the angle follows it,
// dphi/dt = (phi_c - phi) / tau_s (rate-limited); the acceleration follows the command sent
// d_a earlier, da/dt = (a_c - a) / tau_a. The compensator
//   1. keeps the commands it sent (CommandHistory, fixed capacity, allocation-free) and
//      estimates the unmeasured actuator outputs, the actual steering rate xi and the
//      acceleration a, at the step time by running the channel lags over them
//      (update_estimate: xi' = (xi_c(t - d_s) - xi) / tau_s, the servo's equation
//      differentiated; open loop on the commands, so a wrong tau only shapes transients);
//   2. predicts the measured state over each channel's dead time with the commands already
//      sent (predict: RK4 of the bicycle extended by the actuator states, split where a
//      delayed command changes): the Smith-predictor idea with the plant's own model. The
//      channel with the shorter dead time d1 is computed k = floor((d2 - d1) / T) periods
//      before it is sent (queued in its history with its send time), so that both design
//      points, t + d1 + k T and t + d2, lie within one period and every command acting
//      before them is known: the prediction is exact for an exact model;
//   3. inverts the lag (invert_lag): given the lag-free law's held input for the interval
//      at the end of the dead time (its mean over the interval, m_k) and the actuator's
//      predicted output y0 at its start, the held command c that brings the output to
//      m_k + (1 - rho)(m_k - m_{k-1}) at the interval's end (deadbeat on the sampled lag;
//      rho makes the interval mean exact on a ramp, and c = m_k when tau = 0).
// Everything in Scalar S through m::, no heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "ztrack/app/control_types.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace app {

/// Commands kept by the product controller's compensator: 128 periods (1.28 s at 100 Hz).
constexpr std::size_t kActuatorHistoryCapacity = 128;

/// InvalidArgument unless every field of the model is finite and in [0, 1] s.
template <class S>
Status validate_actuator_model(const ActuatorModel<S>& a) {
  const S f[] = {a.delay_steer_s, a.tau_steer_s, a.delay_accel_s, a.tau_accel_s};
  for (S v : f) {
    if (!m::isfinite(v) || v < S(0) || v > S(1)) return Status::InvalidArgument;
  }
  return Status::Ok;
}

/// The two command channels of the vehicle.
enum class ActuatorChannel : std::uint8_t { Steer, Accel };

/// Bicycle state extended by the actuator states: [x, y, psi, v, phi, xi (actual steering rate), a].
template <class S>
using ActuatedStateVec = VecN<S, 7>;

namespace detail {
template <class S, class = void>
struct HasExp : std::false_type {};
template <class S>
struct HasExp<S, decltype(void(ScalarTraits<S>::exp(std::declval<S>())))> : std::true_type {};
}  // namespace detail

/// e^(-x) for x >= 0: m::exp where the scalar has it, else (types without exp, the fixed
/// point) halving x below 1/2, a 12-term Taylor series and squaring back. Cost: one exp, or
/// about 12 + 2 log2(x) multiplications.
template <class S>
S decay(S x) {
  if constexpr (detail::HasExp<S>::value) {
    return m::exp(-x);
  } else {
    int halvings = 0;
    while (x > c<S>(0.5) && halvings < 64) {
      x = x * c<S>(0.5);
      ++halvings;
    }
    S term = S(1), sum = S(1), k = S(0);
    for (int i = 1; i <= 12; ++i) {
      k = k + S(1);  // i in S without a conversion (no floating point on the fixed-point path)
      term = term * (-x) / k;
      sum = sum + term;
    }
    for (int i = 0; i < halvings; ++i) sum = sum * sum;
    return sum;
  }
}

/// Constants of the sampled first-order lag of one channel over a hold of T:
/// e = exp(-T/tau), beta = (tau/T)(1 - e) (mean of the step response's complement),
/// rho = (1 - beta)/(1 - e); tau = 0 gives e = beta = 0, rho = 1.
template <class S>
struct SampledLag {
  S e{S(0)};
  S rho{S(1)};
};

/// The sampled-lag constants of time constant tau_s over the period T (one exp).
template <class S>
SampledLag<S> sampled_lag(S tau_s, S period_s) {
  SampledLag<S> l;
  if (!(tau_s > S(0))) return l;
  l.e = decay<S>(period_s / tau_s);
  const S beta = tau_s / period_s * (S(1) - l.e);
  l.rho = (S(1) - beta) / (S(1) - l.e);
  return l;
}

/// Lag inversion of one channel (header, step 3): the command to hold over [tau, tau + T]
/// so that the output, y0 at tau, ends at m_k + (1 - rho)(m_k - m_{k-1}); m_k is the
/// lag-free law's held input for that interval, m_prev its value one period earlier.
template <class S>
S invert_lag(const SampledLag<S>& l, S m_k, S m_prev, S y0) {
  const S target = m_k + (S(1) - l.rho) * (m_k - m_prev);
  return (target - l.e * y0) / (S(1) - l.e);
}

/// The commands of one channel, oldest first, with their send times (controller time, s,
/// non-decreasing; a queued command carries a future send time); a ring of N entries:
/// push() drops the oldest when full (ActuatorCompensator::configure() makes N cover the
/// longest dead time, so a dropped command is never needed again).
template <class S, std::size_t N>
class CommandHistory {
  static_assert(N >= 4, "the history needs a few entries");

 public:
  struct Sent {
    S t_s{};
    S value{};
  };
  /// Empties the history (commands before the first: zero).
  void clear() {
    head_ = 0;
    n_ = 0;
  }
  /// Appends the command sent at t_s; the oldest is dropped when full.
  void push(S t_s, S value) {
    if (n_ == N) {
      head_ = (head_ + 1) % N;
      --n_;
    }
    e_[(head_ + n_) % N] = Sent{t_s, value};
    ++n_;
  }
  /// Number of commands held.
  std::size_t size() const { return n_; }
  /// The i-th oldest command (i < size()).
  const Sent& at(std::size_t i) const { return e_[(head_ + i) % N]; }
  /// The command last sent at or before t_s (0 if none). Cost: O(entries after t_s).
  S sent_at(S t_s) const {
    for (std::size_t i = n_; i > 0; --i) {
      if (at(i - 1).t_s <= t_s) return at(i - 1).value;
    }
    return S(0);
  }
  /// Send time of the first command after t_s, or `none` if there is none.
  S next_after(S t_s, S none) const {
    S next = none;
    for (std::size_t i = n_; i > 0; --i) {
      if (at(i - 1).t_s <= t_s) break;
      next = at(i - 1).t_s;
    }
    return next;
  }

 private:
  Sent e_[N]{};
  std::size_t head_{0};
  std::size_t n_{0};
};

/// The actuator model with its command history and state estimates (header, steps 1 to 3).
template <class S, std::size_t N = kActuatorHistoryCapacity>
class ActuatorCompensator {
 public:
  /// Stores the model, limits and period; InvalidArgument for a bad model or a period that is
  /// not finite and > 0 (+inf made the queue loop endless), CapacityExceeded if the longest dead
  /// time spans more than N - 3 periods.
  Status configure(const ActuatorModel<S>& a, const VehicleLimits<S>& v, S period_s) {
    if (validate_actuator_model<S>(a) != Status::Ok || !m::isfinite(period_s) || !(period_s > S(0))) {
      return Status::InvalidArgument;
    }
    const S d = m::max(a.delay_steer_s, a.delay_accel_s);
    S cap = S(0);  // N in S, counted (no floating point on the fixed-point path)
    for (std::size_t i = 0; i < N; ++i) cap = cap + S(1);
    if (d / period_s + S(3) > cap) return Status::CapacityExceeded;
    a_ = a;
    v_ = v;
    T_ = period_s;
    lag_steer_ = sampled_lag<S>(a.tau_steer_s, period_s);
    lag_accel_ = sampled_lag<S>(a.tau_accel_s, period_s);
    first_ = a.delay_accel_s <= a.delay_steer_s ? ActuatorChannel::Accel : ActuatorChannel::Steer;
    // k = floor(|d_s - d_a| / T) whole periods, counted (no conversion of S to an integer).
    const S gap = m::abs(a.delay_steer_s - a.delay_accel_s) + c<S>(1e-6) * period_s;
    queue_s_ = S(0);
    while (queue_s_ + period_s <= gap) queue_s_ = queue_s_ + period_s;
    reset();
    return Status::Ok;
  }

  /// Forgets the commands and the estimates (start of a run).
  void reset() {
    hist_[0].clear();
    hist_[1].clear();
    started_ = false;
    m_prev_steer_ = m_prev_accel_ = S(0);
    have_prev_ = false;
  }

  /// The model in use.
  const ActuatorModel<S>& model() const { return a_; }

  /// Step 1: advances the estimates of the actual steering rate and acceleration to t_s
  /// over the delayed commands (exact for the held pieces); on the first call they start at
  /// rest (0, 0). Cost: two exp per piece.
  void update_estimate(S t_s) {
    if (!started_) {
      started_ = true;
      t_est_s_ = t_s;
      xi_ = S(0);
      accel_ = S(0);
      return;
    }
    S s = t_est_s_;
    while (s < t_s - tol()) {
      S b = m::min(t_s, next_switch(s));
      const S xi = command(ActuatorChannel::Steer, s);
      const S ac = m::clamp(command(ActuatorChannel::Accel, s), -v_.max_accel_m_s2, v_.max_accel_m_s2);
      const S h = b - s;
      xi_ = a_.tau_steer_s > S(0) ? xi + (xi_ - xi) * decay<S>(h / a_.tau_steer_s) : xi;
      accel_ = a_.tau_accel_s > S(0) ? ac + (accel_ - ac) * decay<S>(h / a_.tau_accel_s) : ac;
      s = b;
    }
    t_est_s_ = t_s;
  }

  /// The estimated actual steering rate and acceleration at the last update_estimate().
  S steer_rate_rad_s() const { return xi_; }
  S accel_m_s2() const { return accel_; }

  /// The extended state at the last update: measured bicycle, estimated actuators.
  ActuatedStateVec<S> state_now(S x_m, S y_m, S psi_rad, S v_m_s, S phi_rad) const {
    ActuatedStateVec<S> z;
    z << x_m, y_m, psi_rad, v_m_s, phi_rad, xi_, accel_;
    return z;
  }

  /// The channel computed first (the shorter dead time; accel if equal) and the other one.
  ActuatorChannel first_channel() const { return first_; }
  ActuatorChannel second_channel() const {
    return first_ == ActuatorChannel::Accel ? ActuatorChannel::Steer : ActuatorChannel::Accel;
  }
  /// Design point of a channel for the step at t_s: t_s + its dead time, plus the queue's
  /// k T for the first channel (header, step 2).
  S design_time_s(ActuatorChannel ch, S t_s) const {
    const S q = ch == first_ ? queue_s_ : S(0);
    return t_s + delay_s(ch) + q;
  }
  /// Send time of a command of channel ch computed in the step at t_s (queued k periods for the first channel).
  S send_time_s(ActuatorChannel ch, S t_s) const {
    return ch == first_ ? t_s + queue_s_ : t_s;
  }

  /// Step 2: the extended state z at t0_s advanced to t1_s under the delayed commands of the
  /// histories: RK4 pieces of at most one period, split where a delayed command changes.
  /// Cost: ceil((t1 - t0) / T) + (changes) RK4 steps of the 7-state model (sin, cos, tan each).
  ActuatedStateVec<S> predict(ActuatedStateVec<S> z, S t0_s, S t1_s) const {
    S s = t0_s;
    while (s < t1_s - tol()) {
      S b = m::min(t1_s, m::min(s + T_, next_switch(s)));
      const Derivative f{&a_, &v_, command(ActuatorChannel::Steer, s), command(ActuatorChannel::Accel, s)};
      z = model::rk4_step<S, 7>(f, z, b - s);
      z[4] = m::clamp(z[4], -v_.max_steer_rad, v_.max_steer_rad);
      if (!(a_.tau_steer_s > S(0))) z[5] = command(ActuatorChannel::Steer, s);
      if (!(a_.tau_accel_s > S(0))) {
        z[6] = m::clamp(command(ActuatorChannel::Accel, s), -v_.max_accel_m_s2, v_.max_accel_m_s2);
      }
      s = b;
    }
    return z;
  }

  /// The actual output of a channel in the extended state: the steering rate, the acceleration.
  S output(ActuatorChannel ch, const ActuatedStateVec<S>& z) const { return ch == ActuatorChannel::Accel ? z[6] : z[5]; }

  /// Step 3 for one channel: the command to send now so that, a dead time later, the output
  /// follows the lag-free law's held input m_k (invert_lag with this channel's lag and the
  /// previous step's m_k of the channel), clipped to what the channel can use: the
  /// acceleration to +-max_accel, the setpoint rate to +-max_rate (1 + e)/(1 - e) (the
  /// largest inversion of in-limit targets). Remembers m_k for the next step; the caller
  /// records the command (record()).
  S command_for(ActuatorChannel ch, S m_k, const ActuatedStateVec<S>& z_at_design) {
    const bool steer = ch == ActuatorChannel::Steer;
    S& prev = steer ? m_prev_steer_ : m_prev_accel_;
    const S m_prev = have_prev_ ? prev : m_k;
    prev = m_k;
    const SampledLag<S>& l = steer ? lag_steer_ : lag_accel_;
    const S c = (steer && !(a_.tau_steer_s > S(0))) ? m_k : invert_lag<S>(l, m_k, m_prev, output(ch, z_at_design));
    if (!steer) return m::clamp(c, -v_.max_accel_m_s2, v_.max_accel_m_s2);
    const S lim = v_.max_steer_rate_rad_s * (S(1) + l.e) / (S(1) - l.e);
    return m::clamp(c, -lim, lim);
  }

  /// Records the command of channel ch computed in the step at t_s, at its send time
  /// (send_time_s); after the second channel's, the step is complete.
  void record(ActuatorChannel ch, S t_s, S value) {
    hist_[index(ch)].push(send_time_s(ch, t_s), value);
    if (ch != first_) have_prev_ = true;
  }

  /// The command of channel ch to send at t_s (computed k periods earlier for the first
  /// channel; 0 before any).
  S to_send(ActuatorChannel ch, S t_s) const { return hist_[index(ch)].sent_at(t_s + tol()); }

  /// Dead time of a channel.
  S delay_s(ActuatorChannel ch) const { return ch == ActuatorChannel::Steer ? a_.delay_steer_s : a_.delay_accel_s; }

  /// Commands held for channel ch (at most N).
  std::size_t history_size(ActuatorChannel ch) const { return hist_[index(ch)].size(); }

 private:
  /// xdot of the extended model for held (delayed) commands: eq:ackermann_dynamic_state_equations
  /// with the lags of loop::BicyclePlant (its steering servo as the lag of the rate: equal
  /// while the rate stays within its limit).
  struct Derivative {
    const ActuatorModel<S>* a;
    const VehicleLimits<S>* v;
    S xi_c;
    S a_c;
    ActuatedStateVec<S> operator()(const ActuatedStateVec<S>& z) const {
      const S rate = v->max_steer_rate_rad_s;
      const bool lag = a->tau_steer_s > S(0);
      const S xi = m::clamp(lag ? z[5] : xi_c, -rate, rate);
      const S ac = m::clamp(a_c, -v->max_accel_m_s2, v->max_accel_m_s2);
      const S acc = a->tau_accel_s > S(0) ? z[6] : ac;
      S sp, cp;
      m::sincos(z[2], sp, cp);
      ActuatedStateVec<S> d;
      d[0] = z[3] * cp;
      d[1] = z[3] * sp;
      d[2] = z[3] * m::tan(m::clamp(z[4], -v->max_steer_rad, v->max_steer_rad)) / v->wheelbase_m;
      d[3] = acc;
      d[4] = xi;
      d[5] = lag ? (xi_c - z[5]) / a->tau_steer_s : S(0);
      d[6] = a->tau_accel_s > S(0) ? (ac - z[6]) / a->tau_accel_s : S(0);
      return d;
    }
  };

  /// Time tolerance of the piece boundaries.
  S tol() const { return c<S>(1e-3) * T_; }

  static std::size_t index(ActuatorChannel ch) { return ch == ActuatorChannel::Steer ? 0 : 1; }

  /// The command of channel ch acting at time s (sent a dead time earlier).
  S command(ActuatorChannel ch, S s) const { return hist_[index(ch)].sent_at(s + tol() - delay_s(ch)); }

  /// The first time after s at which a delayed command of either channel changes (1e6 s if none).
  S next_switch(S s) const {
    const S none = c<S>(1e6);  // "never": 11 days, within every scalar's range
    S next = none;
    for (ActuatorChannel ch : {ActuatorChannel::Steer, ActuatorChannel::Accel}) {
      const S d = delay_s(ch);
      const S t = hist_[index(ch)].next_after(s + tol() - d, none);
      if (t < none) next = m::min(next, t + d);
    }
    return next;
  }

  ActuatorModel<S> a_{};
  VehicleLimits<S> v_{};
  S T_{c<S>(0.01)};
  SampledLag<S> lag_steer_{}, lag_accel_{};
  CommandHistory<S, N> hist_[2]{};  ///< [steer rate, acceleration]
  ActuatorChannel first_{ActuatorChannel::Accel};
  S queue_s_{};  ///< k T: how long the first channel's commands are queued
  bool started_{false};
  bool have_prev_{false};
  S t_est_s_{};
  S xi_{};
  S accel_{};
  S m_prev_steer_{}, m_prev_accel_{};
};

}  // namespace app
}  // namespace ztrack
