// The route file of ztrack-route (see route_file.hpp, docs/routes-tool.md).
#include "ztrack/route_tool/route_file.hpp"

#include <cmath>

#include "ztrack/config/json_fields.hpp"

namespace ztrack {
namespace route_tool {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string resolve(const std::string& base_dir, const std::string& name) {
  if (name.empty() || name[0] == '/' || base_dir.empty()) return name;
  return base_dir + "/" + name;
}

// One limit in physical units into a raw field: (0, hi] (or [0, hi] if zero_ok), then the
// rounded count must be >= 1 (or >= 0).
template <class Raw>
bool limit(config::JsonFields& f, const char* key, double scale, double hi, bool zero_ok, const char* range_text,
           Raw& out) {
  double x = 0.0;
  if (!f.number(key, x, true, 0.0, hi, !zero_ok, range_text)) return false;
  long long raw = 0;
  if (!to_raw(x, scale, zero_ok ? 0 : 1, static_cast<long long>(std::llround(hi * scale)), raw)) {
    f.fail(f.name(key) + " must be " + range_text + " (rounds to 0 at its resolution)");
    return false;
  }
  out = static_cast<Raw>(raw);
  return true;
}

bool waypoint(config::JsonFields& f, const nlohmann::json& w, std::size_t i, route::WaypointRaw& out) {
  const std::string name = f.name("waypoints") + "[" + std::to_string(i) + "]";
  if (!w.is_array() || w.size() < 3 || w.size() > 5) {
    f.fail(name + " must be [x_m, y_m, heading_rad] with optional speed_cap_m_s and reverse");
    return false;
  }
  for (std::size_t k = 0; k < 4 && k < w.size(); ++k) {
    if (!w[k].is_number() || !std::isfinite(w[k].get<double>())) {
      f.fail(name + "[" + std::to_string(k) + "] must be a finite number");
      return false;
    }
  }
  long long raw = 0;
  if (!to_raw(w[0].get<double>(), 1000.0, route::kPosRawMin, route::kPosRawMax, raw)) {
    f.fail(name + "[0] (x_m) must be in [-8388.608, 8388.607]");
    return false;
  }
  out.x_mm = static_cast<std::int32_t>(raw);
  if (!to_raw(w[1].get<double>(), 1000.0, route::kPosRawMin, route::kPosRawMax, raw)) {
    f.fail(name + "[1] (y_m) must be in [-8388.608, 8388.607]");
    return false;
  }
  out.y_mm = static_cast<std::int32_t>(raw);
  (void)to_raw(wrap_heading_rad(w[2].get<double>()), 1e4, -route::kHeadingRawMax, route::kHeadingRawMax, raw);
  out.heading_1e4_rad = static_cast<std::int16_t>(raw);
  out.speed_cap_mm_s = 0;
  if (w.size() >= 4 && !to_raw(w[3].get<double>(), 1000.0, 0, route::kSpeedRawMax, raw)) {
    f.fail(name + "[3] (speed_cap_m_s) must be in [0, 50] (0: no cap)");
    return false;
  }
  if (w.size() >= 4) out.speed_cap_mm_s = static_cast<std::uint16_t>(raw);
  out.flags = 0;
  if (w.size() == 5) {
    if (!w[4].is_boolean()) {
      f.fail(name + "[4] (reverse) must be true or false");
      return false;
    }
    if (w[4].get<bool>()) out.flags = route::kWaypointReverse;
  }
  return true;
}

}  // namespace

bool to_raw(double x, double scale, long long lo, long long hi, long long& out) {
  if (!std::isfinite(x)) return false;
  const double r = std::round(x * scale);
  if (!(r >= static_cast<double>(lo) && r <= static_cast<double>(hi))) return false;
  out = static_cast<long long>(r);
  return true;
}

double wrap_heading_rad(double psi_rad) {
  double p = std::fmod(psi_rad, 2.0 * kPi);
  if (p > kPi) p -= 2.0 * kPi;
  if (p < -kPi) p += 2.0 * kPi;
  return p;
}

bool parse_route_json(const std::string& text, const std::string& base_dir, RouteFile& out, std::string& error) {
  error.clear();
  nlohmann::json doc;
  if (!config::parse_json_object(text, "route", doc, error)) return false;
  config::JsonFields top(doc, "", "route", error);
  RouteFile rf;
  route::RouteRaw& r = rf.raw;
  double id = 0.0;
  top.integer("route_id", id, true, 1.0, 65535.0, "an integer in [1, 65535]");
  r.route_id = static_cast<std::uint16_t>(id);
  const nlohmann::json* lim = top.object("limits", true);
  if (lim != nullptr) {
    config::JsonFields l = top.child(*lim, "limits");
    limit(l, "kappa_max_per_m", 1e6, 10.0, false, "in (0, 10] 1/m", r.kappa_max_1e6_per_m);
    limit(l, "sigma_max_per_m2", 1e6, 10.0, false, "in (0, 10] 1/m^2", r.sigma_max_1e6_per_m2);
    limit(l, "speed_m_s", 1e3, 50.0, false, "in (0, 50] m/s", r.speed_mm_s);
    if (l.ok() && l.has("profile")) {
      const nlohmann::json* pr = l.object("profile", true);
      if (pr != nullptr) {
        config::JsonFields p = l.child(*pr, "profile");
        r.flags = static_cast<std::uint8_t>(r.flags | route::kFlagProfile);
        const double v_max = r.speed_mm_s / 1000.0;
        limit(p, "v_start_m_s", 1e3, v_max, true, "in [0, limits.speed_m_s]", r.v_start_mm_s);
        limit(p, "accel_max_m_s2", 1e3, 20.0, false, "in (0, 20] m/s^2", r.accel_max_mm_s2);
        limit(p, "decel_max_m_s2", 1e3, 20.0, false, "in (0, 20] m/s^2", r.decel_max_mm_s2);
        limit(p, "jerk_max_m_s3", 1e3, 20.0, false, "in (0, 20] m/s^3", r.jerk_max_mm_s3);
        limit(p, "lat_accel_max_m_s2", 1e3, 20.0, false, "in (0, 20] m/s^2", r.lat_accel_max_mm_s2);
        bool stop = false;
        p.boolean("stop_at_end", stop, false);
        if (stop) r.flags = static_cast<std::uint8_t>(r.flags | route::kFlagStopAtEnd);
      }
    }
  }
  if (top.ok()) {
    if (!top.has("waypoints") || !top.at("waypoints").is_array()) {
      top.fail("waypoints must be an array of [x_m, y_m, heading_rad(, speed_cap_m_s, reverse)]");
    } else {
      const nlohmann::json& wps = top.at("waypoints");
      if (wps.size() < route::kMinWaypoints || wps.size() > route::kMaxWaypoints) {
        top.fail("waypoints must hold 2 to 16 waypoints (got " + std::to_string(wps.size()) + ")");
      } else {
        r.n_waypoints = static_cast<std::uint8_t>(wps.size());
        for (std::size_t i = 0; i < wps.size() && top.ok(); ++i) waypoint(top, wps[i], i, r.waypoints[i]);
      }
    }
  }
  std::string key, counter;
  top.string("key_file", key, false);
  top.string("counter_file", counter, false);
  if (!top.ok()) return false;
  if (route::check_ranges(r) != route::RouteResult::Accepted) {
    error = std::string("route: the fields fail the codec's range check (") + route::to_string(route::check_ranges(r)) +
            ")";
    return false;
  }
  rf.key_file = resolve(base_dir, key);
  rf.counter_file = resolve(base_dir, counter);
  out = rf;
  return true;
}

bool load_route_file(const std::string& path, RouteFile& out, std::string& error) {
  std::string text;
  if (!config::read_text_file(path, "route", text, error)) return false;
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash == 0 ? 1 : slash);
  return parse_route_json(text, dir, out, error);
}

}  // namespace route_tool
}  // namespace ztrack
