// The CanBus contract (tests/hal/can_bus_contract.hpp) on SocketCAN: two SocketCanBus
// nodes on vcan0, CLOCK_MONOTONIC (the kernel's receive stamps converted). Runs INSIDE the
// QEMU VM only, as part of test_socketcan_vm (group CanBusContractSocketCan); needs root,
// vcan0 up and `ip` (busybox).
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "can_bus_contract.hpp"
#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"

namespace {

using ztrack::Status;
using ztrack::platform::SocketCanBus;

const char* const kIf = "vcan0";

SocketCanBus::Options contract_options() {
  SocketCanBus::Options o;
  o.reopen_interval_us = 20000;  // recover within the test's patience (the ECU uses 100 ms)
  return o;
}

class SocketCanBackend final : public ztrack::test::CanBusBackend {
 public:
  SocketCanBackend() {
    (void)std::system("ip link set vcan0 up");  // a previous test may have left it down
    ok_ = a_.open(kIf) == Status::Ok && b_.open(kIf) == Status::Ok;
    if (!ok_) std::snprintf(why_, sizeof why_, "open %s: a: %s, b: %s", kIf, a_.last_error(), b_.last_error());
    // The kernel turns receive timestamping on asynchronously (a static key flipped by a
    // work item) when the first socket asks for it; until then frames are stamped when
    // read, not when received. Give that work item time to run, as a long-running ECU has.
    let_time_pass(50000);
  }
  ~SocketCanBackend() override {
    (void)std::system("ip link set vcan0 up");
    if (inject_fd_ >= 0) ::close(inject_fd_);
  }
  bool ready() const override { return ok_; }
  const char* why_not() const override { return why_; }
  Traits traits() const override {
    Traits t;
    t.counts_filtered = false;     // CAN_RAW_FILTER runs in the kernel: rejected frames are never seen
    t.counts_error_frames = true;  // bus-off arrives as a CAN_ERR_BUSOFF error frame
    t.reopens_after_down = true;
    t.max_delivery_us = 20000;     // vcan delivers inside write(); generous for TCG scheduling
    t.reopen_wait_us = 25000;      // > reopen_interval_us
    t.flood_frames = 3000;         // well above the default socket receive buffer (~200 frames)
    return t;
  }
  ztrack::hal::CanBus& a() override { return a_; }
  ztrack::hal::CanBus& b() override { return b_; }
  std::int64_t now_us() override { return clock_.now_us(); }
  void let_time_pass(std::int64_t dt_us) override {
    timespec ts{static_cast<time_t>(dt_us / 1000000), static_cast<long>((dt_us % 1000000) * 1000)};
    nanosleep(&ts, nullptr);
  }
  void bus_down() override { CHECK_EQUAL(0, std::system("ip link set vcan0 down")); }
  void bus_up() override { CHECK_EQUAL(0, std::system("ip link set vcan0 up")); }
  // vcan has no controller: inject the controller's error frames with a raw socket
  void b_bus_off() override { inject(CAN_ERR_BUSOFF); }
  void b_bus_restarted() override { inject(CAN_ERR_RESTARTED); }

 private:
  void inject(std::uint32_t error_class) {
    if (inject_fd_ < 0) {
      inject_fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
      sockaddr_can addr{};
      addr.can_family = AF_CAN;
      addr.can_ifindex = static_cast<int>(if_nametoindex(kIf));
      CHECK(::bind(inject_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
    }
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | error_class;
    f.can_dlc = CAN_ERR_DLC;
    CHECK(::write(inject_fd_, &f, sizeof f) == static_cast<ssize_t>(sizeof f));
  }

  ztrack::platform::LinuxClock clock_;
  SocketCanBus a_{contract_options()};
  SocketCanBus b_{contract_options()};
  bool ok_{false};
  char why_[320]{};
  int inject_fd_{-1};
};

std::unique_ptr<ztrack::test::CanBusBackend> make_socketcan() { return std::make_unique<SocketCanBackend>(); }

}  // namespace

ZTRACK_CAN_BUS_CONTRACT(CanBusContractSocketCan, make_socketcan)
