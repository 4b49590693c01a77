// The fixed-point translation unit of the Cortex-M3 image: the bit-identity vectors
// (ztrack_fw_m3/fixed_vectors.hpp) timed call by call (CMSDK timer 0, instructions under
// -icount). The nm check of the build (check_no_float.cmake) reads this object: it must
// reference no floating-point helper.
#include "ztrack_fw_m3/m3_vectors.hpp"

#include "ztrack_fw_m3/fixed_vectors.hpp"
#include "ztrack_fw_m3/timer32.hpp"

namespace ztrack_fw_m3 {
namespace {

/// Timer probe: ticks of every call, per primitive, kept for the median.
struct CallTimer {
  PrimitiveCosts* costs;
  std::uint32_t overhead_ticks{0};
  std::uint32_t t0{0};
  std::uint32_t ticks[kCalls] = {};
  int n{0};
  int current{-1};

  void start(int p) {
    if (p != current) flush(p);
    t0 = timer32::now();
  }
  void stop(int) {
    const std::uint32_t t1 = timer32::now();
    const std::uint32_t dt = timer32::elapsed(t0, t1);
    if (n < kCalls) ticks[n++] = dt > overhead_ticks ? dt - overhead_ticks : 0u;
  }
  /// Closes the previous primitive's samples (median and max) and starts primitive p.
  void flush(int p) {
    if (current >= 0 && n > 0) {
      for (int i = 1; i < n; ++i) {  // insertion sort, n <= 256
        const std::uint32_t v = ticks[i];
        int j = i - 1;
        while (j >= 0 && ticks[j] > v) {
          ticks[j + 1] = ticks[j];
          --j;
        }
        ticks[j + 1] = v;
      }
      costs[current].calls = static_cast<std::uint32_t>(n);
      costs[current].median_instructions = timer32::to_instructions(ticks[n / 2]);
      costs[current].max_instructions = timer32::to_instructions(ticks[n - 1]);
    }
    current = p;
    n = 0;
  }
};

}  // namespace

VectorHashes run_m3_vectors(PrimitiveCosts (&costs)[kPrimitiveCount]) {
  CallTimer timer;
  timer32::start();
  timer.costs = costs;
  // Overhead of one start/stop pair (median of 16 empty pairs), subtracted from every sample.
  std::uint32_t cal[16] = {};
  for (std::uint32_t& c : cal) {
    const std::uint32_t a = timer32::now();
    const std::uint32_t b = timer32::now();
    c = timer32::elapsed(a, b);
  }
  std::uint32_t lo = cal[0];
  for (std::uint32_t c : cal) lo = c < lo ? c : lo;
  timer.overhead_ticks = lo;
  const VectorHashes h = run_fixed_vectors(timer);
  timer.flush(-1);
  return h;
}

}  // namespace ztrack_fw_m3
