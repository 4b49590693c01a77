// CMSDK APB timer 0 of the MPS2 boards (0x40000000, clocked at 25 MHz like SysTick) as a
// free-running 32-bit down-counter: SysTick's 24 bits wrap after 655,360 instructions under
// QEMU -icount shift=10, less than one Fresnel or clothoid evaluation; 32 bits last 167 million.
#pragma once

#include <cstdint>

#include "ztrack_fw/systick.hpp"

namespace ztrack_fw_m3 {
namespace timer32 {

inline volatile std::uint32_t& reg(std::uintptr_t off) {
  return *reinterpret_cast<volatile std::uint32_t*>(0x40000000u + off);
}
/// Starts the counter from 0xFFFFFFFF, no interrupt.
inline void start() {
  reg(0x0) = 0u;           // CTRL: stop
  reg(0x8) = 0xFFFFFFFFu;  // RELOAD
  reg(0x4) = 0xFFFFFFFFu;  // VALUE
  reg(0x0) = 1u;           // CTRL: enable
}
/// Current value of the down-counter.
inline std::uint32_t now() { return reg(0x4); }
/// Ticks from `before` to `after` (one wrap at most).
inline std::uint32_t elapsed(std::uint32_t before, std::uint32_t after) { return before - after; }
/// Ticks to instructions (25.6 ticks per instruction, rounded), in 64 bits.
inline std::uint32_t to_instructions(std::uint32_t ticks) {
  return static_cast<std::uint32_t>((std::uint64_t{ticks} * 10u + ztrack_fw::systick::kTicksPerInstructionX10 / 2u) /
                                    ztrack_fw::systick::kTicksPerInstructionX10);
}

}  // namespace timer32
}  // namespace ztrack_fw_m3
