// Fixed-rate loop on CLOCK_MONOTONIC with absolute-time sleeps (clock_nanosleep
// TIMER_ABSTIME), SCHED_FIFO + mlockall when permitted, overrun counting and
// jitter statistics. The task declares its own period (PX4 work-item style).
#pragma once

#include <csignal>
#include <cstdint>
#include <cstdio>

#include "ztrack/platform/linux/latency_histogram.hpp"

namespace ztrack {
namespace platform {

/// A periodic activity: the loop calls step() once per period_us().
class PeriodicTask {
 public:
  virtual ~PeriodicTask() = default;
  /// Name for log lines.
  virtual const char* name() const = 0;
  /// Activation period in microseconds (> 0), read once when the loop starts.
  virtual std::int64_t period_us() const = 0;
  /// One activation; now_us is CLOCK_MONOTONIC at wake-up. Return false to end the loop.
  virtual bool step(std::int64_t now_us) = 0;
};

/// Where the loop reads time and sleeps. The default (all null) is CLOCK_MONOTONIC and
/// clock_nanosleep(TIMER_ABSTIME); tests put a virtual clock here to check the deadline
/// arithmetic exactly, independent of the host's scheduling.
struct LoopTimeSource {
  std::int64_t (*now_ns)(void* ctx){nullptr};
  /// Sleeps until the absolute time deadline_ns; returns 0, or EINTR if interrupted.
  int (*sleep_until_ns)(void* ctx, std::int64_t deadline_ns){nullptr};
  void* ctx{nullptr};
};

struct LoopOptions {
  bool realtime{true};           ///< try SCHED_FIFO at fifo_priority
  int fifo_priority{50};
  bool lock_memory{true};        ///< try mlockall(MCL_CURRENT | MCL_FUTURE)
  std::uint64_t max_activations{0};  ///< 0 = unbounded
  std::FILE* log{stderr};        ///< where set-up notes and statistics go (nullptr: silent)
  LoopTimeSource time{};         ///< null members: CLOCK_MONOTONIC + clock_nanosleep
};

struct LoopStats {
  std::uint64_t activations{0};
  std::uint64_t overruns{0};        ///< activations whose step ended after the next deadline
  std::uint64_t missed_periods{0};  ///< deadlines skipped to recover from overruns
  LatencyHistogram wake_latency;    ///< wake-up time - deadline, us
  LatencyHistogram period_error;    ///< |wake[k] - wake[k-1] - period|, us
  LatencyHistogram exec_time;       ///< duration of step(), us
  bool realtime{false};             ///< SCHED_FIFO was granted
  bool memory_locked{false};        ///< mlockall succeeded
};

class FixedRateLoop {
 public:
  explicit FixedRateLoop(PeriodicTask& task, const LoopOptions& options = LoopOptions{});

  /// Requests SCHED_FIFO / mlockall as configured; one stderr line for each refused.
  void setup_realtime();
  /// Runs step() every period until it returns false, *stop becomes non-zero, or
  /// max_activations is reached. Overruns do not cause bursts: missed deadlines are
  /// skipped. Returns the number of activations.
  std::uint64_t run(const volatile std::sig_atomic_t* stop = nullptr);

  const LoopStats& stats() const { return stats_; }
  /// Prints activations, overruns and p50/p99/max of wake latency, period error and
  /// execution time to options.log (one line each).
  void print_stats() const;
  /// The same as one line into buf (for summaries); returns buf.
  const char* format_stats(char* buf, std::size_t size) const;

 private:
  PeriodicTask& task_;
  std::int64_t now_ns() const;
  int sleep_until_ns(std::int64_t deadline_ns) const;

  LoopOptions options_;
  std::int64_t period_us_{0};
  LoopStats stats_;
};

}  // namespace platform
}  // namespace ztrack
