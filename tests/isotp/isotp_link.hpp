// Test harness: an isotp::Sender and an isotp::Receiver wired back to back, driven by
// explicit time in fixed steps; every frame on the wire is logged with its time, and a
// filter can drop or alter frames of the sender (loss, sequence errors, silence).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/isotp/isotp_tx.hpp"

namespace isotp_test {

namespace zi = ztrack::isotp;
namespace zc = ztrack::can;

constexpr std::uint32_t kReqId = 0x6A0;
constexpr std::uint32_t kFcId = 0x6A8;

struct Logged {
  zc::Frame frame;
  std::int64_t t_us;
  bool from_sender;
};

template <std::size_t RxCap, std::size_t TxCap>
struct Link {
  zi::Receiver<RxCap> rx;
  zi::Sender<TxCap> tx;
  std::vector<Logged> wire;
  std::int64_t t_us{0};
  std::int64_t step_us{100};
  /// Returns false to drop a sender frame (index = count of sender frames so far); may alter it.
  std::function<bool(std::size_t, zc::Frame&)> filter;
  std::size_t sender_frames{0};

  static zi::RxConfig rx_config(std::uint8_t bs = 0, std::int64_t stmin_us = 0) {
    zi::RxConfig c;
    c.rx_id = kReqId;
    c.fc_id = kFcId;
    c.block_size = bs;
    c.stmin_us = stmin_us;
    return c;
  }
  static zi::TxConfig tx_config() {
    zi::TxConfig c;
    c.tx_id = kReqId;
    c.fc_id = kFcId;
    return c;
  }
  bool configure(const zi::RxConfig& rc, const zi::TxConfig& tc) {
    return rx.configure(rc) == ztrack::Status::Ok && tx.configure(tc) == ztrack::Status::Ok;
  }
  /// One time step: sender frames due now go to the receiver, its flow control back; then the timers.
  void step() {
    zc::Frame f;
    while (tx.next_frame(t_us, f)) {
      const std::size_t idx = sender_frames++;
      const bool pass = !filter || filter(idx, f);
      wire.push_back(Logged{f, t_us, true});
      if (pass) rx.on_frame(f, t_us);
      zc::Frame fc;
      while (rx.take_flow_control(fc)) {
        wire.push_back(Logged{fc, t_us, false});
        tx.on_frame(fc, t_us);
      }
    }
    rx.poll(t_us);
    tx.poll(t_us);
    t_us += step_us;
  }
  /// Steps until the receiver holds a message, an error happened, or max_us elapsed; true if a message.
  bool run(std::int64_t max_us) {
    const std::int64_t end = t_us + max_us;
    while (t_us <= end) {
      step();
      if (rx.has_message()) return true;
      if (tx.state() == zi::TxState::Failed) return false;
    }
    return rx.has_message();
  }
  /// Sends data and runs; true if the receiver then holds exactly data.
  bool transfer(const std::vector<std::uint8_t>& data, std::int64_t max_us = 10000000) {
    if (tx.start(data.data(), data.size(), t_us) != ztrack::Status::Ok) return false;
    if (!run(max_us)) return false;
    return rx.message_size() == data.size() && std::equal(data.begin(), data.end(), rx.message());
  }
  std::size_t count(bool from_sender, std::uint8_t pci_type) const {
    std::size_t n = 0;
    for (const Logged& l : wire) n += (l.from_sender == from_sender && (l.frame.data[0] >> 4) == pci_type) ? 1 : 0;
    return n;
  }
};

/// n bytes of a seeded pattern.
inline std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed = 1) {
  std::vector<std::uint8_t> v;  // push_back: GCC 12's -Wstringop-overflow misfires on v(n) + v[i]
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    seed = seed * 1664525U + 1013904223U;
    v.push_back(static_cast<std::uint8_t>(seed >> 24));
  }
  return v;
}

/// A frame on id with the given bytes (DLC = their count).
inline zc::Frame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  zc::Frame f{};
  f.id = id;
  for (std::uint8_t b : bytes) {
    if (f.len < 8) f.data[f.len++] = b;
  }
  return f;
}

}  // namespace isotp_test
