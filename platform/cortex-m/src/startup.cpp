// Start-up code for QEMU's mps2-an386 (Cortex-M4F): vector table, Reset_Handler
// (FPU on, .data copy, .bss zero, stack paint, static constructors, main, exit),
// fault handlers that report through semihosting and exit non-zero, and the few
// C library hooks (__assert_func, abort, _exit) replaced so that none of newlib's
// versions, which would pull in printf and malloc, is linked.
#include <cstdint>

#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"

extern "C" {
extern std::uint32_t __data_start__[];
extern std::uint32_t __data_end__[];
extern std::uint32_t __data_load__[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];
extern std::uint32_t __stack_bottom__[];
extern std::uint32_t __stack_top__[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void Reset_Handler();
void NMI_Handler();
void HardFault_Handler();
void MemManage_Handler();
void BusFault_Handler();
void UsageFault_Handler();
void Default_Handler();
[[noreturn]] void ztrack_fw_fault(const std::uint32_t* frame, std::uint32_t kind);
}

namespace {

constexpr std::uint32_t kStackPaint = 0xC5AC5AC5u;

// System control block registers (ARMv7-M ARM, B3.2).
volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }
constexpr std::uintptr_t kCpacr = 0xE000ED88u;  // coprocessor access control
constexpr std::uintptr_t kCcr = 0xE000ED14u;    // configuration and control
constexpr std::uintptr_t kShcsr = 0xE000ED24u;  // system handler control and state
constexpr std::uintptr_t kCfsr = 0xE000ED28u;   // configurable fault status
constexpr std::uintptr_t kHfsr = 0xE000ED2Cu;   // hard fault status
constexpr std::uintptr_t kMmfar = 0xE000ED34u;  // memmanage fault address
constexpr std::uintptr_t kBfar = 0xE000ED38u;   // bus fault address

const char* fault_name(std::uint32_t kind) {
  switch (kind) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    default: return "unexpected interrupt";
  }
}

}  // namespace

extern "C" {

[[noreturn]] void Reset_Handler() {
  // CP10/CP11 full access: the FPU must be on before any floating-point instruction.
  reg(kCpacr) |= (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  // Separate MemManage/BusFault/UsageFault handlers; trap integer divide by zero.
  reg(kShcsr) |= (1u << 16) | (1u << 17) | (1u << 18);
  reg(kCcr) |= (1u << 4);

  for (std::uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0u;

  // Paint the unused part of the stack (below the current frame) for stack_used_bytes().
  std::uint32_t* sp = nullptr;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = __stack_bottom__; p < sp - 16;) *p++ = kStackPaint;

  for (auto** f = __preinit_array_start; f < __preinit_array_end; ++f) (**f)();
  for (auto** f = __init_array_start; f < __init_array_end; ++f) (**f)();

  ztrack_fw::semihosting::exit(ztrack_fw_main());
}

// Fault entry: pass the stacked exception frame (MSP or PSP per EXC_RETURN bit 2)
// and the exception number to ztrack_fw_fault.
#define ZTRACK_FW_FAULT_ENTRY(name, number)                                     \
  __attribute__((naked)) void name() {                                          \
    __asm__ volatile(                                                           \
        "tst lr, #4\n\t"                                                        \
        "ite eq\n\t"                                                            \
        "mrseq r0, msp\n\t"                                                     \
        "mrsne r0, psp\n\t"                                                     \
        "mov r1, #" #number "\n\t"                                              \
        "b ztrack_fw_fault\n\t");                                               \
  }
ZTRACK_FW_FAULT_ENTRY(NMI_Handler, 2)
ZTRACK_FW_FAULT_ENTRY(HardFault_Handler, 3)
ZTRACK_FW_FAULT_ENTRY(MemManage_Handler, 4)
ZTRACK_FW_FAULT_ENTRY(BusFault_Handler, 5)
ZTRACK_FW_FAULT_ENTRY(UsageFault_Handler, 6)
ZTRACK_FW_FAULT_ENTRY(Default_Handler, 0)
#undef ZTRACK_FW_FAULT_ENTRY

/// Reports a fault (name, status registers, stacked PC and LR) and exits with status 3.
[[noreturn]] void ztrack_fw_fault(const std::uint32_t* frame, std::uint32_t kind) {
  ztrack_fw::TextBuffer<160> t;
  t.str("FAULT ").str(fault_name(kind)).str(" CFSR=").hex32(reg(kCfsr)).str(" HFSR=").hex32(reg(kHfsr));
  t.str(" MMFAR=").hex32(reg(kMmfar)).str(" BFAR=").hex32(reg(kBfar));
  t.str(" PC=").hex32(frame[6]).str(" LR=").hex32(frame[5]).ch('\n');
  ztrack_fw::semihosting::write0(t.c_str());
  ztrack_fw::semihosting::exit(3);
}

/// Failed assert(): reports file, line and expression, exits with status 2.
[[noreturn]] void __assert_func(const char* file, int line, const char* func, const char* expr) {
  ztrack_fw::TextBuffer<200> t;
  t.str("ASSERT ").str(file).ch(':').i64(line).str(" ").str(func).str(": ").str(expr).ch('\n');
  ztrack_fw::semihosting::write0(t.c_str());
  ztrack_fw::semihosting::exit(2);
}

/// abort(): reports and exits with status 134 (newlib's would pull in signals and malloc).
[[noreturn]] void abort() {
  ztrack_fw::semihosting::write0("ABORT\n");
  ztrack_fw::semihosting::exit(134);
}

/// _exit(): the process exit of the C library, mapped to semihosting.
[[noreturn]] void _exit(int status) { ztrack_fw::semihosting::exit(status); }

/// Pure virtual call: reports and exits with status 4.
[[noreturn]] void __cxa_pure_virtual() {
  ztrack_fw::semihosting::write0("PURE VIRTUAL CALL\n");
  ztrack_fw::semihosting::exit(4);
}

}  // extern "C"

namespace ztrack_fw {

std::size_t stack_used_bytes() {
  const std::uint32_t* p = __stack_bottom__;
  while (p < __stack_top__ && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(__stack_top__ - p) * sizeof(std::uint32_t);
}

std::size_t stack_size_bytes() {
  return static_cast<std::size_t>(__stack_top__ - __stack_bottom__) * sizeof(std::uint32_t);
}

}  // namespace ztrack_fw

// Vector table at 0x0: initial MSP, then the ARMv7-M system exceptions, then the
// external interrupts of the board (none enabled; they would report and exit).
using Vector = void (*)();
extern "C" __attribute__((section(".isr_vector"), used)) const Vector ztrack_fw_vectors[16 + 32] = {
    reinterpret_cast<Vector>(__stack_top__),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick (its interrupt is never enabled)
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler,
};
