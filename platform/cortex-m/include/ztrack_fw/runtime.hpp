// Bare-metal runtime of the Cortex-M4F firmware (platform/cortex-m/src/startup.cpp):
// reset, FPU and fault set-up, then the image's entry point, whose return value
// becomes the host-visible exit status.
#pragma once

#include <cstddef>

/// The firmware image's entry point, called by Reset_Handler after .data/.bss and
/// static constructors are set up; its return value is the semihosting exit status.
extern "C" int ztrack_fw_main();

namespace ztrack_fw {

/// Bytes of the main stack touched since reset (stack painted at reset).
std::size_t stack_used_bytes();
/// Size of the main stack reserved by the linker script, bytes.
std::size_t stack_size_bytes();

}  // namespace ztrack_fw
