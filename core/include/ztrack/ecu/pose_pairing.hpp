// Pose pairing: the localisation sends one pose as two frames, POSE_XY and POSE_HEADING,
// tagged with the same POSE_EPOCH (docs/protocol.md, "Pose"). A pose is used only as a
// matched pair of frames that are both fresh, and the pair is as old as its OLDER frame
// (not the time it was looked at, which would stretch the timeout).
#pragma once

#include <cstdint>

#include "ztrack/can/rx_check.hpp"

namespace ztrack {
namespace ecu {

/// Decoded POSE_XY: rear-axle position and epoch (-1: none yet).
template <class S>
struct PoseXyValues {
  S x_m{};
  S y_m{};
  std::int64_t epoch{-1};
};

/// Decoded POSE_HEADING: heading, epoch (-2: none yet, never equal to an unset POSE_XY) and validity.
template <class S>
struct PoseHeadingValues {
  S psi_rad{};
  std::int64_t epoch{-2};
  bool valid{false};
};

/// The last matched pose and its age.
template <class S>
class PosePairing {
 public:
  /// Takes the latest XY and heading frames (each fresh or not, received at xy_us / hd_us) and keeps
  /// them as the pose if both are fresh and carry the same epoch; the pair's time is the older one.
  void update(bool xy_fresh, const PoseXyValues<S>& xy, std::int64_t xy_us, bool hd_fresh,
              const PoseHeadingValues<S>& hd, std::int64_t hd_us) {
    if (!(xy_fresh && hd_fresh && xy.epoch == hd.epoch)) return;
    x_m_ = xy.x_m;
    y_m_ = xy.y_m;
    psi_rad_ = hd.psi_rad;
    valid_ = hd.valid;
    t_us_ = xy_us < hd_us ? xy_us : hd_us;
    have_ = true;
  }
  /// True if a pair exists, is at most timeout_us old at now_us, and both streams are valid.
  bool fresh(std::int64_t now_us, std::int64_t timeout_us, bool streams_valid) const {
    return can::within_timeout(have_, t_us_, now_us, timeout_us) && streams_valid;
  }
  /// Position and heading of the last pair (zero before any).
  S x_m() const { return x_m_; }
  S y_m() const { return y_m_; }
  S psi_rad() const { return psi_rad_; }
  /// POSE_VALID of the last pair (false before any).
  bool localisation_valid() const { return valid_; }
  /// True once a pair has been formed.
  bool has_pair() const { return have_; }
  /// Time of the last pair: receive time of its older frame.
  std::int64_t paired_us() const { return t_us_; }

 private:
  S x_m_{};
  S y_m_{};
  S psi_rad_{};
  bool valid_{false};
  bool have_{false};
  std::int64_t t_us_{0};
};

}  // namespace ecu
}  // namespace ztrack
