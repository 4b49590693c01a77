// Cortex-M3 closed-loop firmware image (QEMU mps2-an385, no FPU): the paper's loop with the
// Q31.32 controller (path table, trajectory and TrackingController in Fixed: src/loop_control.cpp,
// nm-checked) against a double bicycle (src/loop_plant.cpp, soft-float). Prints the figures,
// the hash of every command, and the instructions per control step (exact median by two
// deterministic passes: a 256-instruction histogram, then the median bin one by one).
// Exit status 0 iff setup succeeded, every step was Ok without fixed-point flags, the steady
// error is <= 1 mm, the second pass reproduced the first and the command hash is the recorded
// host value (bit identity).
#include <cstdint>

#include "ztrack/math/fixed_q32.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw_m3/loop_run.hpp"
#include "ztrack_fw_m3/timer32.hpp"

namespace {

using namespace ztrack_fw_m3;
constexpr int kBins = 1024;       // 256-instruction bins, up to 262,144 instructions per step
constexpr std::uint32_t kBinWidth = 256;

std::uint16_t g_hist[kBins];
std::uint16_t g_fine[kBinWidth];

/// Pass 1 (fine_bin < 0): coarse histogram, min, max. Pass 2: counts inside fine_bin.
struct StepTimer {
  int fine_bin{-1};
  std::uint32_t overhead{0};
  std::uint32_t t0{0};
  std::uint32_t min{0xFFFFFFFFu};
  std::uint32_t max{0};
  std::uint32_t n{0};
  void start(int) { t0 = timer32::now(); }
  void stop(int) {
    const std::uint32_t dt = timer32::elapsed(t0, timer32::now());
    const std::uint32_t ins = timer32::to_instructions(dt > overhead ? dt - overhead : 0u);
    ++n;
    min = ins < min ? ins : min;
    max = ins > max ? ins : max;
    const std::uint32_t bin = ins / kBinWidth < kBins ? ins / kBinWidth : kBins - 1;
    if (fine_bin < 0) ++g_hist[bin];
    else if (static_cast<int>(bin) == fine_bin) ++g_fine[ins % kBinWidth];
  }
};

void hex64(ztrack_fw::TextBuffer<200>& t, std::uint64_t v) {
  t.hex32(static_cast<std::uint32_t>(v >> 32));
  ztrack_fw::TextBuffer<16> lo;
  lo.hex32(static_cast<std::uint32_t>(v));
  t.str(lo.c_str() + 2);
}

}  // namespace

extern "C" int ztrack_fw_main() {
  timer32::start();
  StepTimer t1;
  {
    const std::uint32_t a = timer32::now();
    t1.overhead = timer32::elapsed(a, timer32::now());
  }
  const LoopFigures f = run_loop(t1);
  // Median rank n/2 (0-based) from the coarse histogram, then exactly inside its bin.
  std::uint32_t rank = t1.n / 2, seen = 0;
  int bin = 0;
  while (bin < kBins - 1 && seen + g_hist[bin] <= rank) seen += g_hist[bin++];
  StepTimer t2;
  t2.overhead = t1.overhead;
  t2.fine_bin = bin;
  const LoopFigures f2 = run_loop(t2);
  std::uint32_t median = 0, seen2 = seen;
  for (std::uint32_t i = 0; i < kBinWidth; ++i) {
    if (seen2 + g_fine[i] > rank) {
      median = static_cast<std::uint32_t>(bin) * kBinWidth + i;
      break;
    }
    seen2 += g_fine[i];
  }
  const bool deterministic = f2.command_hash == f.command_hash && t2.min == t1.min && t2.max == t1.max;

  ztrack_fw::TextBuffer<200> t;
  t.str("loop setup=").i64(f.setup_status).str(" segments=").i64(f.segments).str(" steps=").i64(f.steps);
  t.str(" ok=").i64(f.steps_ok).str(" flags=").u64(f.flags_union).str(" plant_finite=").i64(f.plant_finite ? 1 : 0).ch('\n');
  ztrack_fw::semihosting::write0(t.c_str());
  t.clear();
  t.str("loop steady_max_error_nm=").i64(ztrack::fixed::to_microseconds(ztrack::Fixed::from_raw(f.steady_max_error_raw) * ztrack::Fixed(1000)));
  t.str(" settle_ms=").i64(f.settle_step * 10).str(" final_x_um=").i64(ztrack::fixed::to_microseconds(ztrack::Fixed::from_raw(f.final_state.x_raw)));
  t.str(" final_y_um=").i64(ztrack::fixed::to_microseconds(ztrack::Fixed::from_raw(f.final_state.y_raw))).ch('\n');
  ztrack_fw::semihosting::write0(t.c_str());
  t.clear();
  t.str("hash loop_commands ");
  hex64(t, f.command_hash);
  t.str(f.command_hash == kExpectedLoopHash ? " matches the recorded host hash\n" : " MISMATCH with the recorded host hash\n");
  ztrack_fw::semihosting::write0(t.c_str());
  t.clear();
  t.str("loop instr_per_step median=").u64(median).str(" max=").u64(t1.max).str(" min=").u64(t1.min);
  t.str(" deterministic=").i64(deterministic ? 1 : 0).ch('\n');
  ztrack_fw::semihosting::write0(t.c_str());
  t.clear();
  t.str("stack used ").u64(ztrack_fw::stack_used_bytes()).str(" of ").u64(ztrack_fw::stack_size_bytes()).str(" B\n");
  ztrack_fw::semihosting::write0(t.c_str());
  const bool ok = f.setup_status == 0 && f.steps_ok == f.steps && f.steps == 6000 && f.flags_union == 0u &&
                  f.plant_finite && f.steady_max_error_raw <= ztrack::Fixed::kOneRaw / 1000 && deterministic &&
                  f.command_hash == kExpectedLoopHash;
  return ok ? 0 : 1;
}
