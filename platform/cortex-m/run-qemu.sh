#!/usr/bin/env bash
# Runs one Cortex-M4F firmware image (ELF) in QEMU's mps2-an386 board and exits
# with the image's own exit status (semihosting SYS_EXIT_EXTENDED). Used as
# CMAKE_CROSSCOMPILING_EMULATOR by toolchain/arm-none-eabi-cortex-m4f.cmake.
# -icount shift=10: every instruction advances virtual time by 2^10 ns, so the
# 25 MHz SysTick moves 25.6 ticks per instruction and timings are deterministic.
# Usage: run-qemu.sh IMAGE.elf   (ZT_QEMU_TIMEOUT seconds, default 120)
set -uo pipefail
if [ $# -lt 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 IMAGE.elf" >&2
  exit 2
fi
exec timeout --kill-after=5 "${ZT_QEMU_TIMEOUT:-120}" \
  qemu-system-arm -M mps2-an386 -nographic -monitor none -serial null \
  -semihosting-config enable=on,target=native -icount shift=10 \
  -kernel "$1"
