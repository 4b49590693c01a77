// Actuator identification from a log.csv (see identify.hpp); the command: cmd_identify.cpp.
#include "ztrack/sim/identify.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>


namespace ztrack {
namespace sim {

double increment_cost(const ChannelLog& log, double d, double tau, std::size_t* n_used) {
  const std::size_t n = log.t_s.size();
  double w = 0.0, cost = 0.0;
  std::size_t j = 0;  // rows [0, j) have reached the plant by the current time
  std::size_t used = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double s = log.t_s[k];
    const double e = log.t_s[k + 1];
    double integral = 0.0;
    while (s < e - 1e-12) {
      while (j < n && log.t_s[j] + d <= s + 1e-9) ++j;
      const double u = j == 0 ? 0.0 : log.u[j - 1];
      const double next = j < n ? log.t_s[j] + d : e;
      const double b = next < e ? next : e;
      const double h = b - s;
      if (tau > 0.0) {
        const double decay = std::exp(-h / tau);
        integral += u * h + (w - u) * tau * (1.0 - decay);
        w = u + (w - u) * decay;
      } else {
        integral += u * h;
        w = u;
      }
      s = b;
    }
    if (log.use[k]) {
      const double r = integral - (log.y[k + 1] - log.y[k]);
      cost += r * r;
      ++used;
    }
  }
  if (n_used != nullptr) *n_used = used;
  return cost;
}

double servo_cost(const ChannelLog& log, double d, double tau, std::size_t* n_used) {
  const std::size_t n = log.t_s.size();
  // The limits as the data shows them: the largest angle and the largest rate reached.
  double lim = 0.0, rate = 0.0;
  for (std::size_t k = 0; k < n; ++k) lim = std::fmax(lim, std::fabs(log.y[k]));
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double dt = log.t_s[k + 1] - log.t_s[k];
    if (dt > 0.0) rate = std::fmax(rate, std::fabs(log.y[k + 1] - log.y[k]) / dt);
  }
  const double set_lim = lim + tau * rate;
  double phi_c = n > 0 ? log.y[0] : 0.0, cost = 0.0;
  std::size_t j = 0, used = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double s = log.t_s[k];
    const double e = log.t_s[k + 1];
    double phi = log.y[k];  // one interval from the measured angle
    while (s < e - 1e-12) {
      while (j < n && log.t_s[j] + d <= s + 1e-9) ++j;
      const double u = j == 0 ? 0.0 : log.u[j - 1];
      const double next = j < n ? log.t_s[j] + d : e;
      const double b = std::fmin(std::fmin(next, e), s + 1e-3);  // 1 ms Euler steps of the servo
      const double h = b - s;
      const double phi_c1 = std::fmax(-set_lim, std::fmin(set_lim, phi_c + u * h));
      const double w = tau > 0.0 ? (0.5 * (phi_c + phi_c1) - phi) / tau : u;
      phi = std::fmax(-lim, std::fmin(lim, phi + std::fmax(-rate, std::fmin(rate, w)) * h));
      phi_c = phi_c1;
      s = b;
    }
    if (log.use[k]) {
      const double r = phi - log.y[k + 1];
      cost += r * r;
      ++used;
    }
  }
  if (n_used != nullptr) *n_used = used;
  return cost;
}

ChannelFit fit_channel(const ChannelLog& log, ChannelCost cost) {
  ChannelFit f;
  const std::size_t n = log.t_s.size();
  if (n < 20) return f;
  double mean = 0.0, sq = 0.0, inc = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += log.u[k];
  mean /= static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) sq += (log.u[k] - mean) * (log.u[k] - mean);
  if (!(std::sqrt(sq / static_cast<double>(n)) > 1e-6)) return f;
  // Coarse grid (20 ms), then 1 ms within +-20 ms of the best point.
  double best = HUGE_VAL, bd = 0.0, bt = 0.0;
  for (int id = 0; id <= 50; ++id) {
    for (int it = 0; it <= 50; ++it) {
      const double c = cost(log, 0.02 * id, 0.02 * it, nullptr);
      if (c < best) {
        best = c;
        bd = 0.02 * id;
        bt = 0.02 * it;
      }
    }
  }
  const double d0 = bd, t0 = bt;
  for (int id = -20; id <= 20; ++id) {
    for (int it = -20; it <= 20; ++it) {
      const double d = d0 + 0.001 * id, t = t0 + 0.001 * it;
      if (d < 0.0 || t < 0.0 || d > 1.0 || t > 1.0) continue;
      const double c = cost(log, d, t, nullptr);
      if (c < best) {
        best = c;
        bd = d;
        bt = t;
      }
    }
  }
  std::size_t used = 0;
  cost(log, bd, bt, &used);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (log.use[k]) inc += (log.y[k + 1] - log.y[k]) * (log.y[k + 1] - log.y[k]);
  }
  f.ok = used >= 10;
  f.delay_s = bd;
  f.tau_s = bt;
  f.samples = used;
  f.rms_residual = used > 0 ? std::sqrt(best / static_cast<double>(used)) : 0.0;
  f.rms_increment = used > 0 ? std::sqrt(inc / static_cast<double>(used)) : 0.0;
  return f;
}

bool read_channel_logs(const std::string& path, ChannelLog& steer, ChannelLog& accel, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "identify: cannot read " + path;
    return false;
  }
  std::string line;
  if (!std::getline(in, line)) {
    error = "identify: " + path + " is empty";
    return false;
  }
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  int it = -1, iv = -1, iphi = -1, ixi = -1, ia = -1;
  for (std::size_t i = 0; i < head.size(); ++i) {
    const int ii = static_cast<int>(i);
    if (head[i] == "t_s") it = ii;
    if (head[i] == "v_m_s") iv = ii;
    if (head[i] == "steer_rad") iphi = ii;
    if (head[i] == "steer_rate_rad_s") ixi = ii;
    if (head[i] == "accel_m_s2") ia = ii;
  }
  if (it < 0 || iv < 0 || iphi < 0 || ixi < 0 || ia < 0) {
    error = "identify: " + path + " lacks one of the columns t_s, v_m_s, steer_rad, steer_rate_rad_s, accel_m_s2";
    return false;
  }
  steer = ChannelLog{};
  accel = ChannelLog{};
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) c.push_back(x);
    if (c.size() < head.size()) continue;
    const double t = std::atof(c[static_cast<std::size_t>(it)].c_str());
    steer.t_s.push_back(t);
    steer.u.push_back(std::atof(c[static_cast<std::size_t>(ixi)].c_str()));
    steer.y.push_back(std::atof(c[static_cast<std::size_t>(iphi)].c_str()));
    accel.t_s.push_back(t);
    accel.u.push_back(std::atof(c[static_cast<std::size_t>(ia)].c_str()));
    accel.y.push_back(std::atof(c[static_cast<std::size_t>(iv)].c_str()));
  }
  const std::size_t n = steer.t_s.size();
  steer.use.assign(n, true);
  accel.use.assign(n, true);
  // The speed stops at 0 (the plant's gear): increments touching standstill are not the model's.
  for (std::size_t k = 0; k + 1 < n; ++k) accel.use[k] = std::fabs(accel.y[k]) > 0.01 && std::fabs(accel.y[k + 1]) > 0.01;
  return true;
}

}  // namespace sim
}  // namespace ztrack
