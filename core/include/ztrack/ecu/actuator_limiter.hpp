// Last line before the CAN frames: saturation and rate limits on the actuator
// command. Whatever the controller produced (including NaN), the output is finite
// and inside the configured limits (docs/protocol.md, "Command limits").
#pragma once

#include <cstdint>

#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

/// Actuator limits applied by the ECU (must lie inside the DBC signal ranges).
template <class S>
struct ActuatorLimits {
  S max_steer_rad{c<S>(0.6)};          ///< |steering angle| limit
  S max_steer_rate_rad_s{c<S>(1.0)};   ///< |steering rate| limit, also the angle slew limit
  S max_accel_m_s2{c<S>(2.0)};         ///< largest acceleration request (> 0)
  S min_accel_m_s2{c<S>(-6.0)};        ///< strongest braking request (< 0)
  S max_jerk_m_s3{c<S>(10.0)};         ///< |d accel / dt| limit (> 0)
};

/// True if the limits are finite, ordered and inside the DBC ranges of STEERING_CMD / ACCEL_CMD.
template <class S>
bool validate(const ActuatorLimits<S>& l) {
  const bool finite = m::isfinite(l.max_steer_rad) && m::isfinite(l.max_steer_rate_rad_s) &&
                      m::isfinite(l.max_accel_m_s2) && m::isfinite(l.min_accel_m_s2) && m::isfinite(l.max_jerk_m_s3);
  return finite && l.max_steer_rad > S(0) && l.max_steer_rad <= S(1) && l.max_steer_rate_rad_s > S(0) &&
         l.max_steer_rate_rad_s <= S(2) && l.max_accel_m_s2 > S(0) && l.max_accel_m_s2 <= S(5) &&
         l.min_accel_m_s2 < S(0) && l.min_accel_m_s2 >= S(-10) && l.max_jerk_m_s3 > S(0);
}

/// A limited actuator command.
template <class S>
struct LimitedCommand {
  S steer_rad{};
  S steer_rate_rad_s{};
  S accel_m_s2{};
  std::int8_t gear{1};     ///< GEAR_REQ: +1 forward, -1 reverse (set by EcuApp's output stage)
  bool limited{false};     ///< some limit was active
  bool not_finite{false};  ///< an input was NaN/inf and was replaced by the held value
};

/// Saturation and slew limits with memory of the last output.
template <class S>
class ActuatorLimiter {
 public:
  /// Sets the limits (assumed validated) and the held output.
  void configure(const ActuatorLimits<S>& l) { lim_ = l; }

  /// Sets the held output (e.g. measured steering angle, zero accel) without limiting.
  void reset(S steer_rad, S accel_m_s2) {
    last_steer_rad_ = m::isfinite(steer_rad) ? m::clamp(steer_rad, -lim_.max_steer_rad, lim_.max_steer_rad) : S(0);
    last_accel_m_s2_ = m::isfinite(accel_m_s2) ? m::clamp(accel_m_s2, lim_.min_accel_m_s2, lim_.max_accel_m_s2) : S(0);
  }

  /// Limits (steer, steer rate, accel) over one period dt_s: |angle| and |rate| saturated, angle
  /// slewed by at most max_steer_rate dt, accel in [min, max] and slewed by at most max_jerk dt.
  LimitedCommand<S> apply(S steer_rad, S steer_rate_rad_s, S accel_m_s2, S dt_s) {
    LimitedCommand<S> o;
    if (!m::isfinite(steer_rad)) { steer_rad = last_steer_rad_; o.not_finite = true; }
    if (!m::isfinite(steer_rate_rad_s)) { steer_rate_rad_s = S(0); o.not_finite = true; }
    if (!m::isfinite(accel_m_s2)) { accel_m_s2 = last_accel_m_s2_; o.not_finite = true; }
    const S dt = (m::isfinite(dt_s) && dt_s > S(0)) ? dt_s : S(0);
    S d = m::clamp(steer_rad, -lim_.max_steer_rad, lim_.max_steer_rad);
    const S dmax = lim_.max_steer_rate_rad_s * dt;
    d = m::clamp(d, last_steer_rad_ - dmax, last_steer_rad_ + dmax);
    d = m::clamp(d, -lim_.max_steer_rad, lim_.max_steer_rad);
    const S r = m::clamp(steer_rate_rad_s, -lim_.max_steer_rate_rad_s, lim_.max_steer_rate_rad_s);
    S a = m::clamp(accel_m_s2, lim_.min_accel_m_s2, lim_.max_accel_m_s2);
    const S amax = lim_.max_jerk_m_s3 * dt;
    a = m::clamp(a, last_accel_m_s2_ - amax, last_accel_m_s2_ + amax);
    a = m::clamp(a, lim_.min_accel_m_s2, lim_.max_accel_m_s2);
    o.limited = !(d == steer_rad) || !(r == steer_rate_rad_s) || !(a == accel_m_s2);
    o.steer_rad = d;
    o.steer_rate_rad_s = r;
    o.accel_m_s2 = a;
    last_steer_rad_ = d;
    last_accel_m_s2_ = a;
    return o;
  }

  /// Steering angle last output (held in SAFE_STOP).
  S last_steer_rad() const { return last_steer_rad_; }
  /// Acceleration last output.
  S last_accel_m_s2() const { return last_accel_m_s2_; }
  /// The limits in use.
  const ActuatorLimits<S>& limits() const { return lim_; }

 private:
  ActuatorLimits<S> lim_{};
  S last_steer_rad_{};
  S last_accel_m_s2_{};
};

}  // namespace ecu
}  // namespace ztrack
