#include "ztrack/platform/linux/fixed_rate_loop.hpp"

#include <errno.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cstring>

namespace ztrack {
namespace platform {
namespace {

std::int64_t ns_of(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + static_cast<std::int64_t>(ts.tv_nsec);
}
timespec ts_of(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}
std::int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ns_of(ts);
}

}  // namespace

std::int64_t FixedRateLoop::now_ns() const {
  return options_.time.now_ns != nullptr ? options_.time.now_ns(options_.time.ctx) : monotonic_now_ns();
}

int FixedRateLoop::sleep_until_ns(std::int64_t deadline_ns) const {
  if (options_.time.sleep_until_ns != nullptr) {
    return options_.time.sleep_until_ns(options_.time.ctx, deadline_ns);
  }
  const timespec when = ts_of(deadline_ns);
  return clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &when, nullptr);
}

FixedRateLoop::FixedRateLoop(PeriodicTask& task, const LoopOptions& options)
    : task_(task), options_(options) {}

void FixedRateLoop::setup_realtime() {
  char refused[256] = "";
  if (options_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      stats_.memory_locked = true;
    } else {
      std::snprintf(refused, sizeof refused, "mlockall (%s)", std::strerror(errno));
    }
  }
  if (options_.realtime) {
    sched_param sp{};
    sp.sched_priority = options_.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      stats_.realtime = true;
    } else {
      const std::size_t len = std::strlen(refused);
      std::snprintf(refused + len, sizeof refused - len, "%sSCHED_FIFO %d (%s)", len ? ", " : "",
                    options_.fifo_priority, std::strerror(errno));
    }
  }
  if (refused[0] != '\0' && options_.log != nullptr) {  // one line, whatever was refused
    std::fprintf(options_.log, "%s: not permitted: %s; running with %s, %s\n", task_.name(), refused,
                 stats_.realtime ? "SCHED_FIFO" : "SCHED_OTHER", stats_.memory_locked ? "locked memory" : "pageable memory");
  }
}

std::uint64_t FixedRateLoop::run(const volatile std::sig_atomic_t* stop) {
  period_us_ = task_.period_us();
  if (period_us_ <= 0) {
    if (options_.log != nullptr) {
      std::fprintf(options_.log, "%s: invalid period %lld us, loop not started\n", task_.name(),
                   static_cast<long long>(period_us_));
    }
    return 0;
  }
  const std::int64_t period_ns = period_us_ * 1000;
  std::int64_t deadline = now_ns() + period_ns;
  std::int64_t prev_wake = -1;
  std::uint64_t n = 0;
  for (;;) {
    if (stop != nullptr && *stop != 0) {
      break;
    }
    if (options_.max_activations != 0U && n >= options_.max_activations) {
      break;
    }
    const int rc = sleep_until_ns(deadline);
    if (rc == EINTR) {
      continue;  // a signal: re-check the stop flag, then sleep to the same deadline
    }
    const std::int64_t wake = now_ns();
    stats_.wake_latency.add((wake - deadline) / 1000);
    if (prev_wake >= 0) {
      stats_.period_error.add((wake - prev_wake - period_ns) / 1000);
    }
    prev_wake = wake;
    ++n;
    ++stats_.activations;
    const bool more = task_.step(wake / 1000);
    const std::int64_t done = now_ns();
    stats_.exec_time.add((done - wake) / 1000);
    deadline += period_ns;
    if (done > deadline) {
      ++stats_.overruns;
      while (deadline <= done) {  // skip the deadlines we have missed: no catch-up burst
        deadline += period_ns;
        ++stats_.missed_periods;
      }
    }
    if (!more) {
      break;
    }
  }
  return n;
}

const char* FixedRateLoop::format_stats(char* buf, std::size_t size) const {
  const LoopStats& s = stats_;
  std::snprintf(buf, size,
                "%s: period %lld us, %llu activations, %llu overruns (%llu missed periods), "
                "wake latency p50 %lld p99 %lld max %lld us, period error p50 %lld p99 %lld max %lld us, "
                "exec p50 %lld p99 %lld max %lld us, %s, %s",
                task_.name(), static_cast<long long>(period_us_),
                static_cast<unsigned long long>(s.activations), static_cast<unsigned long long>(s.overruns),
                static_cast<unsigned long long>(s.missed_periods),
                static_cast<long long>(s.wake_latency.percentile_us(0.5)),
                static_cast<long long>(s.wake_latency.percentile_us(0.99)),
                static_cast<long long>(s.wake_latency.max_us()),
                static_cast<long long>(s.period_error.percentile_us(0.5)),
                static_cast<long long>(s.period_error.percentile_us(0.99)),
                static_cast<long long>(s.period_error.max_us()),
                static_cast<long long>(s.exec_time.percentile_us(0.5)),
                static_cast<long long>(s.exec_time.percentile_us(0.99)),
                static_cast<long long>(s.exec_time.max_us()),
                s.realtime ? "SCHED_FIFO" : "SCHED_OTHER", s.memory_locked ? "mlocked" : "not mlocked");
  return buf;
}

void FixedRateLoop::print_stats() const {
  if (options_.log == nullptr) {
    return;
  }
  char buf[512];
  std::fprintf(options_.log, "%s\n", format_stats(buf, sizeof buf));
}

}  // namespace platform
}  // namespace ztrack
