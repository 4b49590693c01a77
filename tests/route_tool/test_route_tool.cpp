// ztrack-route's library on the host (no CAN): the route file (fields, units, rounding,
// messages naming the field), the sealed message (decodes and verifies with the route
// codec and the real CMAC), hex in and out, ROUTE_STATUS decoding, the choice of the answer
// among repeated statuses, the freshness counter, the exit status per result, and whole
// commands that need no bus (--hex, --dry-run, refusals).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "ztrack/platform/linux/file_counter_store.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/route_tool/exit_code.hpp"
#include "ztrack/route_tool/route_command.hpp"
#include "ztrack/route_tool/route_file.hpp"
#include "ztrack/route_tool/route_message.hpp"
#include "ztrack/route_tool/route_status.hpp"

#include "CppUTest/TestHarness.h"

namespace zr = ztrack::route;
namespace rt = ztrack::route_tool;

namespace {

const std::uint8_t kKey[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                               0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
const char* kKeyHex = "2b7e151628aed2a6abf7158809cf4f3c\n";

const char* kPaper =
    R"({"route_id": 7, "limits": {"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5.0},
        "waypoints": [[0, 0, 0], [30, 5, 3.92699], [50.0004, -0.0005, 0.785398, 3.0, true]],
        "key_file": "route.key", "counter_file": "planner.counter"})";

std::string temp_dir() {
  char tmpl[] = "/tmp/ztrack_route_tool_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d != nullptr ? std::string(d) : std::string("/tmp");
}
void write_file(const std::string& path, const std::string& text, mode_t mode) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  ::chmod(path.c_str(), mode);
}
std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The error of parsing `json` (empty if it parsed).
std::string error_of(const std::string& json) {
  rt::RouteFile rf;
  std::string e;
  if (rt::parse_route_json(json, "", rf, e)) return "";
  return e;
}
std::string with_limits(const std::string& limits) {
  return R"({"route_id": 1, "limits": )" + limits + R"(, "waypoints": [[0, 0, 0], [20, 0, 0]]})";
}
std::string with_waypoints(const std::string& wps) {
  return R"({"route_id": 1, "limits": {"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5},
             "waypoints": )" + wps + "}";
}

}  // namespace

TEST_GROUP(RouteFile){};

TEST(RouteFile, PaperRouteToRawFieldsWithUnitsAndRounding) {
  rt::RouteFile rf;
  std::string e;
  CHECK_TRUE_TEXT(rt::parse_route_json(kPaper, "/etc/planner", rf, e), e.c_str());
  const zr::RouteRaw& r = rf.raw;
  UNSIGNED_LONGS_EQUAL(7, r.route_id);
  UNSIGNED_LONGS_EQUAL(0, r.flags);
  UNSIGNED_LONGS_EQUAL(200000, r.kappa_max_1e6_per_m);
  UNSIGNED_LONGS_EQUAL(50000, r.sigma_max_1e6_per_m2);
  UNSIGNED_LONGS_EQUAL(5000, r.speed_mm_s);
  UNSIGNED_LONGS_EQUAL(3, r.n_waypoints);
  LONGS_EQUAL(30000, r.waypoints[1].x_mm);
  LONGS_EQUAL(5000, r.waypoints[1].y_mm);
  // 3.92699 rad wraps onto [-pi, pi]: 3.92699 - 2 pi = -2.356195 -> -23562
  LONGS_EQUAL(-23562, r.waypoints[1].heading_1e4_rad);
  LONGS_EQUAL(50000, r.waypoints[2].x_mm);   // 50.0004 rounds to 50.000
  LONGS_EQUAL(-1, r.waypoints[2].y_mm);      // -0.0005 rounds half away from zero
  LONGS_EQUAL(7854, r.waypoints[2].heading_1e4_rad);
  UNSIGNED_LONGS_EQUAL(3000, r.waypoints[2].speed_cap_mm_s);
  UNSIGNED_LONGS_EQUAL(zr::kWaypointReverse, r.waypoints[2].flags);
  UNSIGNED_LONGS_EQUAL(0, r.waypoints[0].flags);
  STRCMP_EQUAL("/etc/planner/route.key", rf.key_file.c_str());
  STRCMP_EQUAL("/etc/planner/planner.counter", rf.counter_file.c_str());
  CHECK(zr::check_ranges(r) == zr::RouteResult::Accepted);
}

TEST(RouteFile, ProfileSetsFlagsAndLimits) {
  rt::RouteFile rf;
  std::string e;
  const std::string j = with_limits(
      R"({"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5,
          "profile": {"v_start_m_s": 0, "accel_max_m_s2": 1.5, "decel_max_m_s2": 2, "jerk_max_m_s3": 1,
                      "lat_accel_max_m_s2": 2.5, "stop_at_end": true}})");
  CHECK_TRUE_TEXT(rt::parse_route_json(j, "", rf, e), e.c_str());
  UNSIGNED_LONGS_EQUAL(zr::kFlagProfile | zr::kFlagStopAtEnd, rf.raw.flags);
  UNSIGNED_LONGS_EQUAL(0, rf.raw.v_start_mm_s);
  UNSIGNED_LONGS_EQUAL(1500, rf.raw.accel_max_mm_s2);
  UNSIGNED_LONGS_EQUAL(2000, rf.raw.decel_max_mm_s2);
  UNSIGNED_LONGS_EQUAL(1000, rf.raw.jerk_max_mm_s3);
  UNSIGNED_LONGS_EQUAL(2500, rf.raw.lat_accel_max_mm_s2);
  STRCMP_EQUAL("", rf.key_file.c_str());
}

TEST(RouteFile, EveryBadFieldIsNamed) {
  const std::string lim = R"({"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5})";
  STRCMP_CONTAINS("route: route_id is missing", error_of(R"({"limits": )" + lim + R"(, "waypoints": []})").c_str());
  STRCMP_CONTAINS("route_id must be an integer in [1, 65535]",
                  error_of(R"({"route_id": 0, "limits": )" + lim + "}").c_str());
  STRCMP_CONTAINS("route_id must be", error_of(R"({"route_id": 1.5, "limits": )" + lim + "}").c_str());
  STRCMP_CONTAINS("limits is missing", error_of(R"({"route_id": 3})").c_str());
  STRCMP_CONTAINS("limits.kappa_max_per_m must be in (0, 10] 1/m",
                  error_of(with_limits(R"({"kappa_max_per_m": 0, "sigma_max_per_m2": 0.05, "speed_m_s": 5})")).c_str());
  STRCMP_CONTAINS("limits.kappa_max_per_m must be",
                  error_of(with_limits(R"({"kappa_max_per_m": 10.5, "sigma_max_per_m2": 0.05, "speed_m_s": 5})")).c_str());
  STRCMP_CONTAINS("rounds to 0 at its resolution",
                  error_of(with_limits(R"({"kappa_max_per_m": 1e-7, "sigma_max_per_m2": 0.05, "speed_m_s": 5})")).c_str());
  STRCMP_CONTAINS("limits.sigma_max_per_m2 is missing",
                  error_of(with_limits(R"({"kappa_max_per_m": 0.2, "speed_m_s": 5})")).c_str());
  STRCMP_CONTAINS("limits.speed_m_s must be in (0, 50] m/s",
                  error_of(with_limits(R"({"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 51})")).c_str());
  STRCMP_CONTAINS("limits.profile.v_start_m_s must be in [0, limits.speed_m_s]",
                  error_of(with_limits(R"({"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5,
                     "profile": {"v_start_m_s": 6, "accel_max_m_s2": 1, "decel_max_m_s2": 1, "jerk_max_m_s3": 1,
                                 "lat_accel_max_m_s2": 1}})")).c_str());
  STRCMP_CONTAINS("limits.profile.jerk_max_m_s3 is missing",
                  error_of(with_limits(R"({"kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05, "speed_m_s": 5,
                     "profile": {"v_start_m_s": 0, "accel_max_m_s2": 1, "decel_max_m_s2": 1,
                                 "lat_accel_max_m_s2": 1}})")).c_str());
  STRCMP_CONTAINS("waypoints must hold 2 to 16 waypoints (got 1)", error_of(with_waypoints("[[0, 0, 0]]")).c_str());
  std::string seventeen = "[";
  for (int i = 0; i < 17; ++i) seventeen += std::string(i ? "," : "") + "[" + std::to_string(10 * i) + ", 0, 0]";
  STRCMP_CONTAINS("(got 17)", error_of(with_waypoints(seventeen + "]")).c_str());
  STRCMP_CONTAINS("waypoints must be an array", error_of(with_waypoints("7")).c_str());
  STRCMP_CONTAINS("waypoints[1] must be [x_m, y_m, heading_rad]", error_of(with_waypoints("[[0, 0, 0], [1, 2]]")).c_str());
  STRCMP_CONTAINS("waypoints[1][2] must be a finite number",
                  error_of(with_waypoints(R"([[0, 0, 0], [1, 2, "north"]])")).c_str());
  STRCMP_CONTAINS("waypoints[0][0] (x_m) must be in [-8388.608, 8388.607]",
                  error_of(with_waypoints("[[8388.608, 0, 0], [1, 2, 0]]")).c_str());
  STRCMP_CONTAINS("waypoints[1][1] (y_m)", error_of(with_waypoints("[[0, 0, 0], [1, -8388.6086, 0]]")).c_str());
  STRCMP_CONTAINS("waypoints[1][3] (speed_cap_m_s) must be in [0, 50]",
                  error_of(with_waypoints("[[0, 0, 0], [1, 0, 0, 50.001]]")).c_str());
  STRCMP_CONTAINS("waypoints[1][4] (reverse) must be true or false",
                  error_of(with_waypoints("[[0, 0, 0], [1, 0, 0, 0, 1]]")).c_str());
  STRCMP_CONTAINS("route: not valid JSON", error_of("{").c_str());
  STRCMP_CONTAINS("key_file must be a string",
                  error_of(R"({"route_id": 1, "limits": )" + lim + R"(, "waypoints": [[0,0,0],[9,0,0]], "key_file": 3})").c_str());
  STRCMP_EQUAL("", error_of(with_waypoints("[[-8388.608, 8388.607, -3.14159], [1, 0, 0, 50]]")).c_str());
}

TEST(RouteFile, RoundingAndHeadingWrap) {
  long long r = 0;
  CHECK_TRUE(rt::to_raw(0.0015, 1000.0, -10, 10, r));
  LONGS_EQUAL(2, r);
  CHECK_TRUE(rt::to_raw(-0.0025, 1000.0, -10, 10, r));
  LONGS_EQUAL(-3, r);
  CHECK_FALSE(rt::to_raw(0.0105, 1000.0, -10, 10, r));
  CHECK_FALSE(rt::to_raw(std::numeric_limits<double>::quiet_NaN(), 1.0, -10, 10, r));
  DOUBLES_EQUAL(-3.14159265358979 / 2, rt::wrap_heading_rad(3 * 3.14159265358979 / 2), 1e-12);
  DOUBLES_EQUAL(0.5, rt::wrap_heading_rad(0.5 + 4 * 3.14159265358979323846), 1e-12);
  DOUBLES_EQUAL(-0.5, rt::wrap_heading_rad(-0.5), 0.0);
}

TEST(RouteFile, LoadResolvesNamesAgainstItsDirectory) {
  const std::string d = temp_dir();
  write_file(d + "/r.json", kPaper, 0644);
  rt::RouteFile rf;
  std::string e;
  CHECK_TRUE_TEXT(rt::load_route_file(d + "/r.json", rf, e), e.c_str());
  STRCMP_EQUAL((d + "/route.key").c_str(), rf.key_file.c_str());
  CHECK_FALSE(rt::load_route_file(d + "/missing.json", rf, e));
  STRCMP_CONTAINS("route: cannot open", e.c_str());
}

TEST_GROUP(RouteMessage) {
  ztrack::platform::MbedTlsCmacAuthenticator auth;
  rt::RouteFile rf;
  void setup() override {
    auth.set_key(rt::kRouteKeySlot, kKey);
    std::string e;
    CHECK_TRUE(rt::parse_route_json(kPaper, "", rf, e));
  }
};

TEST(RouteMessage, SealedMessageVerifiesWithTheRouteCheck) {
  std::vector<std::uint8_t> msg;
  std::string e;
  CHECK_TRUE_TEXT(rt::build_message(rf.raw, 42, auth, msg, e), e.c_str());
  UNSIGNED_LONGS_EQUAL(zr::message_size(3), msg.size());
  UNSIGNED_LONGS_EQUAL(0x6A0, rt::route_secoc_params().data_id);
  zr::RouteRaw back{};
  std::uint32_t fv = 0;
  CHECK(zr::verify_route(msg.data(), msg.size(), auth, rt::route_secoc_params(), 41, back, fv) ==
        zr::RouteResult::Accepted);
  UNSIGNED_LONGS_EQUAL(42, fv);
  UNSIGNED_LONGS_EQUAL(7, back.route_id);
  LONGS_EQUAL(rf.raw.waypoints[2].y_mm, back.waypoints[2].y_mm);
  CHECK(zr::verify_route(msg.data(), msg.size(), auth, rt::route_secoc_params(), 42, back, fv) ==
        zr::RouteResult::Replayed);
  ztrack::platform::MbedTlsCmacAuthenticator other;
  std::uint8_t k2[16] = {};
  k2[0] = 1;
  other.set_key(rt::kRouteKeySlot, k2);
  CHECK(zr::verify_route(msg.data(), msg.size(), other, rt::route_secoc_params(), 0, back, fv) ==
        zr::RouteResult::AuthFailed);
  // a different Data ID (another CAN id) does not verify either
  CHECK(zr::verify_route(msg.data(), msg.size(), auth, zr::SecOcParams{rt::kRouteKeySlot, 0x6A1}, 0, back, fv) ==
        zr::RouteResult::AuthFailed);
}

TEST(RouteMessage, NoKeyOrBadRouteIsRefused) {
  ztrack::platform::MbedTlsCmacAuthenticator empty;
  std::vector<std::uint8_t> msg;
  std::string e;
  CHECK_FALSE(rt::build_message(rf.raw, 1, empty, msg, e));
  STRCMP_CONTAINS("no key loaded", e.c_str());
  zr::RouteRaw bad = rf.raw;
  bad.speed_mm_s = 0xFFFF;
  CHECK_FALSE(rt::build_message(bad, 1, auth, msg, e));
  STRCMP_CONTAINS("OUT_OF_RANGE", e.c_str());
  CHECK_TRUE(msg.empty());
}

TEST(RouteMessage, HexBothWays) {
  const std::vector<std::uint8_t> b = {0x01, 0x00, 0xab, 0xFF};
  STRCMP_EQUAL("01 00 ab ff", rt::to_hex(b).c_str());
  std::vector<std::uint8_t> back;
  CHECK_TRUE(rt::parse_hex("01 00 ab ff\n", back));
  CHECK(back == b);
  CHECK_TRUE(rt::parse_hex("0100ABff", back));
  CHECK(back == b);
  CHECK_FALSE(rt::parse_hex("01 0", back));
  CHECK_FALSE(rt::parse_hex("01 0 0", back));
  CHECK_FALSE(rt::parse_hex("01 zz", back));
  CHECK(back == b);  // unchanged on failure
}

TEST(RouteMessage, DescribeNamesTheFields) {
  std::vector<std::uint8_t> msg;
  std::string e;
  CHECK_TRUE(rt::build_message(rf.raw, 3, auth, msg, e));
  const std::string d = rt::describe_message(msg);
  STRCMP_CONTAINS("bytes=89 decode=ACCEPTED", d.c_str());
  STRCMP_CONTAINS("route_id=7 flags=0x00 waypoints=3 freshness=3", d.c_str());
  STRCMP_CONTAINS("waypoint 2: x_m=50.000 y_m=-0.001 heading_rad=0.7854 speed_cap_m_s=3.000 reverse=1", d.c_str());
  msg[10] ^= 1;
  STRCMP_CONTAINS("decode=BAD_CRC", rt::describe_message(msg).c_str());
}

TEST_GROUP(RouteStatus){};

TEST(RouteStatus, RoundTripAndE2EChecks) {
  rt::RouteStatus s;
  s.result_code = 8;
  s.route_id = 0x1234;
  s.active_route_id = 0xBEEF;
  s.progress_raw = 150;
  s.counter = 9;
  s.t_us = 77;
  ztrack::can::Frame f = rt::encode_route_status(s);
  UNSIGNED_LONGS_EQUAL(0x212, f.id);
  rt::RouteStatus d;
  CHECK_TRUE(rt::decode_route_status(f, d));
  UNSIGNED_LONGS_EQUAL(8, d.result_code);
  STRCMP_EQUAL("REPLAYED", d.result_name());
  UNSIGNED_LONGS_EQUAL(0x1234, d.route_id);
  UNSIGNED_LONGS_EQUAL(0xBEEF, d.active_route_id);
  DOUBLES_EQUAL(75.0, d.progress_pct(), 0.0);
  UNSIGNED_LONGS_EQUAL(9, d.counter);
  LONGS_EQUAL(77, d.t_us);
  // the documented byte positions (docs/protocol.md): result 16|8, id 24|16, active 40|16, progress 56|8
  UNSIGNED_LONGS_EQUAL(8, f.data[2]);
  UNSIGNED_LONGS_EQUAL(0x34, f.data[3]);
  UNSIGNED_LONGS_EQUAL(0x12, f.data[4]);
  UNSIGNED_LONGS_EQUAL(0xEF, f.data[5]);
  UNSIGNED_LONGS_EQUAL(150, f.data[7]);
  ztrack::can::Frame g = f;
  g.data[5] ^= 0x10;
  CHECK_FALSE(rt::decode_route_status(g, d));  // CRC-8
  g = f;
  g.len = 7;
  CHECK_FALSE(rt::decode_route_status(g, d));
  g = f;
  g.id = 0x213;
  CHECK_FALSE(rt::decode_route_status(g, d));
  s.result_code = 200;
  CHECK_TRUE(rt::decode_route_status(rt::encode_route_status(s), d));
  STRCMP_EQUAL("UNKNOWN", d.result_name());
}

namespace {
rt::RouteStatus st(std::uint8_t code, std::uint16_t id, std::uint16_t active, std::int64_t t) {
  rt::RouteStatus s;
  s.result_code = code;
  s.route_id = id;
  s.active_route_id = active;
  s.t_us = t;
  return s;
}
}  // namespace

TEST(RouteStatus, AnswerPickerTellsTheAnswerFromRepeats) {
  rt::AnswerPicker p(5, 250000);
  p.before(st(0, 4, 4, 0));
  CHECK_FALSE(p.is_answer(st(0, 5, 5, 1000)));  // before the upload ended: nothing is an answer
  p.sent(100000);
  CHECK_FALSE(p.is_answer(st(0, 4, 4, 110000)));  // another route's status
  CHECK_TRUE(p.is_answer(st(0, 5, 5, 120000)));   // differs from the baseline: at once
  CHECK_TRUE(p.is_answer(st(4, 5, 4, 120000)));   // a rejection of route 5
  CHECK_TRUE(p.is_answer(st(10, 0, 4, 120000)));  // unreadable id: the failed reception of this upload

  // the same route id sent again (a replay): the repeated old answer is not taken early
  rt::AnswerPicker q(5, 250000);
  q.before(st(0, 5, 5, 0));
  q.sent(100000);
  CHECK_FALSE(q.is_answer(st(0, 5, 5, 150000)));
  CHECK_FALSE(q.is_answer(st(0, 5, 5, 349999)));
  CHECK_TRUE(q.is_answer(st(0, 5, 5, 350000)));   // equal but after the grace: the ECU's answer is the same
  CHECK_TRUE(q.is_answer(st(8, 5, 5, 150000)));   // REPLAYED differs: at once
  // progress does not make a status different (it changes every period)
  rt::RouteStatus moved = st(0, 5, 5, 150000);
  moved.progress_raw = 9;
  CHECK_FALSE(q.is_answer(moved));

  rt::AnswerPicker none(5, 250000);  // no status before: the first one with the id
  none.sent(0);
  CHECK_FALSE(none.has_baseline());
  CHECK_TRUE(none.is_answer(st(1, 5, 0, 10)));
}

TEST_GROUP(ExitCode){};

TEST(ExitCode, OnePerResultAndLocalClassesBelowTen) {
  LONGS_EQUAL(0, rt::exit_for_result(0));
  std::set<int> seen;
  for (std::uint8_t c = 1; c < zr::kRouteResultCount; ++c) {
    const int x = rt::exit_for_result(c);
    LONGS_EQUAL(10 + c, x);
    CHECK_TRUE(seen.insert(x).second);
  }
  LONGS_EQUAL(18, rt::exit_for_result(static_cast<std::uint8_t>(zr::RouteResult::Replayed)));
  LONGS_EQUAL(20, rt::exit_for_result(static_cast<std::uint8_t>(zr::RouteResult::TransportError)));
  LONGS_EQUAL(rt::kExitUnknownResult, rt::exit_for_result(zr::kRouteResultCount));
  LONGS_EQUAL(rt::kExitUnknownResult, rt::exit_for_result(255));
  const int local[] = {rt::kExitUsage, rt::kExitSecrets, rt::kExitTransport, rt::kExitNoAnswer};
  for (int l : local) {
    CHECK_TRUE(l > 0 && l < rt::kExitRejectedBase);
    CHECK_TRUE(seen.insert(l).second);
  }
}

TEST_GROUP(RouteCommand) {
  std::string d;
  std::string out_path, err_path;
  std::FILE* out{nullptr};
  std::FILE* err{nullptr};
  void setup() override {
    d = temp_dir();
    write_file(d + "/route.key", kKeyHex, 0600);
    write_file(d + "/r.json", kPaper, 0644);
    out_path = d + "/out.txt";
    err_path = d + "/err.txt";
    out = std::fopen(out_path.c_str(), "w");
    err = std::fopen(err_path.c_str(), "w");
  }
  void teardown() override {
    if (out != nullptr) std::fclose(out);
    if (err != nullptr) std::fclose(err);
  }
  int run(rt::RouteArgs a) {
    const int rc = rt::run_route_command(a, out, err);
    std::fflush(out);
    std::fflush(err);
    return rc;
  }
  std::string out_text() { return read_file(out_path); }
  std::string err_text() { return read_file(err_path); }
};

TEST(RouteCommand, CounterProvisionAdvanceAndDryRun) {
  rt::RouteArgs a;
  a.route_file = d + "/r.json";
  a.dry_run = true;
  LONGS_EQUAL(rt::kExitSecrets, run(a));  // not provisioned yet
  STRCMP_CONTAINS("is not provisioned", err_text().c_str());
  rt::RouteArgs p;
  p.provision = true;
  p.provision_value = 41;
  p.counter_file = d + "/planner.counter";
  LONGS_EQUAL(0, run(p));
  LONGS_EQUAL(0, run(a));  // dry run: freshness 42, counter stays 41
  STRCMP_CONTAINS("freshness=42", out_text().c_str());
  std::uint64_t v = 0;
  ztrack::platform::FileCounterStore store(d + "/planner.counter");
  CHECK(store.load(v) == ztrack::Status::Ok);
  UNSIGNED_LONGS_EQUAL(41, v);
  rt::RouteArgs h;
  h.route_file = d + "/r.json";
  h.hex = true;
  LONGS_EQUAL(0, run(h));  // --hex: the counter is advanced (the bytes will be sent)
  CHECK(store.load(v) == ztrack::Status::Ok);
  UNSIGNED_LONGS_EQUAL(42, v);
  LONGS_EQUAL(0, run(h));
  CHECK(store.load(v) == ztrack::Status::Ok);
  UNSIGNED_LONGS_EQUAL(43, v);
  std::uint32_t fv = 0;
  std::string e;
  p.provision_value = 0xFFFFFFFFULL;
  LONGS_EQUAL(0, run(p));
  CHECK_FALSE(rt::next_freshness(d + "/planner.counter", true, fv, e));
  STRCMP_CONTAINS("exhausted", e.c_str());
}

TEST(RouteCommand, HexIsTheSealedMessage) {
  rt::RouteArgs h;
  h.route_file = d + "/r.json";
  h.hex = true;
  h.freshness_given = true;
  h.freshness = 9;
  h.route_id_given = true;
  h.route_id = 300;
  LONGS_EQUAL(0, run(h));
  std::vector<std::uint8_t> msg;
  CHECK_TRUE(rt::parse_hex(out_text(), msg));
  ztrack::platform::MbedTlsCmacAuthenticator auth;
  auth.set_key(rt::kRouteKeySlot, kKey);
  zr::RouteRaw back{};
  std::uint32_t fv = 0;
  CHECK(zr::verify_route(msg.data(), msg.size(), auth, rt::route_secoc_params(), 8, back, fv) ==
        zr::RouteResult::Accepted);
  UNSIGNED_LONGS_EQUAL(9, fv);
  UNSIGNED_LONGS_EQUAL(300, back.route_id);
}

TEST(RouteCommand, RefusalsAndTheirExitStatus) {
  rt::RouteArgs a;
  a.route_file = d + "/nope.json";
  a.hex = true;
  LONGS_EQUAL(rt::kExitUsage, run(a));
  STRCMP_CONTAINS("cannot open", err_text().c_str());
  write_file(d + "/route.key", kKeyHex, 0644);  // readable by others: refused
  a.route_file = d + "/r.json";
  a.freshness_given = true;
  a.freshness = 1;
  LONGS_EQUAL(rt::kExitSecrets, run(a));
  STRCMP_CONTAINS("key file", err_text().c_str());
  write_file(d + "/route.key", kKeyHex, 0600);
  a.freshness = 0;
  LONGS_EQUAL(rt::kExitUsage, run(a));
  STRCMP_CONTAINS("--freshness must be in [1, 4294967295]", err_text().c_str());
  a.freshness = 5;
  a.hex = false;
  a.repeat = 3;  // --repeat draws its freshness values from the counter file
  LONGS_EQUAL(rt::kExitUsage, run(a));
  STRCMP_CONTAINS("--repeat needs N >= 1 and the counter file", err_text().c_str());
  a.freshness_given = false;
  a.route_id_given = true;
  a.route_id = 65534;
  LONGS_EQUAL(rt::kExitUsage, run(a));
  STRCMP_CONTAINS("--repeat 3 from route id 65534 passes 65535", err_text().c_str());
  rt::RouteArgs l;
  l.listen = true;
  LONGS_EQUAL(rt::kExitUsage, run(l));
  STRCMP_CONTAINS("--listen needs --route-id", err_text().c_str());
  rt::RouteArgs p;
  p.payload_file = d + "/r.json";  // not hex
  LONGS_EQUAL(rt::kExitUsage, run(p));
  STRCMP_CONTAINS("must be 1..4095 bytes of hex", err_text().c_str());
}
