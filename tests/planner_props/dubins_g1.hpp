// Test support: independent G1 Dubins shortest-path length (bounded curvature,
// forward only, curvature allowed to jump), the lower bound for every CC path.
// The six words LSL, RSR, LSR, RSL, RLR, LRL are solved in closed form in the
// frame where the start is at the origin heading along +x and distances are in
// turning radii; every candidate is then replayed from the start pose and kept
// only if it really reaches the goal (so a wrong formula cannot give a short answer).
#pragma once

#include <cmath>
#include <limits>

#include "pose_helpers.hpp"
#include "ztrack/math/pose.hpp"

namespace ztrack_test {

struct DubinsWord {
  int turn[3];     // +1 left, -1 right, 0 straight
  double len[3];   // normalised lengths (radians for turns, radii for straight)
};

inline double dubins_mod2pi(double a) {
  const double two_pi = 2.0 * M_PI;
  double r = std::fmod(a, two_pi);
  if (r < 0.0) r += two_pi;
  return r;
}

/// Replays a word of normalised lengths from `a` with turning radius r = 1/kappa.
inline ztrack::Pose2<double> dubins_replay(const ztrack::Pose2<double>& a, const DubinsWord& w, double kappa) {
  ztrack::Pose2<double> p = a;
  const double r = 1.0 / kappa;
  for (int i = 0; i < 3; ++i) {
    const double l = w.len[i];
    if (w.turn[i] == 0) {
      p.x_m += r * l * std::cos(p.psi_rad);
      p.y_m += r * l * std::sin(p.psi_rad);
    } else {
      const double d = static_cast<double>(w.turn[i]);
      const double psi1 = p.psi_rad + d * l;
      p.x_m += d * r * (std::sin(psi1) - std::sin(p.psi_rad));
      p.y_m += d * r * (-std::cos(psi1) + std::cos(p.psi_rad));
      p.psi_rad = psi1;
    }
  }
  return p;
}

/// Shortest G1 Dubins path length (metres) from a to b with curvature bound kappa.
inline double dubins_g1_length(const ztrack::Pose2<double>& a, const ztrack::Pose2<double>& b, double kappa) {
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double d = std::hypot(dx, dy) * kappa;
  const double th = (d > 0.0) ? std::atan2(dy, dx) : 0.0;
  const double al = dubins_mod2pi(a.psi_rad - th);
  const double be = dubins_mod2pi(b.psi_rad - th);
  const double sa = std::sin(al), sb = std::sin(be), ca = std::cos(al), cb = std::cos(be);
  const double cab = std::cos(al - be);
  DubinsWord cand[8];
  bool ok[8] = {false, false, false, false, false, false, true, true};
  // Single arcs: the limits of LSL / RSR with a zero straight, where atan2 is degenerate.
  cand[6] = {{1, 0, 0}, {dubins_mod2pi(be - al), 0.0, 0.0}};
  cand[7] = {{-1, 0, 0}, {dubins_mod2pi(al - be), 0.0, 0.0}};
  {  // LSL
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      cand[0] = {{1, 0, 1}, {dubins_mod2pi(-al + tmp), std::sqrt(p2), dubins_mod2pi(be - tmp)}};
      ok[0] = true;
    }
  }
  {  // RSR
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      cand[1] = {{-1, 0, -1}, {dubins_mod2pi(al - tmp), std::sqrt(p2), dubins_mod2pi(-be + tmp)}};
      ok[1] = true;
    }
  }
  {  // LSR
    const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      cand[2] = {{1, 0, -1}, {dubins_mod2pi(-al + tmp), p, dubins_mod2pi(-be + tmp)}};
      ok[2] = true;
    }
  }
  {  // RSL
    const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      cand[3] = {{-1, 0, 1}, {dubins_mod2pi(al - tmp), p, dubins_mod2pi(be - tmp)}};
      ok[3] = true;
    }
  }
  {  // RLR
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if (std::fabs(tmp) <= 1.0) {
      const double p = dubins_mod2pi(2.0 * M_PI - std::acos(tmp));
      const double t = dubins_mod2pi(al - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
      cand[4] = {{-1, 1, -1}, {t, p, dubins_mod2pi(al - be - t + p)}};
      ok[4] = true;
    }
  }
  {  // LRL
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if (std::fabs(tmp) <= 1.0) {
      const double p = dubins_mod2pi(2.0 * M_PI - std::acos(tmp));
      const double t = dubins_mod2pi(-al - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
      cand[5] = {{1, -1, 1}, {t, p, dubins_mod2pi(be - al - t + p)}};
      ok[5] = true;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  const double r = 1.0 / kappa;
  for (int i = 0; i < 8; ++i) {
    if (!ok[i]) continue;
    const ztrack::Pose2<double> e = dubins_replay(a, cand[i], kappa);
    const double pos_err = std::hypot(e.x_m - b.x_m, e.y_m - b.y_m);
    const double head_err = ztrack_test::heading_diff_rad(e.psi_rad, b.psi_rad);
    if (pos_err > 1e-7 * (1.0 + r) || head_err > 1e-7) continue;
    const double len = r * (cand[i].len[0] + cand[i].len[1] + cand[i].len[2]);
    if (len < best) best = len;
  }
  return best;
}

}  // namespace ztrack_test
