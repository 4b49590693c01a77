// The simulated vehicle of the host programs: the core's kinematic bicycle plant
// (loop::BicyclePlant, core/include/ztrack/loop/bicycle_plant.hpp: limits, actuator lag,
// RK4 sub-steps) in double, and the host-side seeded Gaussian measurement noise.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace sim {

/// Delay-line capacity of the host plant: 1 s of commands at the plant's 1 ms sub-step
/// (one entry per advance() whose command changed; the CAN vehicle advances in 1 ms steps).
constexpr std::size_t kPlantDelayCapacity = 1024;

/// Vehicle limits and actuator dynamics of the plant (loop::BicyclePlantParams in double).
using PlantParams = loop::BicyclePlantParams<double>;

/// True plant state (loop::BicyclePlantState in double).
using PlantState = loop::BicyclePlantState<double>;

/// The core's bicycle plant in double, with configure() answering true/false.
class Plant : public loop::BicyclePlant<double, kPlantDelayCapacity> {
 public:
  /// Stores the parameters; false (previous kept) if any is out of range (BicyclePlant::configure).
  bool configure(const PlantParams& p) {
    return loop::BicyclePlant<double, kPlantDelayCapacity>::configure(p) == Status::Ok;
  }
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
