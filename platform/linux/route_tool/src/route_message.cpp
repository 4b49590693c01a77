// Building, printing and parsing route messages (see route_message.hpp).
#include "ztrack/route_tool/route_message.hpp"

#include <cstdio>

#include "ztrack/route_tool/route_status.hpp"

namespace ztrack {
namespace route_tool {

route::SecOcParams route_secoc_params() { return route::SecOcParams{kRouteKeySlot, kRouteRequestId}; }

bool build_message(const route::RouteRaw& r, std::uint32_t freshness, const hal::MessageAuthenticator& auth,
                   std::vector<std::uint8_t>& out, std::string& error) {
  std::vector<std::uint8_t> buf(route::kMaxMessageBytes);
  std::size_t n = 0;
  const route::RouteResult c = route::encode_route(r, freshness, buf.data(), buf.size(), n);
  if (c != route::RouteResult::Accepted) {
    error = std::string("route does not encode: ") + route::to_string(c);
    return false;
  }
  const Status s = route::seal_route(buf.data(), n, auth, route_secoc_params());
  if (s != Status::Ok) {
    error = std::string("cannot compute the route's CMAC: ") + to_string(s) +
            (s == Status::NotReady ? " (no key loaded)" : "");
    return false;
  }
  buf.resize(n);
  out = buf;
  return true;
}

std::string to_hex(const std::vector<std::uint8_t>& bytes) {
  std::string s;
  s.reserve(bytes.size() * 3);
  char b[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(b, sizeof b, i == 0 ? "%02x" : " %02x", bytes[i]);
    s += b;
  }
  return s;
}

bool parse_hex(const std::string& text, std::vector<std::uint8_t>& out) {
  std::vector<std::uint8_t> v;
  int hi = -1;
  for (const char c : text) {
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (hi >= 0) return false;  // a lone digit
      continue;
    } else {
      return false;
    }
    if (hi < 0) {
      hi = d;
    } else {
      v.push_back(static_cast<std::uint8_t>(hi * 16 + d));
      hi = -1;
    }
  }
  if (hi >= 0) return false;
  out = v;
  return true;
}

std::string describe_message(const std::vector<std::uint8_t>& msg) {
  std::string s;
  char b[200];
  route::RouteRaw r{};
  std::uint32_t fv = 0;
  const route::RouteResult d = route::decode_route(msg.data(), msg.size(), r, fv);
  std::snprintf(b, sizeof b, "bytes=%zu decode=%s\n", msg.size(), route::to_string(d));
  s += b;
  if (d != route::RouteResult::Accepted) return s;
  const route::RouteLimits<double> l = route::limits_of<double>(r);
  std::snprintf(b, sizeof b, "route_id=%u flags=0x%02x waypoints=%u freshness=%u\n", r.route_id, r.flags,
                r.n_waypoints, fv);
  s += b;
  std::snprintf(b, sizeof b, "kappa_max_per_m=%.6f sigma_max_per_m2=%.6f speed_m_s=%.3f\n", l.kappa_max_per_m,
                l.sigma_max_per_m2, l.speed_m_s);
  s += b;
  if (l.profile) {
    std::snprintf(b, sizeof b,
                  "profile: v_start_m_s=%.3f accel_max_m_s2=%.3f decel_max_m_s2=%.3f jerk_max_m_s3=%.3f "
                  "lat_accel_max_m_s2=%.3f stop_at_end=%d\n",
                  l.v_start_m_s, l.accel_max_m_s2, l.decel_max_m_s2, l.jerk_max_m_s3, l.lat_accel_max_m_s2,
                  l.stop_at_end ? 1 : 0);
    s += b;
  }
  for (std::size_t i = 0; i < r.n_waypoints; ++i) {
    const route::WaypointRaw& w = r.waypoints[i];
    std::snprintf(b, sizeof b, "waypoint %zu: x_m=%.3f y_m=%.3f heading_rad=%.4f speed_cap_m_s=%.3f reverse=%d\n", i,
                  w.x_mm / 1000.0, w.y_mm / 1000.0, w.heading_1e4_rad / 1e4, w.speed_cap_mm_s / 1000.0,
                  (w.flags & route::kWaypointReverse) != 0 ? 1 : 0);
    s += b;
  }
  const std::size_t crc_at = msg.size() - route::kTagBytes - route::kCrcBytes;
  std::snprintf(b, sizeof b, "crc32=0x%08x tag=", route::get_u32_le(msg.data() + crc_at));
  s += b;
  for (std::size_t i = msg.size() - route::kTagBytes; i < msg.size(); ++i) {
    std::snprintf(b, sizeof b, "%02x", msg[i]);
    s += b;
  }
  s += "\n";
  return s;
}

}  // namespace route_tool
}  // namespace ztrack
