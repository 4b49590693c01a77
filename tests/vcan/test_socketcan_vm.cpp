// SocketCAN backend against a real kernel's vcan0: what only this backend does (error
// frames, interface deleted and re-created, open while down, a down/up blip between polls).
// What every backend does is the CanBus contract, test_can_bus_contract_socketcan.cpp in the
// same binary. Runs INSIDE the QEMU VM only (tests/vcan/run_vcan_tests.sh); it needs root,
// vcan0 up, and `ip` (busybox).
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <net/if.h>
#include <unistd.h>
#include <time.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "CppUTest/TestHarness.h"
#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"

using ztrack::Status;
using ztrack::can::Frame;
using ztrack::hal::BusState;
using ztrack::hal::CanFilter;
using ztrack::platform::monotonic_now_us;
using ztrack::platform::SocketCanBus;

namespace {

const char* const kIf = "vcan0";

Frame make(std::uint32_t id, std::uint8_t len, std::uint8_t seed, bool ext = false) {
  Frame f;
  f.id = id;
  f.len = len;
  f.extended = ext;
  for (std::uint8_t i = 0; i < len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seed + i);
  }
  return f;
}

// Polls until a frame arrives or timeout_ms passes (vcan delivers synchronously, so
// a few ms suffice even under TCG).
bool poll_for(SocketCanBus& bus, Frame& out, int timeout_ms) {
  const std::int64_t until = monotonic_now_us() + timeout_ms * 1000;
  while (monotonic_now_us() < until) {
    if (bus.poll(out)) {
      return true;
    }
    timespec ts{0, 200000};
    nanosleep(&ts, nullptr);
  }
  return false;
}

void sleep_ms(int ms) {
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, nullptr);
}

int sh(const char* cmd) { return std::system(cmd); }

}  // namespace

TEST_GROUP(SocketCanVm) {
  SocketCanBus a;
  SocketCanBus b;
  void setup() override {
    CHECK(Status::Ok == a.open(kIf));
    CHECK(Status::Ok == b.open(kIf));
  }
};

TEST(SocketCanVm, ErrorFramesDriveBusState) {
  // vcan has no controller; inject error frames with a raw socket (vcan echoes them
  // to every socket whose CAN_RAW_ERR_FILTER matches).
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  CHECK(s >= 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(kIf));
  CHECK(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  auto inject = [s](std::uint32_t cls, std::uint8_t d1) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | cls;
    f.can_dlc = CAN_ERR_DLC;
    f.data[1] = d1;
    return ::write(s, &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  };
  Frame r;
  CHECK(inject(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  CHECK_FALSE(poll_for(b, r, 30));  // consumed as state, not handed out as data
  CHECK(BusState::ErrorPassive == b.state());
  CHECK(inject(CAN_ERR_BUSOFF, 0));
  CHECK_FALSE(poll_for(b, r, 30));
  CHECK(BusState::BusOff == b.state());
  CHECK(inject(CAN_ERR_RESTARTED, 0));
  CHECK_FALSE(poll_for(b, r, 30));
  CHECK(BusState::Ok == b.state());
  CHECK_EQUAL(3U, b.statistics().error_frames);
  CHECK_EQUAL(1U, b.statistics().bus_off_events);
  ::close(s);
}

TEST(SocketCanVm, InterfaceDeletedAndRecreatedRecovers) {
  const CanFilter only = {0x77, 0x7FF};
  CHECK(Status::Ok == b.set_filters(&only, 1));
  CHECK_EQUAL(0, sh("ip link del vcan0"));
  Frame r;
  CHECK(Status::NotReady == a.send(make(0x75, 1, 0)));  // socket unbound by the kernel
  CHECK(BusState::Down == a.state());
  CHECK_FALSE(b.poll(r));                               // ENODEV on read
  CHECK(BusState::Down == b.state());
  CHECK_EQUAL(0, sh("ip link add dev vcan0 type vcan && ip link set vcan0 up"));
  sleep_ms(150);
  a.service(monotonic_now_us());
  b.service(monotonic_now_us());
  CHECK(BusState::Ok == a.state());
  CHECK(BusState::Ok == b.state());
  CHECK(Status::Ok == a.send(make(0x76, 1, 0)));  // filtered out: filters re-applied
  CHECK(Status::Ok == a.send(make(0x77, 1, 0)));
  CHECK(poll_for(b, r, 100));
  CHECK_EQUAL(0x77U, r.id);
  CHECK_FALSE(poll_for(b, r, 30));
}

TEST(SocketCanVm, OpenWhileDownWaitsForUp) {
  SocketCanBus c;
  CHECK_EQUAL(0, sh("ip link set vcan0 down"));
  CHECK(Status::NotReady == c.open(kIf));  // exists, but down: retried, not refused
  CHECK_FALSE(c.can_unsupported());
  CHECK(BusState::Down == c.state());
  CHECK_EQUAL(0, sh("ip link set vcan0 up"));
  sleep_ms(150);
  c.service(monotonic_now_us());
  CHECK(BusState::Ok == c.state());
  CHECK(Status::Ok == c.send(make(0x42, 1, 0)));
  // b did not poll while the interface was down: its socket is still bound, the
  // blip is counted, and the frames sent since are not lost
  Frame r;
  CHECK(poll_for(b, r, 100));
  CHECK_EQUAL(0x42U, r.id);
  CHECK(BusState::Ok == b.state());
  CHECK_EQUAL(1U, b.statistics().down_events);
  CHECK_EQUAL(0U, b.statistics().reopens);
}
