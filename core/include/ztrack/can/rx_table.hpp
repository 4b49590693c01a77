// Table-driven receive stage (opendbc safety style): one row per received message
// (id, length and timeout from the generated DBC tables, plus the decoder of its
// signals), each row guarded by an RxChecker (length, E2E CRC, alive counter, age).
// A frame reaches its decoder only after its checks passed, and an input stays fresh
// only while its last frame that passed the checks AND decoded inside its DBC ranges
// is younger than the row's timeout (can::within_timeout). Frames are judged at their
// receive time (can::receive_time_us: the backend timestamp, else the step time).
//
// Spec: a type with
//   using Values = ...;                                        // what the decoders fill
//   static constexpr std::array<RxRow<Values>, N> kRows{...};  // one row per message
// No heap; cost per frame: a linear id search over the N rows, the checks, the decoder.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/message_spec.hpp"
#include "ztrack/can/rx_check.hpp"

namespace ztrack {
namespace can {

/// One received message: its generated spec and the decoder of its signals.
template <class Values>
struct RxRow {
  MessageSpec msg;  ///< id, length, DBC receive timeout (ZtRxTimeoutMs)
  /// Decodes the payload into values; false (values unchanged) if a signal is outside its DBC range.
  bool (*decode)(const std::array<std::uint8_t, 8>& data, Values& values);
};

/// Frame counters of a receive stage.
struct RxCounters {
  std::uint32_t frames{0};         ///< frames offered
  std::uint32_t rejected{0};       ///< failed the length/CRC/counter checks
  std::uint32_t decode_errors{0};  ///< passed the checks, a signal outside its DBC range
  std::uint32_t unknown{0};        ///< ids without a row (or extended ids)
};

/// The receive stage over the rows of Spec: checks, decoders and freshness of each input.
template <class Spec>
class RxTable {
 public:
  using Values = typename Spec::Values;
  static constexpr std::size_t kRows = Spec::kRows.size();
  /// Row index returned by consume() for a frame that was not used.
  static constexpr std::size_t kNone = kRows;

  /// (Re)arms every row's checks: N wrong counters in a row tolerated, r good ones revalidate;
  /// timeout_us > 0 replaces the DBC timeouts (a node whose inputs have no ZtRxTimeoutMs).
  void configure(std::uint8_t max_counter_errors, std::uint8_t resync_frames, std::int64_t timeout_us = 0) {
    for (std::size_t i = 0; i < kRows; ++i) {
      RxCheckConfig c = rx_config_for(Spec::kRows[i].msg, max_counter_errors, resync_frames);
      if (timeout_us > 0) c.timeout_us = timeout_us;
      chk_[i] = RxChecker(c);
      have_[i] = false;
      t_us_[i] = 0;
    }
  }

  /// Checks and decodes frame f (received by now_us); returns the index of the row whose
  /// values it updated, kNone if it was unknown, rejected or undecodable (counted).
  std::size_t consume(const Frame& f, std::int64_t now_us) {
    ++cnt_.frames;
    const std::size_t i = row_of(f);
    if (i == kNone) {
      ++cnt_.unknown;
      return kNone;
    }
    const std::int64_t t_us = receive_time_us(f, now_us);
    if (chk_[i].check(f, t_us) != RxVerdict::Accepted) {
      ++cnt_.rejected;
      return kNone;
    }
    if (!Spec::kRows[i].decode(f.data, values_)) {
      ++cnt_.decode_errors;
      return kNone;
    }
    have_[i] = true;
    t_us_[i] = t_us;
    return i;
  }

  /// True if row i's last used frame is within its timeout at now_us and its stream is valid.
  bool fresh(std::size_t i, std::int64_t now_us) const {
    return within_timeout(have_[i], t_us_[i], now_us, chk_[i].config().timeout_us) && chk_[i].stream_valid();
  }
  /// Receive time of row i's last used frame (0 before any).
  std::int64_t received_us(std::size_t i) const { return t_us_[i]; }
  /// True once row i has had a used frame.
  bool received(std::size_t i) const { return have_[i]; }
  /// Receive-check state of row i.
  const RxChecker& checker(std::size_t i) const { return chk_[i]; }
  /// The decoded values (each the last one that passed its checks and ranges).
  const Values& values() const { return values_; }
  /// Frame counters.
  const RxCounters& counters() const { return cnt_; }

 private:
  static std::size_t row_of(const Frame& f) {
    if (f.extended) return kNone;
    for (std::size_t i = 0; i < kRows; ++i) {
      if (Spec::kRows[i].msg.id == f.id) return i;
    }
    return kNone;
  }

  std::array<RxChecker, kRows> chk_{};
  std::array<bool, kRows> have_{};
  std::array<std::int64_t, kRows> t_us_{};
  Values values_{};
  RxCounters cnt_{};
};

}  // namespace can
}  // namespace ztrack
