// Host reference of the fixed-point bit-identity vectors (platform/cortex-m/m3): prints the same
// 'hash NAME 0x...' lines as the Cortex-M3 image, for fw.m3.fixed_matches_host, which the
// cortex-m3 build compiles with the build machine's compiler.
#include <cinttypes>
#include <cstdio>

#include "ztrack_fw_m3/fixed_vectors.hpp"

int main() {
  using namespace ztrack_fw_m3;
  NoTimer t;
  const VectorHashes h = run_fixed_vectors(t);
  for (int p = 0; p < kPrimitiveCount; ++p) std::printf("hash %s 0x%016" PRIx64 "\n", kPrimitiveName[p], h.h[p]);
  std::printf("hash combined 0x%016" PRIx64 "%s\n", h.combined,
              h.combined == kExpectedHash ? " matches the recorded host hash" : " differs from the recorded hash");
  return 0;
}
