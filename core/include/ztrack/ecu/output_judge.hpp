// Whether a controller output may command the vehicle: finite command, a usable status
// (Ok, SpeedTooLowForSteering, or OutsideProvenRegion for at most N steps in a row) and a
// finite tracking error within the limit. Anything else names the reason to stop.
#pragma once

#include <cstdint>

#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

/// The tracking judgement of EcuApp (docs/protocol.md, "Tracker errors").
template <class S>
class OutputJudge {
 public:
  /// Error level above which the output is a tracker error, and the OutsideProvenRegion steps tolerated.
  void configure(S tracking_error_limit_m, std::uint16_t max_outside_region_steps) {
    limit_m_ = tracking_error_limit_m;
    max_outside_ = max_outside_region_steps;
    outside_steps_ = 0;
  }
  /// Restarts the OutsideProvenRegion count (at engagement).
  void reset() { outside_steps_ = 0; }
  /// Reason to stop tracking because of this output (None: usable).
  Reason judge(Status st, S steer_rad, S rate_rad_s, S accel_m_s2, S error_m) {
    if (!(m::isfinite(steer_rad) && m::isfinite(rate_rad_s) && m::isfinite(accel_m_s2))) return Reason::CommandNotFinite;
    if (st == Status::OutsideProvenRegion) {
      if (++outside_steps_ > max_outside_) return Reason::TrackerError;
    } else {
      outside_steps_ = 0;
      if (st != Status::Ok && st != Status::SpeedTooLowForSteering) return Reason::TrackerError;
    }
    if (!m::isfinite(error_m) || error_m > limit_m_) return Reason::TrackerError;
    return Reason::None;
  }

 private:
  S limit_m_{c<S>(2.0)};
  std::uint16_t max_outside_{100};
  std::uint16_t outside_steps_{0};
};

}  // namespace ecu
}  // namespace ztrack
