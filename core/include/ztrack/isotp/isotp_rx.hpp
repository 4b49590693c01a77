// Allocation-free ISO 15765-2 (ISO-TP) receiver, classic CAN, normal addressing
// (docs/protocol.md "ISO-TP"): single frame, first frame + consecutive frames with
// sequence numbers, the flow-control frames it emits (block size and STmin configurable),
// N_Cr supervision on integer-microsecond time passed in, and every failure reported as an
// isotp::Error with the reception abandoned (a message is delivered whole or not at all), except
// a frame of unknown type or without data (BadFrame), which ISO 15765-2 ignores.
// Capacity is the longest message it accepts; a longer first frame is answered FC.OVFLW.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/isotp/isotp_common.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace isotp {

/// Receiver configuration. Times in microseconds.
struct RxConfig {
  std::uint32_t rx_id{0};          ///< CAN id of the sender's SF/FF/CF
  std::uint32_t fc_id{0};          ///< CAN id of the flow-control frames this receiver sends
  bool extended_ids{false};        ///< 29-bit ids (both)
  std::uint8_t block_size{0};      ///< BS: consecutive frames per flow control (0: one FC for the whole message)
  std::int64_t stmin_us{0};        ///< STmin asked of the sender (coded by encode_stmin, 0 .. 127 ms)
  std::int64_t n_cr_us{1000000};   ///< N_Cr: longest wait for the next consecutive frame (ISO default 1000 ms)
  bool pad_flow_control{true};     ///< send flow control with DLC 8, unused bytes = padding
  std::uint8_t padding{0xCC};
};

/// What the receiver counted since configure() (never reset otherwise).
struct RxStatistics {
  std::uint32_t messages{0};          ///< complete messages delivered
  std::uint32_t frames{0};            ///< frames on rx_id handed to on_frame
  std::uint32_t flow_controls{0};     ///< flow-control frames produced (CTS and OVFLW)
  std::uint32_t sequence_errors{0};
  std::uint32_t timeouts{0};          ///< N_Cr expiries
  std::uint32_t overflows{0};
  std::uint32_t unexpected{0};
  std::uint32_t interrupted{0};
  std::uint32_t bad_frames{0};
  std::uint32_t busy{0};
};

template <std::size_t Capacity>
class Receiver {
  static_assert(Capacity >= 1, "ISO-TP receiver needs room for at least one byte");

 public:
  /// Sets the configuration and drops any reception, message and pending frame. Ok;
  /// InvalidArgument for an id beyond 11 (29) bits, n_cr_us <= 0 or stmin_us outside [0, 127 ms].
  Status configure(const RxConfig& c) {
    const std::uint32_t id_max = c.extended_ids ? 0x1FFFFFFFU : 0x7FFU;
    if (c.rx_id > id_max || c.fc_id > id_max || c.rx_id == c.fc_id || c.n_cr_us <= 0 || c.stmin_us < 0 ||
        c.stmin_us > 127000) {
      return Status::InvalidArgument;
    }
    cfg_ = c;
    stats_ = RxStatistics{};
    reset_reception();
    have_message_ = false;
    message_size_ = 0;
    fc_pending_ = false;
    error_ = Error::None;
    configured_ = true;
    return Status::Ok;
  }

  /// Feeds one received CAN frame at now_us (its receive time). Returns false if the frame is
  /// not for this receiver (other id, other id format, remote-less empty frame); true if
  /// it was consumed, whatever its effect. O(8) per frame.
  bool on_frame(const can::Frame& f, std::int64_t now_us) {
    if (!configured_ || f.id != cfg_.rx_id || f.extended != cfg_.extended_ids) return false;
    ++stats_.frames;
    if (f.len == 0 || f.len > 8) {
      fail(Error::BadFrame, stats_.bad_frames);
      return true;
    }
    const std::uint8_t pci = f.data[0];
    switch (static_cast<FrameType>(pci >> 4)) {
      case FrameType::Single: on_single(f); break;
      case FrameType::First: on_first(f, now_us); break;
      case FrameType::Consecutive: on_consecutive(f, now_us); break;
      case FrameType::FlowControl: break;  // for a sender on this id; not ours to judge
      default: fail(Error::BadFrame, stats_.bad_frames); break;
    }
    return true;
  }

  /// N_Cr supervision at now_us: a reception with no consecutive frame for more than
  /// n_cr_us since the last FC sent or CF received is abandoned (Error::TimeoutCr). O(1).
  void poll(std::int64_t now_us) {
    if (receiving_ && now_us - last_activity_us_ > cfg_.n_cr_us) {
      reset_reception();
      fail(Error::TimeoutCr, stats_.timeouts);
    }
  }

  /// Takes the flow-control frame the receiver wants sent (on fc_id), if any; send it at once.
  bool take_flow_control(can::Frame& out) {
    if (!fc_pending_) return false;
    out = fc_;
    fc_pending_ = false;
    return true;
  }

  /// The first error since the last call (None if none): what ended an abandoned reception or refused a frame; clears it.
  Error take_error() {
    const Error e = error_;
    error_ = Error::None;
    return e;
  }

  /// True while a complete message waits for release(); message() / message_size() are valid until then.
  bool has_message() const { return have_message_; }
  /// First byte of the held message (meaningful while has_message()).
  const std::uint8_t* message() const { return buf_.data(); }
  /// Length of the held message in bytes (0 when none).
  std::size_t message_size() const { return have_message_ ? message_size_ : 0; }
  /// Frees the buffer for the next message (until then further messages are refused: Error::Busy).
  void release() {
    have_message_ = false;
    message_size_ = 0;
  }
  /// True while a multi-frame reception is in progress.
  bool receiving() const { return receiving_; }
  /// Counters since configure(); O(1).
  const RxStatistics& statistics() const { return stats_; }
  /// The configuration in use.
  const RxConfig& config() const { return cfg_; }
  /// Longest message accepted, in bytes.
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  /// Counts e; keeps the first error until take_error() (a sequence error is not hidden by the stray CFs after it).
  void fail(Error e, std::uint32_t& counter) {
    ++counter;
    if (error_ == Error::None) error_ = e;
  }
  void reset_reception() {
    receiving_ = false;
    expected_ = 0;
    received_ = 0;
    block_count_ = 0;
  }
  /// An SF/FF during a reception abandons it (ISO 15765-2: N_UNEXP_PDU; the arriving one is processed).
  void interrupt_if_receiving() {
    if (receiving_) {
      reset_reception();
      fail(Error::Interrupted, stats_.interrupted);
    }
  }
  void emit_fc(FlowStatus fs) {
    fc_ = can::Frame{};
    fc_.id = cfg_.fc_id;
    fc_.extended = cfg_.extended_ids;
    fc_.len = cfg_.pad_flow_control ? 8 : 3;
    for (auto& b : fc_.data) b = cfg_.padding;
    fc_.data[0] = static_cast<std::uint8_t>(0x30U | static_cast<std::uint8_t>(fs));
    fc_.data[1] = fs == FlowStatus::ContinueToSend ? cfg_.block_size : 0;
    fc_.data[2] = fs == FlowStatus::ContinueToSend ? encode_stmin(cfg_.stmin_us) : 0;
    if (!cfg_.pad_flow_control) {
      for (std::size_t i = 3; i < 8; ++i) fc_.data[i] = 0;
    }
    fc_pending_ = true;
    ++stats_.flow_controls;
  }
  void deliver(std::size_t n) {
    message_size_ = n;
    have_message_ = true;
    ++stats_.messages;
  }

  void on_single(const can::Frame& f) {
    const std::uint8_t n = static_cast<std::uint8_t>(f.data[0] & 0x0FU);
    interrupt_if_receiving();
    if (n == 0 || n > kSingleFrameMax || f.len < n + 1) {
      fail(Error::BadFrame, stats_.bad_frames);
      return;
    }
    if (have_message_) {
      fail(Error::Busy, stats_.busy);
      return;
    }
    if (n > Capacity) {
      fail(Error::Overflow, stats_.overflows);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) buf_[i] = f.data[1 + i];
    deliver(n);
  }

  void on_first(const can::Frame& f, std::int64_t now_us) {
    interrupt_if_receiving();
    if (f.len != 8) {
      fail(Error::BadFrame, stats_.bad_frames);
      return;
    }
    std::size_t length = (static_cast<std::size_t>(f.data[0] & 0x0FU) << 8) | f.data[1];
    std::size_t first_byte = 2;
    if (length == 0) {  // 32-bit escape (ISO 15765-2:2016) for messages > 4095 bytes
      length = (static_cast<std::size_t>(f.data[2]) << 24) | (static_cast<std::size_t>(f.data[3]) << 16) |
               (static_cast<std::size_t>(f.data[4]) << 8) | f.data[5];
      first_byte = 6;
      if (length <= kMaxShortFfLength) {
        fail(Error::BadFrame, stats_.bad_frames);
        return;
      }
    } else if (length <= kSingleFrameMax) {
      fail(Error::BadFrame, stats_.bad_frames);  // fits a single frame: not a valid first frame
      return;
    }
    if (have_message_) {
      emit_fc(FlowStatus::Overflow);
      fail(Error::Busy, stats_.busy);
      return;
    }
    if (length > Capacity) {
      emit_fc(FlowStatus::Overflow);
      fail(Error::Overflow, stats_.overflows);
      return;
    }
    expected_ = length;
    received_ = 0;
    for (std::size_t i = first_byte; i < 8; ++i) buf_[received_++] = f.data[i];
    next_sn_ = 1;
    block_count_ = 0;
    receiving_ = true;
    last_activity_us_ = now_us;
    emit_fc(FlowStatus::ContinueToSend);
  }

  void on_consecutive(const can::Frame& f, std::int64_t now_us) {
    if (!receiving_) {
      fail(Error::UnexpectedFrame, stats_.unexpected);  // e.g. the rest of an abandoned message
      return;
    }
    if ((f.data[0] & 0x0FU) != next_sn_) {
      reset_reception();
      fail(Error::SequenceError, stats_.sequence_errors);
      return;
    }
    const std::size_t remaining = expected_ - received_;
    const std::size_t take = remaining < kConsecutivePayload ? remaining : kConsecutivePayload;
    if (f.len < take + 1) {
      reset_reception();
      fail(Error::BadFrame, stats_.bad_frames);
      return;
    }
    for (std::size_t i = 0; i < take; ++i) buf_[received_++] = f.data[1 + i];
    next_sn_ = static_cast<std::uint8_t>((next_sn_ + 1U) & 0x0FU);
    last_activity_us_ = now_us;
    if (received_ == expected_) {
      const std::size_t n = expected_;
      reset_reception();
      deliver(n);
      return;
    }
    if (cfg_.block_size != 0) {
      ++block_count_;
      if (block_count_ == cfg_.block_size) {
        block_count_ = 0;
        emit_fc(FlowStatus::ContinueToSend);
      }
    }
  }

  RxConfig cfg_{};
  RxStatistics stats_{};
  std::array<std::uint8_t, Capacity> buf_{};
  std::size_t expected_{0};
  std::size_t received_{0};
  std::size_t message_size_{0};
  std::int64_t last_activity_us_{0};
  can::Frame fc_{};
  std::uint8_t next_sn_{0};
  std::uint8_t block_count_{0};
  Error error_{Error::None};
  bool receiving_{false};
  bool have_message_{false};
  bool fc_pending_{false};
  bool configured_{false};
};

}  // namespace isotp
}  // namespace ztrack
