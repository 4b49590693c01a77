// One piece of a continuous-curvature path and the fixed-capacity path made of them.
//
// Sign convention (matches ztrack-plan's JSON): left turns positive. Along a
// segment, at arc length s in [0, length_m]:
//     kappa(s) = kappa_start_per_m + sigma_per_m2 * s
//     psi(s)   = start.psi_rad + kappa_start_per_m * s + sigma_per_m2 * s^2 / 2
// which is the extended Dubins model (eq:extended_dubins) with d/dt = v d/ds.
// Line: kappa_start = sigma = 0. Arc: sigma = 0. Clothoid: sigma != 0.
// Direction of travel d = `direction` (+1 forward, the default, -1 reverse; steering_functions'
// delta_s = d length): u in [0, length_m] is the distance travelled, kappa is the steering
// curvature tan(phi)/L and sigma its derivative in u, so that
//     dx/du = d cos(psi), dy/du = d sin(psi), dpsi/du = d (kappa_start + sigma u),
// i.e. psi(u) = start.psi_rad + d (kappa_start u + sigma u^2 / 2). For d = +1 this is the above.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

enum class SegmentType : std::uint8_t { Line, Arc, Clothoid };

/// Stable lower-case name of a segment type ("line", "arc", "clothoid").
constexpr const char* to_string(SegmentType t) {
  return t == SegmentType::Line ? "line" : (t == SegmentType::Arc ? "arc" : "clothoid");
}

/// A line, arc or clothoid starting at `start`, parametrised by arc length.
template <class S>
struct Segment {
  SegmentType type{SegmentType::Line};
  Pose2<S> start{};          ///< pose at s = 0
  S length_m{};              ///< arc length, >= 0
  S kappa_start_per_m{};     ///< signed curvature at s = 0 (left positive)
  S sigma_per_m2{};          ///< signed sharpness dkappa/ds (eq:extended_dubins sigma, per metre)
  std::int8_t direction{1};  ///< +1 forward, -1 reverse (dx/du = direction cos psi)
};

/// Fixed-capacity sequence of segments; capacity N is a compile-time constant and
/// pushing past it is reported (Status::CapacityExceeded), never undefined.
template <class S, std::size_t N>
class CcPath {
 public:
  static constexpr std::size_t capacity = N;

  /// Appends one segment; CapacityExceeded (path unchanged) when full.
  Status push(const Segment<S>& seg) {
    if (count_ >= N) return Status::CapacityExceeded;
    segments_[count_++] = seg;
    return Status::Ok;
  }
  /// Removes every segment.
  void clear() { count_ = 0; }
  /// Drops segments past `n` (no-op if n >= size()).
  void truncate(std::size_t n) { if (n < count_) count_ = n; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const Segment<S>& operator[](std::size_t i) const { return segments_[i]; }
  Segment<S>& operator[](std::size_t i) { return segments_[i]; }
  const Segment<S>* begin() const { return segments_.data(); }
  const Segment<S>* end() const { return segments_.data() + count_; }
  /// Sum of the segment lengths, metres.
  S length_m() const {
    S total{};
    for (std::size_t i = 0; i < count_; ++i) total += segments_[i].length_m;
    return total;
  }

 private:
  std::array<Segment<S>, N> segments_{};
  std::size_t count_{0};
};

}  // namespace planner
}  // namespace ztrack
