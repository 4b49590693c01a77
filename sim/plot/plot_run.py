#!/usr/bin/env python3
"""Plots of one ztrack-sim run: DIR/path.png (like the paper's Fig. 6a) and DIR/states.png
(like Fig. 6b / 7: speed, steering rate, error on a log axis). Usage: plot_run.py DIR"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ztrack_plot_common import floor_positive, plt, read_log, read_summary  # noqa: E402


def clip_to_path(d, s, margin_s=3.0):
    """Rows up to path_end + margin (the run-out straight would dwarf the path)."""
    pe = s.get("path_end_s")
    if not pe:
        return d
    t_max = pe + margin_s
    n = sum(1 for t in d["t_s"] if t <= t_max)
    return {k: v[:max(n, 2)] for k, v in d.items()}


def plot_path(d, s, out):
    d = clip_to_path(d, s)
    fig, ax = plt.subplots(figsize=(8, 6.5))
    ax.plot(d["x_ref_m"], d["y_ref_m"], color="0.55", lw=2.5, label=r"reference $x_r(t)$")
    ax.plot(d["q_epsr_x_m"], d["q_epsr_y_m"], color="tab:green", lw=1, ls="--",
            label=r"target $q_{\epsilon r}$ (eps-trajectory / goal point)")
    ax.plot(d["q_eps_x_m"], d["q_eps_y_m"], color="tab:orange", lw=1, ls=":",
            label=r"control point $q_\epsilon$")
    ax.plot(d["x_m"], d["y_m"], color="tab:blue", lw=1.3, label="vehicle (rear axle)")
    ax.plot(d["x_m"][0], d["y_m"][0], "o", color="tab:blue", ms=6)
    wps = s.get("waypoints", [])
    for i, (x, y, psi) in enumerate(wps):
        ax.plot(x, y, "ks", ms=6)
        ax.annotate("", xy=(x + 4 * math.cos(psi), y + 4 * math.sin(psi)), xytext=(x, y),
                    arrowprops=dict(arrowstyle="->", color="k", lw=1.5))
        ax.annotate(r"$w_{%d}$" % (i + 1), (x, y), textcoords="offset points", xytext=(6, -12))
    # Vehicle snapshots every ~2 s.
    n = len(d["t_s"])
    step = max(1, int(round(2.0 / max(d["t_s"][1] - d["t_s"][0], 1e-9)))) if n > 1 else 1
    for k in range(0, n, step):
        ax.plot([d["x_m"][k], d["q_eps_x_m"][k]], [d["y_m"][k], d["q_eps_y_m"][k]], color="tab:orange",
                lw=0.6, alpha=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: %s at %g Hz (%s), until path end + 3 s" % (
        s.get("scenario", "?"), s.get("controller", "?"), s.get("rate_hz", 0), s.get("discretisation", "?")))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_states(d, s, out):
    fig, axs = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    t = d["t_s"]
    axs[0].plot(t, d["v_m_s"], color="tab:blue")
    axs[0].set_ylabel("v (m/s)")
    axs[1].plot(t, d["steer_rate_rad_s"], color="tab:red", label=r"steering rate $\xi$ (rad/s)")
    axs[1].plot(t, d["steer_rad"], color="tab:purple", lw=0.8, label=r"steering angle $\phi$ (rad)")
    axs[1].legend(loc="best", fontsize=8)
    axs[1].set_ylabel("steering")
    axs[2].semilogy(t, floor_positive(d["error_m"]), color="tab:green")
    axs[2].set_ylabel(r"$\|x - x_r(t)\|$ (m)")
    axs[2].set_xlabel("t (s)")
    pe = s.get("path_end_s")
    for ax in axs:
        ax.grid(True, which="both", alpha=0.3)
        if pe:
            ax.axvline(pe, color="0.5", ls="--", lw=0.8)
    if pe:
        axs[2].annotate("path end", (pe, axs[2].get_ylim()[1]), textcoords="offset points",
                        xytext=(3, -10), fontsize=8, color="0.4")
    axs[0].set_title("%s: %s, final error %.2e m, max last 5 s %.2e m" % (
        s.get("scenario", "?"), s.get("controller", "?"), s.get("final_error_m", float("nan")),
        s.get("max_error_last_5s_m", float("nan"))))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = argv[1]
    d = read_log(os.path.join(run_dir, "log.csv"))
    s = read_summary(run_dir)
    plot_path(d, s, os.path.join(run_dir, "path.png"))
    plot_states(d, s, os.path.join(run_dir, "states.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
