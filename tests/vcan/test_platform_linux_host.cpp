// Host-side unit tests of the Linux platform pieces that need no CAN kernel support:
// jitter histogram, error-frame -> bus-state mapping, the fixed-rate loop, and the
// SocketCAN backend's behaviour when SocketCAN is unavailable, and the processes'
// SIGINT/SIGTERM stop flag (number parsing: tests/cli).
#include <linux/can.h>
#include <linux/can/error.h>
#include <signal.h>
#include <time.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "CppUTest/TestHarness.h"
#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/isotp_open.hpp"
#include "ztrack/platform/linux/isotp_socket.hpp"
#include "ztrack/platform/linux/latency_histogram.hpp"
#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"

using ztrack::Status;
using ztrack::hal::BusState;
using namespace ztrack::platform;

TEST_GROUP(LatencyHistogram){};

TEST(LatencyHistogram, PercentilesOfOneToHundred) {
  LatencyHistogram h(1000);
  for (int i = 1; i <= 100; ++i) {
    h.add(i);
  }
  CHECK_EQUAL(100U, h.count());
  CHECK_EQUAL(50, h.percentile_us(0.5));
  CHECK_EQUAL(99, h.percentile_us(0.99));
  CHECK_EQUAL(100, h.percentile_us(1.0));
  CHECK_EQUAL(100, h.max_us());
  DOUBLES_EQUAL(50.5, h.mean_us(), 1e-9);
}

TEST(LatencyHistogram, OverflowAndNegativeSamples) {
  LatencyHistogram h(10);
  h.add(-3);        // recorded as 3
  h.add(5000);      // overflow bin, exact max kept
  CHECK_EQUAL(3, h.percentile_us(0.5));
  CHECK_EQUAL(5000, h.percentile_us(1.0));
  CHECK_EQUAL(5000, h.max_us());
  h.clear();
  CHECK_EQUAL(0U, h.count());
  CHECK_EQUAL(0, h.percentile_us(0.99));
}

TEST_GROUP(ErrorFrame){};

TEST(ErrorFrame, ControllerPassiveThenActive) {
  std::uint8_t d[8] = {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0};
  const std::uint32_t id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  CHECK(BusState::ErrorPassive == bus_state_after_error_frame(id, d, 8, BusState::Ok));
  d[1] = CAN_ERR_CRTL_TX_PASSIVE;
  CHECK(BusState::ErrorPassive == bus_state_after_error_frame(id, d, 8, BusState::Ok));
  d[1] = CAN_ERR_CRTL_ACTIVE;
  CHECK(BusState::Ok == bus_state_after_error_frame(id, d, 8, BusState::ErrorPassive));
  d[1] = CAN_ERR_CRTL_RX_WARNING;  // warning level: still error active, state unchanged
  CHECK(BusState::ErrorPassive == bus_state_after_error_frame(id, d, 8, BusState::ErrorPassive));
}

TEST(ErrorFrame, BusOffAndRestart) {
  std::uint8_t d[8] = {};
  CHECK(BusState::BusOff == bus_state_after_error_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, d, 8, BusState::Ok));
  CHECK(BusState::Ok == bus_state_after_error_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, d, 8, BusState::BusOff));
  // bus-off wins over a restart flag in the same frame
  CHECK(BusState::BusOff ==
        bus_state_after_error_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED, d, 8, BusState::Ok));
  // a data frame id without CAN_ERR_FLAG changes nothing
  CHECK(BusState::ErrorPassive == bus_state_after_error_frame(CAN_ERR_BUSOFF, d, 8, BusState::ErrorPassive));
  // short frame: no controller byte, no crash, state kept
  CHECK(BusState::Ok == bus_state_after_error_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, nullptr, 0, BusState::Ok));
}

TEST(ErrorFrame, SubscribedMaskCoversStateClassesOnly) {
  const std::uint32_t m = subscribed_error_mask();
  CHECK((m & CAN_ERR_BUSOFF) != 0U);
  CHECK((m & CAN_ERR_CRTL) != 0U);
  CHECK((m & CAN_ERR_RESTARTED) != 0U);
  CHECK((m & CAN_ERR_BUSERROR) == 0U);
  STRCMP_EQUAL("bus_off", to_string(BusState::BusOff));
  STRCMP_EQUAL("down", to_string(BusState::Down));
}

namespace {

class CountingTask : public PeriodicTask {
 public:
  CountingTask(std::int64_t period, std::int64_t busy_us, int stop_after)
      : period_(period), busy_us_(busy_us), stop_after_(stop_after) {}
  const char* name() const override { return "test-task"; }
  std::int64_t period_us() const override { return period_; }
  bool step(std::int64_t now_us) override {
    if (count_ == 0) {
      first_us_ = now_us;
    }
    last_us_ = now_us;
    ++count_;
    if (busy_us_ > 0) {
      const std::int64_t until = monotonic_now_us() + busy_us_;
      while (monotonic_now_us() < until) {
      }
    }
    return count_ < stop_after_;
  }
  std::int64_t period_;
  std::int64_t busy_us_;
  int stop_after_;
  int count_{0};
  std::int64_t first_us_{0};
  std::int64_t last_us_{0};
};

LoopOptions quiet_options() {
  LoopOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = nullptr;
  return o;
}

}  // namespace

TEST_GROUP(FixedRateLoop){};

// Virtual time: the loop's clock and sleep come from LoopTimeSource, so the deadline
// arithmetic is checked exactly, whatever the host's load. A wake-up is late by a fixed
// latency; step() consumes a fixed amount of (virtual) work.
struct VirtualTime {
  std::int64_t t_ns{1000000000};
  std::int64_t latency_ns{0};
  std::int64_t work_ns{0};
  std::int64_t wake_us[64]{};
  int wakes{0};
  static std::int64_t now(void* ctx) { return static_cast<VirtualTime*>(ctx)->t_ns; }
  static int sleep_until(void* ctx, std::int64_t deadline_ns) {
    auto* v = static_cast<VirtualTime*>(ctx);
    if (deadline_ns > v->t_ns) v->t_ns = deadline_ns;
    v->t_ns += v->latency_ns;
    return 0;
  }
};

class VirtualTask : public PeriodicTask {
 public:
  VirtualTask(VirtualTime& vt, std::int64_t period_us, int stop_after)
      : vt_(vt), period_(period_us), stop_after_(stop_after) {}
  const char* name() const override { return "virtual-task"; }
  std::int64_t period_us() const override { return period_; }
  bool step(std::int64_t now_us) override {
    if (vt_.wakes < 64) vt_.wake_us[vt_.wakes++] = now_us;
    vt_.t_ns += vt_.work_ns;
    return vt_.wakes < stop_after_;
  }

 private:
  VirtualTime& vt_;
  std::int64_t period_;
  int stop_after_;
};

LoopOptions virtual_options(VirtualTime& vt) {
  LoopOptions o = quiet_options();
  o.time.now_ns = &VirtualTime::now;
  o.time.sleep_until_ns = &VirtualTime::sleep_until;
  o.time.ctx = &vt;
  return o;
}

TEST(FixedRateLoop, RunsAtItsDeclaredPeriod) {
  // 2 ms period, 1.2 ms of work, every wake-up 50 us late. Absolute deadlines: wake k
  // is at t0 + k T + 50 us exactly; a loop sleeping a relative T after each step would
  // drift by 1.25 ms per activation.
  VirtualTime vt;
  vt.latency_ns = 50000;
  vt.work_ns = 1200000;
  const std::int64_t t0_us = vt.t_ns / 1000;
  VirtualTask task(vt, 2000, 50);
  FixedRateLoop loop(task, virtual_options(vt));
  CHECK_EQUAL(50U, loop.run());
  CHECK_EQUAL(50, vt.wakes);
  for (int k = 0; k < 50; ++k) {
    CHECK_EQUAL(t0_us + (k + 1) * 2000 + 50, vt.wake_us[k]);
  }
  CHECK_EQUAL(0U, loop.stats().overruns);
  CHECK_EQUAL(50U, loop.stats().wake_latency.count());
  CHECK_EQUAL(50, loop.stats().wake_latency.max_us());
  CHECK_EQUAL(49U, loop.stats().period_error.count());
  CHECK_EQUAL(0, loop.stats().period_error.max_us());
  CHECK_EQUAL(1200, loop.stats().exec_time.percentile_us(0.5));
}

TEST(FixedRateLoop, OverrunSkipsToTheNextFreeDeadlineWithoutBurst) {
  // 1 ms period, 2.5 ms of work: each activation overruns and misses the two deadlines
  // inside its work, so wake-ups are exactly 3 ms apart (a relative sleep: 3.5 ms).
  VirtualTime vt;
  vt.work_ns = 2500000;
  VirtualTask task(vt, 1000, 10);
  FixedRateLoop loop(task, virtual_options(vt));
  CHECK_EQUAL(10U, loop.run());
  for (int k = 1; k < 10; ++k) {
    CHECK_EQUAL(3000, vt.wake_us[k] - vt.wake_us[k - 1]);
  }
  CHECK_EQUAL(10U, loop.stats().overruns);
  CHECK_EQUAL(20U, loop.stats().missed_periods);
}

TEST(FixedRateLoop, RealClockNeverWakesEarly) {
  // The real CLOCK_MONOTONIC path: only bounds that hold on any host, however loaded.
  CountingTask task(2000, 1200, 20);
  FixedRateLoop loop(task, quiet_options());
  const std::int64_t t_before = monotonic_now_us();
  CHECK_EQUAL(20U, loop.run());
  CHECK_EQUAL(20, task.count_);
  // clock_nanosleep(TIMER_ABSTIME) never wakes early (1 us for the truncation to us)
  CHECK_TEXT(task.last_us_ - t_before >= 20 * 2000 - 1, "loop ran faster than its period");
  CHECK_EQUAL(20U, loop.stats().wake_latency.count());
  CHECK(loop.stats().exec_time.percentile_us(0.5) >= 1199);
}

TEST(FixedRateLoop, CountsOverrunsAndSkipsMissedDeadlines) {
  // 1 ms period, 2.5 ms of work: every activation overruns, and the loop must not
  // burst to catch up (at most one activation per started period).
  CountingTask task(1000, 2500, 10);
  FixedRateLoop loop(task, quiet_options());
  const std::int64_t t0 = monotonic_now_us();
  CHECK_EQUAL(10U, loop.run());
  const std::int64_t elapsed = monotonic_now_us() - t0;
  CHECK_EQUAL(10U, loop.stats().overruns);
  CHECK(loop.stats().missed_periods >= 20U);
  CHECK_TEXT(elapsed >= 10 * 2500, "activations overlapped");
  // 2.5 ms busy wait, measured in whole microseconds: at least 2499 us
  CHECK(loop.stats().exec_time.percentile_us(0.5) >= 2499);
}

TEST(FixedRateLoop, StopsOnFlagAndOnMaxActivations) {
  CountingTask task(1000, 0, 1000000);
  LoopOptions o = quiet_options();
  o.max_activations = 7;
  FixedRateLoop loop(task, o);
  CHECK_EQUAL(7U, loop.run());
  volatile std::sig_atomic_t stop = 1;
  FixedRateLoop loop2(task, quiet_options());
  CHECK_EQUAL(0U, loop2.run(&stop));
}

TEST(FixedRateLoop, RejectsNonPositivePeriod) {
  CountingTask task(0, 0, 5);
  FixedRateLoop loop(task, quiet_options());
  CHECK_EQUAL(0U, loop.run());
  CHECK_EQUAL(0, task.count_);
}

TEST_GROUP(SocketCanBusHost){};

TEST(SocketCanBusHost, UnknownInterfaceIsInvalidArgument) {
  SocketCanBus bus;
  CHECK(Status::InvalidArgument == bus.open("nosuchcan9"));
  CHECK(BusState::Down == bus.state());
  CHECK(Status::InvalidArgument == bus.open(""));
  CHECK(Status::InvalidArgument == bus.open("an-interface-name-far-too-long"));
  ztrack::can::Frame f;
  CHECK_FALSE(bus.poll(f));
  CHECK(Status::NotReady == bus.send(f));
}

TEST(SocketCanBusHost, BadFramesAndFiltersAreRejected) {
  SocketCanBus bus;
  ztrack::can::Frame f;
  f.id = 0x800;  // > 11 bits in a standard frame
  CHECK(Status::InvalidArgument == bus.send(f));
  f.id = 0x100;
  f.len = 9;
  CHECK(Status::InvalidArgument == bus.send(f));
  ztrack::hal::CanFilter many[ztrack::hal::CanBus::kMaxFilters + 1];
  CHECK(Status::InvalidArgument == bus.set_filters(many, ztrack::hal::CanBus::kMaxFilters + 1));
  CHECK(Status::InvalidArgument == bus.set_filters(nullptr, 1));
  CHECK(Status::Ok == bus.set_filters(many, 2));  // stored, applied when a socket opens
}

TEST(SocketCanBusHost, InterfaceWithoutCanIsNotReadyAndDown) {
  // "lo" exists everywhere but is no CAN interface: either PF_CAN is missing (this
  // host) or bind fails; both must end Down with a reason, never Ok.
  SocketCanBus bus;
  CHECK(Status::NotReady == bus.open("lo"));
  CHECK(BusState::Down == bus.state());
  CHECK(bus.last_error()[0] != '\0');
  CHECK(bus.fd() < 0);
  // without SocketCAN in the kernel (this host, CI) the failure is at socket() and is
  // flagged as permanent; with SocketCAN, binding to a non-CAN device fails instead
  const bool at_socket = std::strncmp(bus.last_error(), "socket(PF_CAN)", 14) == 0;
  CHECK_EQUAL(at_socket, bus.can_unsupported());
}

TEST_GROUP(LinuxClock){};

TEST(LinuxClock, MonotonicMicroseconds) {
  LinuxClock clk;
  const std::int64_t a = clk.now_us();
  timespec ts{0, 5000000};
  nanosleep(&ts, nullptr);
  const std::int64_t b = clk.now_us();
  CHECK(b - a >= 5000);
  CHECK(b - a < 1000000);
}

TEST_GROUP(ProcessCli){};

TEST(ProcessCli, SigtermAndSigintSetTheStopFlag) {
  CHECK_TRUE(install_stop_signals());
  CHECK(stop_flag() != nullptr);
  CHECK_FALSE(stop_requested());
  CHECK_EQUAL(0, raise(SIGTERM));  // handled: the test process keeps running
  CHECK_TRUE(stop_requested());
  CHECK_EQUAL(1, static_cast<int>(*stop_flag()));
  CHECK_EQUAL(0, raise(SIGINT));
  CHECK_TRUE(stop_requested());
  // give the default dispositions back to the rest of the test process
  signal(SIGTERM, SIG_DFL);
  signal(SIGINT, SIG_DFL);
}

TEST_GROUP(IsoTpOpenHost){};

// ISO 15765-2 STmin bytes: 0..127 ms as 0x00..0x7F, 100..900 us as 0xF1..0xF9, rounded up.
TEST(IsoTpOpenHost, StminCodes) {
  using ztrack::platform::isotp_stmin_code;
  CHECK_EQUAL(0x00, isotp_stmin_code(0));
  CHECK_EQUAL(0xF1, isotp_stmin_code(1));
  CHECK_EQUAL(0xF1, isotp_stmin_code(100));
  CHECK_EQUAL(0xF2, isotp_stmin_code(101));
  CHECK_EQUAL(0xF9, isotp_stmin_code(900));
  CHECK_EQUAL(0x01, isotp_stmin_code(901));
  CHECK_EQUAL(0x01, isotp_stmin_code(1000));
  CHECK_EQUAL(0x02, isotp_stmin_code(1001));
  CHECK_EQUAL(0x7F, isotp_stmin_code(127000));
}

// Without the interface nothing is opened and the error names it; the receive channel and
// ztrack-route's sender then refuse to work (the sender used to keep an unbound socket).
TEST(IsoTpOpenHost, UnknownInterfaceLeavesNothingOpen) {
  int fd = 7;
  std::string err;
  ztrack::platform::IsoTpOpenOptions o;
  o.rx_id = 0x6A0;
  o.tx_id = 0x6A8;
  CHECK(Status::NotReady == ztrack::platform::open_isotp_socket("nosuchcan9", o, fd, err));
  CHECK_EQUAL(-1, fd);
  STRCMP_CONTAINS("no interface nosuchcan9", err.c_str());
  CHECK(Status::NotReady == ztrack::platform::open_isotp_socket(nullptr, o, fd, err));
  ztrack::platform::IsoTpSocket rx;
  CHECK(Status::NotReady == rx.open("nosuchcan9", 0x6A0, 0x6A8, 8, 0));
  CHECK_FALSE(rx.is_open());
  STRCMP_CONTAINS("nosuchcan9", rx.last_error());
  CHECK(Status::InvalidArgument == rx.open("nosuchcan9", 0x6A0, 0x6A0, 8, 0));
  std::uint8_t buf[8];
  std::size_t n = 1;
  CHECK(Status::NotReady == rx.receive(buf, sizeof buf, n));
  CHECK_EQUAL(0U, n);
}
