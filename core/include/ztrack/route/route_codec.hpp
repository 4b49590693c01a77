// Route message codec (docs/protocol.md, "Routes"): the byte-for-byte little-endian layout
// of one route as carried in one ISO-TP message, allocation-free encoder and decoder, and
// the ordered SecOC-style check (length, version, CRC-32, waypoint count, AES-128-CMAC
// through an authenticator, freshness, ranges). Raw integers travel; physical values are
// derived on demand in any Scalar. A rejected message never writes the caller's route.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/route/bytes.hpp"
#include "ztrack/route/crc32.hpp"
#include "ztrack/route/route_result.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace route {

constexpr std::uint8_t kFormatVersion = 1;
constexpr std::size_t kMaxWaypoints = 16;
constexpr std::size_t kMinWaypoints = 2;
constexpr std::size_t kHeaderBytes = 26;    ///< version .. lat_accel_max
constexpr std::size_t kWaypointBytes = 13;  ///< x, y, heading, speed cap, flags
constexpr std::size_t kFreshnessBytes = 4;  ///< route counter, transmitted in full
constexpr std::size_t kCrcBytes = 4;        ///< CRC-32/ISO-HDLC
constexpr std::size_t kTagBytes = 16;       ///< AES-128-CMAC, not truncated
constexpr std::size_t kTrailerBytes = kFreshnessBytes + kCrcBytes + kTagBytes;

/// Total message size for n waypoints: 26 + 13 n + 24 bytes.
constexpr std::size_t message_size(std::size_t n_waypoints) {
  return kHeaderBytes + kWaypointBytes * n_waypoints + kTrailerBytes;
}
constexpr std::size_t kMinMessageBytes = message_size(0);              ///< 50: shorter is BAD_LENGTH
constexpr std::size_t kMaxMessageBytes = message_size(kMaxWaypoints);  ///< 258 (16 waypoints)
/// Largest message whose waypoint count byte can describe (255 waypoints): 3365 bytes.
constexpr std::size_t kMaxDescribableBytes = message_size(255);

/// Route flags (byte 1).
constexpr std::uint8_t kFlagStopAtEnd = 0x01;  ///< the profile ends at v = 0 on the last waypoint
constexpr std::uint8_t kFlagProfile = 0x02;    ///< the speed-profile limits are in use (else constant cruise speed)
constexpr std::uint8_t kFlagReservedMask = 0xFC;
/// Waypoint flags (waypoint byte 12).
constexpr std::uint8_t kWaypointReverse = 0x01;  ///< direction of travel at this waypoint: reverse
constexpr std::uint8_t kWaypointReservedMask = 0xFE;

/// Raw ranges (inclusive). Beyond them, and the "not available" patterns (all ones of an
/// unsigned field, the most negative value of a signed one) that they exclude, a field is OUT_OF_RANGE.
constexpr std::int32_t kPosRawMax = 8388607;         ///< +-8388.607 m at 1 mm (the POSE_XY range)
constexpr std::int32_t kPosRawMin = -8388608;
constexpr std::int16_t kHeadingRawMax = 31416;       ///< pi at 1e-4 rad
constexpr std::uint32_t kCurvatureRawMax = 10000000; ///< 10 1/m (1/m^2) at 1e-6
constexpr std::uint16_t kSpeedRawMax = 50000;        ///< 50 m/s at 1 mm/s
constexpr std::uint16_t kAccelRawMax = 20000;        ///< 20 m/s^2 (m/s^3) at 1 mm/s^2 (mm/s^3)

/// One waypoint as on the wire: position (1 mm), heading (1e-4 rad), speed cap (1 mm/s, 0 = none), flags.
struct WaypointRaw {
  std::int32_t x_mm{0};
  std::int32_t y_mm{0};
  std::int16_t heading_1e4_rad{0};
  std::uint16_t speed_cap_mm_s{0};
  std::uint8_t flags{0};
};

/// One route as on the wire, without freshness, CRC and tag (those are the message's, not the route's).
struct RouteRaw {
  std::uint16_t route_id{0};                 ///< 1 .. 65535 (0 means "no route" in ROUTE_STATUS)
  std::uint8_t flags{0};                     ///< kFlagStopAtEnd | kFlagProfile
  std::uint32_t kappa_max_1e6_per_m{0};      ///< (0, 10] 1/m
  std::uint32_t sigma_max_1e6_per_m2{0};     ///< (0, 10] 1/m^2
  std::uint16_t speed_mm_s{0};               ///< cruise speed, (0, 50] m/s
  std::uint16_t v_start_mm_s{0};             ///< [0, cruise] (profile)
  std::uint16_t accel_max_mm_s2{0};          ///< (0, 20] (profile)
  std::uint16_t decel_max_mm_s2{0};          ///< (0, 20] (profile)
  std::uint16_t jerk_max_mm_s3{0};           ///< (0, 20] (profile)
  std::uint16_t lat_accel_max_mm_s2{0};      ///< (0, 20] (profile)
  std::uint8_t n_waypoints{0};               ///< 2 .. kMaxWaypoints
  std::array<WaypointRaw, kMaxWaypoints> waypoints{};
};

/// Field offsets of the header (docs/protocol.md table).
namespace offset {
constexpr std::size_t kVersion = 0, kFlags = 1, kRouteId = 2, kNWaypoints = 4, kReserved = 5, kKappaMax = 6,
                      kSigmaMax = 10, kSpeed = 14, kVStart = 16, kAccelMax = 18, kDecelMax = 20, kJerkMax = 22,
                      kLatAccelMax = 24, kWaypoints = 26;
}  // namespace offset

/// Physical values of a raw route, in any Scalar (the ECU's planner input).
template <class S>
struct RouteLimits {
  S kappa_max_per_m, sigma_max_per_m2, speed_m_s, v_start_m_s, accel_max_m_s2, decel_max_m_s2, jerk_max_m_s3,
      lat_accel_max_m_s2;
  bool profile, stop_at_end;
};
/// Converts the raw limits to physical units (raw / 10^6 or raw / 10^3, no offset; one correctly rounded division each).
template <class S>
RouteLimits<S> limits_of(const RouteRaw& r) {
  return RouteLimits<S>{S(static_cast<std::int32_t>(r.kappa_max_1e6_per_m)) / S(1000000),
                        S(static_cast<std::int32_t>(r.sigma_max_1e6_per_m2)) / S(1000000),
                        S(static_cast<std::int32_t>(r.speed_mm_s)) / S(1000),
                        S(static_cast<std::int32_t>(r.v_start_mm_s)) / S(1000),
                        S(static_cast<std::int32_t>(r.accel_max_mm_s2)) / S(1000),
                        S(static_cast<std::int32_t>(r.decel_max_mm_s2)) / S(1000),
                        S(static_cast<std::int32_t>(r.jerk_max_mm_s3)) / S(1000),
                        S(static_cast<std::int32_t>(r.lat_accel_max_mm_s2)) / S(1000),
                        (r.flags & kFlagProfile) != 0U,
                        (r.flags & kFlagStopAtEnd) != 0U};
}

/// Range check of every field of a route (OUT_OF_RANGE, or TOO_MANY_WAYPOINTS for n > 16); O(n).
constexpr RouteResult check_ranges(const RouteRaw& r) {
  if (r.n_waypoints > kMaxWaypoints) return RouteResult::TooManyWaypoints;
  if (r.n_waypoints < kMinWaypoints) return RouteResult::OutOfRange;
  if (r.route_id == 0 || (r.flags & kFlagReservedMask) != 0U) return RouteResult::OutOfRange;
  if (r.kappa_max_1e6_per_m == 0 || r.kappa_max_1e6_per_m > kCurvatureRawMax) return RouteResult::OutOfRange;
  if (r.sigma_max_1e6_per_m2 == 0 || r.sigma_max_1e6_per_m2 > kCurvatureRawMax) return RouteResult::OutOfRange;
  if (r.speed_mm_s == 0 || r.speed_mm_s > kSpeedRawMax) return RouteResult::OutOfRange;
  const std::uint16_t prof[4] = {r.accel_max_mm_s2, r.decel_max_mm_s2, r.jerk_max_mm_s3, r.lat_accel_max_mm_s2};
  if ((r.flags & kFlagProfile) != 0U) {
    if (r.v_start_mm_s > r.speed_mm_s) return RouteResult::OutOfRange;
    for (std::uint16_t p : prof) {
      if (p == 0 || p > kAccelRawMax) return RouteResult::OutOfRange;
    }
  } else {
    // Constant cruise speed (today's behaviour): the profile fields and STOP_AT_END must be zero.
    if ((r.flags & kFlagStopAtEnd) != 0U || r.v_start_mm_s != 0) return RouteResult::OutOfRange;
    for (std::uint16_t p : prof) {
      if (p != 0) return RouteResult::OutOfRange;
    }
  }
  for (std::size_t i = 0; i < r.n_waypoints; ++i) {
    const WaypointRaw& w = r.waypoints[i];
    if (w.x_mm < kPosRawMin || w.x_mm > kPosRawMax || w.y_mm < kPosRawMin || w.y_mm > kPosRawMax) {
      return RouteResult::OutOfRange;
    }
    if (w.heading_1e4_rad < -kHeadingRawMax || w.heading_1e4_rad > kHeadingRawMax) return RouteResult::OutOfRange;
    if (w.speed_cap_mm_s > kSpeedRawMax || (w.flags & kWaypointReservedMask) != 0U) return RouteResult::OutOfRange;
  }
  return RouteResult::Accepted;
}

namespace detail {
/// Writes one waypoint record (13 bytes) at p.
constexpr void put_waypoint(std::uint8_t* p, const WaypointRaw& w) {
  put_u32_le(p, static_cast<std::uint32_t>(w.x_mm));
  put_u32_le(p + 4, static_cast<std::uint32_t>(w.y_mm));
  put_u16_le(p + 8, static_cast<std::uint16_t>(w.heading_1e4_rad));
  put_u16_le(p + 10, w.speed_cap_mm_s);
  p[12] = w.flags;
}
/// Writes the message for header r and n waypoints at wps, UNCHECKED (any n, any value):
/// header, waypoints, freshness, CRC-32, and a zero tag. The test and tool path for
/// deliberately bad routes; returns the size, or 0 if cap is too small. O(size).
constexpr std::size_t write_message(const RouteRaw& r, const WaypointRaw* wps, std::size_t n, std::uint32_t freshness,
                                    std::uint8_t* out, std::size_t cap) {
  const std::size_t size = message_size(n);
  if (size > cap || n > 255) return 0;
  out[offset::kVersion] = kFormatVersion;
  out[offset::kFlags] = r.flags;
  put_u16_le(out + offset::kRouteId, r.route_id);
  out[offset::kNWaypoints] = static_cast<std::uint8_t>(n);
  out[offset::kReserved] = 0;
  put_u32_le(out + offset::kKappaMax, r.kappa_max_1e6_per_m);
  put_u32_le(out + offset::kSigmaMax, r.sigma_max_1e6_per_m2);
  put_u16_le(out + offset::kSpeed, r.speed_mm_s);
  put_u16_le(out + offset::kVStart, r.v_start_mm_s);
  put_u16_le(out + offset::kAccelMax, r.accel_max_mm_s2);
  put_u16_le(out + offset::kDecelMax, r.decel_max_mm_s2);
  put_u16_le(out + offset::kJerkMax, r.jerk_max_mm_s3);
  put_u16_le(out + offset::kLatAccelMax, r.lat_accel_max_mm_s2);
  for (std::size_t i = 0; i < n; ++i) put_waypoint(out + offset::kWaypoints + kWaypointBytes * i, wps[i]);
  const std::size_t fv_at = offset::kWaypoints + kWaypointBytes * n;
  put_u32_le(out + fv_at, freshness);
  put_u32_le(out + fv_at + kFreshnessBytes, crc32_iso_hdlc(out, fv_at + kFreshnessBytes));
  for (std::size_t i = 0; i < kTagBytes; ++i) out[fv_at + kFreshnessBytes + kCrcBytes + i] = 0;
  return size;
}
}  // namespace detail

/// Encodes a range-checked route with its freshness into out (tag left zero: seal_route
/// fills it). Accepted and *size_out = message size, or the check's result (nothing
/// meaningful written) / BAD_LENGTH if cap is too small. O(size).
constexpr RouteResult encode_route(const RouteRaw& r, std::uint32_t freshness, std::uint8_t* out, std::size_t cap,
                                   std::size_t& size_out) {
  const RouteResult c = check_ranges(r);
  if (c != RouteResult::Accepted) return c;
  const std::size_t n = detail::write_message(r, r.waypoints.data(), r.n_waypoints, freshness, out, cap);
  if (n == 0) return RouteResult::BadLength;
  size_out = n;
  return RouteResult::Accepted;
}

/// The authentication parameters of the route channel (SecOC style).
struct SecOcParams {
  std::uint8_t key_slot{0};   ///< key slot of the authenticator (HSM) holding the route key
  std::uint16_t data_id{0};   ///< SecOC Data ID: the ISO-TP request CAN id, first in the MAC input
};

/// The MAC input of a message of len bytes: Data ID (2 bytes LE, in scratch) || bytes [0, len - 16).
inline void mac_input(const std::uint8_t* msg, std::size_t len, const SecOcParams& p, std::uint8_t (&scratch)[2],
                      ConstBytes (&parts)[2]) {
  put_u16_le(scratch, p.data_id);
  parts[0] = ConstBytes{scratch, 2};
  parts[1] = ConstBytes{msg, len - kTagBytes};
}

/// Computes the tag of an encoded message of len bytes into its last 16 bytes with
/// auth.compute(slot, parts, n_parts, tag) (one CMAC over len + 2 bytes). Ok, or the authenticator's error.
template <class Auth>
Status seal_route(std::uint8_t* msg, std::size_t len, const Auth& auth, const SecOcParams& p) {
  if (len < kMinMessageBytes) return Status::InvalidArgument;
  std::uint8_t scratch[2];
  ConstBytes parts[2];
  mac_input(msg, len, p, scratch, parts);
  return auth.compute(p.key_slot, parts, 2, msg + len - kTagBytes);
}

/// Structural checks and decode without authentication: length (BAD_LENGTH), version
/// (BAD_VERSION), CRC-32 (BAD_CRC), count (TOO_MANY_WAYPOINTS), then ranges (OUT_OF_RANGE).
/// On ACCEPTED writes out and freshness_out; otherwise writes nothing. O(len).
constexpr RouteResult decode_route(const std::uint8_t* msg, std::size_t len, RouteRaw& out,
                                   std::uint32_t& freshness_out) {
  if (msg == nullptr || len < kMinMessageBytes) return RouteResult::BadLength;
  if (msg[offset::kVersion] != kFormatVersion) return RouteResult::BadVersion;
  const std::size_t n = msg[offset::kNWaypoints];
  if (len != message_size(n)) return RouteResult::BadLength;
  const std::size_t fv_at = offset::kWaypoints + kWaypointBytes * n;
  if (crc32_iso_hdlc(msg, fv_at + kFreshnessBytes) != get_u32_le(msg + fv_at + kFreshnessBytes)) {
    return RouteResult::BadCrc;
  }
  if (n > kMaxWaypoints) return RouteResult::TooManyWaypoints;
  if (msg[offset::kReserved] != 0) return RouteResult::OutOfRange;
  RouteRaw r{};
  r.flags = msg[offset::kFlags];
  r.route_id = get_u16_le(msg + offset::kRouteId);
  r.n_waypoints = static_cast<std::uint8_t>(n);
  r.kappa_max_1e6_per_m = get_u32_le(msg + offset::kKappaMax);
  r.sigma_max_1e6_per_m2 = get_u32_le(msg + offset::kSigmaMax);
  r.speed_mm_s = get_u16_le(msg + offset::kSpeed);
  r.v_start_mm_s = get_u16_le(msg + offset::kVStart);
  r.accel_max_mm_s2 = get_u16_le(msg + offset::kAccelMax);
  r.decel_max_mm_s2 = get_u16_le(msg + offset::kDecelMax);
  r.jerk_max_mm_s3 = get_u16_le(msg + offset::kJerkMax);
  r.lat_accel_max_mm_s2 = get_u16_le(msg + offset::kLatAccelMax);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = msg + offset::kWaypoints + kWaypointBytes * i;
    WaypointRaw& w = r.waypoints[i];
    w.x_mm = as_i32(get_u32_le(p));
    w.y_mm = as_i32(get_u32_le(p + 4));
    w.heading_1e4_rad = as_i16(get_u16_le(p + 8));
    w.speed_cap_mm_s = get_u16_le(p + 10);
    w.flags = p[12];
  }
  const RouteResult c = check_ranges(r);
  if (c != RouteResult::Accepted) return c;
  out = r;
  freshness_out = get_u32_le(msg + fv_at);
  return RouteResult::Accepted;
}

/// The whole receive check of a secured route message, in this order: length, version,
/// CRC-32, waypoint count (decode_route's structure checks); the CMAC tag through
/// auth.verify (AUTH_FAILED; SECURITY_UNAVAILABLE when the authenticator has no key);
/// freshness > last_freshness (REPLAYED); ranges (OUT_OF_RANGE). On ACCEPTED writes out and
/// freshness_out (the caller persists it when it applies the route); otherwise nothing. O(len).
template <class Auth>
RouteResult verify_route(const std::uint8_t* msg, std::size_t len, const Auth& auth, const SecOcParams& p,
                         std::uint32_t last_freshness, RouteRaw& out, std::uint32_t& freshness_out) {
  if (msg == nullptr || len < kMinMessageBytes) return RouteResult::BadLength;
  if (msg[offset::kVersion] != kFormatVersion) return RouteResult::BadVersion;
  const std::size_t n = msg[offset::kNWaypoints];
  if (len != message_size(n)) return RouteResult::BadLength;
  const std::size_t fv_at = offset::kWaypoints + kWaypointBytes * n;
  if (crc32_iso_hdlc(msg, fv_at + kFreshnessBytes) != get_u32_le(msg + fv_at + kFreshnessBytes)) {
    return RouteResult::BadCrc;
  }
  if (n > kMaxWaypoints) return RouteResult::TooManyWaypoints;
  std::uint8_t scratch[2];
  ConstBytes parts[2];
  mac_input(msg, len, p, scratch, parts);
  const Status v = auth.verify(p.key_slot, parts, 2, msg + len - kTagBytes, kTagBytes);
  if (v == Status::NotReady) return RouteResult::SecurityUnavailable;
  if (v != Status::Ok) return RouteResult::AuthFailed;
  if (get_u32_le(msg + fv_at) <= last_freshness) return RouteResult::Replayed;
  return decode_route(msg, len, out, freshness_out);
}

}  // namespace route
}  // namespace ztrack
