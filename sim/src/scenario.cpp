// Scenario JSON parsing with field-naming error messages.
#include "ztrack/sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace ztrack {
namespace sim {

namespace {

using nlohmann::json;

// What an absent optional sub-object reads as (built once, at start-up).
const json kEmptyObject = json::object();

/// Reads fields of one JSON object, remembering the first error.
class Fields {
 public:
  Fields(const json& obj, std::string prefix, std::string& err) : obj_(obj), prefix_(std::move(prefix)), err_(err) {}

  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  bool has(const char* key) const { return obj_.is_object() && obj_.contains(key); }

  /// A number in the given range; `required` false keeps `out` when the key is absent.
  bool number(const char* key, double& out, bool required, double lo, double hi, bool lo_open,
              const char* range_text) {
    if (!err_.empty()) return false;
    if (!has(key)) {
      if (required) err_ = "scenario: " + name(key) + " is missing";
      return !required;
    }
    const json& v = obj_.at(key);
    if (!v.is_number()) {
      err_ = "scenario: " + name(key) + " must be a number";
      return false;
    }
    const double x = v.get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
    if (!ok) {
      err_ = "scenario: " + name(key) + " must be " + range_text;
      return false;
    }
    out = x;
    return true;
  }

  bool string(const char* key, std::string& out, bool required) {
    if (!err_.empty()) return false;
    if (!has(key)) {
      if (required) err_ = "scenario: " + name(key) + " is missing";
      return !required;
    }
    const json& v = obj_.at(key);
    if (!v.is_string()) {
      err_ = "scenario: " + name(key) + " must be a string";
      return false;
    }
    out = v.get<std::string>();
    return true;
  }

  /// A sub-object; `required` false gives an empty object when absent.
  const json* object(const char* key, bool required) {
    if (!err_.empty()) return nullptr;
    if (!has(key)) {
      if (required) {
        err_ = "scenario: " + name(key) + " is missing";
        return nullptr;
      }
      return &kEmptyObject;
    }
    const json& v = obj_.at(key);
    if (!v.is_object()) {
      err_ = "scenario: " + name(key) + " must be an object";
      return nullptr;
    }
    return &v;
  }

 private:
  const json& obj_;
  std::string prefix_;
  std::string& err_;
};

}  // namespace

bool set_rate(Scenario& s, double rate_hz, std::string& error) {
  if (!std::isfinite(rate_hz) || rate_hz < 1.0 || rate_hz > 10000.0) {
    error = "scenario: controller.rate_hz must be in [1, 10000]";
    return false;
  }
  s.rate_hz = rate_hz;
  s.app.period_us = static_cast<std::int64_t>(std::llround(1e6 / rate_hz));
  return true;
}

bool parse_scenario(const std::string& text, Scenario& out, std::string& error) {
  error.clear();
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    error = std::string("scenario: not valid JSON (") + e.what() + ")";
    return false;
  }
  if (!root.is_object()) {
    error = "scenario: the top level must be an object";
    return false;
  }
  Scenario s;
  std::string err;
  Fields top(root, "", err);
  top.string("name", s.name, true);
  top.number("duration_s", s.duration_s, true, 0.0, 3600.0, true, "in (0, 3600]");

  // vehicle
  if (const json* v = top.object("vehicle", true)) {
    Fields f(*v, "vehicle", err);
    auto& lim = s.app.vehicle;
    double L = 2.5, steer = 0.6, rate = 2.0, acc = 4.0;
    f.number("wheelbase_m", L, true, 0.0, 20.0, true, "in (0, 20]");
    f.number("max_steer_rad", steer, true, 0.0, 1.2, true, "in (0, 1.2]");
    f.number("max_steer_rate_rad_s", rate, true, 0.0, 20.0, true, "in (0, 20]");
    f.number("max_accel_m_s2", acc, true, 0.0, 20.0, true, "in (0, 20]");
    double brake = 0.5 * acc;
    f.number("brake_accel_m_s2", brake, false, 0.0, acc, true, "in (0, max_accel_m_s2]");
    double vmin = 0.1;
    f.number("v_min_steer_m_s", vmin, false, 0.0, 5.0, true, "in (0, 5]");
    f.number("tau_steer_s", s.plant.tau_steer_s, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("tau_accel_s", s.plant.tau_accel_s, false, 0.0, 1.0, false, "in [0, 1]");
    lim.wheelbase_m = L;
    lim.max_steer_rad = steer;
    lim.max_steer_rate_rad_s = rate;
    lim.max_accel_m_s2 = acc;
    lim.brake_accel_m_s2 = brake;
    lim.v_min_steer_m_s = vmin;
    s.plant.wheelbase_m = L;
    s.plant.max_steer_rad = steer;
    s.plant.max_steer_rate_rad_s = rate;
    s.plant.max_accel_m_s2 = acc;
  }

  // trajectory
  if (const json* t = top.object("trajectory", true)) {
    Fields f(*t, "trajectory", err);
    if (err.empty()) {
      if (!f.has("waypoints")) {
        err = "scenario: trajectory.waypoints is missing";
      } else if (!t->at("waypoints").is_array()) {
        err = "scenario: trajectory.waypoints must be an array of [x_m, y_m, psi_rad]";
      } else if (t->at("waypoints").size() < 2) {
        err = "scenario: trajectory.waypoints must have at least 2 waypoints";
      } else if (t->at("waypoints").size() > 16) {
        err = "scenario: trajectory.waypoints must have at most 16 waypoints";
      } else {
        std::size_t i = 0;
        for (const json& w : t->at("waypoints")) {
          bool ok = w.is_array() && w.size() == 3;
          for (std::size_t k = 0; ok && k < 3; ++k) ok = w[k].is_number() && std::isfinite(w[k].get<double>());
          if (!ok) {
            err = "scenario: trajectory.waypoints[" + std::to_string(i) + "] must be [x_m, y_m, psi_rad] (3 finite numbers)";
            break;
          }
          s.waypoints.push_back(Pose2<double>{w[0].get<double>(), w[1].get<double>(), w[2].get<double>()});
          ++i;
        }
      }
    }
    f.number("speed_m_s", s.speed_m_s, true, 0.0, 50.0, true, "> 0 (and <= 50)");
    f.number("kappa_max_per_m", s.kappa_max_per_m, true, 0.0, 10.0, true, "in (0, 10]");
    f.number("sigma_max_per_m2", s.sigma_max_per_m2, true, 0.0, 10.0, true, "in (0, 10]");
    if (err.empty() && std::tan(s.app.vehicle.max_steer_rad) / s.app.vehicle.wheelbase_m < s.kappa_max_per_m) {
      err = "scenario: trajectory.kappa_max_per_m must be <= tan(vehicle.max_steer_rad) / vehicle.wheelbase_m";
    }
  }

  // controller
  if (const json* c = top.object("controller", true)) {
    Fields f(*c, "controller", err);
    std::string type;
    if (f.string("type", type, true) && !app::parse_controller_type(type.c_str(), s.app.controller)) {
      err = "scenario: controller.type must be one of zero_error_eps, plain_eps, pure_pursuit, stanley (got \"" + type + "\")";
    }
    f.number("eps_m", s.app.eps.eps_m, false, 0.0, 50.0, true, "> 0 (and <= 50)");
    f.number("k_p", s.app.eps.k_p, false, 0.0, 1e4, true, "> 0");
    f.number("k_d", s.app.eps.k_d, false, 0.0, 1e4, true, "> 0");
    f.number("v_min_ref_m_s", s.app.eps.v_min_ref_m_s, false, 0.0, 10.0, false, "in [0, 10]");
    double rate = 100.0;
    if (f.number("rate_hz", rate, true, 1.0, 10000.0, false, "in [1, 10000]")) set_rate(s, rate, err);
    std::string disc = "midpoint";
    if (f.string("discretisation", disc, false) && !app::parse_discretisation(disc.c_str(), s.app.discretisation)) {
      err = "scenario: controller.discretisation must be \"zoh\" or \"midpoint\" (got \"" + disc + "\")";
    }
    std::string scalar = "double";
    if (f.string("scalar", scalar, false)) {
      if (scalar == "float") {
        s.use_float = true;
      } else if (scalar != "double") {
        err = "scenario: controller.scalar must be \"double\" or \"float\" (got \"" + scalar + "\")";
      }
    }
    if (const json* pp = f.object("pure_pursuit", false)) {
      Fields g(*pp, "controller.pure_pursuit", err);
      g.number("k_lookahead_s", s.baselines.pure_pursuit.k_lookahead_s, false, 0.0, 10.0, false, "in [0, 10]");
      g.number("l_min_m", s.baselines.pure_pursuit.l_min_m, false, 0.0, 100.0, true, "in (0, 100]");
    }
    if (const json* st = f.object("stanley", false)) {
      Fields g(*st, "controller.stanley", err);
      g.number("k_gain", s.baselines.stanley.k_gain, false, 0.0, 100.0, true, "in (0, 100]");
      g.number("k_soft_m_s", s.baselines.stanley.k_soft_m_s, false, 0.0, 100.0, true, "in (0, 100]");
    }
    if (const json* sp = f.object("speed_loop", false)) {
      Fields g(*sp, "controller.speed_loop", err);
      g.number("k_v_per_s", s.baselines.speed.k_v_per_s, false, 0.0, 100.0, false, "in [0, 100]");
      g.number("k_s_per_s", s.baselines.speed.k_s_per_s, false, 0.0, 100.0, false, "in [0, 100]");
    }
  }

  // initial state
  if (const json* i = top.object("initial_state", true)) {
    Fields f(*i, "initial_state", err);
    f.number("x_m", s.initial.x_m, true, -1e6, 1e6, false, "in [-1e6, 1e6]");
    f.number("y_m", s.initial.y_m, true, -1e6, 1e6, false, "in [-1e6, 1e6]");
    f.number("psi_rad", s.initial.psi_rad, true, -100.0, 100.0, false, "in [-100, 100]");
    f.number("v_m_s", s.initial.v_m_s, true, 0.0, 50.0, false, "in [0, 50]");
    f.number("steer_rad", s.initial.steer_rad, false, -s.app.vehicle.max_steer_rad, s.app.vehicle.max_steer_rad,
             false, "within +-vehicle.max_steer_rad");
  }

  // noise (optional)
  if (const json* n = top.object("noise", false)) {
    Fields f(*n, "noise", err);
    f.number("pos_m", s.noise.pos_m, false, 0.0, 10.0, false, "in [0, 10]");
    f.number("psi_rad", s.noise.psi_rad, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("v_m_s", s.noise.v_m_s, false, 0.0, 10.0, false, "in [0, 10]");
    f.number("steer_rad", s.noise.steer_rad, false, 0.0, 1.0, false, "in [0, 1]");
    double seed = 1;
    if (f.number("seed", seed, false, 0.0, 9007199254740992.0, false, "an integer in [0, 2^53]")) {
      if (seed != std::floor(seed)) err = "scenario: noise.seed must be an integer in [0, 2^53]";
      s.noise.seed = static_cast<std::uint64_t>(seed);
    }
  }

  // simulation (optional)
  if (const json* m = top.object("sim", false)) {
    Fields f(*m, "sim", err);
    double sub = 10;
    if (f.number("substeps", sub, false, 1.0, 1000.0, false, "an integer in [1, 1000]")) {
      if (sub != std::floor(sub)) err = "scenario: sim.substeps must be an integer in [1, 1000]";
      s.plant.substeps = static_cast<int>(sub);
    }
  }

  if (!err.empty()) {
    error = err;
    return false;
  }
  out = std::move(s);
  return true;
}

bool load_scenario(const std::string& path, Scenario& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "scenario: cannot open " + path;
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), out, error);
}

}  // namespace sim
}  // namespace ztrack
