// ztrack-fw-paper: the paper's closed loop (ztrack_fw/paper_loop.hpp) on the Cortex-M4F:
// the ECU's application step in float (hardware FPU) against a double-precision plant
// (soft-float: it stands in for the physics, so its own rounding is kept out of the
// figures; a float plant at 200 m from the origin adds ~1 cm of drift). Reports the
// tracking figures and the instructions per control step.
//
// Instruction counts: SysTick is read right before and after every TrackingController::step.
// The median is exact without storing the 6000 samples: the run is deterministic under
// QEMU's -icount, so pass 1 builds a coarse histogram (64-instruction bins) and pass 2
// re-runs the loop and resolves the median's bin instruction by instruction. Pass 2
// must reproduce pass 1's figures and maximum, which is reported as deterministic=1.
#include <cstdint>
#include <new>

// The simulated vehicle (loop/bicycle_plant.hpp: soft-float double, the test harness, not the
// product) is compiled for size, so that the image keeps its 64 KiB flash budget with the
// plant's actuator dynamics: its dependencies first, at the image's -O2 (the controller uses
// them), then only the plant's own definitions under -Os.
#include "ztrack/app/control_types.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/status.hpp"
#pragma GCC push_options
#pragma GCC optimize("Os")
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack_fw/fmt.hpp"  // the report's number formatting, also for size
#pragma GCC pop_options

#include "ztrack_fw/paper_loop.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

namespace {

namespace sh = ztrack_fw::semihosting;
namespace systick = ztrack_fw::systick;

constexpr std::uint32_t kCoarseBin = 64;   // instructions per pass-1 bin
constexpr std::uint32_t kCoarseBins = 512; // pass 1 covers 0 .. 32767 instructions exactly

/// Instruction counter around each control step; pass 1 coarse, pass 2 fine.
struct StepCounter {
  int pass{0};  // 1 or 2, set by ztrack_fw_main (all-zero initial state keeps this in .bss)
  std::uint32_t fine_lo{0};  // pass 2: first instruction count of the median's coarse bin
  std::uint32_t t0{0};
  std::uint32_t n{0};
  std::uint32_t max{0};
  std::uint32_t min{0};   // set by reset_stats() (all-zero initial state keeps this in .bss)
  std::uint32_t over{0};  // steps beyond the coarse histogram
  std::uint16_t coarse[kCoarseBins]{};
  std::uint16_t fine[kCoarseBin]{};

  void before_step() { t0 = systick::now(); }
  void after_step() {
    const std::uint32_t t1 = systick::now();
    const std::uint32_t instr = systick::to_instructions(systick::elapsed(t0, t1));
    ++n;
    if (instr > max) max = instr;
    if (instr < min) min = instr;
    if (pass == 1) {
      const std::uint32_t bin = instr / kCoarseBin;
      if (bin < kCoarseBins) {
        ++coarse[bin];
      } else {
        ++over;
      }
    } else if (instr >= fine_lo && instr < fine_lo + kCoarseBin) {
      ++fine[instr - fine_lo];
    }
  }
  void reset_stats() {
    n = 0;
    max = 0;
    min = 0xFFFFFFFFu;
  }
};

// The workspace has non-zero default members: constructed at run time in zero-initialised
// storage, so its image does not sit in flash as .data.
using Workspace = ztrack_fw::PaperWorkspace<float, ztrack_fw::kPaperSegments>;
alignas(Workspace) unsigned char g_ws_storage[sizeof(Workspace)];
ztrack_fw::PaperFigures<float> g_fig1;
ztrack_fw::PaperFigures<float> g_fig2;
StepCounter g_counter;

void print(const char* line) { sh::write0(line); }

bool same_figures(const ztrack_fw::PaperFigures<float>& a, const ztrack_fw::PaperFigures<float>& b) {
  return a.status == b.status && a.steps == b.steps && a.steps_ok == b.steps_ok &&
         a.final_error_m == b.final_error_m && a.max_error_m == b.max_error_m &&
         a.final_x_m == b.final_x_m && a.final_y_m == b.final_y_m;
}

}  // namespace

extern "C" int ztrack_fw_main() {
  print("ztrack-fw-paper: zero-error eps-tracking, float, Cortex-M4F (mps2-an386)\n");
  const ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  Workspace& ws = *new (g_ws_storage) Workspace{};
  systick::start();

  g_counter.pass = 1;
  g_counter.reset_stats();
  const ztrack::Status st = ztrack_fw::run_paper_loop<float, ztrack_fw::kPaperSegments, StepCounter, double>(sc, ws, g_counter, g_fig1);
  ztrack_fw::print_figures(g_fig1, print);
  if (st != ztrack::Status::Ok) {
    print("paper loop failed\n");
    return 1;
  }
  const std::uint32_t n1 = g_counter.n;
  const std::uint32_t max1 = g_counter.max;
  const std::uint32_t min1 = g_counter.min;

  // Median = the ceil(n/2)-th smallest count.
  const std::uint32_t rank = (n1 + 1u) / 2u;
  std::uint32_t cum = 0;
  std::uint32_t bin = 0;
  while (bin < kCoarseBins && cum + g_counter.coarse[bin] < rank) cum += g_counter.coarse[bin++];
  bool exact = bin < kCoarseBins;
  std::uint32_t median = bin * kCoarseBin;
  bool deterministic = false;
  if (exact) {
    g_counter.pass = 2;
    g_counter.fine_lo = bin * kCoarseBin;
    g_counter.reset_stats();
    ztrack_fw::run_paper_loop<float, ztrack_fw::kPaperSegments, StepCounter, double>(sc, ws, g_counter, g_fig2);
    deterministic = same_figures(g_fig1, g_fig2) && g_counter.max == max1 && g_counter.min == min1 &&
                    g_counter.n == n1;
    std::uint32_t i = 0;
    while (i < kCoarseBin && cum + g_counter.fine[i] < rank) cum += g_counter.fine[i++];
    exact = deterministic && i < kCoarseBin;
    median = g_counter.fine_lo + i;
  }

  ztrack_fw::TextBuffer<96> t;
  t.str("instr_per_step_median=").u64(median).ch('\n');
  print(t.c_str());
  t.clear();
  t.str("instr_per_step_max=").u64(max1).ch('\n');
  print(t.c_str());
  t.clear();
  t.str("instr_per_step_min=").u64(min1).ch('\n');
  print(t.c_str());
  t.clear();
  t.str("instr_median_exact=").i64(exact ? 1 : 0).str(" deterministic=").i64(deterministic ? 1 : 0)
      .str(" steps_over_histogram=").u64(g_counter.over).ch('\n');
  print(t.c_str());
  t.clear();
  t.str("stack_used_bytes=").u64(ztrack_fw::stack_used_bytes()).str(" of ")
      .u64(ztrack_fw::stack_size_bytes()).ch('\n');
  print(t.c_str());
  return deterministic ? 0 : 1;
}
