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
};

struct RunResult {
  std::vector<LogRow> rows;
  Summary summary;
};

/// Runs the scenario's closed loop; false with a message if the reference cannot be built
/// or the configuration is refused by the app or the plant.
bool run_scenario(const Scenario& s, RunResult& out, std::string& error);

/// Fills the error figures of `sum` from the rows (settle threshold 1 cm).
void summarise(const std::vector<LogRow>& rows, double path_end_s, Summary& sum);

}  // namespace sim
}  // namespace ztrack
