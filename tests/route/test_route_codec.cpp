// The route message codec: the documented byte layout (docs/protocol.md "Routes"), round
// trips over every waypoint count and the fields' extremes, and each rejection with its
// code (BAD_LENGTH, BAD_VERSION, BAD_CRC, TOO_MANY_WAYPOINTS, OUT_OF_RANGE incl. the
// "not available" raw patterns); a rejected message leaves the caller's route untouched.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "CppUTest/TestHarness.h"

#include "route_samples.hpp"
#include "ztrack/route/route_codec.hpp"

namespace zr = ztrack::route;
using route_samples::paper_route;
using route_samples::same_route;

namespace {
/// A sentinel route the rejections must leave as it is.
zr::RouteRaw sentinel() {
  zr::RouteRaw r = paper_route();
  r.route_id = 777;
  return r;
}
/// Decodes and checks that the result is want and, unless ACCEPTED, that out is untouched.
void expect_decode(const std::uint8_t* msg, std::size_t len, zr::RouteResult want) {
  zr::RouteRaw out = sentinel();
  std::uint32_t fv = 0xDEADBEEF;
  const zr::RouteResult got = zr::decode_route(msg, len, out, fv);
  STRCMP_EQUAL(zr::to_string(want), zr::to_string(got));
  if (want != zr::RouteResult::Accepted) {
    CHECK(same_route(out, sentinel()));
    UNSIGNED_LONGS_EQUAL(0xDEADBEEFUL, fv);
  }
}
/// Writes route r UNCHECKED (valid CRC) and expects decode to give want.
void expect_raw(const zr::RouteRaw& r, zr::RouteResult want) {
  std::uint8_t buf[zr::kMaxDescribableBytes];
  const std::size_t n = zr::detail::write_message(r, r.waypoints.data(), r.n_waypoints, 1, buf, sizeof buf);
  CHECK(n > 0);
  expect_decode(buf, n, want);
  std::size_t size = 0;  // the encoder refuses the same route with the same code
  if (want != zr::RouteResult::Accepted) STRCMP_EQUAL(zr::to_string(want), zr::to_string(zr::encode_route(r, 1, buf, sizeof buf, size)));
}
}  // namespace

TEST_GROUP(RouteCodec){};

TEST(RouteCodec, SizesAre50Plus13PerWaypoint) {
  UNSIGNED_LONGS_EQUAL(50, zr::kMinMessageBytes);
  UNSIGNED_LONGS_EQUAL(76, zr::message_size(2));
  UNSIGNED_LONGS_EQUAL(258, zr::kMaxMessageBytes);
}

TEST(RouteCodec, ByteLayoutOfThePaperRoute) {
  const zr::RouteRaw r = paper_route();
  std::uint8_t m[zr::kMaxMessageBytes];
  std::size_t n = 0;
  CHECK(zr::encode_route(r, 0x01020304U, m, sizeof m, n) == zr::RouteResult::Accepted);
  UNSIGNED_LONGS_EQUAL(89, n);  // 26 + 3 x 13 + 24
  const std::uint8_t header[26] = {1, 0, 42, 0, 3, 0, 0x40, 0x0D, 0x03, 0x00, 0x50, 0xC3, 0, 0, 0x88, 0x13,
                                   0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  MEMCMP_EQUAL(header, m, 26);
  // waypoint 1: x = 30000 mm, y = 5000 mm, heading -23562 (0xA3F6), no cap, forward
  const std::uint8_t wp1[13] = {0x30, 0x75, 0, 0, 0x88, 0x13, 0, 0, 0xF6, 0xA3, 0, 0, 0};
  MEMCMP_EQUAL(wp1, m + 26 + 13, 13);
  // waypoint 2: speed cap 3000 mm/s at bytes 10..11
  BYTES_EQUAL(0xB8, m[26 + 26 + 10]);
  BYTES_EQUAL(0x0B, m[26 + 26 + 11]);
  const std::uint8_t fv[4] = {0x04, 0x03, 0x02, 0x01};
  MEMCMP_EQUAL(fv, m + 65, 4);
  const std::uint32_t crc = zr::crc32_iso_hdlc(m, 69);
  UNSIGNED_LONGS_EQUAL(crc, zr::get_u32_le(m + 69));
  for (std::size_t i = 73; i < 89; ++i) BYTES_EQUAL(0, m[i]);  // tag: seal_route's
}

TEST(RouteCodec, RoundTripEveryWaypointCountAndExtremes) {
  route_samples::Lcg g{12345};
  std::uint8_t m[zr::kMaxMessageBytes];
  for (int rep = 0; rep < 400; ++rep) {
    const std::uint8_t n = static_cast<std::uint8_t>(2 + rep % 15);
    const zr::RouteRaw r = route_samples::random_route(g, n);
    const std::uint32_t fv = static_cast<std::uint32_t>(g.next());
    std::size_t size = 0;
    CHECK(zr::encode_route(r, fv, m, sizeof m, size) == zr::RouteResult::Accepted);
    UNSIGNED_LONGS_EQUAL(zr::message_size(n), size);
    zr::RouteRaw back{};
    std::uint32_t fv_back = 0;
    CHECK(zr::decode_route(m, size, back, fv_back) == zr::RouteResult::Accepted);
    CHECK(same_route(r, back));
    UNSIGNED_LONGS_EQUAL(fv, fv_back);
  }
}

TEST(RouteCodec, PhysicalLimitsInDoubleAndFloat) {
  zr::RouteRaw r = paper_route();
  r.flags = zr::kFlagProfile | zr::kFlagStopAtEnd;
  r.accel_max_mm_s2 = 1500;
  r.decel_max_mm_s2 = 2000;
  r.jerk_max_mm_s3 = 2000;
  r.lat_accel_max_mm_s2 = 2000;
  const zr::RouteLimits<double> d = zr::limits_of<double>(r);
  DOUBLES_EQUAL(0.2, d.kappa_max_per_m, 1e-9);
  DOUBLES_EQUAL(0.05, d.sigma_max_per_m2, 1e-9);
  DOUBLES_EQUAL(5.0, d.speed_m_s, 1e-9);
  DOUBLES_EQUAL(1.5, d.accel_max_m_s2, 1e-9);
  CHECK(d.profile && d.stop_at_end);
  const zr::RouteLimits<float> f = zr::limits_of<float>(r);
  DOUBLES_EQUAL(2.0, static_cast<double>(f.lat_accel_max_m_s2), 1e-6);
}

TEST(RouteCodec, BadLengthShortLongAndTruncated) {
  std::uint8_t m[zr::kMaxMessageBytes + 8] = {};
  std::size_t n = 0;
  CHECK(zr::encode_route(paper_route(), 1, m, sizeof m, n) == zr::RouteResult::Accepted);
  expect_decode(m, n, zr::RouteResult::Accepted);
  for (std::size_t len = 0; len < n; ++len) expect_decode(m, len, len == 0 ? zr::RouteResult::BadLength
                                                                             : zr::RouteResult::BadLength);
  expect_decode(m, n + 1, zr::RouteResult::BadLength);
  expect_decode(nullptr, n, zr::RouteResult::BadLength);
  std::size_t small = 0;
  CHECK(zr::encode_route(paper_route(), 1, m, 88, small) == zr::RouteResult::BadLength);
}

TEST(RouteCodec, BadVersion) {
  std::uint8_t m[zr::kMaxMessageBytes];
  std::size_t n = 0;
  CHECK(zr::encode_route(paper_route(), 1, m, sizeof m, n) == zr::RouteResult::Accepted);
  m[0] = 2;
  expect_decode(m, n, zr::RouteResult::BadVersion);
}

TEST(RouteCodec, EveryFlippedBitIsRejectedMostlyAsBadCrc) {
  std::uint8_t m[zr::kMaxMessageBytes];
  std::size_t n = 0;
  CHECK(zr::encode_route(paper_route(), 9, m, sizeof m, n) == zr::RouteResult::Accepted);
  for (std::size_t byte = 0; byte < n - zr::kTagBytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      m[byte] = static_cast<std::uint8_t>(m[byte] ^ (1U << bit));
      const zr::RouteResult want = byte == zr::offset::kVersion       ? zr::RouteResult::BadVersion
                                   : byte == zr::offset::kNWaypoints ? zr::RouteResult::BadLength
                                                                     : zr::RouteResult::BadCrc;
      expect_decode(m, n, want);
      m[byte] = static_cast<std::uint8_t>(m[byte] ^ (1U << bit));
    }
  }
  expect_decode(m, n, zr::RouteResult::Accepted);  // the tag bytes are not the codec's: decode ignores them
}

TEST(RouteCodec, SeventeenWaypointsIsTooManyWaypoints) {
  zr::RouteRaw r = paper_route();
  zr::WaypointRaw wps[17];
  for (int i = 0; i < 17; ++i) wps[i] = zr::WaypointRaw{i * 10000, 0, 0, 0, 0};
  std::uint8_t m[zr::kMaxDescribableBytes];
  const std::size_t n = zr::detail::write_message(r, wps, 17, 1, m, sizeof m);
  UNSIGNED_LONGS_EQUAL(271, n);
  expect_decode(m, n, zr::RouteResult::TooManyWaypoints);
  r.n_waypoints = 17;
  std::size_t size = 0;
  CHECK(zr::encode_route(r, 1, m, sizeof m, size) == zr::RouteResult::TooManyWaypoints);
}

TEST(RouteCodec, OutOfRangeFieldsAndNotAvailablePatterns) {
  using R = zr::RouteResult;
  const zr::RouteRaw base = paper_route();
  expect_raw(base, R::Accepted);
  zr::RouteRaw r = base;
  r.n_waypoints = 1;
  expect_raw(r, R::OutOfRange);
  r = base; r.n_waypoints = 0; expect_raw(r, R::OutOfRange);
  r = base; r.route_id = 0; expect_raw(r, R::OutOfRange);
  r = base; r.flags = 0x04; expect_raw(r, R::OutOfRange);
  r = base; r.kappa_max_1e6_per_m = 0; expect_raw(r, R::OutOfRange);
  r = base; r.kappa_max_1e6_per_m = zr::kCurvatureRawMax + 1; expect_raw(r, R::OutOfRange);
  r = base; r.kappa_max_1e6_per_m = 0xFFFFFFFFU; expect_raw(r, R::OutOfRange);
  r = base; r.sigma_max_1e6_per_m2 = 0xFFFFFFFFU; expect_raw(r, R::OutOfRange);
  r = base; r.speed_mm_s = 0; expect_raw(r, R::OutOfRange);
  r = base; r.speed_mm_s = 0xFFFF; expect_raw(r, R::OutOfRange);
  r = base; r.speed_mm_s = zr::kSpeedRawMax + 1; expect_raw(r, R::OutOfRange);
  // without the PROFILE flag: the profile fields and STOP_AT_END must be zero
  r = base; r.accel_max_mm_s2 = 1000; expect_raw(r, R::OutOfRange);
  r = base; r.v_start_mm_s = 1; expect_raw(r, R::OutOfRange);
  r = base; r.flags = zr::kFlagStopAtEnd; expect_raw(r, R::OutOfRange);
  zr::RouteRaw p = base;
  p.flags = zr::kFlagProfile | zr::kFlagStopAtEnd;
  p.accel_max_mm_s2 = p.decel_max_mm_s2 = p.jerk_max_mm_s3 = p.lat_accel_max_mm_s2 = 2000;
  expect_raw(p, R::Accepted);
  r = p; r.v_start_mm_s = static_cast<std::uint16_t>(r.speed_mm_s + 1); expect_raw(r, R::OutOfRange);
  r = p; r.v_start_mm_s = r.speed_mm_s; expect_raw(r, R::Accepted);
  r = p; r.jerk_max_mm_s3 = 0; expect_raw(r, R::OutOfRange);
  r = p; r.decel_max_mm_s2 = 0xFFFF; expect_raw(r, R::OutOfRange);
  r = p; r.lat_accel_max_mm_s2 = zr::kAccelRawMax + 1; expect_raw(r, R::OutOfRange);
  r = p; r.accel_max_mm_s2 = zr::kAccelRawMax; expect_raw(r, R::Accepted);
  // waypoints: position, heading, speed cap, reserved flags, "not available" patterns
  r = base; r.waypoints[1].x_mm = zr::kPosRawMax + 1; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[1].y_mm = zr::kPosRawMin - 1; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[2].x_mm = static_cast<std::int32_t>(0x80000000U - 0x100000000LL); expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[2].y_mm = -1; expect_raw(r, R::Accepted);
  r = base; r.waypoints[0].heading_1e4_rad = -32768; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[0].heading_1e4_rad = 31417; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[0].heading_1e4_rad = -31416; expect_raw(r, R::Accepted);
  r = base; r.waypoints[1].speed_cap_mm_s = 0xFFFF; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[1].flags = 0x02; expect_raw(r, R::OutOfRange);
  r = base; r.waypoints[1].flags = zr::kWaypointReverse; expect_raw(r, R::Accepted);
}

TEST(RouteCodec, ReservedHeaderByteIsOutOfRange) {
  std::uint8_t m[zr::kMaxMessageBytes];
  std::size_t n = 0;
  CHECK(zr::encode_route(paper_route(), 1, m, sizeof m, n) == zr::RouteResult::Accepted);
  m[zr::offset::kReserved] = 1;
  zr::put_u32_le(m + n - 20, zr::crc32_iso_hdlc(m, n - 20));
  expect_decode(m, n, zr::RouteResult::OutOfRange);
}

TEST(RouteCodec, ResultNamesAreTheDbcNames) {
  const char* names[] = {"ACCEPTED", "BAD_CRC", "BAD_LENGTH", "TOO_MANY_WAYPOINTS", "OUT_OF_RANGE", "INFEASIBLE",
                         "BUSY", "AUTH_FAILED", "REPLAYED", "BAD_VERSION", "TRANSPORT_ERROR", "SECURITY_UNAVAILABLE"};
  UNSIGNED_LONGS_EQUAL(zr::kRouteResultCount, sizeof names / sizeof names[0]);
  for (std::uint8_t i = 0; i < zr::kRouteResultCount; ++i) {
    STRCMP_EQUAL(names[i], zr::to_string(static_cast<zr::RouteResult>(i)));
  }
  STRCMP_EQUAL("UNKNOWN", zr::to_string(static_cast<zr::RouteResult>(zr::kRouteResultCount)));
}

TEST(RouteCodec, DbcFragmentValueTableMatchesTheResultNames) {
  std::ifstream in(ZTRACK_ROUTE_DBC_FRAGMENT);
  CHECK(in.is_open());
  std::string line, table;
  while (std::getline(in, line)) {
    if (line.rfind("VAL_ 530 ROUTE_RESULT ", 0) == 0) table = line;
  }
  std::string want = "VAL_ 530 ROUTE_RESULT";
  for (std::uint8_t i = 0; i < zr::kRouteResultCount; ++i) {
    want += " " + std::to_string(i) + " \"" + zr::to_string(static_cast<zr::RouteResult>(i)) + "\"";
  }
  want += " ;";
  STRCMP_EQUAL(want.c_str(), table.c_str());
}
