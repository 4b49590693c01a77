// Bit identity of the fixed-point closed loop (issue 14): the paper's loop of the Cortex-M3 firmware
// (platform/cortex-m/m3: the generated path table, trajectory and TrackingController in Fixed; double bicycle plant with
// the fixed-point trigonometry, no FMA contraction) gives the recorded command hash on this
// target (x86-64; aarch64 under qemu-aarch64 in the aarch64 preset) and the figures:
// every step Ok without fixed-point flags, steady-state error <= 1 mm, settle in 11.89 s.
#include <cinttypes>
#include <cstdio>

#include "ztrack_fw_m3/loop_run.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

TEST_GROUP(FixedLoopHash){};

TEST(FixedLoopHash, PaperLoopCommandsMatchRecordedHash) {
  using namespace ztrack_fw_m3;
  NoTimer t;
  const LoopFigures f = run_loop(t);
  std::printf("\n  loop: setup %d, %d segments, %" PRId64 "/%" PRId64 " Ok, flags %u, steady max %.3e m, settle %.2f s, hash 0x%016" PRIx64,
              f.setup_status, f.segments, f.steps_ok, f.steps, f.flags_union,
              ztrack::Fixed::from_raw(f.steady_max_error_raw).to_double(), static_cast<double>(f.settle_step) * 0.01,
              f.command_hash);
  LONGS_EQUAL(0, f.setup_status);
  LONGS_EQUAL(12, f.segments);
  LONGS_EQUAL(6000, f.steps);
  LONGS_EQUAL(6000, f.steps_ok);
  LONGS_EQUAL(0u, f.flags_union);
  CHECK_TRUE(f.plant_finite);
  CHECK(f.steady_max_error_raw <= ztrack::Fixed::kOneRaw / 1000);
  LONGS_EQUAL(1189, f.settle_step);
  CHECK(f.command_hash == kExpectedLoopHash);
}
