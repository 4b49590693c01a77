// Plain test program (CppUTest replaces operator new, so not CppUTest): counts heap use
// while 500 route-sized messages go through the ISO-TP sender and receiver (block size 8,
// with and without a lost frame) and are decoded by the route codec; fails on any allocation.
#include <cstdint>
#include <cstdio>

#include "alloc_counter.hpp"
#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/route/route_codec.hpp"

namespace zi = ztrack::isotp;
namespace zr = ztrack::route;

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  static zi::Receiver<512> rx;
  static zi::Sender<512> tx;
  zi::RxConfig rc;
  rc.rx_id = 0x6A0;
  rc.fc_id = 0x6A8;
  rc.block_size = 8;
  zi::TxConfig tc;
  tc.tx_id = 0x6A0;
  tc.fc_id = 0x6A8;
  if (rx.configure(rc) != ztrack::Status::Ok || tx.configure(tc) != ztrack::Status::Ok) return 1;
  zr::RouteRaw r{};
  r.route_id = 1;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.n_waypoints = zr::kMaxWaypoints;
  std::uint8_t msg[zr::kMaxMessageBytes];
  int delivered = 0, lost = 0;
  ztrack_test::alloc_counting_start();
  std::int64_t t = 0;
  for (int rep = 0; rep < 500; ++rep) {
    std::size_t n = 0;
    r.waypoints[1].x_mm = rep;
    if (zr::encode_route(r, static_cast<std::uint32_t>(rep + 1), msg, sizeof msg, n) != zr::RouteResult::Accepted) return 1;
    if (tx.start(msg, n, t) != ztrack::Status::Ok) return 1;
    int frame_no = 0;
    for (int k = 0; k < 2000 && !rx.has_message() && tx.state() != zi::TxState::Failed; ++k, t += 100) {
      ztrack::can::Frame f;
      while (tx.next_frame(t, f)) {
        if (!(rep % 10 == 3 && frame_no == 5)) rx.on_frame(f, t);
        ++frame_no;
        ztrack::can::Frame fc;
        while (rx.take_flow_control(fc)) tx.on_frame(fc, t);
      }
      rx.poll(t);
      tx.poll(t);
      if (rx.take_error() != zi::Error::None) {
        ++lost;
        break;
      }
    }
    if (rx.has_message()) {
      zr::RouteRaw back{};
      std::uint32_t fv = 0;
      if (zr::decode_route(rx.message(), rx.message_size(), back, fv) == zr::RouteResult::Accepted) ++delivered;
      rx.release();
    }
    tx.abort();
    t += 2000000;  // past N_Cr: the receiver is idle again
    rx.poll(t);
    (void)rx.take_error();
  }
  const long allocs = ztrack_test::alloc_counting_stop();
  std::printf("isotp no-alloc: %d delivered, %d lost (expected 450 / 50), %ld allocations\n", delivered, lost, allocs);
  const bool pass = allocs == 0 && delivered == 450 && lost == 50;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
