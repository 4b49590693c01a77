// Self-test image of the bare-metal runtime, built once per mode:
//   ZTRACK_FW_SELFTEST_MODE 0: formatter, FPU and SysTick instruction-count checks; exit 0 if all hold
//   1: exits with status 7 (the host must see 7)
//   2: executes an undefined instruction (the UsageFault handler must report and exit 3)
//   3: fails an assert() (our __assert_func must report and exit 2)
#if defined(ZTRACK_FW_SELFTEST_MODE) && ZTRACK_FW_SELFTEST_MODE == 3
#undef NDEBUG  // this mode tests assert() itself, also in release builds
#endif
#include <cassert>
#include <cstdint>
#include <cstring>

#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/runtime.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

#ifndef ZTRACK_FW_SELFTEST_MODE
#error "ZTRACK_FW_SELFTEST_MODE must be defined"
#endif

namespace {

namespace sh = ztrack_fw::semihosting;

int g_failures = 0;
volatile float g_float_in = 2.0f;  // volatile: the FPU must really run, not the compiler
int g_initialised_data = 42;       // .data copy check
int g_zeroed_bss;                  // .bss zero check
struct Constructed {
  int value;
  Constructed() : value(1234) {}
};
Constructed g_constructed;  // static constructor check

void check(bool ok, const char* what) {
  ztrack_fw::TextBuffer<120> t;
  t.str(ok ? "ok   " : "FAIL ").str(what).ch('\n');
  sh::write0(t.c_str());
  if (!ok) ++g_failures;
}

void check_text(const char* got, const char* want, const char* what) {
  const bool ok = std::strcmp(got, want) == 0;
  ztrack_fw::TextBuffer<160> t;
  t.str(what).str(": '").str(got).str("'");
  if (!ok) t.str(" want '").str(want).str("'");
  check(ok, t.c_str());
}

template <int N>
__attribute__((noinline)) std::uint32_t ticks_of_nops() {
  const std::uint32_t t0 = ztrack_fw::systick::now();
  __asm__ volatile(".rept %c0\n\tnop\n\t.endr" ::"i"(N));
  const std::uint32_t t1 = ztrack_fw::systick::now();
  return ztrack_fw::systick::elapsed(t0, t1);
}

[[maybe_unused]] int selftest() {
  check(g_initialised_data == 42, ".data copied from flash");
  check(g_zeroed_bss == 0, ".bss zeroed");
  check(g_constructed.value == 1234, "static constructor ran");

  ztrack_fw::TextBuffer<64> t;
  check_text(t.fixed(-0.0012345f, 6).c_str(), "-0.001235", "fixed float");
  t.clear();
  check_text(t.fixed(2.9999999, 3).c_str(), "3.000", "fixed carry");
  t.clear();
  check_text(t.i64(INT64_MIN).c_str(), "-9223372036854775808", "i64 min");
  t.clear();
  check_text(t.hex32(0xdeadBEEFu).c_str(), "0xdeadbeef", "hex32");

  const float root = __builtin_sqrtf(g_float_in);
  t.clear();
  check_text(t.fixed(root, 6).c_str(), "1.414214", "FPU sqrt(2)");

  ztrack_fw::systick::start();
  const std::uint32_t base = ticks_of_nops<0>();
  const std::uint32_t hundred = ticks_of_nops<100>();
  const std::uint32_t thousand = ticks_of_nops<1000>();
  const std::uint32_t i100 = ztrack_fw::systick::to_instructions(hundred - base);
  const std::uint32_t i1000 = ztrack_fw::systick::to_instructions(thousand - base);
  t.clear();
  t.str("systick ticks: empty=").u64(base).str(" 100nop=").u64(hundred).str(" 1000nop=").u64(thousand).ch('\n');
  sh::write0(t.c_str());
  t.clear();
  t.str("100 nops counted as ").u64(i100).str(" instructions");
  check(i100 == 100u, t.c_str());
  t.clear();
  t.str("1000 nops counted as ").u64(i1000).str(" instructions");
  check(i1000 == 1000u, t.c_str());

  t.clear();
  t.str("stack used ").u64(ztrack_fw::stack_used_bytes()).str(" of ").u64(ztrack_fw::stack_size_bytes()).ch('\n');
  sh::write0(t.c_str());

  t.clear();
  t.str("selftest failures=").i64(g_failures).ch('\n');
  sh::write0(t.c_str());
  return g_failures == 0 ? 0 : 1;
}

}  // namespace

extern "C" int ztrack_fw_main() {
#if ZTRACK_FW_SELFTEST_MODE == 0
  return selftest();
#elif ZTRACK_FW_SELFTEST_MODE == 1
  sh::write0("deliberate exit status 7\n");
  return 7;
#elif ZTRACK_FW_SELFTEST_MODE == 2
  sh::write0("executing an undefined instruction\n");
  __asm__ volatile("udf #0");
  return 0;
#elif ZTRACK_FW_SELFTEST_MODE == 3
  sh::write0("failing an assert\n");
  assert(g_float_in < 0.0f);
  return 0;
#else
#error "unknown ZTRACK_FW_SELFTEST_MODE"
#endif
}
