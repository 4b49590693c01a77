// Single-precision sin, cos, sincos, tan and atan2 for ScalarTraits<float> (math/scalar.hpp):
// a Cody-Waite reduction by pi/2 and minimax polynomials evaluated in float, about 20 to 40
// instructions each on the Cortex-M4F instead of newlib's 84-170 (its sinf/cosf take a
// multi-precision reduction path above |x| = pi/4). Double keeps libm.
//
// Reduction: k = round(x 2/pi), r = x - k (P1 + P2 + P3) with pi/2 split into two 12-bit
// parts (k P1 and k P2 are exact for |k| < 2^12) and a float remainder, so |r| <= pi/4 +
// rounding for |x| <= kMaxReducedRad. Kernels on |r| <= pi/4 (coefficients fitted for this
// file by Lawson's iteration on relative error, then rounded to float):
//   sin r = r + r^3 (S1 + S2 r^2 + S3 r^4)       (fit error 3.8e-9 relative)
//   cos r = 1 - r^2/2 + r^4 (C1 + C2 r^2 + C3 r^4) (fit error 1.2e-10 relative)
//   atan t = t + t^3 (A1 + ... + A5 t^8), |t| <= tan(pi/8) (fit error 6.7e-10 relative)
// Measured against double libm (tests/math/test_float_trig.cpp, which pins the bounds) the
// results are within 1 ulp for sin and cos, 2 ulp for tan and atan2 over the reduced range.
// Inputs outside it (|x| > kMaxReducedRad, inf, NaN) and atan2 with a zero or non-finite
// argument return false from the *_reduced functions, and the caller uses libm.
#pragma once

// No fused multiply-add contraction in these kernels: the 2Sum of the reduction needs its
// roundings, and the Cortex-M4F (VFMA) then computes the same values as the host (no FMA).
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#endif

// sincos_reduced is kept out of line, so that sin_reduced and cos_reduced share its one copy
// of the kernels (inlined, the three cost the Cortex-M4F paper firmware 0.9 KiB of flash).
#if defined(__GNUC__) || defined(__clang__)
#define ZTRACK_FTRIG_OUTLINE __attribute__((noinline))
#else
#define ZTRACK_FTRIG_OUTLINE
#endif

namespace ztrack {
namespace ftrig {

/// Largest |x| reduced here: k < 2^9 quarter turns, so k P1 and k P2 are exact and the
/// first-order tail correction of k P3 (<= 4e-7) stays below 0.1 ulp.
constexpr float kMaxReducedRad = 512.0f;

/// x = k pi/2 + r_hi + r_lo with |r_hi| <= pi/4 (plus rounding), r_lo the reduction's rounding
/// error (2Sum) and k = round(x 2/pi); |x| <= kMaxReducedRad.
inline int reduce_quarter(float x, float& r_hi, float& r_lo) {
  constexpr float two_over_pi = 0x1.45f306p-1f;
  constexpr float p1 = 0x1.922p+0f;      // pi/2, first 12 bits
  constexpr float p2 = -0x1.2aep-18f;    // next 12 bits
  constexpr float p3 = -0x1.de973ep-31f; // the rest, rounded to float
  const float kf = x * two_over_pi;
  const int k = static_cast<int>(kf < 0.0f ? kf - 0.5f : kf + 0.5f);
  const float fk = static_cast<float>(k);
  const float y = x - fk * p1;  // exact: k < 2^12, p1 has 12 bits
  const float w = -(fk * p2);   // exact
  const float r = y + w;
  const float bb = r - y;       // 2Sum: r + e = y + w exactly
  const float e = (y - (r - bb)) + (w - bb);
  r_hi = r;
  r_lo = e - fk * p3;
  return k;
}

/// sin r for |r| <= pi/4 (minimax, see the file comment).
inline float sin_kernel(float r) {
  const float z = r * r;
  return r + r * z * (-0x1.555546p-3f + z * (0x1.11073cp-7f + z * -0x1.994404p-13f));
}

/// cos r for |r| <= pi/4 (minimax, see the file comment); 1 - r^2/2 with its rounding error
/// carried into the tail.
inline float cos_kernel(float r) {
  const float z = r * r;
  const float hz = 0.5f * z;
  const float w = 1.0f - hz;
  return w + (((1.0f - w) - hz) + z * z * (0x1.55554ap-5f + z * (-0x1.6c0c34p-10f + z * 0x1.99ebb2p-16f)));
}

/// sin(r_hi + r_lo) for |r_lo| <= ulp(r_hi): the kernel at r_hi plus r_lo cos r_hi, with cos
/// r_hi ~ 1 - r_hi^2/2 (the neglected r_hi^4/24 r_lo is below 0.02 ulp).
inline float sin_rr(float r_hi, float r_lo) {
  return sin_kernel(r_hi) + r_lo * (1.0f - 0.5f * r_hi * r_hi);
}

/// cos(r_hi + r_lo) for |r_lo| <= ulp(r_hi): the kernel at r_hi minus r_lo sin r_hi ~ r_lo r_hi.
inline float cos_rr(float r_hi, float r_lo) { return cos_kernel(r_hi) - r_lo * r_hi; }

/// sin and cos of r_hi + r_lo (the values sin_rr and cos_rr give).
inline void sincos_kernel(float r_hi, float r_lo, float& sr, float& cr) {
  sr = sin_rr(r_hi, r_lo);
  cr = cos_rr(r_hi, r_lo);
}

/// sin x and cos x for |x| <= kMaxReducedRad (false and nothing written otherwise: use libm).
ZTRACK_FTRIG_OUTLINE inline bool sincos_reduced(float x, float& s, float& c) {
  if (!(x <= kMaxReducedRad && x >= -kMaxReducedRad)) return false;
  constexpr float pio4 = 0x1.921fb6p-1f;
  if (x <= pio4 && x >= -pio4) {
    s = sin_kernel(x);
    c = cos_kernel(x);
    return true;
  }
  float r_hi, r_lo, sr, cr;
  const int k = reduce_quarter(x, r_hi, r_lo);
  sincos_kernel(r_hi, r_lo, sr, cr);
  switch (k & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
  return true;
}

/// sin x for |x| <= kMaxReducedRad (false otherwise: use libm): sincos_reduced's sine, the same
/// bits (one copy of the kernels instead of three, for about 10 more instructions per call).
inline bool sin_reduced(float x, float& s) {
  float c;
  return sincos_reduced(x, s, c);
}

/// cos x for |x| <= kMaxReducedRad (false otherwise: use libm): sincos_reduced's cosine.
inline bool cos_reduced(float x, float& c) {
  float s;
  return sincos_reduced(x, s, c);
}

/// tan x for |x| <= kMaxReducedRad: sin r / cos r, or -cos r / sin r in odd quarters
/// (false otherwise: use libm). One division.
inline bool tan_reduced(float x, float& t) {
  if (!(x <= kMaxReducedRad && x >= -kMaxReducedRad)) return false;
  float r_hi, r_lo, sr, cr;
  const int k = reduce_quarter(x, r_hi, r_lo);
  sincos_kernel(r_hi, r_lo, sr, cr);
  t = (k & 1) != 0 ? -cr / sr : sr / cr;
  return true;
}

/// atan t for |t| <= tan(pi/8) (minimax, see the file comment).
inline float atan_kernel(float t) {
  const float z = t * t;
  return t + t * z *
                 (-0x1.55554ap-2f +
                  z * (0x1.999196p-3f + z * (-0x1.23b528p-3f + z * (0x1.b1ec82p-4f + z * -0x1.f1ef3cp-5f))));
}

/// atan2(y, x) for finite, non-zero x and y (false otherwise: use libm, which knows the signed
/// zeros and infinities). |y|/|x| is brought to |t| <= tan(pi/8) with one division:
/// t = |y|/|x|, (|y| - |x|)/(|y| + |x|) + pi/4 or -|x|/|y| + pi/2.
inline bool atan2_reduced(float y, float x, float& a) {
  constexpr float big = 0x1.fffffep+127f;
  const float ax = x < 0.0f ? -x : x;
  const float ay = y < 0.0f ? -y : y;
  if (!(ax <= big && ay <= big) || ax == 0.0f || ay == 0.0f) return false;
  constexpr float tan_pi_8 = 0x1.a8279ap-2f;
  constexpr float tan_3pi_8 = 0x1.3504f4p+1f;
  constexpr float pio4_hi = 0x1.921fb6p-1f, pio4_lo = -0x1.777a5cp-26f;
  constexpr float pio2_hi = 0x1.921fb6p+0f, pio2_lo = -0x1.777a5cp-25f;
  constexpr float pi_hi = 0x1.921fb6p+1f, pi_lo = -0x1.777a5cp-24f;
  float r;
  if (ay <= tan_pi_8 * ax) {
    r = atan_kernel(ay / ax);
  } else if (ay >= tan_3pi_8 * ax) {
    r = pio2_hi + (atan_kernel(-ax / ay) + pio2_lo);
  } else {
    r = pio4_hi + (atan_kernel((ay - ax) / (ay + ax)) + pio4_lo);
  }
  if (x < 0.0f) r = pi_hi - (r - pi_lo);
  a = y < 0.0f ? -r : r;
  return true;
}

}  // namespace ftrig
}  // namespace ztrack

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
