// Seeded measurement noise of the host programs (the plant itself: loop/bicycle_plant.hpp).
#include "ztrack/sim/plant.hpp"

#include <cmath>

namespace ztrack {
namespace sim {

double GaussianNoise::uniform() {
  // splitmix64
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double GaussianNoise::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double u1 = uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double th = 2.0 * M_PI * u2;
  spare_ = r * std::sin(th);
  have_spare_ = true;
  return r * std::cos(th);
}

app::Measurement<double> measure(const PlantState& s, const NoiseParams& n, GaussianNoise& g) {
  app::Measurement<double> m{s.x_m, s.y_m, s.psi_rad, s.v_m_s, s.steer_rad};
  if (!n.enabled()) return m;
  m.x_m += n.pos_m * g.normal();
  m.y_m += n.pos_m * g.normal();
  m.psi_rad += n.psi_rad * g.normal();
  m.v_m_s += n.v_m_s * g.normal();
  m.steer_rad += n.steer_rad * g.normal();
  return m;
}

}  // namespace sim
}  // namespace ztrack
