// Compile-only check: the ISO-TP receiver/sender and the route codec build without
// exceptions and RTTI (host) and for a Cortex-M4F with no heap, stdio or software double
// (ztrack_add_cortex_m_compile_check). The functions are extern "C" so that they are kept.
#include <cstddef>
#include <cstdint>

#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/route/route_codec.hpp"

namespace {
ztrack::isotp::Receiver<512> g_rx;
ztrack::isotp::Sender<512> g_tx;
ztrack::route::RouteRaw g_route;

/// The shape verify_route needs from an authenticator (an MCU would call its HSM here).
struct HsmShape {
  ztrack::Status compute(std::uint8_t, const ztrack::route::ConstBytes*, std::size_t, std::uint8_t*) const {
    return ztrack::Status::NotReady;
  }
  ztrack::Status verify(std::uint8_t, const ztrack::route::ConstBytes* parts, std::size_t n, const std::uint8_t*,
                        std::size_t) const {
    return n == 2 && parts[1].size > 0 ? ztrack::Status::CorruptInput : ztrack::Status::NotReady;
  }
};
}  // namespace

extern "C" int zt_isotp_rx_frame(const ztrack::can::Frame* f, std::int64_t now_us, ztrack::can::Frame* fc) {
  g_rx.on_frame(*f, now_us);
  g_rx.poll(now_us);
  const bool have_fc = g_rx.take_flow_control(*fc);
  return static_cast<int>(g_rx.take_error()) + (have_fc ? 100 : 0) + (g_rx.has_message() ? 1000 : 0);
}

extern "C" int zt_isotp_tx(const std::uint8_t* d, std::size_t n, std::int64_t now_us, ztrack::can::Frame* out) {
  if (g_tx.start(d, n, now_us) != ztrack::Status::Ok) g_tx.on_frame(*out, now_us);
  g_tx.poll(now_us);
  return g_tx.next_frame(now_us, *out) ? 1 : 0;
}

extern "C" int zt_route_check(std::uint32_t last_fv, float* speed_out) {
  std::uint32_t fv = 0;
  const HsmShape hsm;
  const ztrack::route::RouteResult r =
      ztrack::route::verify_route(g_rx.message(), g_rx.message_size(), hsm, ztrack::route::SecOcParams{0, 0x6A0},
                                  last_fv, g_route, fv);
  *speed_out = ztrack::route::limits_of<float>(g_route).speed_m_s;
  return static_cast<int>(r);
}
