// SysTick as a cycle counter. QEMU's Cortex-M has no DWT cycle counter, but under
// -icount shift=10 each instruction advances virtual time by 1024 ns, i.e. the
// 25 MHz SysTick by exactly 25.6 ticks, so SYST_CVR differences count instructions.
#pragma once

#include <cstdint>

namespace ztrack_fw {
namespace systick {

constexpr std::uint32_t kReload = 0xFFFFFFu;  ///< 24-bit counter, full range
/// SysTick ticks per executed instruction under -icount shift=10 at 25 MHz, times 10.
constexpr std::uint32_t kTicksPerInstructionX10 = 256u;

inline volatile std::uint32_t& csr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u); }
inline volatile std::uint32_t& rvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E014u); }
inline volatile std::uint32_t& cvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E018u); }

/// Starts SysTick free-running from the processor clock, no interrupt.
inline void start() {
  csr() = 0u;
  rvr() = kReload;
  cvr() = 0u;           // any write clears the counter; it reloads on the next tick
  csr() = (1u << 2) | 1u;  // CLKSOURCE = processor clock, ENABLE
}
/// Current value of the down-counter.
inline std::uint32_t now() { return cvr(); }
/// Ticks elapsed from `before` to `after` (down-counter, one wrap at most).
inline std::uint32_t elapsed(std::uint32_t before, std::uint32_t after) {
  return (before - after) & kReload;
}
/// Ticks converted to instructions (rounded to nearest).
inline std::uint32_t to_instructions(std::uint32_t ticks) {
  return (ticks * 10u + kTicksPerInstructionX10 / 2u) / kTicksPerInstructionX10;
}

}  // namespace systick
}  // namespace ztrack_fw
