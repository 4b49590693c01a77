// Bit identity of the fixed-point primitives (issue 14): the hash of their outputs over the
// seeded vector set (platform/cortex-m/m3/include/ztrack_fw_m3/fixed_vectors.hpp) equals the
// recorded value on this target (x86-64 host, aarch64 under qemu-aarch64); the Cortex-M3 image
// checks the same value in QEMU mps2-an385 (fw.m3.fixed_vectors, fw.m3.fixed_matches_host).
#include <cinttypes>
#include <cstdio>

#include "ztrack_fw_m3/fixed_vectors.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

TEST_GROUP(FixedHash){};

TEST(FixedHash, VectorsMatchRecordedHash) {
  using namespace ztrack_fw_m3;
  NoTimer t;
  const VectorHashes h = run_fixed_vectors(t);
  for (int p = 0; p < kPrimitiveCount; ++p) std::printf("\n  hash %-10s 0x%016" PRIx64, kPrimitiveName[p], h.h[p]);
  std::printf("\n  hash combined   0x%016" PRIx64 " (recorded 0x%016" PRIx64 ")", h.combined, kExpectedHash);
  CHECK(h.combined == kExpectedHash);
  // Deterministic: a second run gives the same bits (no state leaks between runs).
  CHECK(run_fixed_vectors(t).combined == h.combined);
}
