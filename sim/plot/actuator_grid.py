#!/usr/bin/env python3
"""Actuator-dynamics figures of docs/actuator-dynamics.md: runs `ztrack-sim run` (started on
the reference, 100 Hz) on scenarios with actuator dynamics, compensated (exact or
mismatched model) and not, and writes OUT/actuator_grid.{csv,md} and OUT/actuator_grid.png.

usage: actuator_grid.py ZTRACK_SIM SCENARIO_DIR OUT_DIR
"""
import csv
import json
import os
import subprocess
import sys
import tempfile


def run(sim, scenario, plant, model, controller=None):
    """Max error on the path of one run; plant/model = (ds, ts, da, ta); model None: uncompensated."""
    s = json.load(open(scenario))
    s["vehicle"].update(delay_steer_s=plant[0], tau_steer_s=plant[1], delay_accel_s=plant[2], tau_accel_s=plant[3])
    s["controller"].pop("actuator_model", None)
    if model is not None:
        s["controller"]["actuator_model"] = dict(delay_steer_s=model[0], tau_steer_s=model[1],
                                                 delay_accel_s=model[2], tau_accel_s=model[3])
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "s.json")
        json.dump(s, open(f, "w"))
        args = [sim, "run", f, "--out", d, "--no-plots", "--start-on-reference"]
        if controller:
            args += ["--controller", controller]
        subprocess.run(args, stdout=subprocess.DEVNULL, check=True)
        return json.load(open(os.path.join(d, "summary.json")))["max_error_on_path_m"]


def main():
    sim, sdir, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    paper = os.path.join(sdir, "paper.json")
    rows = []
    for tau in (0.05, 0.1, 0.3):
        for d in (0.0, 0.1, 0.24):
            p = (d, tau, d, tau)
            unc = run(sim, paper, p, None)
            comp = run(sim, paper, p, p)
            pp = run(sim, paper, p, None, "pure_pursuit")
            rows.append(dict(tau_s=tau, delay_s=d, uncompensated_m=unc, compensated_m=comp, pure_pursuit_m=pp))
    with open(os.path.join(out, "actuator_grid.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    md = ["| tau (s) | delay (s) | uncompensated (m) | compensated, exact model (m) | ratio | pure pursuit (m) |",
          "|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        md.append("| %g | %g | %.3e | %.3e | %.0f | %.3e |" % (r["tau_s"], r["delay_s"], r["uncompensated_m"],
                                                               r["compensated_m"],
                                                               r["uncompensated_m"] / r["compensated_m"],
                                                               r["pure_pursuit_m"]))
    # Autoware's values on the repo's scenarios: exact model, +30 % delay / -30 % tau, and the reverse.
    aw = (0.24, 0.3, 0.17, 0.2)
    md += ["", "| scenario | uncompensated (m) | exact model (m) | model +30 % delay, -30 % tau (m) | model -30 % delay, +30 % tau (m) |",
           "|---|---:|---:|---:|---:|"]
    for name in ("paper", "figure8", "straight", "uturn", "slalom", "paper_profile", "short_profile", "lateral_profile"):
        sc = os.path.join(sdir, name + ".json")
        if not os.path.exists(sc):
            continue
        unc = run(sim, sc, aw, None)
        ex = run(sim, sc, aw, aw)
        m1 = run(sim, sc, aw, (0.24 * 1.3, 0.3 * 0.7, 0.17 * 1.3, 0.2 * 0.7))
        m2 = run(sim, sc, aw, (0.24 * 0.7, 0.3 * 1.3, 0.17 * 0.7, 0.2 * 1.3))
        md.append("| %s | %.3e | %.3e | %.3e | %.3e |" % (name, unc, ex, m1, m2))
    open(os.path.join(out, "actuator_grid.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d, mk in ((0.0, "o"), (0.1, "s"), (0.24, "^")):
        taus = [r["tau_s"] for r in rows if r["delay_s"] == d]
        ax.semilogy(taus, [r["uncompensated_m"] for r in rows if r["delay_s"] == d], mk + "--",
                    label="uncompensated, delay %g s" % d)
        ax.semilogy(taus, [r["compensated_m"] for r in rows if r["delay_s"] == d], mk + "-",
                    label="compensated, delay %g s" % d)
    ax.set_xlabel("actuator lag tau (s), both channels")
    ax.set_ylabel("max error on the path (m)")
    ax.set_title("paper route, 100 Hz, started on the reference")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "actuator_grid.png"), dpi=110)


if __name__ == "__main__":
    main()
