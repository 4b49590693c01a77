#include "ztrack/platform/linux/linux_clock.hpp"

#include <time.h>

namespace ztrack {
namespace platform {

std::int64_t monotonic_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + static_cast<std::int64_t>(ts.tv_nsec) / 1000;
}

}  // namespace platform
}  // namespace ztrack
