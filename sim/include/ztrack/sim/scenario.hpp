// Scenario files (JSON): vehicle, trajectory waypoints and limits, controller, initial
// state, optional noise/lag. docs/scenario-parameters.md lists every field.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ztrack/app/control_types.hpp"
#include "ztrack/config/route.hpp"
#include "ztrack/eval/baseline_params.hpp"
#include "ztrack/math/pose.hpp"
#include "ztrack/sim/plant.hpp"

namespace ztrack {
namespace sim {

/// The Scalar the application runs in: double, float (an ECU with a single-precision FPU) or
/// fixed (Q31.32 ztrack::Fixed, an ECU without FPU); the plant stays double.
enum class ControllerScalar { Double, Float, Fixed };

/// Stable name: "double", "float", "fixed" (controller.scalar, --scalar, summary.json).
inline const char* to_string(ControllerScalar s) {
  return s == ControllerScalar::Float ? "float" : (s == ControllerScalar::Fixed ? "fixed" : "double");
}

/// Parses "double", "float" or "fixed" (exactly these words); false for anything else.
inline bool parse_controller_scalar(const std::string& name, ControllerScalar& out) {
  if (name == "double") { out = ControllerScalar::Double; return true; }
  if (name == "float") { out = ControllerScalar::Float; return true; }
  if (name == "fixed") { out = ControllerScalar::Fixed; return true; }
  return false;
}

/// One simulation set-up, everything validated.
struct Scenario {
  std::string name;
  double duration_s{20.0};
  PlantParams plant{};
  std::vector<Pose2<double>> waypoints;
  config::RoutePlanner planner{config::RoutePlanner::CcDubins};  ///< trajectory.planner
  std::vector<config::RoutePlanner> leg_planners;  ///< per leg (waypoints' 4th element), empty if none
  double speed_m_s{5.0};
  double kappa_max_per_m{0.2};
  double sigma_max_per_m2{0.05};
  bool has_profile{false};                         ///< trajectory.profile given (else constant speed)
  trajectory::ProfileLimits<double> profile{};     ///< its limits (docs/speed-profile.md)
  double rate_hz{100.0};
  app::ControllerParams<double> app{};   ///< controller, gains, vehicle limits, period
  eval::BaselineParams<double> baselines{};  ///< pure pursuit, Stanley and speed-loop gains (baselines only)
  PlantState initial{};
  ControllerScalar scalar{ControllerScalar::Double};  ///< the application's Scalar (controller.scalar)
  bool start_on_reference{false};   ///< ignore `initial`: start exactly on x_r(0) at v_r, steering atan(L kappa_r)
  NoiseParams noise{};
};

/// Parses and validates a scenario from JSON text; on failure returns false and sets
/// `error` to a message naming the field, e.g. "scenario: trajectory.speed_m_s must be > 0".
bool parse_scenario(const std::string& json_text, Scenario& out, std::string& error);

/// Reads and parses a scenario file (as parse_scenario; also fails on an unreadable file).
bool load_scenario(const std::string& path, Scenario& out, std::string& error);

/// The scenario's route (waypoints, speed, CC limits) as the planner's input.
config::RouteSpec route_of(const Scenario& s);

/// Sets the control rate (and period_us = round(1e6 / rate)); false with a message if out of range.
bool set_rate(Scenario& s, double rate_hz, std::string& error);

}  // namespace sim
}  // namespace ztrack
