#!/usr/bin/env python3
"""Reverse driving and cusps of a run (docs/reverse-and-cusps.md): RUN_DIR/cusps.png (or OUT.png).
Left: the reference path coloured by the direction of travel (blue forward, orange reverse), the
vehicle's rear axle, the cusps (black crosses, from summary.json cusp_poses), the vehicle's body at
the start, at every cusp and at the goal, and an optional scene (grey rectangles: parked cars,
kerb, street edges). Right: signed speed over time (vehicle and reference, the cusps' dwells at
v = 0), the steering angle, and the position error (log scale).
Usage: plot_cusps.py RUN_DIR [OUT.png [SCENE_JSON]]
SCENE_JSON: {"rects": [[x0, y0, x1, y1], ...], "body": [rear_overhang_m, length_m, width_m]}"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ztrack_plot_common import floor_positive, plt, read_log, read_summary  # noqa: E402

FWD, REV = "tab:blue", "tab:orange"


def directions(v, eps=1e-6):
    """Sign of the motion per row, rests taking the sign of the next motion (the gear engaged)."""
    d = [0] * len(v)
    nxt = 1
    for i in range(len(v) - 1, -1, -1):
        if v[i] > eps:
            nxt = 1
        elif v[i] < -eps:
            nxt = -1
        d[i] = nxt
    return d


def body(ax, x, y, psi, rear, length, width, **kw):
    c, s = math.cos(psi), math.sin(psi)
    pts = [(-rear, -width / 2), (length - rear, -width / 2), (length - rear, width / 2), (-rear, width / 2),
           (-rear, -width / 2)]
    ax.plot([x + c * a - s * b for a, b in pts], [y + s * a + c * b for a, b in pts], **kw)
    # a tick at the front
    ax.plot([x + c * (length - rear - 0.4), x + c * (length - rear)], [y + s * (length - rear - 0.4), y + s * (length - rear)],
            **kw)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run, "cusps.png")
    scene = json.loads(argv[3]) if len(argv) > 3 and argv[3] else {}
    d = read_log(os.path.join(run, "log.csv"))
    sm = read_summary(run)
    rear, length, width = scene.get("body", [0.8, 4.0, 1.8])
    t, v = d["t_s"], d["v_m_s"]
    dirs = directions(v)
    fig = plt.figure(figsize=(14, 6.5))
    gs = fig.add_gridspec(3, 2, width_ratios=[1.5, 1])
    ax = fig.add_subplot(gs[:, 0])
    for r in scene.get("rects", []):
        x0, y0, x1, y1 = r
        ax.fill([x0, x1, x1, x0], [y0, y0, y1, y1], color="0.85", zorder=0)
    # reference, coloured by the direction of travel (runs of one sign)
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or dirs[i] != dirs[start]:
            seg = slice(start, min(i + 1, len(t)))
            fwd = dirs[start] > 0
            ax.plot(d["x_ref_m"][seg], d["y_ref_m"][seg], color=FWD if fwd else REV, lw=2.0 if fwd else 4.0,
                    alpha=0.9, zorder=3 if fwd else 2)
            start = i
    ax.plot(d["x_m"], d["y_m"], "k--", lw=0.8, label="rear axle (vehicle)")
    ax.plot([], [], color=FWD, lw=2.5, label="reference, forward")
    ax.plot([], [], color=REV, lw=4.0, label="reference, reverse")
    cusps = sm.get("cusp_poses", [])
    if cusps:
        ax.plot([c[0] for c in cusps], [c[1] for c in cusps], "kx", ms=10, mew=2, label="cusps (%d)" % len(cusps))
    body(ax, d["x_m"][0], d["y_m"][0], d["psi_rad"][0], rear, length, width, color="tab:green", lw=1)
    for c in cusps:
        body(ax, c[0], c[1], c[2], rear, length, width, color="0.3", lw=0.8)
    body(ax, d["x_m"][-1], d["y_m"][-1], d["psi_rad"][-1], rear, length, width, color="tab:red", lw=1.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: %d cusps, final %.1e m / %.1e deg" % (
        sm.get("scenario", ""), sm.get("cusps", 0),
        math.hypot(sm.get("stop_error_along_m", 0), sm.get("stop_error_lateral_m", 0)),
        abs(sm.get("stop_error_heading_rad", 0)) * 180 / math.pi))
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    # signed speeds
    a1 = fig.add_subplot(gs[0, 1])
    vref = []
    with open(os.path.join(run, "log.csv"), newline="") as f:
        for row in csv.DictReader(f):
            vref.append(float(row["v_ref_m_s"]))
    a1.plot(t, [dd * vr for dd, vr in zip(dirs, vref)], color="0.5", lw=2, label="reference (signed)")
    a1.plot(t, v, "k--", lw=0.8, label="vehicle")
    for i in range(1, len(t)):
        if dirs[i] != dirs[i - 1]:
            a1.axvline(t[i], color="k", lw=0.5, alpha=0.5)
    a1.set_ylabel("v (m/s)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2 = fig.add_subplot(gs[1, 1], sharex=a1)
    a2.plot(t, d["steer_rad"], "k", lw=0.8)
    a2.set_ylabel("steering (rad)")
    a2.grid(alpha=0.3)
    a3 = fig.add_subplot(gs[2, 1], sharex=a1)
    a3.semilogy(t, floor_positive(d["error_m"]), "k", lw=0.8)
    a3.set_ylabel("|x - x_r| (m)")
    a3.set_xlabel("t (s)")
    a3.set_title("max while moving %.1e m" % sm.get("max_error_moving_m", 0), fontsize=9)
    a3.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
