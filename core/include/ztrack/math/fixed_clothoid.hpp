// Integer-only clothoid evaluation and Fresnel integrals for the Q31.32 Scalar
// (eq:fresnel_integrals, eq:extended_dubins): the fixed-point counterparts of
// planner::clothoid_integral and planner::fresnel (planner/segment_eval.hpp, planner/fresnel.hpp),
// with the same names and argument order, in namespace ztrack::fixed (so an unqualified call on
// Fixed arguments inside the planner's templates finds these by argument-dependent lookup).
//
// Method: J(s) = int_0^s exp(i (k0 u + sigma u^2/2)) du is split into N equal pieces such that
// on each |A| = |kappa_j h| <= 1 and |B| = |sigma| h^2 <= 1 (N = max(ceil(K s), ceil(sqrt|sigma| s)),
// K = max(|k0|, |k0 + sigma s|)); a piece is h times the power series of
// int_0^1 exp(i (A t + B t^2/2)) dt (terms (n+1) c_{n+1} = i (A c_n + B c_{n-1}), Q4.60, until
// they vanish, at most 44), rotated by the heading at its start, which is carried from piece to
// piece by exact-phase rotations exp(i (A + B/2)) in Q2.62. A_j and B_j come from the exact
// integer products (Q64 curvature x Q32 length), so no phase error accumulates. Sums run in
// 128 bits (Q.92) and are rounded once to Q31.32. Worst errors and cost: docs/fixed-point.md.
#pragma once

#include <cstdint>

#include "ztrack/math/fixed_constants.hpp"
#include "ztrack/math/fixed_elementary.hpp"
#include "ztrack/math/fixed_q32.hpp"
#include "ztrack/math/fixed_wide.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace fixed {

/// Largest number of pieces of one clothoid evaluation (total turning |A| summed <= 4096 rad).
constexpr int kClothoidMaxPieces = 4096;
/// |x| from which fresnel() uses the asymptotic expansion instead of the piecewise series.
constexpr int kFresnelAsymptoticFrom = 6;

namespace detail {

/// round(2^62 / k), k = 0..45 (entry 0 unused), computed at compile time.
struct RecipTable {
  std::int64_t v[46];
  constexpr RecipTable() : v{} {
    for (int i = 1; i < 46; ++i) v[i] = recip_q62(i);
  }
};
constexpr RecipTable kRecip{};

/// int_0^1 exp(i (A t + B t^2 / 2)) dt for |A|, |B| <= ~1 (Q2.62 in, Q4.60 out), power series.
/// Truncation: the loop stops when two consecutive coefficients round to zero (|c_n| < 2^-61).
constexpr void piece_series(std::int64_t A, std::int64_t B, std::int64_t& p_re, std::int64_t& p_im) {
  std::int64_t cm_re = 0, cm_im = 0;                        // c_{n-1}
  std::int64_t c_re = std::int64_t{1} << 60, c_im = 0;      // c_n, c_0 = 1
  std::int64_t s_re = c_re, s_im = 0;                       // sum c_n / (n + 1)
  for (int n = 0; n < 44; ++n) {
    const std::int64_t t_re = mulq(A, c_re, 62) + mulq(B, cm_re, 62);
    const std::int64_t t_im = mulq(A, c_im, 62) + mulq(B, cm_im, 62);
    const std::int64_t r = kRecip.v[n + 1];
    cm_re = c_re;
    cm_im = c_im;
    c_re = -mulq(t_im, r, 62);  // i t / (n + 1)
    c_im = mulq(t_re, r, 62);
    const std::int64_t w = kRecip.v[n + 2];
    s_re += mulq(c_re, w, 62);
    s_im += mulq(c_im, w, 62);
    if (c_re == 0 && c_im == 0 && cm_re == 0 && cm_im == 0) break;
  }
  p_re = s_re;
  p_im = s_im;
}

/// round(a / 2^n) of a two's complement 128-bit value as int64; false if it does not fit.
constexpr bool i128_to_i64(wide::U128 a, int n, std::int64_t& out) {
  const bool negative = wide::is_negative(a);
  const wide::U128 m = wide::shr_round(negative ? wide::neg(a) : a, n);
  if (m.hi != 0u || m.lo > static_cast<std::uint64_t>(Q32::kMaxRaw)) return false;
  out = wide::with_sign(m.lo, negative);
  return true;
}

/// The piecewise integration: N pieces over [0, s] (raw s >= 0), phase(u_raw, h_raw, A, B) gives
/// A = kappa(u) h and B = sigma h^2 (Q2.62) of the piece starting at u. Returns false on overflow
/// of the result.
template <class Phase>
constexpr bool integrate(int N, std::int64_t s_raw, const Phase& phase, std::int64_t& j_re, std::int64_t& j_im) {
  const std::int64_t h = s_raw / N;
  std::int64_t e_re = kOneQ62, e_im = 0;  // exp(i psi(u_j)), Q2.62
  wide::U128 acc_re{}, acc_im{};          // Q.92: Q32 length x Q60 value
  for (int j = 0; j < N; ++j) {
    const std::int64_t u = h * j;
    const std::int64_t hj = (j == N - 1) ? s_raw - u : h;
    std::int64_t A = 0, B = 0;
    phase(u, hj, A, B);
    std::int64_t p_re = 0, p_im = 0;
    piece_series(A, B, p_re, p_im);
    const std::int64_t w_re = mulq(e_re, p_re, 62) - mulq(e_im, p_im, 62);  // Q60
    const std::int64_t w_im = mulq(e_re, p_im, 62) + mulq(e_im, p_re, 62);
    acc_re = wide::add(acc_re, wide::mul_i64(w_re, hj));
    acc_im = wide::add(acc_im, wide::mul_i64(w_im, hj));
    std::int64_t rs = 0, rc = 0;
    sincos_turn(turns_of_q62(A + B / 2), rs, rc);
    const std::int64_t n_re = mulq(e_re, rc, 62) - mulq(e_im, rs, 62);
    const std::int64_t n_im = mulq(e_re, rs, 62) + mulq(e_im, rc, 62);
    e_re = n_re;
    e_im = n_im;
  }
  return i128_to_i64(acc_re, 60, j_re) && i128_to_i64(acc_im, 60, j_im);
}

/// ceil(raw / 2^32) of a raw value >= 0, as a piece count, or kClothoidMaxPieces + 1 if larger.
constexpr int ceil_pieces(Q32 v) {
  if (!v.finite() || v.raw() > (std::int64_t{kClothoidMaxPieces} << 32)) return kClothoidMaxPieces + 1;
  const std::int64_t c = (v.raw() + (Q32::kOneRaw - 1)) / Q32::kOneRaw;  // v >= 0: no overflow here
  return c > kClothoidMaxPieces ? kClothoidMaxPieces + 1 : static_cast<int>(c);
}

}  // namespace detail

/// Local displacement J = int_0^s exp(i (k0 u + sigma u^2/2)) du of a curve leaving the origin
/// with heading 0 (eq:fresnel_integrals), integer-only. s <= 0 gives J = 0. Returns OutOfRange
/// (J = 0, kDomain raised) when more than kClothoidMaxPieces pieces would be needed, NotFinite
/// (kOverflow) for a non-finite input or result. Cost ~8.6e3 Cortex-M3 instructions per piece.
inline Status clothoid_integral(Q32 k0_per_m, Q32 sigma_per_m2, Q32 s_m, Q32& j_re, Q32& j_im) {
  j_re = Q32{};
  j_im = Q32{};
  if (!k0_per_m.finite() || !sigma_per_m2.finite() || !s_m.finite()) {
    raise(kOverflow);
    return Status::NotFinite;
  }
  if (!(s_m > Q32{})) return Status::Ok;
  const Q32 k1 = k0_per_m + sigma_per_m2 * s_m;
  const Q32 kmax = abs(k0_per_m) > abs(k1) ? abs(k0_per_m) : abs(k1);
  const int n1 = detail::ceil_pieces(kmax * s_m);
  const int n2 = detail::ceil_pieces(sqrt(abs(sigma_per_m2)) * s_m);
  int N = n1 > n2 ? n1 : n2;
  if (N < 1) N = 1;
  if (N > kClothoidMaxPieces || !k1.finite()) {
    raise(kDomain);
    return Status::OutOfRange;
  }
  const std::int64_t k0r = k0_per_m.raw(), sgr = sigma_per_m2.raw();
  const auto phase = [k0r, sgr](std::int64_t u, std::int64_t h, std::int64_t& A, std::int64_t& B) {
    // kappa(u) in Q.64 = k0 2^32 + sigma u (exact), A = kappa h (Q.96 -> Q2.62), B = (sigma h) h.
    const wide::U128 kappa = wide::add(wide::shl(wide::from_i64(k0r), 32), wide::mul_i64(sgr, u));
    const std::uint64_t hu = static_cast<std::uint64_t>(h);
    wide::mul_shift_i128_u64(kappa, hu, 34, A);
    wide::mul_shift_i128_u64(wide::mul_i64(sgr, h), hu, 34, B);
  };
  std::int64_t jr = 0, ji = 0;
  if (!detail::integrate(N, s_m.raw(), phase, jr, ji)) {
    raise(kOverflow);
    return Status::NotFinite;
  }
  j_re = Q32::from_raw(jr);
  j_im = Q32::from_raw(ji);
  return Status::Ok;
}

namespace detail {

/// Ratios of consecutive coefficients of the asymptotic f and g (A&S 7.3.27-28):
/// 1*3*...*(4m-1) / 1*3*...*(4m-5) = (4m-3)(4m-1) and 1*3*...*(4m+1) / 1*3*...*(4m-3) = (4m-1)(4m+1),
/// m = 1..6, so the sums are evaluated in Horner form without forming a large coefficient times a
/// tiny power of w (whose rounding the coefficient would amplify).
constexpr std::int64_t kFresnelFRatio[6] = {3, 35, 99, 195, 323, 483};
constexpr std::int64_t kFresnelGRatio[6] = {15, 63, 143, 255, 399, 575};

/// 1 - r1 w (1 - r2 w (1 - ... (1 - r6 w))) = sum_m (-1)^m c_m w^m, w in Q2.62, w <= (1/(36 pi))^2:
/// r_m w <= 575 w < 0.05 (the integer product cannot overflow); ~12 roundings of 2^-63.
constexpr std::int64_t asymptotic_sum(const std::int64_t (&ratio)[6], std::int64_t w) {
  std::int64_t v = kOneQ62;
  for (int m = 5; m >= 0; --m) v = kOneQ62 - mulq(ratio[m] * w, v, 62);
  return v;
}

/// C(x), S(x) in Q2.62 for x >= 6 (raw): C = 1/2 + f sin(pi x^2/2) - g cos, S = 1/2 - f cos - g sin,
/// f = (1/(pi x)) sum (-1)^n (4n-1)!! w^n, g = (1/(pi^2 x^3)) sum (-1)^n (4n+1)!! w^n, w = (pi x^2)^-2;
/// truncation after m = 6 (first omitted terms) < 3e-16 at x = 6. The phase uses x^2 mod 4 from the exact 128-bit square.
constexpr void fresnel_asymptotic(std::int64_t x_raw, std::int64_t& c62, std::int64_t& s62) {
  std::uint64_t q = 0u;  // 1/x in Q2.62 = 2^94 / raw
  wide::div_round(wide::U128{std::uint64_t{1} << 30, 0u}, static_cast<std::uint64_t>(x_raw), q);
  const std::int64_t qi = static_cast<std::int64_t>(q);
  const std::int64_t q2 = mulq(qi, qi, 62);
  const std::int64_t u = mulq(q2, k::kInvPiQ62, 62);  // 1/(pi x^2)
  const std::int64_t w = mulq(u, u, 62);
  const std::int64_t f = mulq(mulq(qi, k::kInvPiQ62, 62), asymptotic_sum(kFresnelFRatio, w), 62);
  const std::int64_t g = mulq(mulq(mulq(q2, qi, 62), k::kInvPi2Q62, 62), asymptotic_sum(kFresnelGRatio, w), 62);
  const wide::U128 x2 = wide::mul_u64(static_cast<std::uint64_t>(x_raw), static_cast<std::uint64_t>(x_raw));
  const std::uint64_t turn = ((x2.hi & 3u) << 62) | (x2.lo >> 2);  // (x^2 mod 4) / 4 turns, Q0.64
  std::int64_t sn = 0, cs = 0;
  sincos_turn(turn, sn, cs);
  const std::int64_t half = std::int64_t{1} << 61;
  c62 = half + mulq(f, sn, 62) - mulq(g, cs, 62);
  s62 = half - mulq(f, cs, 62) - mulq(g, sn, 62);
}

}  // namespace detail

/// Normalised Fresnel integrals C(x) = int_0^x cos(pi t^2/2) dt, S(x) = int_0^x sin(pi t^2/2) dt
/// (eq:fresnel_integrals), integer-only: |x| < 6 by the piecewise series with sigma = pi exact
/// (Q2.62; N = ceil(pi x^2) <= 114 pieces), |x| >= 6 by the asymptotic expansion. +-inf: +-1/2.
inline void fresnel(Q32 x, Q32& C, Q32& Sf) {
  if (!x.finite()) {
    C = x.raw() > 0 ? Q32::from_raw(Q32::kOneRaw / 2) : Q32::from_raw(-Q32::kOneRaw / 2);
    Sf = C;
    return;
  }
  const std::int64_t ax = static_cast<std::int64_t>(wide::mag(x.raw()));
  std::int64_t cr = 0, sr = 0;
  if (ax >= std::int64_t{kFresnelAsymptoticFrom} * Q32::kOneRaw) {
    std::int64_t c62 = 0, s62 = 0;
    detail::fresnel_asymptotic(ax, c62, s62);
    cr = detail::shr_round_i64(c62, 30);
    sr = detail::shr_round_i64(s62, 30);
  } else if (ax > 0) {
    // N = ceil(pi x^2): |A| = pi u h <= pi x h <= 1 needs N >= pi x^2; |B| = pi h^2 <= 1 then too.
    const wide::U128 x2 = wide::shr_round(wide::mul_u64(static_cast<std::uint64_t>(ax), static_cast<std::uint64_t>(ax)), 32);
    int N = detail::ceil_pieces(Q32::from_raw(static_cast<std::int64_t>(x2.lo)) * Q32::from_raw(k::kPiQ32));
    if (N < 1) N = 1;
    const auto phase = [](std::int64_t u, std::int64_t h, std::int64_t& A, std::int64_t& B) {
      // A = pi u h, B = pi h^2: Q.64 products times pi in Q2.62, shifted by 64 to Q2.62.
      const std::uint64_t hu = static_cast<std::uint64_t>(h);
      wide::mul_shift_i128_u64(wide::mul_u64(static_cast<std::uint64_t>(u), hu), k::kPiQ62, 64, A);
      wide::mul_shift_i128_u64(wide::mul_u64(hu, hu), k::kPiQ62, 64, B);
    };
    detail::integrate(N, ax, phase, cr, sr);  // |C|, |S| < 1: cannot overflow
  }
  if (x.raw() < 0) {
    cr = -cr;
    sr = -sr;
  }
  C = Q32::from_raw(cr);
  Sf = Q32::from_raw(sr);
}

}  // namespace fixed
}  // namespace ztrack
