// Runs the Cortex-M3 closed loop (loop.hpp) for 60 s at 100 Hz and summarises it: steps, Status
// counts, fixed-point flags, steady-state error (last 5 s), settle time (< 1 cm), and an FNV-1a
// hash of every command's raw bits (the bit-identity figure). Shared by the M3 image
// (src/loop_main.cpp, with a timer) and the host reference (tests/math/fixed_loop_host.cpp).
#pragma once

#include <cstdint>

#include "ztrack_fw_m3/fixed_vectors.hpp"
#include "ztrack_fw_m3/loop.hpp"

namespace ztrack_fw_m3 {

/// The recorded command hash of the loop (x86-64 host; aarch64 with -ffp-contract=off for the
/// plant, and the Cortex-M3 in QEMU reproduce it bit for bit).
constexpr std::uint64_t kExpectedLoopHash = 0xB1B6AD488D13BA66ull;

/// What one 60 s run measured.
struct LoopFigures {
  int setup_status{-1};
  int segments{0};
  std::int64_t steps{0};
  std::int64_t steps_ok{0};
  std::uint32_t flags_union{0};
  std::int64_t steady_max_error_raw{0};  ///< Q31.32, last 5 s
  std::int64_t settle_step{-1};          ///< first step after which the error stays < 1 cm
  bool plant_finite{true};
  std::uint64_t command_hash{0};
  LoopMeasurement final_state{};
};

/// T: start() / stop() around every loop_step (cost measurement; NoTimer on the host).
template <class T>
LoopFigures run_loop(T& timer) {
  LoopFigures f;
  f.setup_status = loop_setup(f.segments);
  if (f.setup_status != 0) return f;
  plant_reset();
  Fnv64 h;
  const std::int64_t cm = ztrack::Fixed::kOneRaw / 100;  // 1 cm
  for (std::int64_t t_us = 0; t_us < 60000000; t_us += 10000) {
    const LoopMeasurement m = plant_measure();
    timer.start(0);
    const LoopCommand c = loop_step(t_us, m);
    timer.stop(0);
    ++f.steps;
    if (c.status == 0) ++f.steps_ok;
    f.flags_union |= c.fixed_flags;
    h.add(static_cast<std::uint64_t>(c.accel_raw));
    h.add(static_cast<std::uint64_t>(c.steer_rate_raw));
    h.add(static_cast<std::uint64_t>(c.steer_raw));
    h.add(static_cast<std::uint64_t>(c.status));
    if (t_us >= 55000000 && c.error_raw > f.steady_max_error_raw) f.steady_max_error_raw = c.error_raw;
    if (c.error_raw >= cm) f.settle_step = -1;
    else if (f.settle_step < 0) f.settle_step = f.steps - 1;
    if (!plant_advance(c)) {
      f.plant_finite = false;
      break;
    }
  }
  f.final_state = plant_measure();
  h.add(static_cast<std::uint64_t>(f.final_state.x_raw));
  h.add(static_cast<std::uint64_t>(f.final_state.y_raw));
  f.command_hash = h.h;
  return f;
}

}  // namespace ztrack_fw_m3
