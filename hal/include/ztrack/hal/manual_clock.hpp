// HAL: a monotonic clock that advances only when told to (tests and simulators drive
// time explicitly, opendbc/SITL style). No OS.
#pragma once

#include <cstdint>

#include "ztrack/hal/clock.hpp"

namespace ztrack {
namespace hal {

class ManualClock final : public MonotonicClock {
 public:
  /// Starts at start_us.
  explicit ManualClock(std::int64_t start_us = 0) : now_us_(start_us) {}
  /// The time last set.
  std::int64_t now_us() const override { return now_us_; }
  /// Sets the time; a value before the current time is ignored (the clock never decreases).
  void set_us(std::int64_t t_us) {
    if (t_us > now_us_) now_us_ = t_us;
  }
  /// Advances the time by dt_us (negative values are ignored).
  void advance_us(std::int64_t dt_us) {
    if (dt_us > 0) now_us_ += dt_us;
  }

 private:
  std::int64_t now_us_;
};

}  // namespace hal
}  // namespace ztrack
