// The fixed-point bit-identity vectors (issue 14): every integer-only primitive of the Q31.32
// Scalar (ztrack/math/fixed*.hpp) over a fixed, seeded input set, each output's raw bits and the
// sticky flags folded into one FNV-1a 64 hash per primitive. Shared by the Cortex-M3 image
// (platform/cortex-m/m3, QEMU mps2-an385, soft-float ABI, no FPU) and the host
// (tests/math/test_fixed_hash.cpp, the build-time host reference): all must print the same
// hashes, and kExpectedHash is their recorded combination.
#pragma once

#include <cstdint>

#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"

namespace ztrack_fw_m3 {

/// FNV-1a over the 8 bytes of each value, little-endian order on every target.
struct Fnv64 {
  std::uint64_t h{0xCBF29CE484222325ull};
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xFFu;
      h *= 0x100000001B3ull;
    }
  }
  void add(ztrack::Fixed x) { add(static_cast<std::uint64_t>(x.raw())); }
};

/// SplitMix64: the seeded inputs.
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Raw value of any magnitude: a random 64-bit pattern arithmetically shifted right by 0..63.
  std::int64_t any() {
    const std::int64_t v = static_cast<std::int64_t>(next());
    const int sh = static_cast<int>(next() & 63u);
    return v >= 0 ? (v >> sh) : ~((~v) >> sh);
  }
  /// Raw value uniform in [-lim, lim] (lim > 0).
  std::int64_t within(std::int64_t lim) {
    const std::uint64_t span = 2u * static_cast<std::uint64_t>(lim) + 1u;
    return static_cast<std::int64_t>(next() % span) - lim;
  }
};

enum Primitive : int {
  kAddSub, kMul, kDiv, kSin, kCos, kTan, kAtan2, kAsin, kAcos, kSqrt, kHypot, kFloorFmod,
  kFresnel, kClothoid, kClothoidOnePiece, kPrimitiveCount
};
constexpr const char* kPrimitiveName[kPrimitiveCount] = {
    "add_sub", "mul", "div", "sin", "cos", "tan", "atan2", "asin", "acos", "sqrt", "hypot",
    "floor_fmod", "fresnel", "clothoid", "clothoid_1p"};
/// Calls per primitive (clothoid: fewer, each integrates up to ~50 pieces).
constexpr int kCalls = 256;
constexpr int kClothoidCalls = 48;

/// The recorded combined hash (FNV-1a of the per-primitive hashes in order): host x86-64 value;
/// the Cortex-M3 image and aarch64 must reproduce it bit for bit.
constexpr std::uint64_t kExpectedHash = 0x698702B27CFE6445ull;

/// Per-primitive hashes and their combination.
struct VectorHashes {
  std::uint64_t h[kPrimitiveCount] = {};
  std::uint64_t combined{0};
};

/// A timer that does nothing (host); the firmware passes SysTick-based probes with the same interface.
struct NoTimer {
  void start(int) {}
  void stop(int) {}
};

/// Runs every primitive over its inputs and hashes the raw outputs and the flags after each
/// group. T: start(prim) / stop(prim) around each call (cost measurement).
template <class T>
VectorHashes run_fixed_vectors(T& timer) {
  using ztrack::Fixed;
  namespace fx = ztrack::fixed;
  const auto R = [](std::int64_t r) { return Fixed::from_raw(r); };
  VectorHashes out;
  constexpr std::int64_t one = Fixed::kOneRaw;
  for (int p = 0; p < kPrimitiveCount; ++p) {
    SplitMix64 rng{0x5EED0000ull + static_cast<std::uint64_t>(p)};
    Fnv64 f;
    fx::clear_flags();
    const int calls = p == kClothoid ? kClothoidCalls : kCalls;  // clothoid_1p: N = 1 piece each
    for (int i = 0; i < calls; ++i) {
      switch (p) {
        case kAddSub: {
          const Fixed a = R(rng.any()), b = R(rng.any());
          timer.start(p);
          const Fixed s = a + b, d = a - b;
          timer.stop(p);
          f.add(s);
          f.add(d);
          break;
        }
        case kMul: {
          const Fixed a = R(rng.any()), b = R(rng.any());
          timer.start(p);
          const Fixed m = a * b;
          timer.stop(p);
          f.add(m);
          break;
        }
        case kDiv: {
          const Fixed a = R(rng.any()), b = R(rng.any());
          timer.start(p);
          const Fixed q = a / b;
          timer.stop(p);
          f.add(q);
          break;
        }
        case kSin:
        case kCos: {
          const Fixed x = R(i < calls / 2 ? rng.within(64 * one) : rng.any());
          timer.start(p);
          const Fixed y = p == kSin ? ztrack::m::sin(x) : ztrack::m::cos(x);
          timer.stop(p);
          f.add(y);
          break;
        }
        case kTan: {
          const Fixed x = R(rng.within(3 * one / 2));
          timer.start(p);
          const Fixed y = ztrack::m::tan(x);
          timer.stop(p);
          f.add(y);
          break;
        }
        case kAtan2: {
          const Fixed y = R(rng.any()), x = R(rng.any());
          timer.start(p);
          const Fixed a = ztrack::m::atan2(y, x);
          timer.stop(p);
          f.add(a);
          break;
        }
        case kAsin:
        case kAcos: {
          const Fixed x = R(i < calls - 8 ? rng.within(one) : rng.within(2 * one));
          timer.start(p);
          const Fixed y = p == kAsin ? ztrack::m::asin(x) : ztrack::m::acos(x);
          timer.stop(p);
          f.add(y);
          break;
        }
        case kSqrt: {
          const std::int64_t r = rng.any();
          const Fixed x = R(i < calls - 8 ? (r < 0 ? -r : r) : r);
          timer.start(p);
          const Fixed y = ztrack::m::sqrt(x);
          timer.stop(p);
          f.add(y);
          break;
        }
        case kHypot: {
          const Fixed x = R(rng.any()), y = R(rng.any());
          timer.start(p);
          const Fixed h = ztrack::m::hypot(x, y);
          timer.stop(p);
          f.add(h);
          break;
        }
        case kFloorFmod: {
          const Fixed x = R(rng.any()), y = R(rng.any());
          timer.start(p);
          const Fixed a = ztrack::m::floor(x), b = ztrack::m::fmod(x, y);
          timer.stop(p);
          f.add(a);
          f.add(b);
          break;
        }
        case kFresnel: {
          const Fixed x = R(i < calls - 32 ? rng.within(8 * one) : rng.any());
          Fixed c, s;
          timer.start(p);
          fx::fresnel(x, c, s);
          timer.stop(p);
          f.add(c);
          f.add(s);
          break;
        }
        default: {
          // kClothoid: the planner's range, |k0| <= 0.3 1/m, |sigma| <= 0.1 1/m^2, s <= 40 m;
          // kClothoidOnePiece: |k0| <= 0.2, |sigma| <= 0.05, s <= 1 m, one piece (the cost of a piece).
          const bool one_piece = p == kClothoidOnePiece;
          const Fixed k0 = R(rng.within(one_piece ? one / 5 : 3 * one / 10));
          const Fixed sg = R(rng.within(one_piece ? one / 20 : one / 10));
          const Fixed s = R(static_cast<std::int64_t>(rng.next() % static_cast<std::uint64_t>((one_piece ? 1 : 40) * one)));
          Fixed jr, ji;
          timer.start(p);
          const ztrack::Status st = fx::clothoid_integral(k0, sg, s, jr, ji);
          timer.stop(p);
          f.add(jr);
          f.add(ji);
          f.add(static_cast<std::uint64_t>(st));
          break;
        }
      }
    }
    f.add(static_cast<std::uint64_t>(fx::flags()));
    out.h[p] = f.h;
  }
  Fnv64 all;
  for (int p = 0; p < kPrimitiveCount; ++p) all.add(out.h[p]);
  out.combined = all.h;
  fx::clear_flags();
  return out;
}

}  // namespace ztrack_fw_m3
