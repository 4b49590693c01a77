"""Shared helpers for the ztrack-sim plot scripts (matplotlib, Agg backend)."""
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

COLUMNS_FLOAT = [
    "t_s", "x_m", "y_m", "psi_rad", "v_m_s", "steer_rad", "steer_rate_rad_s", "accel_m_s2",
    "x_ref_m", "y_ref_m", "q_eps_x_m", "q_eps_y_m", "q_epsr_x_m", "q_epsr_y_m", "error_m",
]


def read_log(path):
    """log.csv as a dict of column name -> list of floats (status kept as strings)."""
    cols = {name: [] for name in COLUMNS_FLOAT}
    cols["status"] = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for name in COLUMNS_FLOAT:
                cols[name].append(float(row[name]))
            cols["status"].append(row.get("status", ""))
    return cols


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def floor_positive(values, floor=1e-12):
    """Values clipped below at `floor` so they can go on a log axis."""
    return [max(v, floor) for v in values]


__all__ = ["plt", "read_log", "read_summary", "floor_positive"]
