// The simulated vehicle: kinematic bicycle (eq:ackermann_dynamic_state_equations) with
// steering-angle, steering-rate and acceleration limits, an optional first-order lag on
// the steering-rate and acceleration actuators, integrated by RK4 at a sub-step of the
// control period, and an optional seeded Gaussian measurement noise. Host code (double).
#pragma once

#include <cstdint>

#include "ztrack/app/control_types.hpp"

namespace ztrack {
namespace sim {

/// Vehicle limits and actuator dynamics of the plant.
struct PlantParams {
  double wheelbase_m{2.5};
  double max_steer_rad{0.6};
  double max_steer_rate_rad_s{2.0};
  double max_accel_m_s2{4.0};
  double tau_steer_s{0.0};   ///< first-order lag of the steering-rate actuator, 0 = none
  double tau_accel_s{0.0};   ///< first-order lag of the acceleration actuator, 0 = none
  int substeps{10};          ///< RK4 steps per control period
};

/// True plant state: rear axle, heading, speed (never negative: no reverse), steering
/// angle, and the actuators' actual outputs.
struct PlantState {
  double x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
  double steer_rate_rad_s{};  ///< actual steering rate (after the lag)
  double accel_m_s2{};        ///< actual acceleration (after the lag)
};

/// Kinematic bicycle with limits and actuator lag.
class Plant {
 public:
  /// Stores the parameters; false if any is out of range (non-positive wheelbase, limits, substeps).
  bool configure(const PlantParams& p);
  /// Sets the state (steering angle clipped to its limit, speed to >= 0).
  void reset(const PlantState& s);
  /// Integrates over dt_s with the command held (ZOH), in `substeps` RK4 steps.
  void advance(const app::ActuatorCommand<double>& cmd, double dt_s);
  const PlantState& state() const { return s_; }
  const PlantParams& params() const { return p_; }

 private:
  PlantParams p_{};
  PlantState s_{};
};

/// Standard deviations of the measurement noise; all zero = exact measurements.
struct NoiseParams {
  double pos_m{0.0};
  double psi_rad{0.0};
  double v_m_s{0.0};
  double steer_rad{0.0};
  std::uint64_t seed{1};
  bool enabled() const { return pos_m > 0 || psi_rad > 0 || v_m_s > 0 || steer_rad > 0; }
};

/// Seeded Gaussian noise: a 64-bit generator (splitmix64) and Box-Muller, so the sequence
/// is the same on every platform and standard library for a given seed.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) : state_(seed) {}
  /// Uniform in (0, 1).
  double uniform();
  /// Standard normal sample.
  double normal();

 private:
  std::uint64_t state_;
  bool have_spare_{false};
  double spare_{0.0};
};

/// The measurement the ECU would see: the plant state plus the configured noise.
app::Measurement<double> measure(const PlantState& s, const NoiseParams& n, GaussianNoise& g);

}  // namespace sim
}  // namespace ztrack
