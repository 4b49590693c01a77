// HAL monotonic clock on Linux CLOCK_MONOTONIC.
#pragma once

#include <cstdint>

#include "ztrack/hal/clock.hpp"

namespace ztrack {
namespace platform {

/// CLOCK_MONOTONIC in integer microseconds.
std::int64_t monotonic_now_us();

class LinuxClock final : public hal::MonotonicClock {
 public:
  /// Microseconds of CLOCK_MONOTONIC (arbitrary origin, never decreases).
  std::int64_t now_us() const override { return monotonic_now_us(); }
};

}  // namespace platform
}  // namespace ztrack
