// Semihosting calls: r0 = operation, r1 = parameter (block address), BKPT 0xAB.
#include "ztrack_fw/semihosting.hpp"

namespace ztrack_fw {
namespace semihosting {
namespace {

constexpr std::uint32_t kSysWritec = 0x03;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;

std::uint32_t call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write0(const char* text) { call(kSysWrite0, text); }

void writec(char ch) { call(kSysWritec, &ch); }

void exit(int status) {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  call(kSysExitExtended, block);
  // Only reached if the host lacks SYS_EXIT_EXTENDED; on 32-bit ARM the plain
  // SYS_EXIT takes the reason code itself.
  call(kSysExit, reinterpret_cast<const void*>(
                     status == 0 ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown));
  for (;;) {
    __asm__ volatile("wfi");
  }
}

}  // namespace semihosting
}  // namespace ztrack_fw
