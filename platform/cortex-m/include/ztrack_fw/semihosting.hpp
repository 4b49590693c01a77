// ARM semihosting for the Cortex-M firmware: text output and exit status reach
// the host (QEMU -semihosting-config enable=on,target=native) through BKPT 0xAB.
#pragma once

#include <cstdint>

namespace ztrack_fw {
namespace semihosting {

/// Writes a NUL-terminated string to the host console (SYS_WRITE0).
void write0(const char* text);
/// Writes one character to the host console (SYS_WRITEC).
void writec(char ch);
/// Ends the program with `status` as the host process' exit status
/// (SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit and the status as subcode;
/// plain SYS_EXIT as a fallback, which only tells zero from non-zero).
[[noreturn]] void exit(int status);

}  // namespace semihosting
}  // namespace ztrack_fw
