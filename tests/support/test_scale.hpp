// Sample sizes of the long property sweeps, scaled for slow test hosts.
//
// ZTRACK_TEST_SCALE=K (environment, integer >= 1, default 1) divides the sample counts of the
// planner's, profile's and Fresnel quadrature's random and grid sweeps by K. The host suite runs
// them whole (K = 1); the aarch64 suite under qemu-user (about 10x slower) and the ASan build
// set K in their CTest presets (CMakePresets.json), so the same properties are checked there on
// a deterministic subset: the first of every K queries of the same seeded sequence.
#pragma once

#include <cstdlib>

namespace ztrack_test {

/// The divisor K of ZTRACK_TEST_SCALE (1 when unset, malformed, or below 1; at most 1000).
inline int test_scale() {
  const char* s = std::getenv("ZTRACK_TEST_SCALE");
  if (s == nullptr || *s == '\0') return 1;
  char* end = nullptr;
  const long k = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || k < 1) return 1;
  return k > 1000 ? 1000 : static_cast<int>(k);
}

/// n queries scaled down by test_scale(), at least 1.
inline int scaled_count(int n) {
  const int k = test_scale();
  return n / k > 0 ? n / k : 1;
}

/// True for the samples a scaled sweep keeps: every K-th index (all of them when K = 1).
inline bool keep_sample(long index) { return index % test_scale() == 0; }

}  // namespace ztrack_test
