// The ECU configuration's routes section (docs/ecu-config.md): config/ecu/routes.json loads
// with routes over CAN and no start-up route; the keys and their ranges; a file without
// routes still needs route.waypoints; the written JSON reads back equal.
#include <string>

#include "ztrack/config/ecu_config.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;

namespace {

const std::string kBase = R"({"name": "t", "rates": {"control_hz": 100}, "vehicle": {"wheelbase_m": 2.5,
  "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2.0, "max_accel_m_s2": 4.0}, "controller": {"type": "zero_error_eps"})";

bool parse(const std::string& rest, config::EcuProgramConfig& c, std::string& err) {
  return config::parse_ecu_config(kBase + rest + "}", c, err);
}

}  // namespace

TEST_GROUP(RouteConfig){};

TEST(RouteConfig, ShippedRoutesConfigWaitsForARouteOverCan) {
  config::EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(ZTRACK_SOURCE_DIR "/config/ecu/routes.json", c, err), err.c_str());
  CHECK(c.routes.enabled);
  CHECK(!c.has_start_route);
  STRCMP_EQUAL("/etc/ztrack/route.key", c.routes.key_file.c_str());
  STRCMP_EQUAL("/var/lib/ztrack/route.counter", c.routes.counter_file.c_str());
  CHECK(c.routes.plan.engage_from_anywhere);
  DOUBLES_EQUAL(0.5, c.routes.plan.on_start_max_m, 0.0);
  config::EcuProgramConfig back;
  CHECK_TEXT(config::parse_ecu_config(config::to_json_text(c), back, err), err.c_str());
  CHECK(back.routes.enabled && !back.has_start_route);
  STRCMP_EQUAL(config::to_json_text(c).c_str(), config::to_json_text(back).c_str());
}

TEST(RouteConfig, PaperConfigHasNoRoutesOverCan) {
  config::EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(ZTRACK_SOURCE_DIR "/config/ecu/paper.json", c, err), err.c_str());
  CHECK(!c.routes.enabled);
  CHECK(c.has_start_route);
  CHECK(config::to_json_text(c).find("\"routes\"") == std::string::npos);
}

TEST(RouteConfig, KeysAndTheirMessages) {
  config::EcuProgramConfig c;
  std::string err;
  // without routes over CAN the route section and its waypoints stay required
  CHECK(!parse("", c, err));
  STRCMP_CONTAINS("route is missing", err.c_str());
  CHECK(!parse(R"(, "route": {"tracking_s": 10})", c, err));
  STRCMP_CONTAINS("route.waypoints is missing", err.c_str());
  // with them, both are optional (an empty waypoint list too)
  CHECK_TEXT(parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c"})", c, err), err.c_str());
  CHECK(!c.has_start_route);
  CHECK_TEXT(parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c"},
                   "route": {"waypoints": [], "tracking_s": 5})", c, err), err.c_str());
  CHECK(!c.has_start_route);
  DOUBLES_EQUAL(5.0, c.tracking_s, 0.0);
  CHECK_TEXT(parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c", "isotp_block_size": 8,
                   "isotp_stmin_us": 500, "engage_from_anywhere": false, "on_start_max_m": 1.5, "on_start_max_rad": 0.2,
                   "join_lead_s": 2, "join_lead_min_m": 4},
                   "route": {"waypoints": [[0, 0, 0], [10, 0, 0]], "speed_m_s": 2, "kappa_max_per_m": 0.2,
                   "sigma_max_per_m2": 0.05, "tracking_s": 5})", c, err), err.c_str());
  CHECK(c.has_start_route);
  CHECK_EQUAL(8, c.routes.block_size);
  CHECK_EQUAL(500, c.routes.stmin_us);
  CHECK(!c.routes.plan.engage_from_anywhere);
  DOUBLES_EQUAL(1.5, c.routes.plan.on_start_max_m, 0.0);
  DOUBLES_EQUAL(0.2, c.routes.plan.on_start_max_rad, 0.0);
  DOUBLES_EQUAL(2.0, c.routes.plan.join_lead_s, 0.0);
  DOUBLES_EQUAL(4.0, c.routes.plan.join_lead_min_m, 0.0);
  // refusals name the field
  CHECK(!parse(R"(, "routes": {"enabled": true, "counter_file": "c"})", c, err));
  STRCMP_CONTAINS("routes.key_file is missing", err.c_str());
  CHECK(!parse(R"(, "routes": {"enabled": true, "key_file": "k"})", c, err));
  STRCMP_CONTAINS("routes.counter_file is missing", err.c_str());
  CHECK(!parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c", "isotp_block_size": 256})", c, err));
  STRCMP_CONTAINS("routes.isotp_block_size must be an integer in [0, 255]", err.c_str());
  CHECK(!parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c", "isotp_stmin_us": 200000})", c, err));
  STRCMP_CONTAINS("routes.isotp_stmin_us must be an integer in [0, 127000]", err.c_str());
  CHECK(!parse(R"(, "routes": {"enabled": true, "key_file": "k", "counter_file": "c", "on_start_max_m": 0})", c, err));
  STRCMP_CONTAINS("routes.on_start_max_m must be in (0, 100]", err.c_str());
  CHECK(!parse(R"(, "routes": {"enabled": "yes", "key_file": "k", "counter_file": "c"})", c, err));
  STRCMP_CONTAINS("routes.enabled must be true or false", err.c_str());
}
