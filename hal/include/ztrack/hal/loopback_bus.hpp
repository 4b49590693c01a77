// HAL: an in-memory CAN bus for unit tests and the in-process simulator. A
// LoopbackLink owns two endpoints wired to each other: what one sends, the other
// receives (if its acceptance filters pass it), through fixed-capacity ring buffers.
// Each endpoint's bus state is settable; a BusOff or Down endpoint neither sends
// nor receives. No heap, no OS.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/hal/can_bus.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace hal {

/// Fixed-capacity FIFO of CAN frames; push on a full ring is refused (returns false).
template <std::size_t N>
class FrameRing {
 public:
  static_assert(N > 0, "capacity must be positive");
  /// Appends f; false (ring unchanged) when full.
  bool push(const can::Frame& f) {
    if (count_ == N) return false;
    buf_[(head_ + count_) % N] = f;
    ++count_;
    return true;
  }
  /// Removes the oldest frame into out; false when empty.
  bool pop(can::Frame& out) {
    if (count_ == 0) return false;
    out = buf_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }
  /// Frames queued.
  std::size_t size() const { return count_; }
  /// Drops every queued frame.
  void clear() { head_ = count_ = 0; }

 private:
  std::array<can::Frame, N> buf_{};
  std::size_t head_{0};
  std::size_t count_{0};
};

/// Two CanBus endpoints connected back to back; Capacity frames of receive queue each.
template <std::size_t Capacity = 64>
class LoopbackLink {
 public:
  class Endpoint final : public CanBus {
   public:
    /// Delivers f to the peer endpoint (filters applied); NotReady if this end is bus-off/down.
    Status send(const can::Frame& f) override {
      if (f.len > 8 || (!f.extended && f.id > 0x7FFU) || (f.extended && f.id > 0x1FFFFFFFU)) {
        return Status::InvalidArgument;
      }
      if (!usable()) {
        ++tx_refused_;
        return Status::NotReady;
      }
      ++tx_count_;
      peer_->deliver(f);
      return Status::Ok;
    }
    /// Takes the oldest received frame; false when none (or the endpoint is bus-off/down).
    bool poll(can::Frame& out) override { return usable() && rx_.pop(out); }
    /// Replaces the acceptance filters; n == 0 receives nothing, n > kMaxFilters is InvalidArgument.
    Status set_filters(const CanFilter* filters, std::size_t n) override {
      if (n > kMaxFilters || (n > 0 && filters == nullptr)) return Status::InvalidArgument;
      for (std::size_t i = 0; i < n; ++i) filters_[i] = filters[i];
      n_filters_ = n;
      return Status::Ok;
    }
    /// The state set by set_state() (Ok by default).
    BusState state() const override { return state_; }

    /// Sets the state this endpoint reports (tests: error passive, bus-off, down).
    void set_state(BusState s) { state_ = s; }
    /// Frames received while the queue was full (dropped, oldest kept).
    std::uint32_t rx_overflows() const { return rx_overflows_; }
    /// Frames the filters rejected.
    std::uint32_t rx_filtered() const { return rx_filtered_; }
    /// Frames sent successfully.
    std::uint32_t tx_count() const { return tx_count_; }
    /// send() calls refused because the endpoint was bus-off or down.
    std::uint32_t tx_refused() const { return tx_refused_; }
    /// Frames waiting in the receive queue.
    std::size_t pending() const { return rx_.size(); }

   private:
    friend class LoopbackLink;
    bool usable() const { return state_ == BusState::Ok || state_ == BusState::ErrorPassive; }
    bool accepts(const can::Frame& f) const {
      for (std::size_t i = 0; i < n_filters_; ++i) {
        if ((f.id & filters_[i].mask) == (filters_[i].id & filters_[i].mask)) return true;
      }
      return false;
    }
    void deliver(const can::Frame& f) {
      if (!usable()) return;
      if (!accepts(f)) {
        ++rx_filtered_;
        return;
      }
      if (!rx_.push(f)) ++rx_overflows_;
    }

    Endpoint* peer_{nullptr};
    FrameRing<Capacity> rx_{};
    std::array<CanFilter, kMaxFilters> filters_{{CanFilter{0U, 0U}}};  // default: accept all
    std::size_t n_filters_{1};
    BusState state_{BusState::Ok};
    std::uint32_t rx_overflows_{0};
    std::uint32_t rx_filtered_{0};
    std::uint32_t tx_count_{0};
    std::uint32_t tx_refused_{0};
  };

  LoopbackLink() {
    a_.peer_ = &b_;
    b_.peer_ = &a_;
  }
  LoopbackLink(const LoopbackLink&) = delete;
  LoopbackLink& operator=(const LoopbackLink&) = delete;

  /// First endpoint (e.g. the ECU side).
  Endpoint& a() { return a_; }
  /// Second endpoint (e.g. the vehicle/simulator side).
  Endpoint& b() { return b_; }

 private:
  Endpoint a_{};
  Endpoint b_{};
};

}  // namespace hal
}  // namespace ztrack
