// ztrack-plan argument parsing, planning and JSON output (see plan_cli.hpp).
#include "plan_cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack_plan {

using Path = ztrack::planner::CcPath<double, kPathCapacity>;
using Trajectory = ztrack::trajectory::CcTrajectory<double, kPathCapacity>;

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {

/// x with -0 turned into +0, so the JSON never shows "-0.0".
double num(double x) { return x + 0.0; }

bool take_option_value(const std::vector<std::string>& args, std::size_t& i, const std::string& name,
                       std::string& value, std::string& error) {
  const std::string& a = args[i];
  if (a.size() > name.size() && a.compare(0, name.size(), name) == 0 && a[name.size()] == '=') {
    value = a.substr(name.size() + 1);
    return true;
  }
  if (i + 1 >= args.size()) {
    error = name + ": missing value";
    return false;
  }
  value = args[++i];
  return true;
}

bool is_option(const std::string& a, const std::string& name) {
  return a == name || (a.size() > name.size() && a.compare(0, name.size() + 1, name + "=") == 0);
}

bool parse_positive(const std::string& name, const std::string& text, double& out, std::string& error) {
  const std::optional<double> v = parse_number(text);
  if (!v) {
    error = name + ": not a finite number: '" + text + "'";
    return false;
  }
  if (!(*v > 0.0)) {
    error = name + ": must be > 0, got " + text;
    return false;
  }
  out = *v;
  return true;
}

nlohmann::json segment_json(const ztrack::planner::Segment<double>& seg) {
  nlohmann::json j;
  j["type"] = ztrack::planner::to_string(seg.type);
  j["length_m"] = num(seg.length_m);
  j["kappa_start"] = num(seg.kappa_start_per_m);
  j["sigma"] = num(seg.sigma_per_m2);
  j["x0"] = num(seg.start.x_m);
  j["y0"] = num(seg.start.y_m);
  j["psi0"] = num(seg.start.psi_rad);
  return j;
}

/// Plans consecutive legs through the waypoints into `path`.
bool plan_path(const PlanRequest& req, Path& path, std::string& error) {
  ztrack::planner::CcPlanner<double> planner;
  ztrack::planner::CcLimits<double> limits{};
  limits.kappa_max_per_m = req.kappa_max_per_m;
  limits.sigma_max_per_m2 = req.sigma_max_per_m2;
  ztrack::Status st = planner.configure(limits);
  if (st != ztrack::Status::Ok) {
    error = std::string("planner rejected the limits: ") + ztrack::to_string(st);
    return false;
  }
  st = planner.plan_waypoints(req.waypoints.data(), req.waypoints.size(), path);
  if (st == ztrack::Status::CapacityExceeded) {
    error = "path needs more than " + std::to_string(kPathCapacity) + " segments (too many waypoints)";
    return false;
  }
  if (st != ztrack::Status::Ok) {
    error = std::string("planning failed: ") + ztrack::to_string(st);
    return false;
  }
  return true;
}

}  // namespace

bool parse_plan_args(const std::vector<std::string>& args, PlanRequest& req, std::string& error) {
  bool have_kappa = false, have_sigma = false;
  std::vector<double> numbers;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string value;
    if (is_option(a, "--kappa-max")) {
      if (!take_option_value(args, i, "--kappa-max", value, error)) return false;
      if (!parse_positive("--kappa-max", value, req.kappa_max_per_m, error)) return false;
      have_kappa = true;
    } else if (is_option(a, "--sigma-max")) {
      if (!take_option_value(args, i, "--sigma-max", value, error)) return false;
      if (!parse_positive("--sigma-max", value, req.sigma_max_per_m2, error)) return false;
      have_sigma = true;
    } else if (is_option(a, "--speed")) {
      if (!take_option_value(args, i, "--speed", value, error)) return false;
      if (!parse_positive("--speed", value, req.speed_m_s, error)) return false;
    } else if (is_option(a, "--sample")) {
      if (!take_option_value(args, i, "--sample", value, error)) return false;
      double dt = 0;
      if (!parse_positive("--sample", value, dt, error)) return false;
      req.sample_dt_s = dt;
    } else if (a.size() > 2 && a[0] == '-' && a[1] == '-') {
      error = "unknown option '" + a + "'";
      return false;
    } else {
      const std::optional<double> v = parse_number(a);
      if (!v) {
        error = "waypoint value " + std::to_string(numbers.size() + 1) + ": not a finite number: '" + a + "'";
        return false;
      }
      numbers.push_back(*v);
    }
  }
  if (!have_kappa) {
    error = "--kappa-max is required";
    return false;
  }
  if (!have_sigma) {
    error = "--sigma-max is required";
    return false;
  }
  if (numbers.size() < 6 || numbers.size() % 3 != 0) {
    error = "expected waypoints as x y theta triples, at least two of them; got " +
            std::to_string(numbers.size()) + " numbers";
    return false;
  }
  req.waypoints.clear();
  for (std::size_t k = 0; k < numbers.size(); k += 3) {
    req.waypoints.push_back(ztrack::Pose2<double>{numbers[k], numbers[k + 1], numbers[k + 2]});
  }
  return true;
}

bool run_plan(const PlanRequest& req, nlohmann::json& out, std::string& error) {
  auto path = std::make_unique<Path>();
  if (!plan_path(req, *path, error)) return false;
  out = nlohmann::json::object();
  out["length_m"] = num(path->length_m());
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& seg : *path) segs.push_back(segment_json(seg));
  out["segments"] = segs;
  if (!req.sample_dt_s) return true;

  auto trj = std::make_unique<Trajectory>();
  const ztrack::Status st = trj->build(*path, req.speed_m_s);
  if (st != ztrack::Status::Ok) {
    error = std::string("trajectory build failed: ") + ztrack::to_string(st);
    return false;
  }
  const double dt = *req.sample_dt_s;
  const double T = trj->duration_s();
  const double n_steps = std::floor(T / dt * (1.0 + 1e-12));
  if (!(n_steps + 1.0 <= double(kMaxSamples))) {
    error = "--sample " + std::to_string(dt) + " would give more than " + std::to_string(kMaxSamples) + " samples";
    return false;
  }
  const auto n = static_cast<std::size_t>(n_steps);
  nlohmann::json samples = nlohmann::json::array();
  for (std::size_t k = 0; k <= n + 1; ++k) {
    double t = double(k) * dt;
    if (k == n + 1) {
      // always end exactly at the final time
      if (T - double(n) * dt <= 1e-9 * (1.0 + T)) break;
      t = T;
    }
    ztrack::trajectory::TrajectorySample<double> s;
    if (trj->sample(t, s) != ztrack::Status::Ok) {
      error = "trajectory evaluation failed at t = " + std::to_string(t);
      return false;
    }
    samples.push_back({{"t", num(t)},
                       {"x", num(s.d.p_m.x())},
                       {"y", num(s.d.p_m.y())},
                       {"psi", num(s.psi_rad)},
                       {"kappa", num(s.kappa_per_m)},
                       {"vx", num(s.d.v_m_s.x())},
                       {"vy", num(s.d.v_m_s.y())},
                       {"ax", num(s.d.a_m_s2.x())},
                       {"ay", num(s.d.a_m_s2.y())},
                       {"jx", num(s.d.j_m_s3.x())},
                       {"jy", num(s.d.j_m_s3.y())}});
  }
  out["speed_m_s"] = req.speed_m_s;
  out["duration_s"] = T;
  out["samples"] = samples;
  return true;
}

nlohmann::json run_batch_line(const std::string& line) {
  static const char* const kNames[8] = {"x0", "y0", "th0", "x1", "y1", "th1", "kappa_max", "sigma_max"};
  std::istringstream in(line);
  std::vector<std::string> fields;
  std::string f;
  while (in >> f) fields.push_back(f);
  if (fields.size() != 8) {
    return {{"error", "expected 8 fields (x0 y0 th0 x1 y1 th1 kappa_max sigma_max), got " +
                          std::to_string(fields.size())}};
  }
  double v[8];
  for (std::size_t i = 0; i < 8; ++i) {
    const std::optional<double> x = parse_number(fields[i]);
    if (!x) {
      return {{"error", "field " + std::to_string(i + 1) + " (" + kNames[i] + "): not a number: '" + fields[i] + "'"}};
    }
    v[i] = *x;
  }
  for (std::size_t i = 6; i < 8; ++i) {
    if (!(v[i] > 0.0)) {
      return {{"error", "field " + std::to_string(i + 1) + " (" + kNames[i] + "): must be > 0, got " + fields[i]}};
    }
  }
  PlanRequest req;
  req.kappa_max_per_m = v[6];
  req.sigma_max_per_m2 = v[7];
  req.waypoints = {ztrack::Pose2<double>{v[0], v[1], v[2]}, ztrack::Pose2<double>{v[3], v[4], v[5]}};
  nlohmann::json out;
  std::string error;
  if (!run_plan(req, out, error)) return {{"error", error}};
  return out;
}

}  // namespace ztrack_plan
