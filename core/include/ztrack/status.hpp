// Errors are values: every fallible core function returns a Status (or a
// Result<T> carrying one). No exceptions anywhere in the core.
#pragma once

#include <cstdint>

namespace ztrack {

/// Outcome of a core operation; Ok is zero, every other value names the reason.
enum class Status : std::uint8_t {
  Ok = 0,
  InvalidArgument,        ///< a parameter is out of range, not finite, or inconsistent
  NotFinite,              ///< an input or an intermediate value is NaN or infinite
  ReferenceSpeedTooLow,   ///< v_r <= threshold: psi_r and the flat states are undefined (NOTES 7)
  SpeedTooLowForSteering, ///< |v| below the bicycle-mapping threshold (eq:bicycle-angular-accel)
  OutsideProvenRegion,    ///< |psi_eps_r - psi| >= pi/2 (thm:eps-path-tracking)
  CapacityExceeded,       ///< a fixed-capacity container is full
  Infeasible,             ///< no path/solution exists under the given limits
  OutOfRange,             ///< a time/index outside the defined domain
  NotReady,               ///< used before initialisation
  StaleInput,             ///< input older than its timeout
  CorruptInput,           ///< wrong length, CRC or counter
};

/// Short, stable, human-readable name of a Status (for logs and CLIs).
constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::InvalidArgument: return "invalid_argument";
    case Status::NotFinite: return "not_finite";
    case Status::ReferenceSpeedTooLow: return "reference_speed_too_low";
    case Status::SpeedTooLowForSteering: return "speed_too_low_for_steering";
    case Status::OutsideProvenRegion: return "outside_proven_region";
    case Status::CapacityExceeded: return "capacity_exceeded";
    case Status::Infeasible: return "infeasible";
    case Status::OutOfRange: return "out_of_range";
    case Status::NotReady: return "not_ready";
    case Status::StaleInput: return "stale_input";
    case Status::CorruptInput: return "corrupt_input";
  }
  return "unknown";
}

/// A value together with the Status of computing it; value is meaningful only if ok().
template <class T>
struct Result {
  T value{};
  Status status{Status::Ok};
  constexpr bool ok() const { return status == Status::Ok; }
};

}  // namespace ztrack
