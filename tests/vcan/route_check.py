#!/usr/bin/python3
"""route_check.py - judges the route tests of the VM (route_vm.sh) on the host and writes the
table (docs/routes-vm.md). Every check prints PASS/FAIL; the last line is "N passed, M failed".
The table's pass/fail columns depend only on the results, never on timing figures.
"""
import argparse
import collections
import csv
import math
import os
import re
import sys

EXIT = {"ACCEPTED": 0, "BAD_CRC": 11, "BAD_LENGTH": 12, "TOO_MANY_WAYPOINTS": 13, "OUT_OF_RANGE": 14,
        "INFEASIBLE": 15, "BUSY": 16, "AUTH_FAILED": 17, "REPLAYED": 18, "BAD_VERSION": 19,
        "TRANSPORT_ERROR": 20, "SECURITY_UNAVAILABLE": 21}
LOCAL = {2: "usage", 3: "secrets", 4: "sender transfer failed (no FC within N_Bs)", 5: "no answer"}


class Judge:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        print(("PASS: " if ok else "FAIL: ") + what)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok


def tool_result(path):
    """(result name, exit status, fields) of one ztrack-route output file ending in rc=N."""
    if not os.path.exists(path):
        return None, None, {}
    text = open(path).read()
    rc = re.search(r"^rc=(\d+)", text, re.M)
    m = re.search(r"result=(\S+)(.*)", text)
    fields = dict(re.findall(r"(\w+)=(\"[^\"]*\"|\S+)", m.group(0))) if m else {}
    return (m.group(1) if m else None), (int(rc.group(1)) if rc else None), fields


def read_rows(rt):
    rows = []
    for line in open(os.path.join(rt, "bad_routes.txt")):
        if line.startswith("#") or not line.strip():
            continue
        name, kind, inp, rid, expected, what = line.rstrip("\n").split("|")
        rows.append(dict(name=name, kind=kind, input=inp, id=int(rid), ecu=expected, what=what))
    return rows


def loss_counts(path):
    tries = []
    for line in open(path) if os.path.exists(path) else []:
        m = re.match(r"try=(\d+) rc=(\d+) (.*)", line)
        if not m:
            continue
        res = re.search(r"result=(\S+)", m.group(3))
        tries.append(dict(i=int(m.group(1)), rc=int(m.group(2)), result=res.group(1) if res else "?",
                          text=m.group(3)))
    return tries


def describe_rc(t):
    if t["result"] != "NONE":
        return t["result"]
    return "no answer: " + LOCAL.get(t["rc"], "exit %d" % t["rc"])


# ---------------------------------------------------------------- candump and signals
def read_candump(path):
    """[(t_s, id, bytes)] of a candump -L log."""
    out = []
    for line in open(path) if os.path.exists(path) else []:
        m = re.match(r"\((\d+\.\d+)\) \S+ ([0-9A-Fa-f]+)#([0-9A-Fa-f]*)", line)
        if m:
            out.append((float(m.group(1)), int(m.group(2), 16), bytes.fromhex(m.group(3))))
    return out


def bits(data, start, length, signed=False):
    """Intel (little-endian) signal start|length of 8 data bytes."""
    v = (int.from_bytes(data.ljust(8, b"\0"), "little") >> start) & ((1 << length) - 1)
    if signed and v >= 1 << (length - 1):
        v -= 1 << length
    return v


def pct(xs, q):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    k = min(len(xs) - 1, max(0, int(math.ceil(q * len(xs))) - 1))
    return xs[k]


def read_csv(path):
    return list(csv.DictReader(open(path))) if os.path.exists(path) else []


# ---------------------------------------------------------------- phase goal
def goal_phase(j, d, rt):
    p = os.path.join(d, "goal")
    res, rc, f = tool_result(os.path.join(p, "a_isotpsend.txt"))
    j.check(res == "ACCEPTED" and rc == 0, "goal (a): route A from isotpsend (make-route-payload's bytes) "
            "ACCEPTED by the ECU in INIT (%s, exit %s)" % (res, rc))
    ecu_txt = open(os.path.join(p, "ecu.txt")).read() if os.path.exists(os.path.join(p, "ecu.txt")) else ""
    sim = read_csv(os.path.join(p, "sim", "log.csv"))
    goal = (28.0, 5.0)
    # closest approach of the driven path (the vehicle log's positions joined by segments: at
    # 5 m/s and 100 Hz the samples are 5 cm apart) to the goal
    pts = [(float(r["x_m"]), float(r["y_m"])) for r in sim]
    dmin = float("inf")
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        vx, vy = bx - ax, by - ay
        l2 = vx * vx + vy * vy
        u = 0.0 if l2 == 0 else max(0.0, min(1.0, ((goal[0] - ax) * vx + (goal[1] - ay) * vy) / l2))
        dmin = min(dmin, math.hypot(ax + u * vx - goal[0], ay + u * vy - goal[1]))
    engaged = "TRACKING" in ecu_txt
    complete = "TRAJECTORY_COMPLETE" in ecu_txt
    j.check(engaged and complete and dmin < 0.005,
            "goal (a): route A driven to its goal (28, 5): the driven path passes it at %.4f m (< 0.005), the ECU ended it "
            "TRAJECTORY_COMPLETE (%s)" % (dmin, "yes" if complete else "no"))
    return dmin


# ---------------------------------------------------------------- phase drive
REF_COLS = ("ref_s_m", "ref_x_m", "ref_y_m", "ref_psi_rad", "ref_kappa_per_m", "ref_v_m_s")


def join_figures(rows, t_from_us, t_to_us, sigma_max):
    """Continuity of the ECU's logged reference between consecutive steps in [t_from, t_to]: with the
    arc length travelled ds = (v0 + v1) / 2 dt (the reference's own s restarts at every join's cut),
    position residual |p1 - p0 - ds (cos, sin)(psi_mid)|, heading residual |psi1 - psi0 - ds kappa_mid|,
    curvature step beyond the sharpness limit |kappa1 - kappa0| - sigma_max ds, speed step |v1 - v0|;
    a jump of J in any of them shows as (at least) J."""
    r = [x for x in rows if t_from_us <= int(x["t_us"]) <= t_to_us and x.get("ref_s_m", "") not in ("", "nan")]
    pos = head = kap = spd = 0.0
    for a, b in zip(r, r[1:]):
        dt = (int(b["t_us"]) - int(a["t_us"])) * 1e-6
        ds = 0.5 * (float(a["ref_v_m_s"]) + float(b["ref_v_m_s"])) * dt
        pa, pb = float(a["ref_psi_rad"]), float(b["ref_psi_rad"])
        dpsi = math.atan2(math.sin(pb - pa), math.cos(pb - pa))
        pm = pa + 0.5 * dpsi
        ex = float(b["ref_x_m"]) - float(a["ref_x_m"]) - ds * math.cos(pm)
        ey = float(b["ref_y_m"]) - float(a["ref_y_m"]) - ds * math.sin(pm)
        ka, kb = float(a["ref_kappa_per_m"]), float(b["ref_kappa_per_m"])
        pos = max(pos, math.hypot(ex, ey))
        head = max(head, abs(dpsi - ds * 0.5 * (ka + kb)))
        kap = max(kap, abs(kb - ka) - sigma_max * abs(ds))
        spd = max(spd, abs(float(b["ref_v_m_s"]) - float(a["ref_v_m_s"])))
    return dict(steps=len(r), pos=pos, head=head, kappa=max(kap, 0.0), speed=spd)


def bursts_of(times, gap_s=0.18):
    """Clusters of ISO-TP frame times separated by more than gap_s: one per upload on the bus."""
    out = []
    for t in times:
        if out and t - out[-1][1] <= gap_s:
            out[-1][1] = t
        else:
            out.append([t, t])
    return out


def period_stats(steer, t_from, t_to, windows, quiet_margin_s=0.5):
    """Periods (ms) of the steering command between t_from and t_to, split into those that overlap
    an upload window and those farther than quiet_margin_s from every window."""
    up, quiet = [], []
    for (a, _), (b, _) in zip(steer, steer[1:]):
        if a < t_from or b > t_to:
            continue
        dt = (b - a) * 1e3
        if any(a <= w1 and b >= w0 for w0, w1 in windows):
            up.append(dt)
        elif all(b < w0 - quiet_margin_s or a > w1 + quiet_margin_s for w0, w1 in windows):
            quiet.append(dt)
    return up, quiet


def drive_phase(j, d, rt, n_loss, md):
    p = os.path.join(d, "drive")
    out = {}
    res, rc, _ = tool_result(os.path.join(p, "b_first.txt"))
    j.check(res == "ACCEPTED" and rc == 0, "drive: route B from ztrack-route ACCEPTED in INIT (%s, exit %s)" % (res, rc))
    res, rc, fc = tool_result(os.path.join(p, "c_join.txt"))
    j.check(res == "ACCEPTED" and rc == 0 and fc.get("active_route_id") == "3",
            "drive (b): route C sent mid-drive ACCEPTED, active route 3 (%s, exit %s)" % (res, rc))
    dump = read_candump(os.path.join(p, "vcan0.candump"))
    rows = read_csv(os.path.join(p, "ecu.csv"))

    # the bus: CONTROLLER_STATUS (state 12|3, tracking error 24|16 mm), STEERING_CMD (16|20 s, 1e-5 rad),
    # the ISO-TP frames of the uploads (0x6A0), ROUTE_STATUS (result 16|8, id 24|16, active 40|16)
    status = [(t, bits(b, 12, 3), bits(b, 24, 16) * 1e-3) for t, i, b in dump if i == 0x210]
    steer = [(t, bits(b, 16, 20, True) * 1e-5) for t, i, b in dump if i == 0x180]
    isotp = [t for t, i, b in dump if i == 0x6A0]
    rstat = [(t, bits(b, 16, 8), bits(b, 24, 16), bits(b, 40, 16)) for t, i, b in dump if i == 0x212]
    t_track = next((t for t, st, _ in status if st == 2), None)
    left = next((t for t, st, _ in status if t_track is not None and t > t_track and st != 2), None)
    tracking_to = left if left is not None else (dump[-1][0] if dump else 0.0)
    bursts = bursts_of(isotp)
    t_last_upload = isotp[-1] if isotp else 0.0
    j.check(t_track is not None and tracking_to > t_last_upload,
            "drive: TRACKING from engagement through the last upload (%d bursts of ISO-TP frames on vcan0)" % len(bursts))

    # (b) the join, from the ECU's step log (ref_* columns: the reference it tracked at every step)
    figures = None
    if rows and all(c in rows[0] for c in REF_COLS):
        t0_log = int(rows[0]["t_us"])
        t_c = next((int(r["t_us"]) for r in rows if r["state"] == "TRACKING" and r["ref_y_m"] not in ("", "nan")
                    and abs(float(r["ref_y_m"])) > 1e-9), None)  # the reference leaves B (y = 0)
        if t_c is not None:
            figures = join_figures(rows, t_c - 2000000, t_c + 20000000, 0.05)
            err = [float(r["error_m"]) for r in rows if t_c - 2000000 <= int(r["t_us"]) <= t_c + 20000000]
            figures["err"] = max(err) if err else float("nan")
            figures["t_join_s"] = (t_c - t0_log) * 1e-6
            whole = join_figures(rows, t0_log, int(rows[-1]["t_us"]), 0.05)
            figures["whole"] = whole
    if figures is None:
        j.check(False, "drive (b): the ECU log has no reference columns (%s) or no join" % ", ".join(REF_COLS))
    else:
        j.check(figures["pos"] <= 1e-3 and figures["head"] <= 1e-3 and figures["kappa"] <= 1e-6 and
                figures["speed"] <= 1e-6 and figures["err"] < 0.01,
                "drive (b): join onto C (the reference leaves B at t = %.2f s of the ECU log; 2 s before to 20 s "
                "after, %d steps): position residual %.2e m (<= 1e-3), heading residual %.2e rad (<= 1e-3), "
                "curvature step beyond sigma_max ds %.2e 1/m (<= 1e-6), speed step %.2e m/s, tracking error "
                "max %.4f m (< 0.01)" % (figures["t_join_s"], figures["steps"], figures["pos"], figures["head"],
                                         figures["kappa"], figures["speed"], figures["err"]))
    out["figures"] = figures

    # (c) the bad routes while C is driven: their uploads are bursts 2 .. 2 + n on the bus
    bad = read_rows(rt)
    md += ["", "## Bad routes against the ECU while route C is driven (phase drive)", "",
           "| input | what | expected | answer | exit | active route after | TRACKING, tracking error < 1 cm | "
           "steering command steps within the baseline | pass |",
           "|---|---|---|---|---:|---:|---|---|---|"]
    bad_bursts = bursts[2:2 + len(bad)]
    base = []
    if bad_bursts:
        t_b0 = bad_bursts[0][0]
        s0 = [v for t, v in steer if t_b0 - 2.0 <= t < t_b0 - 0.05]
        base = [abs(b - a) for a, b in zip(s0, s0[1:])]
    base_max = max(base) if base else float("nan")
    for k, r in enumerate(bad):
        res, rc, f = tool_result(os.path.join(p, "bad_%s.txt" % r["name"]))
        ok_code = res == r["ecu"] and rc == EXIT.get(r["ecu"], -1)
        active_after = f.get("active_route_id", "?")
        ok_run = ok_cmd = False
        if k < len(bad_bursts):
            w0, w1 = bad_bursts[k][0] - 0.05, bad_bursts[k][1] + (1.3 if r["kind"] == "frames" else 0.3)
            st = [(x, e) for t, x, e in status if w0 <= t <= w1]
            ok_run = bool(st) and all(x == 2 and e < 0.01 for x, e in st)
            sw = [v for t, v in steer if w0 <= t <= w1]
            steps = [abs(b - a) for a, b in zip(sw, sw[1:])]
            ok_cmd = bool(steps) and max(steps) <= base_max + 1e-5
        ok = ok_code and active_after == "3" and ok_run and ok_cmd
        j.check(ok, "drive (c) %s: %s -> %s (exit %s), expected %s; active route after %s (3: C keeps running); "
                "TRACKING, error < 1 cm: %s; steering steps within the 2 s baseline (%.1e rad): %s" % (
                    r["name"], r["what"], res, rc, r["ecu"], active_after, ok_run, base_max, ok_cmd))
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["name"], r["what"], r["ecu"], res, rc, active_after, "yes" if ok_run else "NO",
            "yes" if ok_cmd else "NO", "yes" if ok else "NO"))

    # (d) the loss test: every ACCEPTED answer made its route active, nothing else ever became active
    tries = loss_counts(os.path.join(p, "loss.txt"))
    counts = collections.Counter(describe_rc(t) for t in tries)
    acc = [1000 + t["i"] for t in tries if t["result"] == "ACCEPTED"]
    acc_answer_ok = all(re.search(r"active_route_id=%d\b" % (1000 + t["i"]), t["text"])
                        for t in tries if t["result"] == "ACCEPTED")
    exit_ok = all(t["rc"] == EXIT.get(t["result"], t["rc"]) and (t["result"] != "NONE" or t["rc"] in (4, 5))
                  for t in tries)
    t_l0 = bursts[2 + len(bad)][0] if len(bursts) > 2 + len(bad) else float("inf")
    actives = []
    for t, _, _, a in rstat:
        if t >= t_l0 - 0.01 and (not actives or actives[-1] != a):
            actives.append(a)
    changed_to = [a for a in actives if a != 3]
    never_partial = changed_to == acc  # in order: each accepted id once, no other id
    st = [(x, e) for t, x, e in status if t_l0 <= t <= t_last_upload + 0.3]
    ran = bool(st) and all(x == 2 and e < 0.01 for x, e in st)
    j.check(len(tries) == n_loss and acc_answer_ok and exit_ok and never_partial and ran,
            "drive (d): 2 %% loss on 0x6A0/0x6A8, %d of %d tries: %s; the active route changed exactly to the %d "
            "accepted ids, in order (%s); TRACKING with error < 1 cm throughout: %s" % (
                len(tries), n_loss, dict(counts), len(acc), "yes" if never_partial else "NO: %s" % changed_to[:8],
                ran))
    relay = open(os.path.join(p, "loss_relay.txt")).read() if os.path.exists(os.path.join(p, "loss_relay.txt")) else ""
    m = re.search(r"dropped=(\d+).*selected=(\d+)", relay)
    out["loss"] = dict(counts=counts, dropped=int(m.group(1)) if m else 0, selected=int(m.group(2)) if m else 0,
                       tries=len(tries), accepted=len(acc))

    # (e) the 100 Hz command stream: periods overlapping an upload vs far from every upload
    windows = [(b0, b1 + 0.05) for b0, b1 in bursts]
    up, quiet = period_stats(steer, (t_track or 0) + 0.5, tracking_to - 0.1, windows)
    out["period"] = dict(up_n=len(up), up_p99=pct(up, 0.99), up_max=max(up) if up else float("nan"),
                         q_n=len(quiet), q_p99=pct(quiet, 0.99), q_max=max(quiet) if quiet else float("nan"))
    pr = out["period"]
    j.check(pr["up_n"] > 100 and pr["q_n"] > 100 and pr["up_max"] < 50 and pr["q_max"] < 50,
            "drive (e): STEERING_CMD period without uploads p99 %.2f ms, max %.2f ms (%d periods); during uploads "
            "p99 %.2f ms, max %.2f ms (%d periods); every period < 50 ms (the receive timeout)" % (
                pr["q_p99"], pr["q_max"], pr["q_n"], pr["up_p99"], pr["up_max"], pr["up_n"]))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--rt", required=True)
    ap.add_argument("--loss-tries", type=int, default=200)
    ap.add_argument("--vm-wall-s", default="?")
    ap.add_argument("--table", required=True)
    ap.add_argument("--doc")
    a = ap.parse_args()
    j = Judge()
    dmin = goal_phase(j, a.dir, a.rt)
    md = []
    dr = drive_phase(j, a.dir, a.rt, a.loss_tries, md)
    f = dr["figures"]
    lo = dr["loss"]
    pr = dr["period"]
    doc = ["# Routes over CAN in the VM", "",
           "Generated by `tests/vcan/run_route_tests.sh --doc docs/routes-vm.md` (CTest `vcan.routes`, labels "
           "vcan;routes): one QEMU VM (`-icount shift=2,sleep=off`, Debian's kernel, `can-isotp`), ztrack-ecu with "
           "routes over CAN and no start-up route, `ztrack-sim vehicle` on vcan0, ztrack-route / isotpsend / cansend "
           "as the planner. The pass/fail columns depend only on the answers and the logged states; the figures "
           "are this run's.", "",
           "## Route A from isotpsend, driven to its goal (phase goal)", "",
           "make-route-payload's bytes (`scripts/make-route-payload`, freshness 1) through can-utils `isotpsend`: "
           "ACCEPTED in INIT; the vehicle engaged and drove A to its goal: its path (the vehicle log) passes "
           "(28, 5) at %.4f m; the ECU ended the route TRAJECTORY_COMPLETE." % dmin, "",
           "## Route C joined mid-drive (phase drive)", ""]
    if f:
        doc.append("Route B (the x axis) from ztrack-route, then route C (y = 10 from x = 60) sent while B is "
                   "driven at 5 m/s: the ECU keeps B to a zero-curvature point ahead and joins C with a CC-Dubins "
                   "leg. From the ECU's step log (the reference it tracked, 100 Hz), 2 s before to 20 s after the "
                   "reference leaves B (%d steps): position residual %.2e m, heading residual %.2e rad, curvature "
                   "step beyond sigma_max ds %.2e 1/m, speed step %.2e m/s between consecutive steps (a jump of J "
                   "shows as J); tracking error at most %.4f m. Over the whole run (all %d joins of the loss "
                   "test too): %.2e m, %.2e rad, %.2e 1/m, %.2e m/s." % (
                       f["steps"], f["pos"], f["head"], f["kappa"], f["speed"], f["err"], lo["accepted"] + 1,
                       f["whole"]["pos"], f["whole"]["head"], f["whole"]["kappa"], f["whole"]["speed"]))
    doc += md
    doc += ["", "## 2 % loss on the upload path (phase drive)", "",
            "%d uploads of C's line under new ids from vcan1 through `ztrack-fault-relay --fault loss=0.02 --ids "
            "6A0,6A8` (seed 7; %d of %d ISO-TP frames dropped) while C is driven: %s. Every ACCEPTED answer named "
            "its route active, the active route changed exactly to the %d accepted ids and to nothing else." % (
                lo["tries"], lo["dropped"], lo["selected"],
                ", ".join("%s %d" % kv for kv in sorted(lo["counts"].items())), lo["accepted"]), "",
            "## The 100 Hz command stream (candump -L timestamps inside the VM)", "",
            "The guest's clock under `-icount shift=2,sleep=off` advances with the instructions it executes, so "
            "these periods show what the uploads and the planning thread do to the ECU's SCHED_FIFO loop inside "
            "the guest, not the host's load.", "",
            "| STEERING_CMD periods | n | p99 (ms) | max (ms) |", "|---|---:|---:|---:|",
            "| farther than 0.5 s from any upload | %d | %.2f | %.2f |" % (pr["q_n"], pr["q_p99"], pr["q_max"]),
            "| overlapping an upload (ISO-TP frames to 50 ms after) | %d | %.2f | %.2f |" % (
                pr["up_n"], pr["up_p99"], pr["up_max"]),
            "", "VM wall time %s s; %d checks passed, %d failed." % (a.vm_wall_s, j.passed, j.failed), ""]
    text = "\n".join(doc)
    open(a.table, "w").write(text)
    if a.doc:
        open(a.doc, "w").write(text)
    print("%d passed, %d failed" % (j.passed, j.failed))
    return 0 if j.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
