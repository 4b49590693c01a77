// isotp_kernel_peer: the core's ISO-TP receiver/sender on a raw SocketCAN socket, as the
// peer of the kernel's CAN_ISOTP stack (can-utils isotpsend / isotprecv) in the VM
// (tests/isotp/vm_isotp.sh). Request id 0x6A0, flow control 0x6A8.
//   isotp_kernel_peer route-hex               a 16-waypoint route message (CRC valid, zero tag), hex
//   isotp_kernel_peer recv IFACE BS STMIN_US  receive one message: "len=N crc32=X route=RESULT" + hex line;
//                                             exit 0 message, 1 ISO-TP error (named), 2 no message in 5 s
//   isotp_kernel_peer send IFACE < hex        send the hex bytes of stdin; exit 0 when sent, 1 on error
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/route/route_codec.hpp"

namespace zi = ztrack::isotp;
namespace zr = ztrack::route;
using ztrack::platform::monotonic_now_us;

namespace {
constexpr std::uint32_t kReq = 0x6A0;
constexpr std::uint32_t kFc = 0x6A8;

void print_hex(const std::uint8_t* d, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) std::printf("%s%02X", i == 0 ? "" : " ", d[i]);
  std::printf("\n");
}

int route_hex() {
  zr::RouteRaw r{};
  r.route_id = 13;
  r.flags = zr::kFlagProfile | zr::kFlagStopAtEnd;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.accel_max_mm_s2 = r.decel_max_mm_s2 = r.jerk_max_mm_s3 = r.lat_accel_max_mm_s2 = 2000;
  r.n_waypoints = zr::kMaxWaypoints;
  for (std::size_t i = 0; i < zr::kMaxWaypoints; ++i) {
    r.waypoints[i] = zr::WaypointRaw{static_cast<std::int32_t>(i * 20000), static_cast<std::int32_t>((i % 3) * 5000),
                                     static_cast<std::int16_t>((i % 5) * 1000 - 2000), 0, 0};
  }
  std::uint8_t m[zr::kMaxMessageBytes];
  std::size_t n = 0;
  if (zr::encode_route(r, 1, m, sizeof m, n) != zr::RouteResult::Accepted) return 1;
  print_hex(m, n);
  return 0;
}

int recv(const char* ifname, int bs, long stmin_us) {
  ztrack::platform::SocketCanBus bus;
  if (bus.open(ifname) != ztrack::Status::Ok) {
    std::fprintf(stderr, "open %s: %s\n", ifname, bus.last_error());
    return 1;
  }
  static zi::Receiver<512> rx;
  zi::RxConfig c;
  c.rx_id = kReq;
  c.fc_id = kFc;
  c.block_size = static_cast<std::uint8_t>(bs);
  c.stmin_us = stmin_us;
  if (rx.configure(c) != ztrack::Status::Ok) return 1;
  const std::int64_t end = monotonic_now_us() + 5000000;
  while (monotonic_now_us() < end) {
    ztrack::can::Frame f;
    while (bus.poll(f)) {
      rx.on_frame(f, monotonic_now_us());
      ztrack::can::Frame fc;
      while (rx.take_flow_control(fc)) bus.send(fc);
    }
    rx.poll(monotonic_now_us());
    const zi::Error e = rx.take_error();
    if (e != zi::Error::None) {
      std::printf("isotp_error=%s\n", zi::to_string(e));
      return 1;
    }
    if (rx.has_message()) {
      zr::RouteRaw route{};
      std::uint32_t fv = 0;
      const zr::RouteResult res = zr::decode_route(rx.message(), rx.message_size(), route, fv);
      std::printf("len=%zu crc32=%08X route=%s fc=%u\n", rx.message_size(),
                  zr::crc32_iso_hdlc(rx.message(), rx.message_size()), zr::to_string(res),
                  rx.statistics().flow_controls);
      print_hex(rx.message(), rx.message_size());
      return 0;
    }
    struct timespec ts{0, 100000};
    nanosleep(&ts, nullptr);
  }
  std::printf("timeout\n");
  return 2;
}

int send(const char* ifname) {
  std::vector<std::uint8_t> data;
  std::string tok;
  while (std::cin >> tok) data.push_back(static_cast<std::uint8_t>(std::strtoul(tok.c_str(), nullptr, 16)));
  ztrack::platform::SocketCanBus bus;
  if (bus.open(ifname) != ztrack::Status::Ok) return 1;
  static zi::Sender<4095> tx;
  zi::TxConfig c;
  c.tx_id = kReq;
  c.fc_id = kFc;
  if (tx.configure(c) != ztrack::Status::Ok || tx.start(data.data(), data.size(), monotonic_now_us()) != ztrack::Status::Ok) {
    return 1;
  }
  while (tx.state() == zi::TxState::Sending || tx.state() == zi::TxState::WaitFlowControl) {
    ztrack::can::Frame f;
    while (bus.poll(f)) tx.on_frame(f, monotonic_now_us());
    tx.poll(monotonic_now_us());
    while (tx.next_frame(monotonic_now_us(), f)) {
      while (bus.send(f) == ztrack::Status::CapacityExceeded) {
        struct timespec ts{0, 50000};
        nanosleep(&ts, nullptr);
      }
    }
    struct timespec ts{0, 50000};
    nanosleep(&ts, nullptr);
  }
  if (tx.state() != zi::TxState::Done) {
    std::printf("isotp_error=%s\n", zi::to_string(tx.error()));
    return 1;
  }
  std::printf("sent=%zu\n", data.size());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "route-hex") == 0) return route_hex();
  if (argc >= 5 && std::strcmp(argv[1], "recv") == 0) return recv(argv[2], std::atoi(argv[3]), std::atol(argv[4]));
  if (argc >= 3 && std::strcmp(argv[1], "send") == 0) return send(argv[2]);
  std::fprintf(stderr, "usage: isotp_kernel_peer route-hex | recv IFACE BS STMIN_US | send IFACE < hex\n");
  return 2;
}
