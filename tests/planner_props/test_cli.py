#!/usr/bin/env python3
"""CTest (label cli): runs the built ztrack-plan on good and bad input and checks
the JSON it prints and its exit codes. Usage: test_cli.py PATH_TO_ztrack-plan"""
import json
import math
import subprocess
import sys

EXE = sys.argv[1]
failures = []


def run(args, stdin=None):
    p = subprocess.run([EXE] + args, input=stdin, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


PAPER = ["0", "0", "0", "30", "5", str(5 * math.pi / 4), "50", "0", str(math.pi / 4)]
LIMITS = ["--kappa-max", "0.2", "--sigma-max", "0.05"]

# 1. plan through the paper's waypoints
rc, out, err = run(LIMITS + PAPER)
check(rc == 0, f"good plan exits 0 (got {rc}, stderr {err!r})")
doc = json.loads(out) if rc == 0 else {"length_m": 0, "segments": []}
segs = doc["segments"]
check(len(segs) >= 2, "plan has segments")
check(all(s["type"] in ("line", "arc", "clothoid") for s in segs), "segment types are line/arc/clothoid")
check(abs(sum(s["length_m"] for s in segs) - doc["length_m"]) < 1e-9, "length_m is the sum of the segments")
check(all(abs(s["sigma"]) <= 0.05 + 1e-12 for s in segs), "|sigma| <= sigma_max")
check(all(abs(s["kappa_start"]) <= 0.2 + 1e-12 for s in segs), "|kappa_start| <= kappa_max")
check(all((s["type"] == "clothoid") == (s["sigma"] != 0) for s in segs), "only clothoids have sigma != 0")
check(any(s["kappa_start"] > 0 for s in segs) and any(s["kappa_start"] < 0 for s in segs),
      "signed curvature: both turn directions appear on this route")
check(doc["length_m"] > 50.0, "length exceeds the straight-line distance")
check("samples" not in doc, "no samples without --sample")

# 2. --sample: time-indexed trajectory at 5 m/s
rc, out, err = run(LIMITS + ["--speed", "5", "--sample", "0.05"] + PAPER)
check(rc == 0, f"sampled plan exits 0 (got {rc}, {err!r})")
if rc == 0:
    d = json.loads(out)
    smp = d["samples"]
    T = d["duration_s"]
    check(abs(T - d["length_m"] / 5.0) < 1e-9, "duration = length / speed")
    check(smp[0]["t"] == 0 and abs(smp[0]["x"]) < 1e-12 and abs(smp[0]["y"]) < 1e-12, "first sample at the start")
    check(abs(smp[-1]["t"] - T) < 1e-9, "last sample at the final time")
    check(abs(smp[-1]["x"] - 50) < 1e-9 and abs(smp[-1]["y"]) < 1e-9, "last sample at the goal")
    check(all(b["t"] > a["t"] for a, b in zip(smp, smp[1:])), "times increase")
    check(all(abs(math.hypot(s["vx"], s["vy"]) - 5) < 1e-9 for s in smp), "|v| = 5 at every sample")
    check(all(math.hypot(b["x"] - a["x"], b["y"] - a["y"]) <= 5 * (b["t"] - a["t"]) + 1e-9
              for a, b in zip(smp, smp[1:])), "consecutive samples at most v dt apart")
    check(all(abs(math.hypot(s["ax"], s["ay"]) - 25 * abs(s["kappa"])) < 1e-9 for s in smp), "|a| = v^2 |kappa|")
    keys = {"t", "x", "y", "psi", "kappa", "vx", "vy", "ax", "ay", "jx", "jy"}
    check(all(keys <= set(s) for s in smp), "every sample has all fields")

# 3. bad arguments: exit 2, message on stderr, nothing on stdout
bad = [
    (["--kappa-max", "0.2", "--sigma-max", "0"] + PAPER, "sigma-max"),
    (["--kappa-max", "0.2", "--sigma-max", "-1"] + PAPER, "sigma-max"),
    (["--kappa-max", "0", "--sigma-max", "0.05"] + PAPER, "kappa-max"),
    (["--kappa-max", "abc", "--sigma-max", "0.05"] + PAPER, "kappa-max"),
    (["--kappa-max", "nan", "--sigma-max", "0.05"] + PAPER, "kappa-max"),
    (LIMITS + ["0", "0", "0", "1", "2"], "triples"),
    (LIMITS + ["0", "0", "0"], "triples"),
    (LIMITS + ["0", "0", "0", "1", "x", "0"], "not a finite number"),
    (LIMITS + ["0", "0", "0", "1", "inf", "0"], "not a finite number"),
    (["--kappa-max", "0.2"] + PAPER, "--sigma-max is required"),
    (LIMITS + ["--frobnicate"] + PAPER, "unknown option"),
    (LIMITS + ["--sample", "0"] + PAPER, "sample"),
    (LIMITS + ["--speed", "-5", "--sample", "0.1"] + PAPER, "speed"),
    (LIMITS + ["--sample"], "missing value"),
    (LIMITS + ["--sample", "1e-12"] + PAPER, "samples"),
    (["batch", "extra"], "batch"),
]
for args, needle in bad:
    rc, out, err = run(args)
    check(rc == 2, f"{args}: exit 2 (got {rc})")
    check(out == "", f"{args}: nothing on stdout")
    check(needle in err, f"{args}: stderr names the problem ({needle!r} in {err!r})")

# 4. capacity overflow: 200 waypoints need more segments than the CLI's path holds
many = []
for i in range(200):
    many += [str(10.0 * i), str(0.0 if i % 2 == 0 else 3.0), str(math.pi if i % 2 else 0.0)]
rc, out, err = run(LIMITS + many)
check(rc == 2 and "segments" in err, f"overflow -> exit 2 with a clear message (got {rc}, {err!r})")

# 5. batch mode: one JSON object per non-blank line, errors in-band, continues
lines = [
    "0 0 0 10 0 0 0.2 0.05",
    "1 2 3",
    "0 0 0 10 0 0 abc 0.05",
    "0 0 0 10 0 nan 0.2 0.05",
    "0 0 0 10 0 0 0.2 0",
    "",
    "0 0 0 0 10 3.14159 1 1",
]
rc, out, err = run(["batch"], "\n".join(lines) + "\n")
check(rc == 0, f"batch exits 0 (got {rc})")
rows = [json.loads(x) for x in out.splitlines()]
check(len(rows) == 6, f"one object per non-blank line (got {len(rows)})")
if len(rows) == 6:
    check("length_m" in rows[0] and rows[0]["length_m"] >= 10 - 1e-9, "batch line 1 planned")
    check("expected 8 fields" in rows[1].get("error", ""), f"wrong field count named: {rows[1]}")
    check("field 7 (kappa_max): not a number" in rows[2].get("error", ""), f"field 7 named: {rows[2]}")
    check("field 6 (th1): not a number" in rows[3].get("error", ""), f"field 6 named: {rows[3]}")
    check("field 8 (sigma_max): must be > 0" in rows[4].get("error", ""), f"field 8 named: {rows[4]}")
    check("length_m" in rows[5] and "error" not in rows[5], "batch continues after errors")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
