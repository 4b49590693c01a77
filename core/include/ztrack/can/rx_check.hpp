// Receive checks of one input message, in the style of opendbc's safety rx checks:
// length, E2E CRC, alive counter (wrong counters are counted; more than N wrong in a
// row invalidate the stream until it resynchronises) and age timeout. Time is an
// explicit argument (integer microseconds), so tests drive it.
#pragma once

#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/message_spec.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace can {

/// The freshness rule, written once: true if an event that happened (have) at t_us is at most
/// timeout_us old at now_us; an event stamped in the future (now_us < t_us) is not fresh.
constexpr bool within_timeout(bool have, std::int64_t t_us, std::int64_t now_us, std::int64_t timeout_us) {
  return have && now_us >= t_us && (now_us - t_us) <= timeout_us;
}

/// The time frame f was received: its backend timestamp when it has one that is not after now_us
/// (a clock step or a foreign clock must not make a frame younger than the step), else now_us.
/// kNoTimestamp is negative, so the test timestamp_us >= 0 also rejects it.
constexpr std::int64_t receive_time_us(const Frame& f, std::int64_t now_us) {
  static_assert(kNoTimestamp < 0, "receive_time_us: kNoTimestamp must fail timestamp_us >= 0");
  return (f.timestamp_us >= 0 && f.timestamp_us <= now_us) ? f.timestamp_us : now_us;
}

/// Parameters of the receive checks of one message.
struct RxCheckConfig {
  std::uint32_t id{0};
  std::uint8_t len{8};
  std::int64_t timeout_us{0};                ///< max age of the last accepted frame (> 0)
  std::uint8_t max_consecutive_counter_errors{3};  ///< N: N+1 wrong counters in a row invalidate
  std::uint8_t resync_frames{2};             ///< correct counters in a row that revalidate the stream
};

/// RxCheckConfig for message spec `msg` with its DBC timeout (ZtRxTimeoutMs).
constexpr RxCheckConfig rx_config_for(const MessageSpec& msg, std::uint8_t max_counter_errors = 3,
                                      std::uint8_t resync_frames = 2) {
  return RxCheckConfig{msg.id, msg.len, msg.rx_timeout_us, max_counter_errors, resync_frames};
}

/// Why a frame was or was not accepted.
enum class RxVerdict : std::uint8_t { Accepted, WrongId, BadLength, BadCrc, StreamInvalid, Unconfigured };

/// Receive-check state of one message stream.
class RxChecker {
 public:
  RxChecker() = default;
  explicit RxChecker(const RxCheckConfig& cfg) : cfg_(cfg) {}

  /// True if the configuration is usable (positive timeout, 8-byte-or-less length).
  bool config_valid() const { return cfg_.timeout_us > 0 && cfg_.len >= 2 && cfg_.len <= 8; }

  /// Runs length, CRC and counter checks on frame f received at now_us; Accepted means its data may be used.
  RxVerdict check(const Frame& f, std::int64_t now_us) {
    if (!config_valid()) return RxVerdict::Unconfigured;
    if (f.id != cfg_.id || f.extended) return RxVerdict::WrongId;
    if (f.len != cfg_.len) {
      ++length_errors_;
      return RxVerdict::BadLength;
    }
    if (!crc_ok(f)) {
      ++crc_errors_;
      return RxVerdict::BadCrc;
    }
    const std::uint8_t ctr = alive_counter(f);
    // After a timeout (or at start) the first good frame sets the counter reference.
    const bool resume = !within_timeout(have_counter_, last_rx_us_, now_us, cfg_.timeout_us);
    if (resume) {
      consecutive_counter_errors_ = 0;
      good_run_ = 0;
    } else if (ctr == next_counter(last_counter_)) {
      consecutive_counter_errors_ = 0;
      if (!stream_valid_) {
        ++good_run_;
        if (good_run_ >= cfg_.resync_frames) stream_valid_ = true;
      }
    } else {
      ++counter_errors_;
      good_run_ = 0;
      if (consecutive_counter_errors_ < 255U) ++consecutive_counter_errors_;
      if (consecutive_counter_errors_ > cfg_.max_consecutive_counter_errors) stream_valid_ = false;
    }
    have_counter_ = true;
    last_counter_ = ctr;
    last_rx_us_ = now_us;
    if (!stream_valid_) return RxVerdict::StreamInvalid;
    have_accepted_ = true;
    last_accept_us_ = now_us;
    return RxVerdict::Accepted;
  }

  /// True if a frame was accepted no longer than timeout_us ago and the stream is valid.
  bool fresh(std::int64_t now_us) const {
    return have_accepted_ && stream_valid_ && !age_exceeded(now_us);
  }

  /// Status of the stream at now_us: Ok (fresh), StaleInput (never / too old), CorruptInput (counter-invalid).
  Status status(std::int64_t now_us) const {
    if (!stream_valid_) return Status::CorruptInput;
    if (!have_accepted_ || age_exceeded(now_us)) return Status::StaleInput;
    return Status::Ok;
  }

  /// False while the stream is invalidated by more than N consecutive wrong counters.
  bool stream_valid() const { return stream_valid_; }
  /// Frames rejected for a wrong length.
  std::uint32_t length_errors() const { return length_errors_; }
  /// Frames rejected for a CRC mismatch.
  std::uint32_t crc_errors() const { return crc_errors_; }
  /// Wrong alive counters seen in total.
  std::uint32_t counter_errors() const { return counter_errors_; }
  /// Wrong alive counters in a row (0 after a correct one).
  std::uint8_t consecutive_counter_errors() const { return consecutive_counter_errors_; }
  /// Receive time of the last accepted frame.
  std::int64_t last_accept_us() const { return last_accept_us_; }
  /// The check parameters.
  const RxCheckConfig& config() const { return cfg_; }

 private:
  bool age_exceeded(std::int64_t now_us) const {
    return !within_timeout(have_accepted_, last_accept_us_, now_us, cfg_.timeout_us);
  }

  RxCheckConfig cfg_{};
  bool have_counter_{false};
  bool have_accepted_{false};
  bool stream_valid_{true};
  std::uint8_t last_counter_{0};
  std::uint8_t consecutive_counter_errors_{0};
  std::uint8_t good_run_{0};
  std::uint32_t length_errors_{0};
  std::uint32_t crc_errors_{0};
  std::uint32_t counter_errors_{0};
  std::int64_t last_accept_us_{0};
  std::int64_t last_rx_us_{0};
};

}  // namespace can
}  // namespace ztrack
