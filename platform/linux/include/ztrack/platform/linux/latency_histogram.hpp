// Bounded-memory histogram of non-negative durations in 1 us bins, for loop jitter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ztrack {
namespace platform {

class LatencyHistogram {
 public:
  /// Bins of 1 us from 0 to range_us - 1; larger values land in an overflow bin
  /// (they still count for max_us() exactly and make percentiles report >= range_us).
  explicit LatencyHistogram(std::int64_t range_us = 20000);

  /// Records one sample; negative samples are recorded as their absolute value.
  void add(std::int64_t value_us);
  void clear();

  std::uint64_t count() const { return count_; }
  /// Smallest v with at least fraction p (0..1) of the samples <= v; 0 if empty.
  std::int64_t percentile_us(double p) const;
  std::int64_t max_us() const { return max_us_; }
  double mean_us() const;

 private:
  std::vector<std::uint64_t> bins_;  // bins_[range] is the overflow bin
  std::uint64_t count_{0};
  std::int64_t max_us_{0};
  double sum_us_{0.0};
};

}  // namespace platform
}  // namespace ztrack
