#!/usr/bin/env python3
"""Reads candump -L logs written by ztrack (ztrack-ecu/ztrack-sim vehicle --candump,
docs/replay.md) with python-can's CanutilsLogReader, the reader the issue names, and
checks that it sees every line as a message: frames with their direction (R received,
T sent), the records on channel "ztrack", and time stamps that parse to the same
microseconds as the text. Prints one PASS/FAIL line per file; exit 0 if all pass.

usage: candump_python_can.py LOG...
"""
import sys

import can


def check(path):
    text = [l for l in open(path).read().splitlines() if l.strip()]
    msgs = list(can.CanutilsLogReader(path))
    if len(msgs) != len(text):
        return f"{len(msgs)} messages for {len(text)} lines"
    n_rx = n_tx = n_rec = 0
    for line, m in zip(text, msgs):
        stamp = line[1:line.index(")")]
        if abs(m.timestamp - float(stamp)) > 1e-6:
            return f"time stamp {stamp} read as {m.timestamp!r}"
        if m.channel == "ztrack":
            n_rec += 1
            continue
        want_rx = line.endswith(" R")
        if not (line.endswith(" R") or line.endswith(" T")):
            return f"frame without a direction: {line}"
        if m.is_rx != want_rx:
            return f"direction read wrongly: {line}"
        frame = line.split()[2]
        ident, data = frame.split("#")
        if m.arbitration_id != int(ident, 16) or bytes(m.data).hex().upper() != data.upper():
            return f"frame read wrongly: {line}"
        n_rx += want_rx
        n_tx += not want_rx
    if n_rx + n_tx == 0:
        return "no frames"
    return f"ok: {len(msgs)} messages, {n_rx} received, {n_tx} sent, {n_rec} ztrack records"


def main():
    bad = 0
    for p in sys.argv[1:]:
        r = check(p)
        ok = r.startswith("ok:")
        bad += not ok
        print(f"{'PASS' if ok else 'FAIL'}: python-can reads {p}: {r}")
    return 1 if bad or len(sys.argv) < 2 else 0


if __name__ == "__main__":
    sys.exit(main())
