#!/usr/bin/python3
"""Judges the fault-injection matrix (run_fault_matrix.sh) from what the VM left behind and
writes the table of docs/fault-injection.md.

Per row (tests/vcan/fault_rows.txt) it reads the ECU's candump log (ztrack-ecu --candump:
received frames, step records, sent frames; docs/replay.md), the vehicle's candump log,
the ECU's CSV step log, the vehicle's log.csv/summary.json and the relay's onset time, all
through python-can's CanutilsLogReader and the DBC through canmatrix (independent of the
core's codec), and checks:

- the reaction: the first step at or after the fault's onset whose CONTROLLER_STATUS is not
  TRACKING (state, reason, time after onset) against the row's expectation; for a timeout
  reason also the time from the last frame that kept the stream fresh (DBC timeout ..
  timeout + 3 periods) where the row asks for it; never TRACKING again after leaving it;
- the invariants on every logged frame: every frame the ECU sent and every frame the vehicle
  sent has a correct CRC and alive counter (+1 mod 16 per id, across frames the bus refused),
  every signal inside its DBC range, nothing non-finite (also in the ECU's CSV), and no
  actuation request (STEER_REQ_ACTIVE, ACCEL_REQ_ACTIVE) in a step whose status is INIT or READY;
- the tracking error: the largest TRACKING_ERROR the ECU reported after the onset while
  TRACKING, and the vehicle's true error (its log) after the onset and at the end.

Prints PASS/FAIL lines and "N passed, M failed"; writes the table (--table, --doc).
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_vcan_run import Dbc, ID, STATE_NAMES, FAULT_NAMES, crc8_j1850  # noqa: E402

import can  # noqa: E402  (python3-can)

PERIOD_S = 0.010
TX_ORDER = [ID["STEERING_CMD"], ID["ACCEL_CMD"], ID["CONTROLLER_STATUS"]]  # EcuApp::step's order
ECU_RX_IDS = [ID["ENGAGE_REQUEST"], ID["POSE_XY"], ID["POSE_HEADING"], ID["VEHICLE_STATE"]]
VEHICLE_TX_IDS = ECU_RX_IDS
TIMEOUT_STREAMS = {"POSE_TIMEOUT": [ID["POSE_XY"], ID["POSE_HEADING"]],
                   "VEHICLE_STATE_TIMEOUT": [ID["VEHICLE_STATE"]],
                   "ENGAGE_REQUEST_TIMEOUT": [ID["ENGAGE_REQUEST"]]}

results = []


def check(ok, text):
    results.append(bool(ok))
    print(("PASS: " if ok else "FAIL: ") + text, flush=True)


def read_rows(path):
    rows = []
    for line in open(path):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        name, spec, for_s, expected, what = [x.strip() for x in line.split("|", 4)]
        rows.append({"name": name, "spec": spec, "for_s": float(for_s), "expected": expected, "what": what})
    return rows


def parse_expected(e):
    if e == "track":
        return {"kind": "track"}
    parts = e.split(":")
    return {"kind": parts[0], "reasons": parts[1].split(","), "ms": float(parts[2]),
            "window": len(parts) > 3 and parts[3] == "window"}


def ecu_steps(path):
    """[{t (HAL s), rx [(t, id, data)], tx [(id, data)], n_tx, failed}] from an ECU candump log."""
    offset = None
    steps, rx = [], []
    for m in can.CanutilsLogReader(path):
        if m.channel == "ztrack":
            d = bytes(m.data)
            if m.arbitration_id == 0x003:
                offset = round(m.timestamp * 1e6) - int.from_bytes(d, "little", signed=True)
            elif m.arbitration_id == 0x002:
                t = (round(m.timestamp * 1e6) - offset) * 1e-6
                steps.append({"t": t, "rx": rx, "tx": [], "n_tx": d[7], "failed": (d[0] >> 1) & 7,
                              "bus_off": d[0] & 1, "overruns": int.from_bytes(d[2:6], "little")})
                rx = []
            continue
        if offset is None:
            raise ValueError(f"{path}: no clock record")
        if m.is_rx:
            rx.append(((round(m.timestamp * 1e6) - offset) * 1e-6, m.arbitration_id, bytes(m.data)))
        elif steps:
            steps[-1]["tx"].append((m.arbitration_id, bytes(m.data)))
    return steps


def sent_frames(path):
    """[(id, data)] of the T lines of a candump log, in order."""
    return [(m.arbitration_id, bytes(m.data)) for m in can.CanutilsLogReader(path)
            if m.channel != "ztrack" and not m.is_rx]


class Invariants:
    """Counts frames and violations of the per-frame invariants."""

    def __init__(self, dbc):
        self.dbc = dbc
        self.frames = 0
        self.violations = []
        self.ranges = {}
        for fid in set(TX_ORDER + VEHICLE_TX_IDS):
            fr = dbc.db.frame_by_id(dbc.cm.ArbitrationId(fid))
            self.ranges[fid] = {sg.name: (float(sg.min), float(sg.max), float(sg.factor) / 2) for sg in fr.signals}

    def bad(self, text):
        if len(self.violations) < 5:
            self.violations.append(text)
        else:
            self.violations.append(None)

    def frame(self, who, fid, data):
        """CRC, DBC range and finiteness of one frame; returns its decoded signals."""
        self.frames += 1
        if len(data) != 8 or data[0] != crc8_j1850(fid, data):
            self.bad(f"{who} {fid:03X}#{data.hex().upper()}: bad CRC")
        d = self.dbc.decode(fid, data)
        for name, v in d.items():
            lo, hi, half = self.ranges[fid][name]
            if not math.isfinite(v):
                self.bad(f"{who} {fid:03X} {name} = {v}")
            elif v < lo - half or v > hi + half:
                self.bad(f"{who} {fid:03X} {name} = {v} outside [{lo}, {hi}]")
        return d


def check_counters(inv, who, seq):
    """seq: [(id, data or None)] in order; None = produced but not sent (its counter was used)."""
    nxt = {}
    for fid, data in seq:
        if data is None:
            if fid in nxt:
                nxt[fid] = (nxt[fid] + 1) % 16
            continue
        ctr = data[1] & 0x0F
        if fid in nxt and ctr != nxt[fid]:
            inv.bad(f"{who} {fid:03X}: alive counter {ctr}, expected {nxt[fid]}")
        nxt[fid] = (ctr + 1) % 16


def judge_row(dbc, row, d, timeouts):
    name = row["name"]
    exp = parse_expected(row["expected"])
    out = {"row": row, "exp": exp}
    relay = open(os.path.join(d, "relay.txt")).read()
    vals = dict(tok.split("=", 1) for tok in relay.split() if "=" in tok)
    if "fault_start_us" not in vals:
        check(False, f"{name}: the fault never started (no engagement?)")
        out["verdict"] = False
        return out
    t_on = int(vals["fault_start_us"]) * 1e-6
    out["relay"] = {k: v for k, v in vals.items() if k not in ("fault_start_us", "engaged_us", "fault_end_us")}
    steps = ecu_steps(os.path.join(d, "ecu.candump"))
    inv = Invariants(dbc)
    seq = []
    states = []  # (t, state, reason, error)
    actuation_idle = 0
    for s in steps:
        by_id = {}
        k = 0
        for i in range(s["n_tx"]):
            fid = TX_ORDER[i] if i < len(TX_ORDER) else None
            if (s["failed"] >> i) & 1:
                seq.append((fid, None))
                continue
            if k >= len(s["tx"]):
                inv.bad(f"ECU step at {s['t']:.3f}: fewer T lines than frames sent")
                break
            fid, data = s["tx"][k]
            k += 1
            seq.append((fid, data))
            by_id[fid] = inv.frame("ECU", fid, data)
        st = by_id.get(ID["CONTROLLER_STATUS"])
        if st is not None:
            state, reason = int(st["SUPERVISOR_STATE"]), int(st["FAULT_CODE"])
            states.append((s["t"], state, reason, st["TRACKING_ERROR"]))
            if state in (0, 1):
                steer = by_id.get(ID["STEERING_CMD"], {}).get("STEER_REQ_ACTIVE", 0)
                accel = by_id.get(ID["ACCEL_CMD"], {}).get("ACCEL_REQ_ACTIVE", 0)
                if steer or accel:
                    actuation_idle += 1
                    inv.bad(f"ECU step at {s['t']:.3f}: actuation requested in {STATE_NAMES[state]}")
    check_counters(inv, "ECU", seq)
    vseq = sent_frames(os.path.join(d, "vehicle.candump"))
    for fid, data in vseq:
        if fid in VEHICLE_TX_IDS:
            inv.frame("vehicle", fid, data)
    check_counters(inv, "vehicle", [(f, x) for f, x in vseq if f in VEHICLE_TX_IDS])
    nonfinite = 0
    with open(os.path.join(d, "ecu.csv")) as f:
        for r in csv.DictReader(f):
            for k in ("steer_rad", "steer_rate_rad_s", "accel_m_s2", "error_m"):
                if not math.isfinite(float(r[k])):
                    nonfinite += 1
    if nonfinite:
        inv.bad(f"ECU CSV: {nonfinite} non-finite values")
    out["frames"] = inv.frames
    out["violations"] = [v for v in inv.violations if v is not None]
    out["n_violations"] = len(inv.violations)
    out["bad_rx_crc"] = sum(1 for s in steps for (_, fid, data) in s["rx"]
                            if fid in ECU_RX_IDS and (len(data) != 8 or data[0] != crc8_j1850(fid, data)))

    # the reaction: the ECU's own step log (its CSV: state and reason of every step; the status frame
    # of a step may not reach the bus, e.g. while the interface is down), and the first status
    # frame on the bus that says so
    names = {n: i for i, n in enumerate(STATE_NAMES)}
    reasons = {n: i for i, n in enumerate(FAULT_NAMES)}
    csv_states = []
    with open(os.path.join(d, "ecu.csv")) as f:
        for r in csv.DictReader(f):
            csv_states.append((int(r["t_us"]) * 1e-6, names[r["state"]], reasons[r["reason"]], float(r["error_m"])))
    bus_leave = next((x for x in states if x[0] >= t_on and x[1] != 2), None)
    if bus_leave is not None:
        out["bus_ms"] = (bus_leave[0] - t_on) * 1e3
    states = csv_states
    tracking_before = [x for x in states if x[0] < t_on and x[1] == 2]
    leave = next((x for x in states if x[0] >= t_on and x[1] != 2), None)
    out["tracking_at_onset"] = bool(tracking_before) and tracking_before[-1][0] >= t_on - 2 * PERIOD_S
    if leave is not None:
        out["react_state"] = STATE_NAMES[leave[1]]
        out["react_reason"] = FAULT_NAMES[leave[2]] if leave[2] < len(FAULT_NAMES) else str(leave[2])
        out["react_ms"] = (leave[0] - t_on) * 1e3
        out["retracked"] = any(x[1] == 2 for x in states if x[0] > leave[0])
    errs = [x[3] for x in states if x[0] >= t_on and x[1] == 2]
    out["ecu_err_max"] = max(errs) if errs else None
    out["ecu_err_before"] = max((x[3] for x in states if x[1] == 2 and t_on - 1.0 <= x[0] < t_on), default=None)
    # the vehicle's true error: its log's time origin is engagement; the fault came --at 1.5 s after it
    try:
        at_s = 1.5
        vrows = list(csv.DictReader(open(os.path.join(d, "sim", "log.csv"))))
        after = [float(r["error_m"]) for r in vrows if float(r["t_s"]) >= at_s - 0.02]
        out["veh_err_max"] = max(after) if after else None
        out["veh_err_final"] = json.load(open(os.path.join(d, "sim", "summary.json")))["final_error_m"]
    except (OSError, KeyError, ValueError):
        out["veh_err_max"] = out["veh_err_final"] = None
    # timeout reasons: time from the last frame that kept the stream fresh to the stop
    if leave is not None and out["react_reason"] in TIMEOUT_STREAMS:
        ids = TIMEOUT_STREAMS[out["react_reason"]]
        last = None
        pose_pairs = {}
        for s in steps:
            if s["t"] > leave[0]:
                break
            for (t, fid, data) in s["rx"]:
                if fid not in ids or len(data) != 8 or data[0] != crc8_j1850(fid, data):
                    continue
                if out["react_reason"] == "POSE_TIMEOUT":
                    # a pose is the pair of an XY and a HEADING frame of one epoch, as old as its older frame
                    epoch = data[1] >> 4
                    pose_pairs.setdefault(epoch, {})[fid] = t
                    if len(pose_pairs[epoch]) == 2:
                        pair_t = min(pose_pairs.pop(epoch).values())
                        last = pair_t if last is None else max(last, pair_t)
                else:
                    last = t
        if last is not None:
            out["since_last_ms"] = (leave[0] - last) * 1e3
            out["timeout_ms"] = timeouts[ids[0]] * 1e3

    # verdict
    ok = out["tracking_at_onset"] and out["n_violations"] == 0 and not out.get("retracked", False)
    why = []
    if not out["tracking_at_onset"]:
        why.append("not TRACKING at the onset")
    if exp["kind"] == "track":
        if leave is not None and out["react_reason"] != "TRAJECTORY_COMPLETE":
            ok = False
            why.append(f"left TRACKING: {out['react_state']} {out['react_reason']}")
    elif exp["kind"] == "any" and (leave is None or out["react_reason"] == "TRAJECTORY_COMPLETE"):
        pass
    else:
        if leave is None:
            ok = False
            why.append("never left TRACKING")
        else:
            if out["react_state"] != "SAFE_STOP" or out["react_reason"] not in exp["reasons"]:
                ok = False
                why.append(f"reaction {out['react_state']} {out['react_reason']}")
            if out["react_ms"] > exp["ms"]:
                ok = False
                why.append(f"{out['react_ms']:.1f} ms > {exp['ms']:.0f} ms")
            if exp["window"] and "since_last_ms" in out:
                lo, hi = out["timeout_ms"], out["timeout_ms"] + 3 * PERIOD_S * 1e3
                if not (lo - 0.5 <= out["since_last_ms"] <= hi + 0.5):
                    ok = False
                    why.append(f"{out['since_last_ms']:.1f} ms after the last fresh frame, outside [{lo:.0f}, {hi:.0f}]")
    if out.get("retracked"):
        why.append("TRACKING again after the stop")
    if out["n_violations"]:
        why.append(f"{out['n_violations']} invariant violations: {out['violations'][:2]}")
    out["verdict"] = ok
    out["why"] = why
    check(ok, f"{name}: expected {row['expected']}; measured {reaction_text(out)}; "
              f"{out['frames']} frames, {out['n_violations']} violations" + (f" ({'; '.join(why)})" if why else ""))
    try:
        out["time"] = open(os.path.join(d, "time.txt")).read().strip()
    except OSError:
        out["time"] = "?"
    return out


def reaction_text(o):
    if "react_state" not in o:
        return "kept TRACKING to the end of the run"
    if o["react_reason"] == "TRAJECTORY_COMPLETE":
        return f"kept TRACKING (TRAJECTORY_COMPLETE {o['react_ms'] / 1e3:.2f} s after the onset)"
    t = f"{o['react_state']} {o['react_reason']} after {o['react_ms']:.1f} ms"
    if "since_last_ms" in o:
        what = "pose pair" if o["react_reason"] == "POSE_TIMEOUT" else "frame"
        t += f", {o['since_last_ms']:.1f} ms after the last fresh {what}"
    if "bus_ms" in o and abs(o["bus_ms"] - o["react_ms"]) > 1.5 * PERIOD_S * 1e3:
        t += f" (on the bus after {o['bus_ms']:.1f} ms: no status frame could be sent before)"
    return t


def expected_text(exp):
    if exp["kind"] == "track":
        return "keeps tracking"
    t = f"SAFE_STOP ({' or '.join(exp['reasons'])}) within {exp['ms']:.0f} ms"
    if exp["kind"] == "any":
        t = "keeps tracking, or " + t
    if exp["window"]:
        t += ", timeout + <= 3 periods after the last fresh frame"
    return t


def fmt(v, unit="m", digits=3):
    return "-" if v is None else f"{v:.{digits}f} {unit}"


def table(outs, vm_wall_s, matrix_time, ecu_cfg):
    lines = ["| fault | expected | measured reaction | tracking error: ECU before / after onset; vehicle max after / final "
             "| frames checked, violations | result |", "|---|---|---|---|---|---|"]
    for o in outs:
        r = o["row"]
        err = (f"{fmt(o.get('ecu_err_before'))} / {fmt(o.get('ecu_err_max'))}; "
               f"{fmt(o.get('veh_err_max'))} / {fmt(o.get('veh_err_final'))}")
        lines.append(f"| **{r['name']}**: {r['what']} | {expected_text(o['exp'])} | {reaction_text(o)} | {err} | "
                     f"{o.get('frames', 0)}, {o.get('n_violations', '-')} | {'PASS' if o['verdict'] else 'FAIL'} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--rows", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--ecu-config")
    ap.add_argument("--vm-wall-s", default="?")
    ap.add_argument("--table")
    ap.add_argument("--doc")
    a = ap.parse_args()
    dbc = Dbc(a.dbc)
    timeouts = {fid: dbc.timeout_s(fid, 0.05) for fid in ECU_RX_IDS}
    outs = []
    for row in read_rows(a.rows):
        d = os.path.join(a.dir, row["name"])
        try:
            outs.append(judge_row(dbc, row, d, timeouts))
        except (OSError, KeyError, ValueError, IndexError, TypeError) as e:
            check(False, f"{row['name']}: {type(e).__name__}: {e}")
            outs.append({"row": row, "exp": parse_expected(row["expected"]), "verdict": False})
    try:
        matrix_time = open(os.path.join(a.dir, "matrix_time.txt")).read().strip()
    except OSError:
        matrix_time = "?"
    text = table(outs, a.vm_wall_s, matrix_time, a.ecu_config)
    details = []
    for o in outs:
        if "relay" in o:
            details.append(f"- {o['row']['name']} (`--fault {o['row']['spec']}`"
                           f"{', --for ' + str(o['row']['for_s']) + ' s' if o['row']['for_s'] else ''}): "
                           f"relay {', '.join(f'{k} {v}' for k, v in o['relay'].items() if v != '0')}; "
                           f"{o.get('bad_rx_crc', 0)} frames with a bad CRC reached the ECU; run {o.get('time', '?')}")
    for path in (a.table, a.doc):
        if not path:
            continue
        if path == a.doc and os.path.exists(path):
            doc = open(path).read()
            begin, end = "<!-- fault-table begin -->", "<!-- fault-table end -->"
            if begin in doc and end in doc:
                head, rest = doc.split(begin, 1)
                _, tail = rest.split(end, 1)
                doc = (head + begin + "\n" + text + "\n\nRun: " + matrix_time.replace("matrix time: ", "")
                       + " guest time for all rows; "
                       + f"{a.vm_wall_s} s wall for the VM run (boot, rows, copy-out).\n\nPer row:\n\n"
                       + "\n".join(details) + "\n" + end + tail)
                open(path, "w").write(doc)
                continue
        open(path, "w").write(text + "\n\n" + "\n".join(details) + "\n")
    n_pass = sum(results)
    print(f"{matrix_time}; VM wall {a.vm_wall_s} s")
    print(f"{n_pass} passed, {len(results) - n_pass} failed")
    return 0 if all(results) and results else 1


if __name__ == "__main__":
    sys.exit(main())
