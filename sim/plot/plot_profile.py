#!/usr/bin/env python3
"""Speed profile of a profiled run: RUN_DIR/profile.png (or OUT.png).
Left: the path, the reference and the vehicle; top right: speed over time, vehicle against
the reference; bottom right: the reference's v(s) with its limits (cruise speed, lateral cap
sqrt(a_lat / |kappa(s)|)) and the jerk-free forward-backward optimum on the same samples.
Usage: plot_profile.py RUN_DIR [OUT.png [V_MAX A_ACCEL A_DECEL A_LAT]]   (reads RUN_DIR/log.csv and
summary.json; the limits default to the issue's example: 5, 1.5, 2, 2)"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ztrack_plot_common import plt, read_summary  # noqa: E402


def read_cols(path, names):
    cols = {n: [] for n in names}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for n in names:
                cols[n].append(float(row[n]))
    return cols


def jerk_free(s, kappa, v_max, a_acc, a_dec, a_lat, v0):
    """Forward-backward pass on the (s, kappa) samples: the jerk-free time-optimal v(s)."""
    cap = [min(v_max, math.sqrt(a_lat / abs(k))) if abs(k) > 1e-12 else v_max for k in kappa]
    v = list(cap)
    v[0] = min(v0, cap[0])
    for i in range(len(s) - 1):
        v[i + 1] = min(v[i + 1], math.sqrt(v[i] ** 2 + 2 * a_acc * (s[i + 1] - s[i])))
    v[-1] = 0.0
    for i in range(len(s) - 1, 0, -1):
        v[i - 1] = min(v[i - 1], math.sqrt(v[i] ** 2 + 2 * a_dec * (s[i] - s[i - 1])))
    t = sum(2 * (s[i + 1] - s[i]) / (v[i] + v[i + 1]) for i in range(len(s) - 1) if v[i] + v[i + 1] > 0)
    return cap, v, t


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run, "profile.png")
    d = read_cols(os.path.join(run, "log.csv"),
                  ["t_s", "x_m", "y_m", "v_m_s", "x_ref_m", "y_ref_m", "v_ref_m_s", "a_ref_m_s2", "kappa_ref_per_m"])
    sm = read_summary(run)
    T = sm.get("trajectory_duration_s", d["t_s"][-1])
    lims = [float(x) for x in argv[3:7]] if len(argv) >= 7 else [sm.get("speed_m_s", 5.0), 1.5, 2.0, 2.0]
    v_max, a_acc, a_dec, a_lat = lims
    # Arc length of the reference: integral of v_ref over t (trapezoid), up to the stop.
    s, t_s, kap, vr = [0.0], [d["t_s"][0]], [d["kappa_ref_per_m"][0]], [d["v_ref_m_s"][0]]
    for i in range(1, len(d["t_s"])):
        if d["t_s"][i] > T + 1e-9:
            break
        dt = d["t_s"][i] - d["t_s"][i - 1]
        s.append(s[-1] + 0.5 * (d["v_ref_m_s"][i] + d["v_ref_m_s"][i - 1]) * dt)
        t_s.append(d["t_s"][i])
        kap.append(d["kappa_ref_per_m"][i])
        vr.append(d["v_ref_m_s"][i])
    cap, vjf, tjf = jerk_free(s, kap, v_max, a_acc, a_dec, a_lat, vr[0])

    fig = plt.figure(figsize=(14, 6.5))
    ax_p = fig.add_subplot(1, 2, 1)
    ax_t = fig.add_subplot(2, 2, 2)
    ax_s = fig.add_subplot(2, 2, 4)
    ax_p.plot(d["x_ref_m"], d["y_ref_m"], color="0.6", lw=3, label="reference x_r")
    ax_p.plot(d["x_m"], d["y_m"], color="tab:blue", lw=1.2, label="vehicle (rear axle)")
    for (x, y, psi) in sm.get("waypoints", []):
        ax_p.plot(x, y, "ks", ms=6)
        ax_p.annotate("", xy=(x + 4 * math.cos(psi), y + 4 * math.sin(psi)), xytext=(x, y),
                      arrowprops=dict(arrowstyle="->", color="k", lw=1.5))
    ax_p.set_aspect("equal", adjustable="datalim")
    ax_p.set_xlabel("x (m)")
    ax_p.set_ylabel("y (m)")
    ax_p.grid(True, alpha=0.3)
    ax_p.legend(fontsize=8)
    stop = "stop: along %+.1e m, lateral %+.1e m" % (sm.get("stop_error_along_m", float("nan")),
                                                   sm.get("stop_error_lateral_m", float("nan")))
    ax_p.set_title("%s / %s (%s)" % (sm.get("scenario", ""), sm.get("controller", ""), stop), fontsize=9)

    ax_t.plot(d["t_s"], d["v_ref_m_s"], color="0.5", lw=3, label="reference v_r")
    ax_t.plot(d["t_s"], d["v_m_s"], color="tab:blue", lw=1.2, label="vehicle v")
    ax_t.plot(d["t_s"], d["a_ref_m_s2"], color="tab:green", lw=1.0, ls="--", label="reference a_r (m/s^2)")
    ax_t.axvline(T, color="0.5", ls=":", lw=0.8, label="trajectory end %.2f s" % T)
    ax_t.set_xlabel("t (s)")
    ax_t.set_ylabel("speed (m/s)")
    ax_t.grid(True, alpha=0.3)
    ax_t.legend(fontsize=7, loc="lower center")
    ax_t.set_title("speed over time", fontsize=9)

    ax_s.plot(s, [min(c, v_max * 1.6) for c in cap], color="tab:red", lw=1.0, label="limit: min(cruise, sqrt(a_lat/|kappa|))")
    ax_s.plot(s, vjf, color="tab:orange", lw=1.0, ls="--", label="jerk-free optimum (%.2f s)" % tjf)
    ax_s.plot(s, vr, color="k", lw=1.5, label="profile v(s) (%.2f s)" % T)
    ax_s.set_xlabel("s (m)")
    ax_s.set_ylabel("v (m/s)")
    ax_s.set_ylim(0, v_max * 1.6)
    ax_s.grid(True, alpha=0.3)
    ax_s.legend(fontsize=7, loc="upper right")
    ax_s.set_title("v(s) and its limits", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
