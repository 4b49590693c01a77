// Allocation-free ISO 15765-2 (ISO-TP) sender, classic CAN, normal addressing: the
// counterpart of isotp::Receiver for the tests and a host tool (docs/protocol.md "ISO-TP").
// It segments one message into SF or FF + CFs, waits for flow control (N_Bs), honours the
// receiver's block size and STmin, FC.WAIT (at most max_wait_frames in a row) and FC.OVFLW.
// Time is integer microseconds passed in; the caller sends what next_frame() hands out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/isotp/isotp_common.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace isotp {

/// Sender configuration. Times in microseconds.
struct TxConfig {
  std::uint32_t tx_id{0};            ///< CAN id of the SF/FF/CF this sender transmits
  std::uint32_t fc_id{0};            ///< CAN id of the receiver's flow control
  bool extended_ids{false};
  std::int64_t n_bs_us{1000000};     ///< N_Bs: longest wait for a flow control (ISO default 1000 ms)
  std::int64_t min_separation_us{0}; ///< the sender's own floor on the CF spacing (the larger of it and STmin applies)
  std::uint8_t max_wait_frames{10};  ///< N_WFTmax: FC.WAIT accepted in a row
  bool pad{true};                    ///< DLC 8 always, unused bytes = padding (else the shortest DLC)
  std::uint8_t padding{0xCC};
};

/// Where a transmission is.
enum class TxState : std::uint8_t { Idle, Sending, WaitFlowControl, Done, Failed };

template <std::size_t Capacity>
class Sender {
 public:
  /// Sets the configuration and abandons any transmission. Ok; InvalidArgument for an id
  /// beyond 11 (29) bits, equal ids, n_bs_us <= 0 or a negative separation.
  Status configure(const TxConfig& c) {
    const std::uint32_t id_max = c.extended_ids ? 0x1FFFFFFFU : 0x7FFU;
    if (c.tx_id > id_max || c.fc_id > id_max || c.tx_id == c.fc_id || c.n_bs_us <= 0 || c.min_separation_us < 0) {
      return Status::InvalidArgument;
    }
    cfg_ = c;
    state_ = TxState::Idle;
    error_ = Error::None;
    configured_ = true;
    return Status::Ok;
  }

  /// Starts sending n bytes (copied) at now_us. Ok; NotReady while a transmission is in
  /// progress or unconfigured; InvalidArgument for n == 0; CapacityExceeded for n > Capacity. O(n).
  Status start(const std::uint8_t* data, std::size_t n, std::int64_t now_us) {
    if (!configured_ || state_ == TxState::Sending || state_ == TxState::WaitFlowControl) return Status::NotReady;
    if (n == 0 || data == nullptr) return Status::InvalidArgument;
    if (n > Capacity) return Status::CapacityExceeded;
    for (std::size_t i = 0; i < n; ++i) buf_[i] = data[i];
    size_ = n;
    sent_ = 0;
    sn_ = 1;
    first_sent_ = false;
    waits_ = 0;
    due_us_ = now_us;
    error_ = Error::None;
    state_ = TxState::Sending;
    return Status::Ok;
  }

  /// The next frame of the message if one is due at now_us (SF, FF, or the next CF once
  /// STmin has passed and the block is not exhausted); false otherwise. O(8).
  bool next_frame(std::int64_t now_us, can::Frame& out) {
    if (state_ != TxState::Sending || now_us < due_us_) return false;
    out = blank();
    if (!first_sent_) {
      first_sent_ = true;
      if (size_ <= kSingleFrameMax) {
        out.data[0] = static_cast<std::uint8_t>(size_);
        copy_payload(out, 1, size_);
        finish_len(out, 1 + size_);
        state_ = TxState::Done;
        return true;
      }
      std::size_t at = 2;
      if (size_ <= kMaxShortFfLength) {
        out.data[0] = static_cast<std::uint8_t>(0x10U | ((size_ >> 8) & 0x0FU));
        out.data[1] = static_cast<std::uint8_t>(size_ & 0xFFU);
      } else {
        out.data[0] = 0x10;
        out.data[1] = 0x00;
        for (int i = 0; i < 4; ++i) out.data[2 + i] = static_cast<std::uint8_t>((size_ >> (24 - 8 * i)) & 0xFFU);
        at = 6;
      }
      copy_payload(out, at, 8 - at);
      out.len = 8;
      wait_fc(now_us);
      return true;
    }
    out.data[0] = static_cast<std::uint8_t>(0x20U | sn_);
    sn_ = static_cast<std::uint8_t>((sn_ + 1U) & 0x0FU);
    const std::size_t remaining = size_ - sent_;
    const std::size_t take = remaining < kConsecutivePayload ? remaining : kConsecutivePayload;
    copy_payload(out, 1, take);
    finish_len(out, 1 + take);
    if (sent_ == size_) {
      state_ = TxState::Done;
      return true;
    }
    due_us_ = now_us + separation_us_;
    if (block_size_ != 0) {
      ++block_sent_;
      if (block_sent_ == block_size_) wait_fc(now_us);
    }
    return true;
  }

  /// Feeds a received frame at now_us; consumes the receiver's flow control (returns true
  /// for any frame on fc_id). CTS opens a block, WAIT restarts N_Bs, OVFLW fails the
  /// transmission (Error::Overflow); a reserved flow status fails it too (Error::BadFrame).
  bool on_frame(const can::Frame& f, std::int64_t now_us) {
    if (!configured_ || f.id != cfg_.fc_id || f.extended != cfg_.extended_ids) return false;
    if (state_ != TxState::WaitFlowControl) return true;  // unsolicited flow control: ignored
    if (f.len < 3 || (f.data[0] >> 4) != static_cast<std::uint8_t>(FrameType::FlowControl)) {
      fail(Error::BadFrame);
      return true;
    }
    switch (static_cast<FlowStatus>(f.data[0] & 0x0FU)) {
      case FlowStatus::ContinueToSend: {
        block_size_ = f.data[1];
        block_sent_ = 0;
        waits_ = 0;
        const std::int64_t st = decode_stmin_us(f.data[2]);
        separation_us_ = st > cfg_.min_separation_us ? st : cfg_.min_separation_us;
        due_us_ = now_us;
        state_ = TxState::Sending;
        break;
      }
      case FlowStatus::Wait:
        // Compared before counting: the uint8_t count wrapped at 255, and max_wait_frames = 255
        // accepted WAITs without limit.
        if (waits_ >= cfg_.max_wait_frames) {
          fail(Error::WaitLimit);
        } else {
          ++waits_;
          fc_deadline_us_ = now_us + cfg_.n_bs_us;
        }
        break;
      case FlowStatus::Overflow: fail(Error::Overflow); break;
      default: fail(Error::BadFrame); break;
    }
    return true;
  }

  /// N_Bs supervision at now_us: no flow control for longer than n_bs_us fails the
  /// transmission (Error::TimeoutBs). O(1).
  void poll(std::int64_t now_us) {
    if (state_ == TxState::WaitFlowControl && now_us > fc_deadline_us_) fail(Error::TimeoutBs);
  }

  /// Stops the transmission where it is (a sender that goes silent mid-message); Idle.
  void abort() { state_ = TxState::Idle; }

  /// Where the transmission is (Done once the last frame was handed out).
  TxState state() const { return state_; }
  /// Why the transmission Failed (None otherwise).
  Error error() const { return error_; }
  /// Earliest time the next frame may go (valid while Sending).
  std::int64_t next_due_us() const { return due_us_; }
  /// Longest message it can send, in bytes.
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  can::Frame blank() const {
    can::Frame f{};
    f.id = cfg_.tx_id;
    f.extended = cfg_.extended_ids;
    for (auto& b : f.data) b = cfg_.padding;
    return f;
  }
  void copy_payload(can::Frame& f, std::size_t at, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) f.data[at + i] = buf_[sent_++];
  }
  void finish_len(can::Frame& f, std::size_t used) {
    f.len = cfg_.pad ? std::uint8_t{8} : static_cast<std::uint8_t>(used);
    if (!cfg_.pad) {
      for (std::size_t i = used; i < 8; ++i) f.data[i] = 0;
    }
  }
  void wait_fc(std::int64_t now_us) {
    state_ = TxState::WaitFlowControl;
    fc_deadline_us_ = now_us + cfg_.n_bs_us;
  }
  void fail(Error e) {
    error_ = e;
    state_ = TxState::Failed;
  }

  TxConfig cfg_{};
  std::array<std::uint8_t, Capacity> buf_{};
  std::size_t size_{0};
  std::size_t sent_{0};
  std::int64_t due_us_{0};
  std::int64_t fc_deadline_us_{0};
  std::int64_t separation_us_{0};
  std::uint8_t sn_{1};
  std::uint8_t block_size_{0};
  std::uint8_t block_sent_{0};
  std::uint8_t waits_{0};
  Error error_{Error::None};
  TxState state_{TxState::Idle};
  bool first_sent_{false};
  bool configured_{false};
};

}  // namespace isotp
}  // namespace ztrack
