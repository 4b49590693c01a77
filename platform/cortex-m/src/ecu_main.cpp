// ztrack-fw-ecu: the whole ECU step on the Cortex-M4F (ztrack_fw/ecu_loop.hpp): EcuApp in
// float (receive checks, pose pairing, supervisor, TrackingController, limiter, encode) frames in,
// frames out, against the simulated vehicle (VehicleNode) and a double bicycle plant through
// the loopback CAN bus, on the paper scenario. Reports the tracking figures and the
// instructions per ECU step and per stage of EcuApp::step; ztrack-fw-ecu-stale
// (ZTRACK_FW_ECU_STALE_POSE) stops the POSE frames mid-run and checks the SAFE_STOP.
//
// Instruction counts: the EcuApp stage probe reads SysTick (-icount shift=10: one
// instruction = 25.6 ticks, ztrack_fw/systick.hpp) at the start of step() and after each
// stage; the samples of the TRACKING steps are kept (static storage) and their exact
// median and maximum printed. The marks themselves cost ~5 instructions each (7 per step).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>

#include "ztrack_fw/ecu_loop.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

#ifndef ZTRACK_FW_ECU_STALE_POSE
#define ZTRACK_FW_ECU_STALE_POSE 0
#endif

namespace {

namespace sh = ztrack_fw::semihosting;
namespace systick = ztrack_fw::systick;
using ztrack::ecu::EcuStage;

constexpr int kMarks = static_cast<int>(EcuStage::Transmit) + 1;
constexpr int kStages = kMarks - 1;  // Receive .. Transmit, each from the previous mark
constexpr std::uint32_t kMaxSamples = 8192;
const char* const kStageNames[kStages] = {"rx_decode_checks", "pairing_freshness", "supervisor",
                                          "controller", "judge_limiter", "encode"};

/// SysTick at each stage mark of the current step, and the samples of the TRACKING steps.
struct StageStats {
  std::uint32_t marks[kMarks];
  std::uint32_t n;
  std::uint32_t full[kMaxSamples];
  std::uint32_t stage[kStages][kMaxSamples];
};
StageStats g_stats;

/// The EcuApp stage probe: SysTick at every mark.
struct SysTickStageProbe {
  void mark(EcuStage s) { g_stats.marks[static_cast<int>(s)] = systick::now(); }
};

/// Keeps the step's stage counts when the ECU was TRACKING (the controller ran).
struct TrackingStepHook {
  void before_step() {}
  void after_step(bool tracking) {
    if (!tracking || g_stats.n >= kMaxSamples) return;
    const std::uint32_t i = g_stats.n++;
    g_stats.full[i] = systick::to_instructions(systick::elapsed(g_stats.marks[0], g_stats.marks[kMarks - 1]));
    for (int k = 0; k < kStages; ++k) {
      g_stats.stage[k][i] = systick::to_instructions(systick::elapsed(g_stats.marks[k], g_stats.marks[k + 1]));
    }
  }
};

using Workspace = ztrack_fw::EcuLoopWorkspace<float, ztrack_fw::kPaperSegments, SysTickStageProbe>;
alignas(Workspace) unsigned char g_ws_storage[sizeof(Workspace)];
ztrack_fw::EcuFigures<float> g_fig;

void print(const char* line) { sh::write0(line); }

/// Median (the ceil(n/2)-th smallest) and maximum of v[0..n) (reorders v).
void median_max(std::uint32_t* v, std::uint32_t n, std::uint32_t& median, std::uint32_t& max) {
  median = max = 0;
  if (n == 0) return;
  max = *std::max_element(v, v + n);
  std::uint32_t* mid = v + (n - 1u) / 2u;
  std::nth_element(v, mid, v + n);
  median = *mid;
}

void print_counts(const char* key, std::uint32_t* v, std::uint32_t n) {
  std::uint32_t med = 0;
  std::uint32_t max = 0;
  median_max(v, n, med, max);
  ztrack_fw::TextBuffer<96> t;
  t.str(key).str("_median=").u64(med).str(" ").str(key).str("_max=").u64(max).ch('\n');
  print(t.c_str());
}

}  // namespace

// The loopback endpoints derive from hal::CanBus, whose virtual destructor makes the compiler
// emit a deleting destructor naming operator delete. Nothing here is heap-allocated, so no code
// calls it; defined as a trap so that the heap allocator is not linked (fw.heap_link_rejected).
void operator delete(void*) noexcept { __builtin_trap(); }
void operator delete(void*, std::size_t) noexcept { __builtin_trap(); }

extern "C" int ztrack_fw_main() {
  print(ZTRACK_FW_ECU_STALE_POSE ? "ztrack-fw-ecu-stale: ECU in the loop, POSE frames stopped mid-run, Cortex-M4F\n"
                                 : "ztrack-fw-ecu: the whole ECU step in the loop, float, Cortex-M4F (mps2-an386)\n");
  const ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  Workspace& ws = *new (g_ws_storage) Workspace{};
  ztrack_fw::EcuLoopOptions opt;
  if (ZTRACK_FW_ECU_STALE_POSE) opt.stop_pose_after_us = ztrack_fw::kStalePoseAfterUs;
  TrackingStepHook hook;
  systick::start();
  const ztrack::Status st =
      ztrack_fw::run_ecu_loop<float, ztrack_fw::kPaperSegments, TrackingStepHook, double>(sc, ws, hook, opt, g_fig);
  ztrack_fw::print_ecu_figures(g_fig, print);
  if (st != ztrack::Status::Ok) {
    print("ECU loop failed\n");
    return 1;
  }
  const std::uint32_t n = g_stats.n;
  ztrack_fw::TextBuffer<96> t;
  t.str("instr_samples=").u64(n).ch('\n');
  print(t.c_str());
  print_counts("instr_per_ecu_step", g_stats.full, n);
  for (int k = 0; k < kStages; ++k) {
    t.clear();
    t.str("instr_stage_").str(kStageNames[k]);
    print_counts(t.c_str(), g_stats.stage[k], n);
  }
  t.clear();
  t.str("stack_used_bytes=").u64(ztrack_fw::stack_used_bytes()).str(" of ").u64(ztrack_fw::stack_size_bytes()).ch('\n');
  print(t.c_str());
  if (ZTRACK_FW_ECU_STALE_POSE) {
    const bool ok = ztrack_fw::stale_pose_verdict(g_fig, sc.controller.period_us);
    print(ok ? "stale_pose_verdict=PASS\n" : "stale_pose_verdict=FAIL\n");
    return ok ? 0 : 1;
  }
  return g_fig.steps_failed == 0 && g_fig.rx_rejected == 0 ? 0 : 1;
}
