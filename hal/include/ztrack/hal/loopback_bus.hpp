// HAL: an in-memory CAN bus for unit tests and the in-process simulator. A
// LoopbackLink owns two endpoints wired to each other: what one sends, the other
// receives (if its acceptance filters pass it), through fixed-capacity ring buffers.
// Delivery is instantaneous: a frame is stamped with the link's clock (if it was given
// one) when it is queued at the receiver, which is also its send time. Each endpoint's
// bus state is settable; a BusOff or Down endpoint neither sends nor receives.
// No heap, no OS.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/hal/can_bus.hpp"
#include "ztrack/hal/clock.hpp"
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
    /// Delivers f to the peer endpoint (filters applied, stamped with the link's clock):
    /// Ok; InvalidArgument for a bad id/len; NotReady if this end is bus-off/down.
    /// A full receive queue at the peer is the peer's rx_dropped, not a send failure
    /// (as on a real bus, the sender does not know). Cost: O(filters of the peer).
    Status send(const can::Frame& f) override {
      if (f.len > 8 || (!f.extended && f.id > 0x7FFU) || (f.extended && f.id > 0x1FFFFFFFU)) {
        ++stats_.tx_invalid;
        return Status::InvalidArgument;
      }
      if (!usable()) {
        ++stats_.tx_failed;
        return Status::NotReady;
      }
      ++stats_.tx_frames;
      peer_->deliver(f, clock_ != nullptr ? clock_->now_us() : can::kNoTimestamp);
      return Status::Ok;
    }
    /// Takes the oldest received frame (timestamp_us = delivery time on the link's clock,
    /// kNoTimestamp without a clock); false when none (or the endpoint is bus-off/down).
    bool poll(can::Frame& out) override {
      if (!usable() || !rx_.pop(out)) return false;
      ++stats_.rx_frames;
      return true;
    }
    /// Replaces the acceptance filters; n == 0 receives nothing, n > kMaxFilters is InvalidArgument.
    Status set_filters(const CanFilter* filters, std::size_t n) override {
      if (n > kMaxFilters || (n > 0 && filters == nullptr)) return Status::InvalidArgument;
      for (std::size_t i = 0; i < n; ++i) filters_[i] = filters[i];
      n_filters_ = n;
      return Status::Ok;
    }
    /// The state set by set_state() (Ok by default).
    BusState state() const override { return state_; }
    /// Counters since construction: rx_dropped = receive-queue overflows (oldest kept),
    /// rx_filtered = frames the filters rejected, bus_off/down_events = set_state() transitions.
    BusStatistics statistics() const override { return stats_; }
    /// Nothing to do: the loopback has no driver to recover and no error frames.
    void service(std::int64_t /*now_us*/) override {}
    /// Always "": nothing can fail beyond what send()'s Status says.
    const char* last_error() const override { return ""; }

    /// Sets the state this endpoint reports (tests: error passive, bus-off, down); entering
    /// BusOff or Down counts bus_off_events / down_events.
    void set_state(BusState s) {
      if (s != state_ && s == BusState::BusOff) ++stats_.bus_off_events;
      if (s != state_ && s == BusState::Down) ++stats_.down_events;
      state_ = s;
    }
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
    void deliver(const can::Frame& f, std::int64_t t_us) {
      if (!usable()) return;  // a receiver that is off the bus does not see the frame at all
      if (!accepts(f)) {
        ++stats_.rx_filtered;
        return;
      }
      can::Frame stamped = f;
      stamped.timestamp_us = t_us;
      if (!rx_.push(stamped)) ++stats_.rx_dropped;
    }

    Endpoint* peer_{nullptr};
    const MonotonicClock* clock_{nullptr};
    FrameRing<Capacity> rx_{};
    std::array<CanFilter, kMaxFilters> filters_{{CanFilter{0U, 0U}}};  // default: accept all
    std::size_t n_filters_{1};
    BusState state_{BusState::Ok};
    BusStatistics stats_{};
  };

  /// A link without a clock: received frames carry can::kNoTimestamp.
  LoopbackLink() : LoopbackLink(nullptr) {}
  /// A link whose frames are stamped with clock.now_us() at delivery; clock must outlive the link.
  explicit LoopbackLink(const MonotonicClock& clock) : LoopbackLink(&clock) {}
  LoopbackLink(const LoopbackLink&) = delete;
  LoopbackLink& operator=(const LoopbackLink&) = delete;
  LoopbackLink(LoopbackLink&&) = delete;
  LoopbackLink& operator=(LoopbackLink&&) = delete;
  ~LoopbackLink() = default;

  /// First endpoint (e.g. the ECU side).
  Endpoint& a() { return a_; }
  /// Second endpoint (e.g. the vehicle/simulator side).
  Endpoint& b() { return b_; }

 private:
  explicit LoopbackLink(const MonotonicClock* clock) {
    a_.peer_ = &b_;
    b_.peer_ = &a_;
    a_.clock_ = clock;
    b_.clock_ = clock;
  }

  Endpoint a_{};
  Endpoint b_{};
};

}  // namespace hal
}  // namespace ztrack
