// The route file of ztrack-route (docs/routes-tool.md): a JSON document with the route id,
// the planning limits, up to 16 oriented waypoints and the paths of the planner's key and
// freshness counter files, read field by field (messages name the field) and converted to
// the raw wire integers of the route codec (core/include/ztrack/route/route_codec.hpp).
// Host code.
#pragma once

#include <string>

#include "ztrack/route/route_codec.hpp"

namespace ztrack {
namespace route_tool {

/// One route as read from its file: the raw route and where its secrets live.
struct RouteFile {
  route::RouteRaw raw{};
  std::string key_file;      ///< "key_file" (resolved against the route file's directory), "" if absent
  std::string counter_file;  ///< "counter_file" (resolved likewise), "" if absent
};

/// Parses the JSON text of a route file; relative file names are resolved against base_dir
/// ("" keeps them as written). False with "route: <field> ..." in error on the first bad
/// field. The result always passes route::check_ranges. O(text).
bool parse_route_json(const std::string& text, const std::string& base_dir, RouteFile& out, std::string& error);

/// Reads and parses the route file at path (parse_route_json with its directory as base_dir).
bool load_route_file(const std::string& path, RouteFile& out, std::string& error);

/// Physical value x (units of the field) as a raw count at `scale` counts per unit, rounded
/// to nearest; false if x is not finite or the count leaves [lo, hi].
bool to_raw(double x, double scale, long long lo, long long hi, long long& out);

/// Heading in rad wrapped onto [-pi, pi] (the wire range of heading_i).
double wrap_heading_rad(double psi_rad);

}  // namespace route_tool
}  // namespace ztrack
