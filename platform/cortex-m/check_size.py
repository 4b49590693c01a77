#!/usr/bin/env python3
"""Checks a firmware image against its flash and RAM budget with arm-none-eabi-size
(Berkeley format): flash = text + data, RAM = data + bss (.bss includes the stack).
Usage: check_size.py SIZE_TOOL IMAGE FLASH_MAX_BYTES RAM_MAX_BYTES"""
import subprocess
import sys


def main() -> int:
    if len(sys.argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    tool, image, flash_max, ram_max = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    out = subprocess.run([tool, "-B", image], stdout=subprocess.PIPE, text=True, check=True).stdout
    print(out, end="")
    text, data, bss = (int(v) for v in out.splitlines()[1].split()[:3])
    flash, ram = text + data, data + bss
    ok = flash <= flash_max and ram <= ram_max
    print(f"flash {flash} B ({flash / 1024:.1f} KiB) of {flash_max} B; "
          f"RAM {ram} B ({ram / 1024:.1f} KiB) of {ram_max} B: {'ok' if ok else 'OVER BUDGET'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
