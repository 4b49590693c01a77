// Cortex-M3 fixed-point proof image (QEMU mps2-an385, no FPU): runs the bit-identity vectors of
// the Q31.32 primitives and prints, per primitive, the hash of its outputs and its instructions
// per call (median, max), then the combined hash; exit status 0 iff it equals the recorded
// kExpectedHash (the host's value), 1 otherwise.
#include <cstdint>

#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"
#include "ztrack_fw_m3/m3_vectors.hpp"

namespace {

void hex64(ztrack_fw::TextBuffer<160>& t, std::uint64_t v) {
  t.hex32(static_cast<std::uint32_t>(v >> 32));
  ztrack_fw::TextBuffer<16> lo;
  lo.hex32(static_cast<std::uint32_t>(v));
  t.str(lo.c_str() + 2);  // without the second 0x
}

}  // namespace

extern "C" int ztrack_fw_main() {
  using namespace ztrack_fw_m3;
  ztrack_fw::systick::start();
  PrimitiveCosts costs[kPrimitiveCount];
  const VectorHashes h = run_m3_vectors(costs);
  for (int p = 0; p < kPrimitiveCount; ++p) {
    ztrack_fw::TextBuffer<160> t;
    t.str("hash ").str(kPrimitiveName[p]).ch(' ');
    hex64(t, h.h[p]);
    t.str(" calls=").u64(costs[p].calls).str(" instr_median=").u64(costs[p].median_instructions);
    t.str(" instr_max=").u64(costs[p].max_instructions).ch('\n');
    ztrack_fw::semihosting::write0(t.c_str());
  }
  ztrack_fw::TextBuffer<160> t;
  t.str("hash combined ");
  hex64(t, h.combined);
  t.str(h.combined == kExpectedHash ? " matches the recorded host hash\n" : " MISMATCH with the recorded host hash ");
  if (h.combined != kExpectedHash) {
    hex64(t, kExpectedHash);
    t.ch('\n');
  }
  ztrack_fw::semihosting::write0(t.c_str());
  ztrack_fw::TextBuffer<80> s;
  s.str("stack used ").u64(ztrack_fw::stack_used_bytes()).str(" of ").u64(ztrack_fw::stack_size_bytes()).str(" B\n");
  ztrack_fw::semihosting::write0(s.c_str());
  return h.combined == kExpectedHash ? 0 : 1;
}
