#!/usr/bin/env python3
"""Runs a firmware image (through its command line, e.g. run-qemu.sh IMAGE) and
compares the "key=value" figures it prints with a reference file written by the
host build of the same loop (ztrack-fw-paper-host). Passes iff the command exits
0 and every compared key is present in both and agrees within its tolerance.

Usage: compare_figures.py REFERENCE [--exact KEY]... [--tol KEY=ABS]... -- COMMAND [ARGS...]
Only the keys named are compared: --exact as text, --tol numerically within ABS."""
import argparse
import re
import subprocess
import sys

TOKEN = re.compile(r"([a-z_][a-z0-9_]*)=(\S+)")


def parse(text):
    figures = {}
    for line in text.splitlines():
        for key, value in TOKEN.findall(line):
            figures[key] = value
    return figures


def main() -> int:
    argv = sys.argv[1:]
    if "--" not in argv:
        print(__doc__, file=sys.stderr)
        return 2
    split = argv.index("--")
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("--tol", action="append", default=[], help="KEY=ABS numeric tolerance")
    ap.add_argument("--exact", action="append", default=[], help="KEY compared as text")
    args = ap.parse_args(argv[:split])
    command = argv[split + 1:]

    with open(args.reference, encoding="ascii") as f:
        ref = parse(f.read())
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=600, check=False)
    sys.stdout.write(proc.stdout)
    got = parse(proc.stdout)

    ok = proc.returncode == 0
    if not ok:
        print(f"compare_figures: firmware exit status {proc.returncode}")
    print(f"{'key':24} {'firmware':>16} {'host':>16} {'|diff|':>12} {'tolerance':>10}")
    for key in args.exact:
        a, b = got.get(key), ref.get(key)
        same = a is not None and a == b
        ok &= same
        print(f"{key:24} {str(a):>16} {str(b):>16} {'':>12} {'exact':>10} {'ok' if same else 'MISMATCH'}")
    for spec in args.tol:
        key, tol = spec.split("=", 1)
        tol = float(tol)
        a, b = got.get(key), ref.get(key)
        try:
            diff = abs(float(a) - float(b))
            good = diff <= tol
        except (TypeError, ValueError):
            diff, good = float("nan"), False
        ok &= good
        print(f"{key:24} {str(a):>16} {str(b):>16} {diff:12.6g} {tol:10.3g} {'ok' if good else 'MISMATCH'}")
    print("compare_figures: " + ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
