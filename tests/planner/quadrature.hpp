// Independent long-double Gauss-Legendre quadrature for the planner tests: the reference
// values the closed forms (Fresnel, clothoid end points) are checked against.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace ztrack_test {

/// Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1], by Newton on P_n.
template <std::size_t N>
struct GaussLegendre {
  std::array<long double, N> x{};
  std::array<long double, N> w{};
  GaussLegendre() {
    const long double pi = 3.141592653589793238462643383279502884L;
    for (std::size_t i = 0; i < N; ++i) {
      long double z = std::cos(pi * (static_cast<long double>(i) + 0.75L) /
                               (static_cast<long double>(N) + 0.5L));
      long double dp = 0.0L;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1.0L;
        long double p1 = z;
        for (std::size_t k = 2; k <= N; ++k) {
          const long double kk = static_cast<long double>(k);
          const long double p2 = ((2.0L * kk - 1.0L) * z * p1 - (kk - 1.0L) * p0) / kk;
          p0 = p1;
          p1 = p2;
        }
        dp = static_cast<long double>(N) * (z * p1 - p0) / (z * z - 1.0L);
        const long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = z;
      w[i] = 2.0L / ((1.0L - z * z) * dp * dp);
    }
  }
};

/// Integral of f over [a, b] with `panels` composite 12-point Gauss-Legendre panels.
template <class F>
long double integrate(F f, long double a, long double b, int panels) {
  static const GaussLegendre<12> gl;
  const long double h = (b - a) / static_cast<long double>(panels);
  long double sum = 0.0L;
  for (int p = 0; p < panels; ++p) {
    const long double mid = a + (static_cast<long double>(p) + 0.5L) * h;
    long double part = 0.0L;
    for (std::size_t i = 0; i < 12; ++i) part += gl.w[i] * f(mid + 0.5L * h * gl.x[i]);
    sum += 0.5L * h * part;
  }
  return sum;
}

}  // namespace ztrack_test
