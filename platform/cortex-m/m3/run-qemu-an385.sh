#!/usr/bin/env bash
# Runs one Cortex-M3 firmware image (ELF) in QEMU's mps2-an385 board (Cortex-M3, no FPU) and
# exits with the image's own exit status (semihosting SYS_EXIT_EXTENDED). Used as
# CMAKE_CROSSCOMPILING_EMULATOR by toolchain/arm-none-eabi-cortex-m3.cmake. -icount shift=10:
# every instruction advances virtual time by 2^10 ns, so the 25 MHz SysTick counts 25.6 ticks
# per instruction (ztrack_fw/systick.hpp), as on the an386 (../run-qemu.sh).
# Usage: run-qemu-an385.sh IMAGE.elf   (ZT_QEMU_TIMEOUT seconds, default 120)
set -uo pipefail
if [ $# -lt 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 IMAGE.elf" >&2
  exit 2
fi
exec timeout --kill-after=5 "${ZT_QEMU_TIMEOUT:-120}" \
  qemu-system-arm -M mps2-an385 -cpu cortex-m3 -nographic -monitor none -serial null \
  -semihosting-config enable=on,target=native -icount shift=10 \
  -kernel "$1"
