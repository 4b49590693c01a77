// Normalised Fresnel integrals C(x) = int_0^x cos(pi t^2/2) dt, S(x) = int_0^x sin(pi t^2/2) dt
// (the integrals behind eq:fresnel_integrals after scaling), and their auxiliary function.
//
// Method: for |x| <= 1.5 the power series of F(x) = C + iS = sum_k (i pi/2)^k x^(2k+1) / (k! (2k+1));
// above, F(x) = (1+i)/2 - x h(x) e^(i pi x^2/2), where x h(x) comes from the continued fraction
// of erfc at z = sqrt(pi)/2 (1-i) x (erfc z = 2z/sqrt(pi) e^(-z^2) / (2z^2+1 - 1*2/(2z^2+5 - 3*4/...))),
// evaluated with the modified Lentz algorithm; for |x| > 1/eps the leading asymptotic terms (x^2
// would overflow or carry no digits). Absolute error ~1e-15 (double) for all finite x.
// Non-finite input: +-inf gives +-0.5, NaN gives NaN.
#pragma once

#include "ztrack/math/scalar.hpp"

namespace ztrack {
namespace planner {
namespace detail {

/// 1/k for k = 1..129 as a compile-time table (no divisions in the series loops; v[0] = 0).
template <class S>
struct Reciprocals {
  S v[130];
  constexpr Reciprocals() : v{} {
    v[0] = S(0);
    for (int k = 1; k < 130; ++k) v[k] = c<S>(1.0L / static_cast<long double>(k));
  }
};

/// Series / continued-fraction switch point |x| (eq:fresnel_integrals).
template <class S>
constexpr S fresnel_switch() { return c<S>(1.5); }

/// True for x > 1/eps: there |g(x)| < eps/pi, F(x) = (1+i)/2 to rounding, g(x) = i/(pi x) +
/// 1/(pi^2 x^3) to rounding, and x^2 (the phase, the continued fraction) would lose every
/// digit or overflow to inf (eq:fresnel_integrals).
template <class S>
bool fresnel_asymptotic(S ax) { return ax * m::epsilon<S>() > S(1); }

/// Power series of F(x) = C(x) + i S(x) for small |x| (eq:fresnel_integrals).
template <class S>
void fresnel_series(S x, S& C, S& Sf) {
  static constexpr Reciprocals<S> rc{};
  const S p = m::pi<S>() * x * x * c<S>(0.5);
  S term = x;  // x p^k / k!
  S sc = S(0);
  S ss = S(0);
  for (int k = 0; k < 64; ++k) {
    const S contrib = term * rc.v[2 * k + 1];
    switch (k & 3) {
      case 0: sc += contrib; break;
      case 1: ss += contrib; break;
      case 2: sc -= contrib; break;
      default: ss -= contrib; break;
    }
    if (m::abs(contrib) <= m::epsilon<S>() * c<S>(0.25) * (m::abs(sc) + m::abs(ss))) break;
    term = term * p * rc.v[k + 1];
  }
  C = sc;
  Sf = ss;
}

/// g(x) = x h(x) = ((1+i)/2 - F(x)) e^(-i pi x^2/2) by the erfc continued fraction, x >= 1.5
/// (eq:fresnel_integrals).
template <class S>
void fresnel_aux_cf(S x, S& g_re, S& g_im) {
  const S tiny = c<S>(1e-30);
  const S eps = m::epsilon<S>();
  // Modified Lentz for f = b0 + a1/(b1 + a2/(b2 + ...)), b_n = 1 + 4n - i pi x^2, a_n = -(2n-1)(2n).
  const S bim = -m::pi<S>() * x * x;
  S f_re = S(1);
  S f_im = bim;
  S c_re = f_re;
  S c_im = f_im;
  S d_re = S(0);
  S d_im = S(0);
  for (int n = 1; n < 500; ++n) {
    const S a = -static_cast<S>((2 * n - 1) * (2 * n));
    const S b_re = static_cast<S>(1 + 4 * n);
    // D = 1 / (b + a D)
    S t_re = b_re + a * d_re;
    S t_im = bim + a * d_im;
    if (m::abs(t_re) + m::abs(t_im) < tiny) t_re = tiny;
    const S tn = t_re * t_re + t_im * t_im;
    d_re = t_re / tn;
    d_im = -t_im / tn;
    // C = b + a / C
    const S cn = c_re * c_re + c_im * c_im;
    S u_re = b_re + a * c_re / cn;
    S u_im = bim - a * c_im / cn;
    if (m::abs(u_re) + m::abs(u_im) < tiny) u_re = tiny;
    c_re = u_re;
    c_im = u_im;
    // delta = C D, f *= delta
    const S del_re = c_re * d_re - c_im * d_im;
    const S del_im = c_re * d_im + c_im * d_re;
    const S nf_re = f_re * del_re - f_im * del_im;
    const S nf_im = f_re * del_im + f_im * del_re;
    f_re = nf_re;
    f_im = nf_im;
    // A few ulps: C D of nearly reciprocal values need not round to exactly 1.
    if (m::abs(del_re - S(1)) + m::abs(del_im) <= c<S>(4) * eps) break;
  }
  // g = x / f
  const S fn = f_re * f_re + f_im * f_im;
  g_re = x * f_re / fn;
  g_im = -x * f_im / fn;
}

/// cos and sin of pi x^2 / 2 with x^2 reduced modulo 4 first (eq:fresnel_integrals).
template <class S>
void fresnel_phase(S x, S& cs, S& sn) {
  const S q = m::fmod(x * x, c<S>(4));
  const S ph = m::pi<S>() * c<S>(0.5) * q;
  cs = m::cos(ph);
  sn = m::sin(ph);
}

}  // namespace detail

/// Normalised Fresnel integrals C(x), S(x) with argument pi t^2 / 2 (eq:fresnel_integrals).
template <class S>
void fresnel(S x, S& C, S& Sf) {
  if (!m::isfinite(x)) {
    if (x != x) {  // NOLINT(misc-redundant-expression): NaN test (the m:: seam has no isnan)
      C = x;
      Sf = x;
    } else {
      C = x > S(0) ? c<S>(0.5) : -c<S>(0.5);
      Sf = C;
    }
    return;
  }
  const S ax = m::abs(x);
  S cr;
  S sr;
  if (detail::fresnel_asymptotic(ax)) {
    cr = c<S>(0.5);
    sr = c<S>(0.5);
  } else if (ax <= detail::fresnel_switch<S>()) {
    detail::fresnel_series(ax, cr, sr);
  } else {
    S g_re;
    S g_im;
    detail::fresnel_aux_cf(ax, g_re, g_im);
    S cs;
    S sn;
    detail::fresnel_phase(ax, cs, sn);
    // F = (1+i)/2 - g e^(i pi x^2/2)
    cr = c<S>(0.5) - (g_re * cs - g_im * sn);
    sr = c<S>(0.5) - (g_re * sn + g_im * cs);
  }
  if (x < S(0)) {
    cr = -cr;
    sr = -sr;
  }
  C = cr;
  Sf = sr;
}

/// Auxiliary function g(x) = ((1+i)/2 - (C(x) + i S(x))) e^(-i pi x^2/2) for x >= 0, which is
/// smooth and ~ i/(pi x) for large x; x < 0 is treated as |x| (eq:fresnel_integrals).
template <class S>
void fresnel_aux(S x, S& g_re, S& g_im) {
  const S ax = m::abs(x);
  if (!m::isfinite(ax)) {
    g_re = ax != ax ? ax : S(0);  // NOLINT(misc-redundant-expression): NaN test
    g_im = g_re;
    return;
  }
  if (detail::fresnel_asymptotic(ax)) {
    const S q = (S(1) / m::pi<S>()) / ax;  // 1/(pi x) without overflowing pi x
    g_re = q * q / ax;
    g_im = q;
    return;
  }
  if (ax > detail::fresnel_switch<S>()) {
    detail::fresnel_aux_cf(ax, g_re, g_im);
    return;
  }
  S cr;
  S sr;
  detail::fresnel_series(ax, cr, sr);
  S cs;
  S sn;
  detail::fresnel_phase(ax, cs, sn);
  const S a_re = c<S>(0.5) - cr;
  const S a_im = c<S>(0.5) - sr;
  // (a) * e^(-i ph)
  g_re = a_re * cs + a_im * sn;
  g_im = a_im * cs - a_re * sn;
}

}  // namespace planner
}  // namespace ztrack
