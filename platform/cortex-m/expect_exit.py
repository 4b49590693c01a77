#!/usr/bin/env python3
"""Runs a command and passes iff it exits with the expected status and its
output (stdout+stderr) matches a regular expression.
Usage: expect_exit.py STATUS REGEX COMMAND [ARGS...]"""
import re
import subprocess
import sys


def main() -> int:
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    want = int(sys.argv[1])
    pattern = re.compile(sys.argv[2])
    proc = subprocess.run(sys.argv[3:], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=300, check=False)
    sys.stdout.write(proc.stdout)
    ok = True
    if proc.returncode != want:
        print(f"expect_exit: exit status {proc.returncode}, want {want}")
        ok = False
    if not pattern.search(proc.stdout):
        print(f"expect_exit: output does not match {sys.argv[2]!r}")
        ok = False
    print("expect_exit: " + ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
