// ztrack-route-peer: a minimal ECU-side route endpoint for the VM tests of ztrack-route
// (tests/vcan/route_vm.sh, phase "peer"): receives route messages through the kernel's
// CAN_ISOTP socket (rx ROUTE_REQUEST 0x6A0, FC on 0x6A8), checks them with route::verify_route
// (mbedTLS CMAC, freshness kept in memory), and answers on ROUTE_STATUS at once and every
// 100 ms; a failed reception (the kernel's EILSEQ / ETIMEDOUT / ...) answers TRANSPORT_ERROR
// for route id 0. No planning: ACCEPTED means "verified". Test tool, Linux only.
//
//   ztrack-route-peer --if vcan0 --key FILE [--last-freshness N]
// stdout: one line per message: "peer: result=NAME route_id=N freshness=F bytes=B".
#include <linux/can.h>
#include <linux/can/isotp.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/route/route_codec.hpp"
#include "ztrack/route_tool/route_message.hpp"
#include "ztrack/route_tool/route_status.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int open_isotp_rx(const char* ifname) {
  const int s = socket(PF_CAN, SOCK_DGRAM | SOCK_NONBLOCK, CAN_ISOTP);
  if (s < 0) return -1;
  can_isotp_options opts{};
  opts.flags = CAN_ISOTP_TX_PADDING;
  opts.txpad_content = 0xCC;
  setsockopt(s, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &opts, sizeof opts);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(ifname));
  addr.can_addr.tp.rx_id = 0x6A0;
  addr.can_addr.tp.tx_id = 0x6A8;
  if (addr.can_ifindex == 0 || bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    close(s);
    return -1;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ztrack;
  std::string ifname = "vcan0", key;
  unsigned long last = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--if") ifname = argv[i + 1];
    else if (a == "--key") key = argv[i + 1];
    else if (a == "--last-freshness") last = std::strtoul(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: ztrack-route-peer --if IF --key FILE [--last-freshness N]\n");
      return 2;
    }
  }
  platform::MbedTlsCmacAuthenticator auth;
  if (auth.load_key_file(route_tool::kRouteKeySlot, key) != Status::Ok) {
    std::fprintf(stderr, "ztrack-route-peer: key: %s\n", auth.last_error());
    return 2;
  }
  platform::SocketCanBus bus;
  const int rx = open_isotp_rx(ifname.c_str());
  if (bus.open(ifname.c_str()) != Status::Ok || rx < 0) {
    std::fprintf(stderr, "ztrack-route-peer: cannot open %s: %s\n", ifname.c_str(), std::strerror(errno));
    return 1;
  }
  bus.set_filters(nullptr, 0);  // send only
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  route_tool::RouteStatus st;  // the answer being repeated
  std::uint32_t last_fv = static_cast<std::uint32_t>(last);
  std::int64_t next_us = platform::monotonic_now_us();
  bool have_answer = false;
  std::uint8_t buf[4096];
  while (g_stop == 0) {
    pollfd p{rx, POLLIN, 0};
    poll(&p, 1, 10);
    const ssize_t n = recv(rx, buf, sizeof buf, 0);
    const std::int64_t now = platform::monotonic_now_us();
    bool answer_now = false;
    if (n > 0) {
      route::RouteRaw r{};
      std::uint32_t fv = 0;
      const route::RouteResult res = route::verify_route(buf, static_cast<std::size_t>(n), auth,
                                                         route_tool::route_secoc_params(), last_fv, r, fv);
      st.result_code = static_cast<std::uint8_t>(res);
      st.route_id = n >= 4 ? static_cast<std::uint16_t>(buf[2] | (buf[3] << 8)) : 0;
      if (res == route::RouteResult::Accepted) {
        last_fv = fv;
        st.active_route_id = r.route_id;
      }
      std::printf("peer: result=%s route_id=%u freshness=%u bytes=%zd\n", route::to_string(res), st.route_id,
                  res == route::RouteResult::Accepted ? fv : 0U, n);
      answer_now = true;
    } else if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      st.result_code = static_cast<std::uint8_t>(route::RouteResult::TransportError);
      st.route_id = 0;
      std::printf("peer: result=TRANSPORT_ERROR route_id=0 errno=%s\n", std::strerror(errno));
      answer_now = true;
    }
    if (answer_now) have_answer = true;
    if (have_answer && (answer_now || now >= next_us)) {
      bus.send(route_tool::encode_route_status(st));
      st.counter = static_cast<std::uint8_t>((st.counter + 1) & 0x0F);
      next_us = now + 100000;
    }
  }
  close(rx);
  return 0;
}
