// Deliberately calls malloc: linking this image must fail on the linker script's
// heap ASSERT (ctest fw.heap_link_rejected), proving the guard is active.
#include <cstdlib>

#include "ztrack_fw/runtime.hpp"

extern "C" int ztrack_fw_main() {
  void* volatile p = std::malloc(16);
  return p == nullptr ? 1 : 0;
}
