// libFuzzer target: one `ztrack-plan batch` line (sim/plan/plan_cli.cpp, run_batch_line) on
// arbitrary text. Properties on every input:
//  * the answer is a JSON object: {"error": text} or {"length_m", "segments"};
//  * the line is split here independently (whitespace, as std::istream >> does): not 8 fields ->
//    "expected 8 fields (...), got N" with this N; a field strtod does not read completely as a
//    finite number -> the error names the first such field ("field i (name): ..."); kappa_max or
//    sigma_max <= 0 -> the error names it; a plan only when all 8 are good;
//  * a plan: its segments, rebuilt from the JSON, pass path_check.hpp (independent quadrature from the
//    start pose reaches the goal, limits respected); an error for 8 good fields is a planner
//    Status ("planner rejected the limits: ", "planning failed: ").
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "path_check.hpp"
#include "plan_cli.hpp"
#include "ztrack/planner/cc_circle.hpp"

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

bool good_number(const std::string& s, double& out) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string line(reinterpret_cast<const char*>(data), size);
  if (line.find('\0') != std::string::npos) return 0;  // a line of a text stream
  static const char* const kNames[8] = {"x0", "y0", "th0", "x1", "y1", "th1", "kappa_max", "sigma_max"};
  std::vector<std::string> fields;
  std::string cur;
  for (char c : line) {
    if (is_space(c)) {
      if (!cur.empty()) fields.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) fields.push_back(cur);

  const nlohmann::json out = ztrack_plan::run_batch_line(line);
  ZT_FUZZ_CHECK(out.is_object(), "answer is not an object");
  const bool is_error = out.contains("error");
  std::string err = is_error && out["error"].is_string() ? out["error"].get<std::string>() : "";
  ZT_FUZZ_CHECK(!is_error || (out.size() == 1 && !err.empty()), "malformed error answer");

  if (fields.size() != 8) {
    ZT_FUZZ_CHECK(is_error && starts_with(err, "expected 8 fields (x0 y0 th0 x1 y1 th1 kappa_max sigma_max), got " +
                                                   std::to_string(fields.size())),
                  "%zu fields: %s", fields.size(), out.dump().c_str());
    return 0;
  }
  double v[8];
  for (int i = 0; i < 8; ++i) {
    if (!good_number(fields[static_cast<std::size_t>(i)], v[i])) {
      const std::string want = "field " + std::to_string(i + 1) + " (" + kNames[i] + "): ";
      ZT_FUZZ_CHECK(is_error && starts_with(err, want), "bad field %d '%s' answered %s", i + 1,
                    fields[static_cast<std::size_t>(i)].c_str(), out.dump().c_str());
      return 0;
    }
  }
  for (int i = 6; i < 8; ++i) {
    if (!(v[i] > 0)) {
      const std::string want = "field " + std::to_string(i + 1) + " (" + kNames[i] + "): must be > 0";
      ZT_FUZZ_CHECK(is_error && starts_with(err, want), "non-positive %s answered %s", kNames[i], out.dump().c_str());
      return 0;
    }
  }
  if (is_error) {
    ZT_FUZZ_CHECK(starts_with(err, "planner rejected the limits: ") || starts_with(err, "planning failed: "),
                  "good fields, error '%s'", err.c_str());
    return 0;
  }
  ZT_FUZZ_CHECK(out.contains("length_m") && out["length_m"].is_number() && out.contains("segments") &&
                    out["segments"].is_array(),
                "plan answer without length_m / segments: %s", out.dump().c_str());
  ztrack::planner::CcPath<double, 64> path;
  for (const auto& j : out["segments"]) {
    ztrack::planner::Segment<double> s;
    const std::string type = j.at("type").get<std::string>();
    ZT_FUZZ_CHECK(type == "line" || type == "arc" || type == "clothoid", "segment type '%s'", type.c_str());
    s.type = type == "line" ? ztrack::planner::SegmentType::Line
                            : (type == "arc" ? ztrack::planner::SegmentType::Arc : ztrack::planner::SegmentType::Clothoid);
    s.length_m = j.at("length_m").get<double>();
    s.kappa_start_per_m = j.at("kappa_start").get<double>();
    s.sigma_per_m2 = j.at("sigma").get<double>();
    s.start = ztrack::Pose2<double>{j.at("x0").get<double>(), j.at("y0").get<double>(), j.at("psi0").get<double>()};
    ZT_FUZZ_CHECK(path.push(s) == ztrack::Status::Ok, "more than 64 segments in one leg");
  }
  ZT_FUZZ_CHECK(std::fabs(out["length_m"].get<double>() - path.length_m()) <= 1e-12 * (1.0 + path.length_m()),
                "length_m %g, segments sum %g", out["length_m"].get<double>(), path.length_m());
  ztrack::planner::CcCircle<double> cc;
  ZT_FUZZ_CHECK(ztrack::planner::make_cc_circle(v[6], v[7], cc) == ztrack::Status::Ok, "planned with bad limits");
  ztrack_fuzz::check_path(path, {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6], v[7], cc.r_m, true);
  return 0;
}
