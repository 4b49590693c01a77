// HAL: the only time source of the core - a monotonic clock in integer microseconds.
#pragma once

#include <cstdint>

namespace ztrack {
namespace hal {

class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  /// Microseconds since an arbitrary fixed origin; never decreases.
  virtual std::int64_t now_us() const = 0;
};

}  // namespace hal
}  // namespace ztrack
