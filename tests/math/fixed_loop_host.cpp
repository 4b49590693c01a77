// Host reference of the Cortex-M3 closed loop (platform/cortex-m/m3/include/ztrack_fw_m3/loop_run.hpp):
// the same controller and plant translation units compiled for the build machine; prints the
// 'hash loop_commands 0x...' line the image must reproduce (fw.m3.loop_matches_host).
#include <cinttypes>
#include <cstdio>

#include "ztrack_fw_m3/loop_run.hpp"

int main() {
  using namespace ztrack_fw_m3;
  NoTimer t;
  const LoopFigures f = run_loop(t);
  std::printf("loop setup=%d segments=%d steps=%" PRId64 " ok=%" PRId64 " flags=%u plant_finite=%d\n",
              f.setup_status, f.segments, f.steps, f.steps_ok, f.flags_union, f.plant_finite ? 1 : 0);
  std::printf("loop steady_max_error_raw=%" PRId64 " settle_ms=%" PRId64 "\n", f.steady_max_error_raw, f.settle_step * 10);
  std::printf("hash loop_commands 0x%016" PRIx64 "\n", f.command_hash);
  return f.setup_status == 0 ? 0 : 1;
}
