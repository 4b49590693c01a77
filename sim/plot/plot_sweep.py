#!/usr/bin/env python3
"""Error vs control rate for the ZOH and midpoint discretisations, log-log, with T and T^2
slopes for reference. Usage: plot_sweep.py sweep.csv OUT.png"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ztrack_plot_common import plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    series = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            series.setdefault(row["discretisation"], []).append(
                (float(row["rate_hz"]), float(row["max_error_on_path_m"])))
    fig, ax = plt.subplots(figsize=(7, 5))
    style = {"zoh": ("tab:red", "o", "ZOH (law at t_k)"),
             "midpoint": ("tab:blue", "s", "midpoint (law at t_k + T/2, interval-mean feed-forward)")}
    for name, pts in series.items():
        pts.sort()
        c, mk, label = style.get(name, ("k", "x", name))
        ax.loglog([p[0] for p in pts], [max(p[1], 1e-15) for p in pts], marker=mk, color=c, label=label)
    if "zoh" in series and series["zoh"]:
        r0, e0 = sorted(series["zoh"])[0]
        rs = [p[0] for p in sorted(series["zoh"])]
        ax.loglog(rs, [e0 * (r0 / r) for r in rs], color="tab:red", ls=":", lw=0.8, label="slope T")
    if "midpoint" in series and series["midpoint"]:
        r0, e0 = sorted(series["midpoint"])[0]
        rs = [p[0] for p in sorted(series["midpoint"])]
        ax.loglog(rs, [e0 * (r0 / r) ** 2 for r in rs], color="tab:blue", ls=":", lw=0.8, label="slope T^2")
    ax.set_xlabel("control rate (Hz)")
    ax.set_ylabel("max error over the planned path (m)")
    ax.set_title("zero-error eps tracking: discretisation error vs rate")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
