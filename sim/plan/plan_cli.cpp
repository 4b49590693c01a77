// ztrack-plan argument parsing, planning and JSON output (see plan_cli.hpp).
#include "plan_cli.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "ztrack/cli/cli.hpp"

#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack_plan {

using Path = ztrack::planner::CcPath<double, kPathCapacity>;
using Trajectory = ztrack::trajectory::CcTrajectory<double, kPathCapacity>;

namespace {

/// x with -0 turned into +0, so the JSON never shows "-0.0".
double num(double x) { return x + 0.0; }

nlohmann::json segment_json(const ztrack::planner::Segment<double>& seg) {
  nlohmann::json j;
  j["type"] = ztrack::planner::to_string(seg.type);
  j["direction"] = int(seg.direction);
  j["length_m"] = num(seg.length_m);
  j["kappa_start"] = num(seg.kappa_start_per_m);
  j["sigma"] = num(seg.sigma_per_m2);
  j["x0"] = num(seg.start.x_m);
  j["y0"] = num(seg.start.y_m);
  j["psi0"] = num(seg.start.psi_rad);
  return j;
}

/// Plans consecutive legs through the waypoints into `path` with planner P.
template <class P>
bool plan_path_with(const PlanRequest& req, Path& path, std::string& error) {
  P planner;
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

/// Plans consecutive legs through the waypoints into `path` with the requested planner.
bool plan_path(const PlanRequest& req, Path& path, std::string& error) {
  if (req.planner == PlannerKind::CcReedsShepp) {
    return plan_path_with<ztrack::planner::CcRsPlanner<double>>(req, path, error);
  }
  return plan_path_with<ztrack::planner::CcPlanner<double>>(req, path, error);
}

/// Adds --planner (cc_dubins | cc_reeds_shepp) to app, bound to name.
void add_planner_option(CLI::App& app, std::string& name) {
  app.add_option("--planner", name, "cc_dubins (default, forward only) or cc_reeds_shepp (forward and reverse)")
      ->check(CLI::IsMember({"cc_dubins", "cc_reeds_shepp"}));
}

PlannerKind planner_of(const std::string& name) {
  return name == "cc_reeds_shepp" ? PlannerKind::CcReedsShepp : PlannerKind::CcDubins;
}

}  // namespace

int parse_plan_command_line(int argc, const char* const* argv, PlanCommand& cmd) {
  // A waypoint value starting with '-' is one CLI11 takes for a short option unless a digit
  // follows: "-.5" is written "-0.5" for it; "-inf", "-x" (the program has no short option
  // but -h) are bad waypoint values.
  std::vector<std::string> args(argv, argv + argc);
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-' || a[1] == '-' || (a[1] >= '0' && a[1] <= '9') || a == "-h") continue;
    double x = 0.0;
    if (a[1] == '.' && ztrack::cli::parse_finite(a, x)) {
      a.insert(1, "0");
    } else {
      return ztrack::cli::usage_error("ztrack-plan", "waypoint value '" + a + "': not a finite number");
    }
  }
  std::vector<const char*> av;
  for (const std::string& a : args) av.push_back(a.c_str());

  PlanRequest& req = cmd.request;
  double sample_dt = 0.0;
  std::vector<std::string> numbers;
  CLI::App app{"Plans CC-Dubins (default) or CC-Reeds-Shepp paths through oriented waypoints and prints JSON "
               "(each segment with its direction, +1 forward, -1 reverse). K in 1/m, S (sharpness "
               "dkappa/ds) in 1/m^2, V in m/s (default 1), DT in s; headings in rad.",
               "ztrack-plan"};
  std::string planner_name = "cc_dubins";
  std::string batch_planner_name;
  add_planner_option(app, planner_name);
  const ztrack::cli::Range positive{0.0, 1e300, true, "> 0"};
  auto* kappa = ztrack::cli::add_number(app, "--kappa-max", req.kappa_max_per_m, positive, "curvature limit K (1/m)");
  auto* sigma = ztrack::cli::add_number(app, "--sigma-max", req.sigma_max_per_m2, positive, "sharpness limit S (1/m^2)");
  ztrack::cli::add_number(app, "--speed", req.speed_m_s, positive, "speed V of --sample (m/s, default 1)");
  auto* sample = ztrack::cli::add_number(app, "--sample", sample_dt, positive, "sample the trajectory every DT s");
  app.add_option("waypoints", numbers, "x0 y0 th0 x1 y1 th1 [x y th ...]");
  CLI::App* batch = app.add_subcommand("batch", "stdin lines 'x0 y0 th0 x1 y1 th1 kappa_max sigma_max' -> JSON lines");
  add_planner_option(*batch, batch_planner_name);
  const int rc = ztrack::cli::parse(app, static_cast<int>(av.size()), av.data(), "ztrack-plan");
  if (rc >= 0) return rc;
  cmd.batch = batch->parsed();
  req.planner = planner_of(batch_planner_name.empty() ? planner_name : batch_planner_name);
  if (cmd.batch) {
    if (kappa->count() + sigma->count() + sample->count() > 0 || !numbers.empty()) {
      return ztrack::cli::usage_error("ztrack-plan", "batch takes no further arguments");
    }
    return -1;
  }
  if (sample->count() > 0) req.sample_dt_s = sample_dt;
  if (kappa->count() == 0) return ztrack::cli::usage_error("ztrack-plan", "--kappa-max is required");
  if (sigma->count() == 0) return ztrack::cli::usage_error("ztrack-plan", "--sigma-max is required");
  std::vector<double> v;
  for (const std::string& a : numbers) {
    double x = 0.0;
    if (!ztrack::cli::parse_finite(a, x)) {
      return ztrack::cli::usage_error("ztrack-plan", "waypoint value " + std::to_string(v.size() + 1) +
                                                         ": not a finite number: '" + a + "'");
    }
    v.push_back(x);
  }
  if (v.size() < 6 || v.size() % 3 != 0) {
    return ztrack::cli::usage_error("ztrack-plan", "expected waypoints as x y theta triples, at least two of them; got " +
                                                       std::to_string(v.size()) + " numbers");
  }
  req.waypoints.clear();
  for (std::size_t k = 0; k < v.size(); k += 3) req.waypoints.push_back(ztrack::Pose2<double>{v[k], v[k + 1], v[k + 2]});
  return -1;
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

  for (const auto& seg : *path) {
    if (seg.direction < 0) {
      error = "--sample: the time-indexed trajectory is forward only, and this path has reverse segments";
      return false;
    }
  }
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

nlohmann::json run_batch_line(const std::string& line, PlannerKind planner) {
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
    double x = 0.0;
    if (!ztrack::cli::parse_finite(fields[i], x)) {
      return {{"error", "field " + std::to_string(i + 1) + " (" + kNames[i] + "): not a number: '" + fields[i] + "'"}};
    }
    v[i] = x;
  }
  for (std::size_t i = 6; i < 8; ++i) {
    if (!(v[i] > 0.0)) {
      return {{"error", "field " + std::to_string(i + 1) + " (" + kNames[i] + "): must be > 0, got " + fields[i]}};
    }
  }
  PlanRequest req;
  req.planner = planner;
  req.kappa_max_per_m = v[6];
  req.sigma_max_per_m2 = v[7];
  req.waypoints = {ztrack::Pose2<double>{v[0], v[1], v[2]}, ztrack::Pose2<double>{v[3], v[4], v[5]}};
  nlohmann::json out;
  std::string error;
  if (!run_plan(req, out, error)) return {{"error", error}};
  return out;
}

}  // namespace ztrack_plan
