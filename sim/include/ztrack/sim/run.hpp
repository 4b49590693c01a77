// The in-process closed loop: plant (RK4 sub-steps, ZOH command) and the controller's step at
// the scenario's rate; one log row per control step and a summary of the error.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ztrack/sim/scenario.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace sim {

/// One control step: true plant state at t_k, the command computed there, diagnostics.
struct LogRow {
  double t_s{}, x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
  double steer_rate_rad_s{}, accel_m_s2{};           ///< command held over [t_k, t_k + T)
  double x_ref_m{}, y_ref_m{};                        ///< x_r(t_k)
  double q_eps_x_m{}, q_eps_y_m{}, q_epsr_x_m{}, q_epsr_y_m{};
  double error_m{};                                   ///< |x(t_k) - x_r(t_k)|, true (noise-free) position
  Status status{Status::Ok};
  bool in_proven_region{false};
  double v_ref_m_s{}, a_ref_m_s2{}, kappa_ref_per_m{};  ///< reference speed, acceleration along the path, curvature
  bool ref_at_goal{false};                              ///< the reference rests on its goal
  bool goal_reached{false};                             ///< the controller reported the goal reached
};

/// Error figures and counters of one run (written as summary.json).
struct Summary {
  std::string scenario, controller, discretisation;
  std::string scalar{"double"};         ///< scalar type the application ran in
  double rate_hz{}, duration_s{}, path_end_s{}, path_length_m{};
  double final_error_m{}, max_error_last_5s_m{}, rms_error_m{};
  double max_error_on_path_last_5s_m{};  ///< max error over [path_end - 5 s, path_end)
  double max_error_on_path_m{};          ///< max error over [0, path_end)
  std::optional<double> settle_time_s;   ///< first time after which error stays < 1 cm
  std::int64_t steps{}, overruns{}, period_us{};
  double max_step_us{}, mean_step_us{};   ///< wall time of the controller's step on this host
  std::int64_t steps_not_ok{}, steps_outside_proven_region{}, steps_steer_saturated{},
      steps_accel_saturated{};
  double max_abs_steer_rate_rad_s{}, max_abs_accel_m_s2{};
  bool noise{false};
  std::uint64_t seed{};
  bool profiled{false};                  ///< the reference has a speed profile (trajectory.profile)
  // Stop on the goal (docs/speed-profile.md): final rear-axle pose in the final waypoint's frame.
  bool goal_reached{false};              ///< the controller reports the goal reached at the end of the run
  std::optional<double> stopped_at_s;    ///< first time at standstill (|v| < 0.05 m/s) after the reference stopped
  double stop_error_along_m{}, stop_error_lateral_m{}, stop_error_heading_rad{};
  double max_error_m{};                  ///< max error over the whole run
  double max_error_moving_m{};           ///< max error while the reference moves (t < trajectory_duration_s)
  // The reference on a 1 ms grid over the run: a, j along the path, v^2 |kappa|.
  double ref_max_accel_m_s2{}, ref_min_accel_m_s2{}, ref_max_jerk_m_s3{}, ref_max_lat_accel_m_s2{};
  double trajectory_duration_s{};        ///< the reference's time to the end of the path (the stop)
  // Cusps (docs/reverse-and-cusps.md): the route's planner, the changes of direction and the stops there.
  std::string planner{"cc_dubins"};      ///< trajectory.planner
  std::int64_t cusps{};                  ///< changes of the direction of travel of the reference
  std::vector<Pose2<double>> cusp_poses; ///< the pose of each cusp
  /// Largest |along|, |lateral|, |heading| error of the rear axle in the cusp's frame at the end of
  /// each cusp's dwell (the vehicle at rest there), over all cusps (0 without cusps).
  double cusp_stop_max_along_m{}, cusp_stop_max_lateral_m{}, cusp_stop_max_heading_rad{};
};

struct RunResult {
  std::vector<LogRow> rows;
  Summary summary;
};

/// Runs the scenario's closed loop; false with a message if the reference cannot be built
/// or the configuration is refused by the app or the plant.
bool run_scenario(const Scenario& s, RunResult& out, std::string& error);

/// The lead-in of a run (microseconds, whole periods): the longest modelled dead time plus two
/// periods when the scenario starts on the reference with a product controller compensating
/// its actuators (it engages on the reference's lead-in line that long before t = 0), else 0.
std::int64_t lead_in_us(const Scenario& s);

/// Fills the error figures of `sum` from the rows (settle threshold 1 cm).
void summarise(const std::vector<LogRow>& rows, double path_end_s, Summary& sum);

/// Fills the cusp figures of `sum` (cusps, cusp_poses, the stop errors at the end of each dwell
/// in the cusp's frame) from the rows, the cusps' stop times and poses and the dwell.
void summarise_cusps(const std::vector<LogRow>& rows, const std::vector<double>& cusp_t_s, double dwell_s,
                     const std::vector<Pose2<double>>& cusp_poses, Summary& sum);

/// Fills the stop figures of `sum` (goal_reached, stopped_at_s, stop errors in the frame of
/// `goal`, max_error_m) from the rows.
void summarise_stop(const std::vector<LogRow>& rows, const Pose2<double>& goal, Summary& sum);

}  // namespace sim
}  // namespace ztrack
