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


# 6. every segment carries its direction; CC-Dubins paths are forward only
rc, out, err = run(LIMITS + PAPER)
check(rc == 0 and all(s.get("direction") == 1 for s in json.loads(out)["segments"]),
      "cc_dubins (default): every segment has direction 1")
rc, out, err = run(["--planner", "cc_dubins"] + LIMITS + PAPER)
rc0, out0, _ = run(LIMITS + PAPER)
check(rc == 0 and out == out0, "--planner cc_dubins is the default")
rc, out, err = run(["--planner", "frobnicate"] + LIMITS + PAPER)
check(rc == 2 and out == "" and "planner" in err, f"unknown planner -> exit 2 ({err!r})")


# 7. cc_reeds_shepp: integrate the printed segments with exactly
#    dx/du = d cos(theta), dy/du = d sin(theta), dtheta/du = d (kappa_start + sigma u)
#    (theta in closed form, x and y by composite 5-point Gauss-Legendre) and check the goal.
GL_X = [-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640]
GL_W = [0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891]


def integrate(x, y, th, seg, pieces=64):
    d, k0, sg, L = seg["direction"], seg["kappa_start"], seg["sigma"], seg["length_m"]
    theta = lambda u: th + d * (k0 * u + 0.5 * sg * u * u)
    h = L / pieces
    for i in range(pieces):
        a = i * h
        for xi, wi in zip(GL_X, GL_W):
            u = a + 0.5 * h * (xi + 1.0)
            x += 0.5 * h * wi * d * math.cos(theta(u))
            y += 0.5 * h * wi * d * math.sin(theta(u))
    return x, y, theta(L)


def ang(a):
    return abs(math.atan2(math.sin(a), math.cos(a)))


def check_rs(doc, start, goal, kappa, sigma, what):
    segs = doc["segments"]
    check(all(s["direction"] in (1, -1) for s in segs), f"{what}: direction is 1 or -1")
    check(all(s["length_m"] >= 0 for s in segs), f"{what}: length_m >= 0")
    check(all(abs(s["kappa_start"]) <= kappa + 1e-12 and abs(s["sigma"]) <= sigma + 1e-12 for s in segs),
          f"{what}: limits")
    x, y, th = start
    k_prev = 0.0
    for s in segs:
        check(abs(s["kappa_start"] - k_prev) < 1e-9, f"{what}: curvature continuous at every joint and cusp")
        k_prev = s["kappa_start"] + s["sigma"] * s["length_m"]
        x, y, th = integrate(x, y, th, s)
    check(abs(k_prev) < 1e-9, f"{what}: zero curvature at the goal")
    ep = math.hypot(x - goal[0], y - goal[1])
    eh = ang(th - goal[2])
    check(ep < 1e-9 and eh < 1e-9, f"{what}: integrated segments reach the goal (error {ep:.3g} m, {eh:.3g} rad)")
    check(abs(sum(s["length_m"] for s in segs) - doc["length_m"]) < 1e-9, f"{what}: length_m is the sum")
    return sum(1 for a, b in zip(segs, segs[1:]) if a["direction"] != b["direction"])


# parallel parking: 2 m to the left, same heading (cusps, reverse segments)
rc, out, err = run(["--planner", "cc_reeds_shepp"] + LIMITS + ["0", "0", "0", "0", "2", "0"])
check(rc == 0, f"cc_reeds_shepp plan exits 0 ({err!r})")
if rc == 0:
    cusps = check_rs(json.loads(out), (0, 0, 0), (0, 2, 0), 0.2, 0.05, "parallel shift")
    check(cusps >= 1, "parallel shift has a cusp")
rc, out, err = run(["--planner", "cc_reeds_shepp", "--sample", "0.1"] + LIMITS + ["0", "0", "0", "0", "2", "0"])
check(rc == 2 and "reverse" in err, f"--sample refuses reverse paths ({err!r})")

# batch --planner cc_reeds_shepp: the same 8 fields per line; seeded random queries
import random
rnd = random.Random(12)
qs = []
for _ in range(200):
    k, sgm = rnd.choice([(0.2, 0.05), (1.0, 1.0), (0.1, 0.02)])
    box = 4.0 / k
    qs.append([rnd.uniform(-box, box), rnd.uniform(-box, box), rnd.uniform(-math.pi, math.pi),
               rnd.uniform(-box, box), rnd.uniform(-box, box), rnd.uniform(-math.pi, math.pi), k, sgm])
text = "\n".join(" ".join(repr(v) for v in q) for q in qs) + "\n"
rc, out, err = run(["batch", "--planner", "cc_reeds_shepp"], text)
check(rc == 0, f"batch --planner cc_reeds_shepp exits 0 ({err!r})")
rows = [json.loads(x) for x in out.splitlines()]
check(len(rows) == len(qs), "one answer per query")
rc_d, out_d, _ = run(["batch"], text)
rows_d = [json.loads(x) for x in out_d.splitlines()]
reverse_seen = 0
for i, (q, r) in enumerate(zip(qs, rows)):
    if "error" in r:
        check(False, f"batch rs query {i}: {r['error']}")
        continue
    check_rs(r, q[0:3], q[3:6], q[6], q[7], f"batch rs query {i}")
    reverse_seen += any(s["direction"] == -1 for s in r["segments"])
    if i < len(rows_d) and "length_m" in rows_d[i]:
        check(r["length_m"] <= rows_d[i]["length_m"] + 1e-9, f"batch rs query {i}: not longer than CC-Dubins")
check(reverse_seen > 50, f"reverse segments appear ({reverse_seen} of {len(qs)})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
