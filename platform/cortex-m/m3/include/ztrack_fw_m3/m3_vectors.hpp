// Interface between the Cortex-M3 image's main (semihosting output) and its fixed-point
// translation unit (src/fixed_vectors.cpp).
#pragma once

#include <cstdint>

#include "ztrack_fw_m3/fixed_vectors.hpp"

namespace ztrack_fw_m3 {

/// Instructions per call of one primitive (25 MHz timer ticks / 25.6 under QEMU -icount shift=10,
/// probe overhead subtracted).
struct PrimitiveCosts {
  std::uint32_t calls{0};
  std::uint32_t median_instructions{0};
  std::uint32_t max_instructions{0};
};

/// Runs the bit-identity vectors with every call timed; fills costs, returns the hashes.
VectorHashes run_m3_vectors(PrimitiveCosts (&costs)[kPrimitiveCount]);

}  // namespace ztrack_fw_m3
