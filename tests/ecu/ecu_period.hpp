// One ECU period over a hal::LoopbackLink, shared by the ECU tests: the ECU is side a.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"

namespace ztrack_test {

/// Reads up to RxCap frames the ECU side of link received, steps app at t_us with a TxCap
/// frame buffer (tx_limit frames offered, at most TxCap), sends what it produced back on the
/// ECU side, and returns how many frames it sent.
template <std::size_t RxCap, std::size_t TxCap, class App, class Link>
std::size_t ecu_period(App& app, Link& link, std::int64_t t_us, std::size_t tx_limit = TxCap) {
  ztrack::can::Frame rx[RxCap];
  std::size_t n = 0;
  while (n < RxCap && link.a().poll(rx[n])) ++n;
  ztrack::can::Frame tx[TxCap];
  const std::size_t n_tx = app.step(t_us, rx, n, tx, tx_limit < TxCap ? tx_limit : TxCap);
  for (std::size_t k = 0; k < n_tx; ++k) link.a().send(tx[k]);
  return n_tx;
}

}  // namespace ztrack_test
