// Kinematic bicycle plant with limits, lag and RK4 sub-steps; seeded measurement noise.
#include "ztrack/sim/plant.hpp"

#include <algorithm>
#include <cmath>

#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"

namespace ztrack {
namespace sim {

namespace {

// State [x, y, psi, v, phi, xi_act, a_act].
using X = VecN<double, 7>;

X derivative(const X& x, const PlantParams& p, double xi_cmd, double a_cmd) {
  const double xi_c = std::clamp(xi_cmd, -p.max_steer_rate_rad_s, p.max_steer_rate_rad_s);
  const double a_c = std::clamp(a_cmd, -p.max_accel_m_s2, p.max_accel_m_s2);
  const double xi = p.tau_steer_s > 0 ? x[5] : xi_c;
  const double a = p.tau_accel_s > 0 ? x[6] : a_c;
  // The bicycle (eq:ackermann_dynamic_state_equations) at the clipped steering angle and speed.
  model::BicycleStateVec<double> b = x.head<5>();
  b[3] = std::max(x[3], 0.0);
  b[4] = std::clamp(x[4], -p.max_steer_rad, p.max_steer_rad);
  X d;
  d.head<5>() = model::bicycle_derivative<double>(b, p.wheelbase_m, a, xi);
  // No reverse: a stopped vehicle does not roll backwards under braking.
  if (x[3] <= 0.0 && a < 0.0) d[3] = 0.0;
  // The steering stops at its end stops.
  if ((x[4] >= p.max_steer_rad && xi > 0.0) || (x[4] <= -p.max_steer_rad && xi < 0.0)) d[4] = 0.0;
  d[5] = p.tau_steer_s > 0 ? (xi_c - x[5]) / p.tau_steer_s : 0.0;
  d[6] = p.tau_accel_s > 0 ? (a_c - x[6]) / p.tau_accel_s : 0.0;
  return d;
}

}  // namespace

bool Plant::configure(const PlantParams& p) {
  const bool ok = p.wheelbase_m > 0 && p.max_steer_rad > 0 && p.max_steer_rad < 1.57 &&
                  p.max_steer_rate_rad_s > 0 && p.max_accel_m_s2 > 0 && p.tau_steer_s >= 0 &&
                  p.tau_accel_s >= 0 && p.substeps >= 1 && p.substeps <= 1000 &&
                  std::isfinite(p.wheelbase_m + p.max_steer_rad + p.max_steer_rate_rad_s +
                                p.max_accel_m_s2 + p.tau_steer_s + p.tau_accel_s);
  if (ok) p_ = p;
  return ok;
}

void Plant::reset(const PlantState& s) {
  s_ = s;
  s_.steer_rad = std::clamp(s.steer_rad, -p_.max_steer_rad, p_.max_steer_rad);
  s_.v_m_s = std::max(s.v_m_s, 0.0);
}

void Plant::advance(const app::ActuatorCommand<double>& cmd, double dt_s) {
  // A non-finite command is treated as the safe one (the app never emits one).
  const double xi_cmd = std::isfinite(cmd.steer_rate_rad_s) ? cmd.steer_rate_rad_s : 0.0;
  const double a_cmd = std::isfinite(cmd.accel_m_s2) ? cmd.accel_m_s2 : -p_.max_accel_m_s2;
  X x;
  x << s_.x_m, s_.y_m, s_.psi_rad, s_.v_m_s, s_.steer_rad, s_.steer_rate_rad_s, s_.accel_m_s2;
  const double h = dt_s / p_.substeps;
  const auto f = [&](const X& y) { return derivative(y, p_, xi_cmd, a_cmd); };
  for (int i = 0; i < p_.substeps; ++i) {
    x = model::rk4_step<double, 7>(f, x, h);
    x[3] = std::max(x[3], 0.0);
    x[4] = std::clamp(x[4], -p_.max_steer_rad, p_.max_steer_rad);
  }
  s_.x_m = x[0];
  s_.y_m = x[1];
  s_.psi_rad = x[2];
  s_.v_m_s = x[3];
  s_.steer_rad = x[4];
  s_.steer_rate_rad_s = p_.tau_steer_s > 0 ? x[5] : std::clamp(xi_cmd, -p_.max_steer_rate_rad_s, p_.max_steer_rate_rad_s);
  s_.accel_m_s2 = p_.tau_accel_s > 0 ? x[6] : std::clamp(a_cmd, -p_.max_accel_m_s2, p_.max_accel_m_s2);
}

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
