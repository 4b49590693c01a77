#include "ztrack/platform/linux/latency_histogram.hpp"

#include <cmath>

namespace ztrack {
namespace platform {

LatencyHistogram::LatencyHistogram(std::int64_t range_us)
    : bins_(static_cast<std::size_t>(range_us > 0 ? range_us : 1) + 1U, 0U) {}

void LatencyHistogram::add(std::int64_t value_us) {
  const std::int64_t v = value_us < 0 ? -value_us : value_us;
  const std::size_t overflow = bins_.size() - 1U;
  const std::size_t i = static_cast<std::uint64_t>(v) < overflow ? static_cast<std::size_t>(v) : overflow;
  ++bins_[i];
  ++count_;
  if (v > max_us_) {
    max_us_ = v;
  }
  sum_us_ += static_cast<double>(v);
}

void LatencyHistogram::clear() {
  for (auto& b : bins_) {
    b = 0U;
  }
  count_ = 0U;
  max_us_ = 0;
  sum_us_ = 0.0;
}

std::int64_t LatencyHistogram::percentile_us(double p) const {
  if (count_ == 0U) {
    return 0;
  }
  const double clamped = p < 0.0 ? 0.0 : (p > 1.0 ? 1.0 : p);
  auto need = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_)));
  if (need == 0U) {
    need = 1U;
  }
  std::uint64_t seen = 0U;
  for (std::size_t i = 0; i + 1U < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= need) {
      return static_cast<std::int64_t>(i);
    }
  }
  return max_us_;  // in the overflow bin: the exact maximum is the honest answer
}

double LatencyHistogram::mean_us() const {
  return count_ == 0U ? 0.0 : sum_us_ / static_cast<double>(count_);
}

}  // namespace platform
}  // namespace ztrack
