// Pins the conversion of SocketCAN's kernel receive stamps (CLOCK_REALTIME) to the HAL
// clock (CLOCK_MONOTONIC): platform::kernel_rx_to_monotonic_us. Host only, no CAN needed.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/platform/linux/socket_can_bus.hpp"

using ztrack::platform::kernel_rx_to_monotonic_us;

namespace {
// a wall clock 1.7e9 s after the epoch, a monotonic clock 1234.5 s after boot
constexpr std::int64_t kRealNowNs = 1700000000LL * 1000000000LL + 250000000LL;
constexpr std::int64_t kMonoNowNs = 1234LL * 1000000000LL + 500000000LL;
}  // namespace

TEST_GROUP(KernelRxTime){};

TEST(KernelRxTime, ShiftsByTheOffsetBetweenTheClocks) {
  // received 3.5 ms before the clocks were read
  const std::int64_t rx_real_ns = kRealNowNs - 3500000;
  CHECK_EQUAL((kMonoNowNs - 3500000) / 1000, kernel_rx_to_monotonic_us(rx_real_ns, kRealNowNs, kMonoNowNs, 0));
  // sub-microsecond parts are truncated, as the HAL clock truncates CLOCK_MONOTONIC
  CHECK_EQUAL((kMonoNowNs - 3500000) / 1000,
              kernel_rx_to_monotonic_us(rx_real_ns + 999, kRealNowNs, kMonoNowNs, 0));
}

TEST(KernelRxTime, NeverInTheFuture) {
  // wall clock stepped back by 2 s between reception and poll: the stamp would lie 2 s ahead
  const std::int64_t rx_real_ns = kRealNowNs + 2000000000LL;
  CHECK_EQUAL(kMonoNowNs / 1000, kernel_rx_to_monotonic_us(rx_real_ns, kRealNowNs, kMonoNowNs, 0));
}

TEST(KernelRxTime, NeverBeforeThePreviousStamp) {
  // wall clock stepped forward: a frame would appear older than the one handed out before it
  const std::int64_t floor_us = kMonoNowNs / 1000 - 100;
  const std::int64_t rx_real_ns = kRealNowNs - 5000000;  // 5 ms ago on the (stepped) wall clock
  CHECK_EQUAL(floor_us, kernel_rx_to_monotonic_us(rx_real_ns, kRealNowNs, kMonoNowNs, floor_us));
  // and a floor beyond now wins over now (stamps never decrease)
  CHECK_EQUAL(kMonoNowNs / 1000 + 7, kernel_rx_to_monotonic_us(kRealNowNs, kRealNowNs, kMonoNowNs,
                                                              kMonoNowNs / 1000 + 7));
}
