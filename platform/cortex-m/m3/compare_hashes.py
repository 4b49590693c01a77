#!/usr/bin/env python3
"""Bit identity of the fixed-point vectors: runs the host reference and the target command and
compares every 'hash NAME 0x...' line (issue 14). Prints both columns; exit 0 iff all equal
and both printed the same primitives.
Usage: compare_hashes.py HOST_EXE -- TARGET_CMD..."""
import re
import subprocess
import sys

HASH = re.compile(r"^hash (\S+) (0x[0-9a-f]{16})", re.M)


def hashes(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    return dict(HASH.findall(p.stdout)), p.returncode, p.stdout


def main() -> int:
    if "--" not in sys.argv or sys.argv.index("--") != 2:
        print(__doc__, file=sys.stderr)
        return 2
    host, hrc, _ = hashes([sys.argv[1]])
    target, trc, tout = hashes(sys.argv[3:])
    ok = bool(host) and host.keys() == target.keys()
    for name in host:
        same = host[name] == target.get(name)
        ok = ok and same
        print(f"{name:12s} host {host[name]} target {target.get(name, 'missing'):18s} {'same' if same else 'DIFFERENT'}")
    if not ok:
        print(tout)
    print("bit-identical" if ok else "NOT bit-identical", f"(host exit {hrc}, target exit {trc})")
    return 0 if ok and hrc == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
