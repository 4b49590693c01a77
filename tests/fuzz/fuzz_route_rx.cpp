// libFuzzer target: the route upload path of the ECU, ISO-TP reception (isotp::Receiver, the
// ECU's 512-byte buffer on ROUTE_REQUEST 0x6A0, flow control on 0x6A8) followed by the SecOC
// check (route::verify_route with the real AES-128-CMAC of the Linux backend) and the
// unauthenticated decoder (route::decode_route).
//
// An input is a sequence of events. Some build a genuine route (fields from the input, sealed
// with the ECU's key and a fresh counter), cut it into SF/FF/CF frames the way a sender does,
// and let the input drop, repeat, swap or corrupt frames and stall time; others inject raw
// frames on any id. Properties checked on every input:
//  - the receiver delivers whole messages only: the length of a delivered message is the one
//    its SF/FF announced, never more than the capacity, and a transfer delivered without any
//    injected fault is byte-identical to what was sent;
//  - a delivered message verify_route ACCEPTs is byte-identical to a message sealed in this run
//    (never a partial, spliced or corrupted route), its counter is greater than the last
//    accepted one, every decoded field passes check_ranges, and re-encoding it gives the same
//    bytes; an accepted counter is never accepted twice (REPLAYED);
//  - decode_route and verify_route agree: the structural codes (BAD_LENGTH, BAD_VERSION, BAD_CRC,
//    TOO_MANY_WAYPOINTS) are the same, and verify's ACCEPTED implies decode's ACCEPTED with the
//    same fields;
//  - every flow control the receiver emits is on 0x6A8, 8 bytes, PCI type 3.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_support.hpp"
#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/route/route_codec.hpp"

namespace zr = ztrack::route;
namespace zi = ztrack::isotp;
using ztrack::Status;
using ztrack::can::Frame;
using ztrack_fuzz::Reader;

namespace {

constexpr std::uint32_t kRouteRequestId = 0x6A0;
constexpr std::uint32_t kRouteFcId = 0x6A8;
constexpr std::size_t kRxCapacity = 512;
constexpr zr::SecOcParams kParams{1, 0x6A0};
constexpr std::uint8_t kKey[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                   0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
constexpr std::size_t kMaxEvents = 64;
constexpr std::size_t kMaxSealed = kMaxEvents;  // every genuine message of an input is remembered
constexpr std::size_t kMaxFrames = 64;  // a 512-byte message is 1 FF + 73 CF: longer ones are cut (and not delivered)

struct Sealed {
  std::uint8_t bytes[zr::kMaxMessageBytes];
  std::size_t size;
};

/// A route whose fields come from the input: mostly in range (so that planning-relevant
/// decoding is reached), sometimes arbitrary.
zr::RouteRaw route_from(Reader& in) {
  zr::RouteRaw r{};
  const std::uint8_t mode = in.u8();
  const bool arbitrary = (mode & 0x80U) != 0U;
  r.route_id = in.u16();
  r.flags = arbitrary ? in.u8() : static_cast<std::uint8_t>(in.u8() & 0x03U);
  r.kappa_max_1e6_per_m = arbitrary ? in.u32() : 1U + in.u32() % zr::kCurvatureRawMax;
  r.sigma_max_1e6_per_m2 = arbitrary ? in.u32() : 1U + in.u32() % zr::kCurvatureRawMax;
  r.speed_mm_s = arbitrary ? in.u16() : static_cast<std::uint16_t>(1U + in.u16() % zr::kSpeedRawMax);
  r.v_start_mm_s = in.u16();
  r.accel_max_mm_s2 = in.u16();
  r.decel_max_mm_s2 = in.u16();
  r.jerk_max_mm_s3 = in.u16();
  r.lat_accel_max_mm_s2 = in.u16();
  r.n_waypoints = static_cast<std::uint8_t>(arbitrary ? in.u8() % 20U : 2U + in.u8() % 15U);
  for (std::size_t i = 0; i < r.n_waypoints && i < zr::kMaxWaypoints; ++i) {
    zr::WaypointRaw& w = r.waypoints[i];
    w.x_mm = static_cast<std::int32_t>(in.u32());
    w.y_mm = static_cast<std::int32_t>(in.u32());
    w.heading_1e4_rad = static_cast<std::int16_t>(in.u16());
    w.speed_cap_mm_s = in.u16();
    w.flags = in.u8();
    if (!arbitrary) {
      w.x_mm %= zr::kPosRawMax;
      w.y_mm %= zr::kPosRawMax;
      w.heading_1e4_rad = static_cast<std::int16_t>(w.heading_1e4_rad % zr::kHeadingRawMax);
      w.speed_cap_mm_s = static_cast<std::uint16_t>(w.speed_cap_mm_s % zr::kSpeedRawMax);
      w.flags &= zr::kWaypointReverse;
    }
  }
  return r;
}

/// Cuts msg into the SF or FF + CFs of ISO 15765-2 (12-bit length; the 32-bit escape for
/// longer); returns the number of frames (at most kMaxFrames). Written here rather than taken
/// from isotp::Sender on purpose: the oracle's framing is independent of the code under test.
std::size_t segment(const std::uint8_t* msg, std::size_t len, Frame (&out)[kMaxFrames]) {
  std::size_t n = 0;
  auto frame = [&]() -> Frame& {
    Frame& f = out[n++];
    f = Frame{};
    f.id = kRouteRequestId;
    f.len = 8;
    f.data.fill(0xCC);
    return f;
  };
  if (len <= 7) {
    Frame& f = frame();
    f.data[0] = static_cast<std::uint8_t>(len);
    std::memcpy(&f.data[1], msg, len);
    f.len = static_cast<std::uint8_t>(len + 1);
    return n;
  }
  std::size_t at = 0;
  Frame& ff = frame();
  if (len <= zi::kMaxShortFfLength) {
    ff.data[0] = static_cast<std::uint8_t>(0x10U | (len >> 8));
    ff.data[1] = static_cast<std::uint8_t>(len & 0xFFU);
    std::memcpy(&ff.data[2], msg, 6);
    at = 6;
  } else {
    ff.data[0] = 0x10;
    ff.data[1] = 0x00;
    for (int i = 0; i < 4; ++i) ff.data[2 + i] = static_cast<std::uint8_t>(len >> (24 - 8 * i));
    std::memcpy(&ff.data[6], msg, 2);
    at = 2;
  }
  std::uint8_t sn = 1;
  while (at < len && n < kMaxFrames) {
    Frame& cf = frame();
    const std::size_t k = len - at < 7 ? len - at : 7;
    cf.data[0] = static_cast<std::uint8_t>(0x20U | sn);
    std::memcpy(&cf.data[1], msg + at, k);
    at += k;
    sn = static_cast<std::uint8_t>((sn + 1U) & 0x0FU);
  }
  return n;
}

struct Run {
  zi::Receiver<kRxCapacity> rx;
  ztrack::platform::MbedTlsCmacAuthenticator auth;
  Sealed sealed[kMaxSealed];
  std::size_t n_sealed{0};
  std::uint32_t next_freshness{1};
  std::uint32_t last_accepted{0};
  std::int64_t now_us{0};
  // The last SF/FF's announced length (what a delivered message must have).
  std::size_t announced{0};

  void drain_fc() {
    Frame fc;
    while (rx.take_flow_control(fc)) {
      ZT_FUZZ_CHECK(fc.id == kRouteFcId && fc.len == 8 && (fc.data[0] >> 4) == 3U, "flow control id 0x%x len %u pci 0x%02x",
                    static_cast<unsigned>(fc.id), static_cast<unsigned>(fc.len), static_cast<unsigned>(fc.data[0]));
    }
  }

  void note_pci(const Frame& f) {
    if (f.id != kRouteRequestId || f.extended || f.len == 0) return;
    const unsigned type = f.data[0] >> 4;
    if (type == 0) announced = f.data[0] & 0x0FU;
    if (type == 1 && f.len >= 2) {
      announced = (static_cast<std::size_t>(f.data[0] & 0x0FU) << 8) | f.data[1];
      if (announced == 0 && f.len >= 6) {
        announced = (static_cast<std::size_t>(f.data[2]) << 24) | (static_cast<std::size_t>(f.data[3]) << 16) |
                    (static_cast<std::size_t>(f.data[4]) << 8) | f.data[5];
      }
    }
  }

  /// Feeds one frame; a message it completes is checked at once (against expected when the
  /// transfer was clean) and released, as the ECU does.
  void feed(const Frame& f, const std::uint8_t* expected = nullptr, std::size_t expected_len = 0) {
    note_pci(f);
    rx.on_frame(f, now_us);
    drain_fc();
    if (rx.has_message()) {
      ZT_FUZZ_CHECK(rx.message_size() <= kRxCapacity && rx.message_size() == announced,
                    "delivered %zu bytes, announced %zu", rx.message_size(), announced);
      check_message(rx.message(), rx.message_size(), expected, expected_len);
      rx.release();
    }
  }

  bool is_sealed(const std::uint8_t* m, std::size_t len) const {
    for (std::size_t i = 0; i < n_sealed; ++i) {
      if (sealed[i].size == len && std::memcmp(sealed[i].bytes, m, len) == 0) return true;
    }
    return false;
  }

  /// The ECU's check of a delivered message, and the properties of its result.
  void check_message(const std::uint8_t* m, std::size_t len, const std::uint8_t* expected, std::size_t expected_len) {
    if (expected != nullptr) {
      ZT_FUZZ_CHECK(len == expected_len && std::memcmp(m, expected, len) == 0, "clean transfer delivered other bytes");
    }
    zr::RouteRaw v{};
    std::uint32_t fv = 0;
    const zr::RouteResult rv = zr::verify_route(m, len, auth, kParams, last_accepted, v, fv);
    zr::RouteRaw d{};
    std::uint32_t fd = 0;
    const zr::RouteResult rd = zr::decode_route(m, len, d, fd);
    const bool structural = rv == zr::RouteResult::BadLength || rv == zr::RouteResult::BadVersion ||
                            rv == zr::RouteResult::BadCrc || rv == zr::RouteResult::TooManyWaypoints;
    if (structural) ZT_FUZZ_CHECK(rd == rv, "verify %s, decode %s", zr::to_string(rv), zr::to_string(rd));
    if (rv != zr::RouteResult::Accepted) return;
    ZT_FUZZ_CHECK(is_sealed(m, len), "ACCEPTED a message this run never sealed (%zu bytes)", len);
    ZT_FUZZ_CHECK(fv > last_accepted, "ACCEPTED counter %u after %u", fv, last_accepted);
    ZT_FUZZ_CHECK(rd == zr::RouteResult::Accepted && fd == fv && d.n_waypoints == v.n_waypoints &&
                      std::memcmp(&d.waypoints, &v.waypoints, sizeof v.waypoints) == 0,
                  "decode disagrees with verify");
    ZT_FUZZ_CHECK(zr::check_ranges(v) == zr::RouteResult::Accepted, "ACCEPTED a route out of range");
    std::uint8_t again[zr::kMaxMessageBytes];
    std::size_t n_again = 0;
    ZT_FUZZ_CHECK(zr::encode_route(v, fv, again, sizeof again, n_again) == zr::RouteResult::Accepted && n_again == len &&
                      std::memcmp(again, m, len - zr::kTagBytes) == 0,
                  "re-encoding an ACCEPTED route gives other bytes");
    last_accepted = fv;
    // The same message again is a replay.
    ZT_FUZZ_CHECK(zr::verify_route(m, len, auth, kParams, last_accepted, v, fv) == zr::RouteResult::Replayed,
                  "an accepted counter accepted twice");
  }

};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  Run run;
  zi::RxConfig cfg;
  cfg.rx_id = kRouteRequestId;
  cfg.fc_id = kRouteFcId;
  cfg.block_size = static_cast<std::uint8_t>(in.u8() & 0x0FU);
  cfg.n_cr_us = 150000;
  ZT_FUZZ_CHECK(run.rx.configure(cfg) == Status::Ok, "configure");
  ZT_FUZZ_CHECK(run.auth.set_key(kParams.key_slot, kKey) == Status::Ok, "set_key");

  for (std::size_t event = 0; event < kMaxEvents && !in.empty(); ++event) {
    const std::uint8_t op = in.u8();
    switch (op & 3U) {
      case 0: {  // a genuine route, transferred with the input's faults
        const zr::RouteRaw r = route_from(in);
        std::uint8_t msg[zr::kMaxMessageBytes + 64];
        // Valid routes through encode_route; deliberately bad ones through write_message.
        std::size_t len = 0;
        if (zr::encode_route(r, run.next_freshness, msg, zr::kMaxMessageBytes, len) != zr::RouteResult::Accepted) {
          zr::WaypointRaw wps[zr::kMaxWaypoints + 1];  // one more than allowed: TOO_MANY_WAYPOINTS
          for (std::size_t i = 0; i < zr::kMaxWaypoints; ++i) wps[i] = r.waypoints[i];
          wps[zr::kMaxWaypoints] = r.waypoints[zr::kMaxWaypoints - 1];
          const std::size_t n_wp = r.n_waypoints <= zr::kMaxWaypoints + 1 ? r.n_waypoints : zr::kMaxWaypoints + 1;
          len = zr::detail::write_message(r, wps, n_wp, run.next_freshness, msg, sizeof msg);
        }
        if (len == 0) break;
        if ((op & 0x04U) == 0U) {
          ZT_FUZZ_CHECK(zr::seal_route(msg, len, run.auth, kParams) == Status::Ok, "seal");
          if (len <= zr::kMaxMessageBytes && run.n_sealed < kMaxSealed) {
            std::memcpy(run.sealed[run.n_sealed].bytes, msg, len);
            run.sealed[run.n_sealed].size = len;
            ++run.n_sealed;
          }
        }
        if ((op & 0x08U) == 0U) ++run.next_freshness;  // else: the next route reuses the counter (a replay)
        Frame frames[kMaxFrames];
        const std::size_t n = segment(msg, len, frames);
        const bool faulty = (op & 0x10U) != 0U;
        bool injected = false;
        for (std::size_t k = 0; k < n; ++k) {
          Frame f = frames[k];
          std::int64_t dt_us = 1000;
          if (faulty) {
            const std::uint8_t fault = in.u8();
            switch (fault & 7U) {
              case 1: injected = true; continue;  // dropped
              case 2: injected = true; run.feed(f); break;  // repeated
              case 3:  // one byte flipped
                injected = true;
                f.data[in.u8() % 8U] ^= static_cast<std::uint8_t>(1U << (in.u8() % 8U));
                break;
              case 4:  // swapped with the next
                if (k + 1 < n) {
                  injected = true;
                  Frame g = frames[k + 1];
                  frames[k + 1] = f;
                  f = g;
                }
                break;
              case 5: injected = true; dt_us = static_cast<std::int64_t>(in.u16()) * 10; break;  // stall up to 655 ms
              case 6: injected = true; f.len = static_cast<std::uint8_t>(in.u8() % 9U); break;  // truncated DLC
              default: break;
            }
          }
          run.now_us += dt_us;
          run.rx.poll(run.now_us);
          const bool whole = !injected && k + 1 == n && len <= kRxCapacity;
          run.feed(f, whole ? msg : nullptr, len);
          (void)run.rx.take_error();
        }
        if (!faulty && len <= kRxCapacity && n < kMaxFrames) {
          ZT_FUZZ_CHECK(!run.rx.receiving(), "a clean transfer left the receiver mid-message");
        }
        break;
      }
      case 1: {  // a raw frame on the request id, the FC id, or another id
        Frame f;
        const std::uint8_t which = in.u8();
        f.id = (which & 3U) == 0U ? in.u32() & 0x7FFU : ((which & 3U) == 1U ? kRouteFcId : kRouteRequestId);
        f.extended = (which & 0x04U) != 0U;
        f.len = static_cast<std::uint8_t>(in.u8() % 9U);
        for (auto& b : f.data) b = in.u8();
        run.now_us += in.u16();
        run.feed(f);
        (void)run.rx.take_error();
        break;
      }
      case 2:  // time passes (N_Cr supervision)
        run.now_us += static_cast<std::int64_t>(in.u32() % 2000000U);
        run.rx.poll(run.now_us);
        (void)run.rx.take_error();
        break;
      default: {  // a whole message handed to the checks directly (the kernel CAN_ISOTP path)
        std::uint8_t msg[kRxCapacity];
        const std::size_t len = in.u16() % (kRxCapacity + 1);
        for (std::size_t i = 0; i < len; ++i) msg[i] = in.u8();
        if (len >= zr::kMinMessageBytes && (op & 0x04U) != 0U) {  // make the CRC right so the MAC check is reached
          const std::size_t n = msg[zr::offset::kNWaypoints];
          if (zr::message_size(n) == len) {
            const std::size_t fv_at = zr::offset::kWaypoints + zr::kWaypointBytes * n;
            zr::put_u32_le(msg + fv_at + zr::kFreshnessBytes, zr::crc32_iso_hdlc(msg, fv_at + zr::kFreshnessBytes));
          }
        }
        run.check_message(msg, len, nullptr, 0);
        break;
      }
    }
  }
  return 0;
}
