// log.csv, summary.json, compare.md, and the plot-script launcher.
#include "ztrack/sim/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#ifndef ZTRACK_SIM_PLOT_DIR
#define ZTRACK_SIM_PLOT_DIR "sim/plot"
#endif

namespace ztrack {
namespace sim {

bool write_log_csv(const std::string& path, const std::vector<LogRow>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  std::fputs(
      "t_s,x_m,y_m,psi_rad,v_m_s,steer_rad,steer_rate_rad_s,accel_m_s2,x_ref_m,y_ref_m,"
      "q_eps_x_m,q_eps_y_m,q_epsr_x_m,q_epsr_y_m,error_m,in_proven_region,status,v_ref_m_s,a_ref_m_s2,"
      "kappa_ref_per_m\n",
      f);
  for (const LogRow& r : rows) {
    std::fprintf(f,
                 "%.9g,%.12g,%.12g,%.12g,%.12g,%.12g,%.9g,%.9g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.9g,%d,%s,%.12g,"
                 "%.12g,%.12g\n",
                 r.t_s, r.x_m, r.y_m, r.psi_rad, r.v_m_s, r.steer_rad, r.steer_rate_rad_s, r.accel_m_s2,
                 r.x_ref_m, r.y_ref_m, r.q_eps_x_m, r.q_eps_y_m, r.q_epsr_x_m, r.q_epsr_y_m, r.error_m,
                 r.in_proven_region ? 1 : 0, to_string(r.status), r.v_ref_m_s, r.a_ref_m_s2, r.kappa_ref_per_m);
  }
  return std::fclose(f) == 0;
}

bool write_summary_json(const std::string& path, const Summary& s, const Scenario& sc) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["controller"] = s.controller;
  j["discretisation"] = s.discretisation;
  j["scalar"] = s.scalar;
  j["rate_hz"] = s.rate_hz;
  j["period_us"] = s.period_us;
  j["duration_s"] = s.duration_s;
  j["path_end_s"] = s.path_end_s;
  j["path_length_m"] = s.path_length_m;
  j["final_error_m"] = s.final_error_m;
  j["max_error_last_5s_m"] = s.max_error_last_5s_m;
  j["max_error_on_path_last_5s_m"] = s.max_error_on_path_last_5s_m;
  j["max_error_on_path_m"] = s.max_error_on_path_m;
  j["rms_error_m"] = s.rms_error_m;
  if (s.settle_time_s) {
    j["settle_time_s"] = *s.settle_time_s;
  } else {
    j["settle_time_s"] = nullptr;
  }
  j["steps"] = s.steps;
  j["overruns"] = s.overruns;
  j["max_step_us"] = s.max_step_us;
  j["mean_step_us"] = s.mean_step_us;
  j["steps_not_ok"] = s.steps_not_ok;
  j["steps_outside_proven_region"] = s.steps_outside_proven_region;
  j["steps_steer_saturated"] = s.steps_steer_saturated;
  j["steps_accel_saturated"] = s.steps_accel_saturated;
  j["max_abs_steer_rate_rad_s"] = s.max_abs_steer_rate_rad_s;
  j["max_abs_accel_m_s2"] = s.max_abs_accel_m_s2;
  j["goal_reached"] = s.goal_reached;
  if (s.stopped_at_s) {
    j["stopped_at_s"] = *s.stopped_at_s;
  } else {
    j["stopped_at_s"] = nullptr;
  }
  j["stop_error_along_m"] = s.stop_error_along_m;
  j["stop_error_lateral_m"] = s.stop_error_lateral_m;
  j["stop_error_heading_rad"] = s.stop_error_heading_rad;
  j["max_error_m"] = s.max_error_m;
  j["ref_max_accel_m_s2"] = s.ref_max_accel_m_s2;
  j["ref_min_accel_m_s2"] = s.ref_min_accel_m_s2;
  j["ref_max_jerk_m_s3"] = s.ref_max_jerk_m_s3;
  j["ref_max_lat_accel_m_s2"] = s.ref_max_lat_accel_m_s2;
  j["trajectory_duration_s"] = s.trajectory_duration_s;
  j["max_error_moving_m"] = s.max_error_moving_m;
  j["planner"] = s.planner;
  j["cusps"] = s.cusps;
  nlohmann::ordered_json cps = nlohmann::ordered_json::array();
  for (const auto& c : s.cusp_poses) cps.push_back({c.x_m, c.y_m, c.psi_rad});
  j["cusp_poses"] = cps;
  j["cusp_stop_max_along_m"] = s.cusp_stop_max_along_m;
  j["cusp_stop_max_lateral_m"] = s.cusp_stop_max_lateral_m;
  j["cusp_stop_max_heading_rad"] = s.cusp_stop_max_heading_rad;
  j["noise"] = s.noise;
  j["seed"] = s.seed;
  j["eps_m"] = sc.app.eps.eps_m;
  j["speed_m_s"] = sc.speed_m_s;
  j["kappa_max_per_m"] = sc.kappa_max_per_m;
  j["sigma_max_per_m2"] = sc.sigma_max_per_m2;
  nlohmann::ordered_json wps = nlohmann::ordered_json::array();
  for (const auto& w : sc.waypoints) wps.push_back({w.x_m, w.y_m, w.psi_rad});
  j["waypoints"] = wps;
  std::ofstream f(path, std::ios::binary);
  if (!f) return false;
  f << j.dump(2) << "\n";
  return static_cast<bool>(f);
}

namespace {
std::string compare_table(const std::vector<Summary>& rows, bool with_scalar) {
  std::ostringstream o;
  char buf[256];
  o << (with_scalar ? "| controller | scalar |" : "| controller |")
    << " final error (m) | max error last 5 s (m) | RMS error (m) | settle time (s) | max error on path, last 5 s (m) |\n";
  o << (with_scalar ? "|---|---|" : "|---|") << "---:|---:|---:|---:|---:|\n";
  for (const Summary& s : rows) {
    char settle[32];
    if (s.settle_time_s) {
      std::snprintf(settle, sizeof settle, "%.2f", *s.settle_time_s);
    } else {
      std::snprintf(settle, sizeof settle, "never");
    }
    const std::string name = with_scalar ? s.controller + " | " + s.scalar : s.controller;
    std::snprintf(buf, sizeof buf, "| %s | %.3e | %.3e | %.3e | %s | %.3e |\n", name.c_str(),
                  s.final_error_m, s.max_error_last_5s_m, s.rms_error_m, settle, s.max_error_on_path_last_5s_m);
    o << buf;
  }
  // Profiled runs: the stop on the goal (docs/speed-profile.md).
  bool profiled = false;
  for (const Summary& s : rows) profiled = profiled || s.profiled;
  if (profiled) {
    o << "\nStop on the goal (final rear-axle pose in the final waypoint's frame):\n\n";
    o << "| controller | goal reached | stopped at (s) | along (m) | lateral (m) | heading (deg) | max error while moving (m) | max error (m) |\n";
    o << "|---|---|---:|---:|---:|---:|---:|---:|\n";
    for (const Summary& s : rows) {
      char stopped[32];
      if (s.stopped_at_s) {
        std::snprintf(stopped, sizeof stopped, "%.2f", *s.stopped_at_s);
      } else {
        std::snprintf(stopped, sizeof stopped, "never");
      }
      std::snprintf(buf, sizeof buf, "| %s | %s | %s | %+.3e | %+.3e | %+.3f | %.3e | %.3e |\n", s.controller.c_str(),
                    s.goal_reached ? "yes" : "no", stopped, s.stop_error_along_m, s.stop_error_lateral_m,
                    s.stop_error_heading_rad * 180.0 / M_PI, s.max_error_moving_m, s.max_error_m);
      o << buf;
    }
  }
  return o.str();
}
}  // namespace

std::string compare_table_markdown(const std::vector<Summary>& rows) { return compare_table(rows, false); }

std::string compare_table_markdown_by_scalar(const std::vector<Summary>& rows) { return compare_table(rows, true); }

std::string find_plot_python() {
  std::vector<std::string> candidates;
  if (const char* e = std::getenv("ZTRACK_PYTHON")) candidates.emplace_back(e);
  candidates.emplace_back("/usr/bin/python3");
  candidates.emplace_back("python3");
  for (const std::string& c : candidates) {
    const std::string cmd = "\"" + c + "\" -c \"import matplotlib\" >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return c;
  }
  return "";
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char ch : s) {
    if (ch == '\'') {
      r += "'\\''";
    } else {
      r += ch;
    }
  }
  return r + "'";
}
}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  static const std::string py = find_plot_python();
  if (py.empty()) {
    std::cerr << "ztrack-sim: warning: python3 with matplotlib not found, plots skipped "
                 "(install python3-matplotlib or set ZTRACK_PYTHON)\n";
    return false;
  }
  std::string dir = ZTRACK_SIM_PLOT_DIR;
  if (const char* e = std::getenv("ZTRACK_PLOT_DIR")) dir = e;
  std::string cmd = shell_quote(py) + " " + shell_quote(dir + "/" + script);
  for (const std::string& a : args) cmd += " " + shell_quote(a);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "ztrack-sim: warning: plot script " << script << " failed\n";
    return false;
  }
  return true;
}

bool make_dirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return std::filesystem::is_directory(dir, ec);
}

}  // namespace sim
}  // namespace ztrack
