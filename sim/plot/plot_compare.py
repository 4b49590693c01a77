#!/usr/bin/env python3
"""Overlay of several runs: DIR/compare.png (paths and error vs time, log axis).
Usage: plot_compare.py DIR CONTROLLER... (reads DIR/<controller>/log.csv)"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ztrack_plot_common import floor_positive, plt, read_log, read_summary  # noqa: E402

COLORS = ["tab:blue", "tab:orange", "tab:red", "tab:purple", "tab:brown", "tab:pink"]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = argv[1]
    fig, (ax_p, ax_e) = plt.subplots(1, 2, figsize=(14, 5.8))
    first = True
    for i, name in enumerate(argv[2:]):
        run = os.path.join(out_dir, name)
        d = read_log(os.path.join(run, "log.csv"))
        s = read_summary(run)
        full_t, full_e = d["t_s"], d["error_m"]
        pe = s.get("path_end_s")
        if pe:
            n = max(2, sum(1 for t in d["t_s"] if t <= pe + 3.0))
            d = {k: v[:n] for k, v in d.items()}
        if first:
            ax_p.plot(d["x_ref_m"], d["y_ref_m"], color="0.6", lw=3, label="reference")
            for (x, y, psi) in s.get("waypoints", []):
                ax_p.plot(x, y, "ks", ms=6)
                ax_p.annotate("", xy=(x + 4 * math.cos(psi), y + 4 * math.sin(psi)), xytext=(x, y),
                              arrowprops=dict(arrowstyle="->", color="k", lw=1.5))
            pe = s.get("path_end_s")
            if pe:
                ax_e.axvline(pe, color="0.5", ls="--", lw=0.8, label="path end")
            first = False
        c = COLORS[i % len(COLORS)]
        ax_p.plot(d["x_m"], d["y_m"], color=c, lw=1.2, label=name)
        ax_e.semilogy(full_t, floor_positive(full_e), color=c, lw=1.2, label=name)
    ax_p.set_aspect("equal", adjustable="datalim")
    ax_p.set_xlabel("x (m)")
    ax_p.set_ylabel("y (m)")
    ax_p.grid(True, alpha=0.3)
    ax_p.legend(fontsize=8)
    ax_p.set_title("vehicle paths (until path end + 3 s)")
    ax_e.set_xlabel("t (s)")
    ax_e.set_ylabel(r"$\|x - x_r(t)\|$ (m)")
    ax_e.grid(True, which="both", alpha=0.3)
    ax_e.legend(fontsize=8)
    ax_e.set_title("tracking error (rear axle to time-indexed reference)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "compare.png"), dpi=100)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
