#!/usr/bin/python3
"""Host-side checks of the artefacts the VM suite leaves behind (run_vcan_tests.sh).

Reads the candump -L logs recorded inside the VM, decodes them with the project's DBC
through canmatrix (an implementation independent of the core's codec) and compares
them with what ztrack-ecu logged, with the simulator's summary.json, and with the
timing rules of the protocol. Prints PASS/FAIL lines and "N passed, M failed".
"""
import argparse
import csv
import json
import os
import sys
import warnings

ECU_PERIOD_S = 0.010
STATE_TIMEOUT_S = 0.050
POSE_TIMEOUT_S = 0.050
ID = {"ENGAGE_REQUEST": 0x100, "POSE_XY": 0x110, "POSE_HEADING": 0x111, "VEHICLE_STATE": 0x120,
      "STEERING_CMD": 0x180, "ACCEL_CMD": 0x181, "CONTROLLER_STATUS": 0x210}
STATE_NAMES = ["INIT", "READY", "TRACKING", "SAFE_STOP", "FAULT"]
FAULT_NAMES = ["NONE", "DISENGAGE_REQUEST", "POSE_TIMEOUT", "VEHICLE_STATE_TIMEOUT",
               "ENGAGE_REQUEST_TIMEOUT", "LOCALISATION_INVALID", "TRACKER_ERROR",
               "COMMAND_NOT_FINITE", "BUS_OFF", "SAFE_STOP_TIMEOUT", "INVALID_CONFIG",
               "TRAJECTORY_COMPLETE", "ENGAGE_REQUEST_INVALID", "LOCAL_STOP_REQUEST", "SHUTDOWN", "GOAL_REACHED",
               "STEP_DEADLINE_MISSED", "POSE_JUMP"]

results = []


def check(ok, text):
    results.append(bool(ok))
    print(("PASS: " if ok else "FAIL: ") + text, flush=True)


def crc8_j1850(frame_id, data):
    """CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over id lo, id hi, data[1..7]."""
    crc = 0xFF
    for b in [frame_id & 0xFF, (frame_id >> 8) & 0xFF] + list(data[1:8]):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def read_candump(path):
    """[(t_s, id, bytes)] from a candump -L log."""
    frames = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or not parts[0].startswith("("):
                continue
            t = float(parts[0].strip("()"))
            cid, _, hexdata = parts[2].partition("#")
            frames.append((t, int(cid, 16), bytes.fromhex(hexdata)))
    return frames


class Dbc:
    def __init__(self, path):
        warnings.filterwarnings("ignore")
        import canmatrix.formats  # noqa: E402  (python3-canmatrix, host only)
        import canmatrix as cm
        self.cm = cm
        self.db = canmatrix.formats.loadp_flat(path)

    def half_lsb(self, frame_id, signal):
        fr = self.db.frame_by_id(self.cm.ArbitrationId(frame_id))
        for sg in fr.signals:
            if sg.name == signal:
                return float(sg.factor) / 2.0
        raise KeyError(signal)

    def timeout_s(self, frame_id, default):
        fr = self.db.frame_by_id(self.cm.ArbitrationId(frame_id))
        try:
            v = fr.attribute("ZtRxTimeoutMs", self.db)
            return float(v) / 1000.0 if v is not None else default
        except Exception:  # noqa: BLE001 - older canmatrix: keep the protocol's default
            return default

    def decode(self, frame_id, data):
        fr = self.db.frame_by_id(self.cm.ArbitrationId(frame_id))
        return {k: float(v.phys_value) for k, v in fr.decode(bytearray(data)).items()}


def statuses(dbc, frames):
    out = []
    for t, cid, data in frames:
        if cid == ID["CONTROLLER_STATUS"]:
            d = dbc.decode(cid, data)
            out.append((t, int(d["SUPERVISOR_STATE"]), int(d["FAULT_CODE"]), d))
    return out


def check_e2e(frames, names, label):
    bad_crc = 0
    bad_ctr = 0
    n = 0
    for name in names:
        fid = ID[name]
        last = None
        for t, cid, data in frames:
            if cid != fid:
                continue
            n += 1
            if len(data) != 8 or data[0] != crc8_j1850(cid, data):
                bad_crc += 1
                continue
            ctr = data[1] & 0x0F
            if last is not None and ctr != (last + 1) % 16:
                bad_ctr += 1
            last = ctr
    check(n > 0 and bad_crc == 0 and bad_ctr == 0,
          f"{label}: {n} frames of {','.join(names)}: {bad_crc} CRC errors, {bad_ctr} counter jumps")


def check_run1(dbc, d):
    frames = read_candump(os.path.join(d, "run1.candump"))
    check(len(frames) > 1000, f"c: candump recorded {len(frames)} frames of the closed-loop run")
    check_e2e(frames, ["STEERING_CMD", "ACCEL_CMD", "CONTROLLER_STATUS"], "c: ECU frames E2E")
    check_e2e(frames, ["VEHICLE_STATE", "POSE_XY", "POSE_HEADING", "ENGAGE_REQUEST"], "c: vehicle frames E2E")

    # commanded values: candump + canmatrix vs the ECU's own log, frame by frame
    rows = list(csv.DictReader(open(os.path.join(d, "run1_ecu.csv"))))
    # tolerance: half the DBC resolution of each signal (the encoder rounds to nearest)
    for name, cols in (("STEERING_CMD", (("STEER_ANGLE_CMD", "steer_rad"),
                                         ("STEER_RATE_CMD", "steer_rate_rad_s"),
                                         ("STEER_REQ_ACTIVE", "steer_active"))),
                       ("ACCEL_CMD", (("ACCEL_REQ", "accel_m_s2"),
                                      ("ACCEL_REQ_ACTIVE", "accel_active"),
                                      ("STANDSTILL_REQ", "standstill")))):
        cols = [(sig, col, dbc.half_lsb(ID[name], sig) if dbc.half_lsb(ID[name], sig) < 0.5 else 0.0)
                for sig, col in cols]
        key = "steer_frame" if name == "STEERING_CMD" else "accel_frame"
        logged = [r for r in rows if r.get(key)]
        wire = [(t, data) for t, cid, data in frames if cid == ID[name]]
        # walk both in order; the log may hold frames sent before candump started
        by_hex = {}
        for i, r in enumerate(logged):
            by_hex.setdefault(r[key].upper(), []).append(i)
        matched = 0
        worst = {c[0]: 0.0 for c in cols}
        bad = 0
        j = 0
        for t, data in wire:
            cands = [i for i in by_hex.get(data.hex().upper(), []) if i >= j]
            if not cands:
                bad += 1
                continue
            j = cands[0]
            r = logged[j]
            dec = dbc.decode(ID[name], data)
            for sig, col, tol in cols:
                err = abs(dec[sig] - float(r[col]))
                worst[sig] = max(worst[sig], err)
                if err > tol * (1 + 1e-6) + 1e-12:
                    bad += 1
            matched += 1
        check(matched > 0 and bad == 0 and matched >= 0.99 * len(wire),
              f"c: {name}: {matched}/{len(wire)} recorded frames decode (canmatrix) to the ECU's "
              f"logged commands; max |decoded - logged|: " +
              ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
    st = statuses(dbc, frames)
    visited = []
    for _, s, _, _ in st:
        if not visited or visited[-1] != STATE_NAMES[s]:
            visited.append(STATE_NAMES[s])
    print(f"  run1 status sequence: {' -> '.join(visited)}")
    check("TRACKING" in visited, "c: CONTROLLER_STATUS shows TRACKING in the closed-loop run")

    summary_path = os.path.join(d, "run1", "summary.json")
    try:
        summary = json.load(open(summary_path))
    except (OSError, ValueError) as e:
        check(False, f"b: summary.json readable ({e})")
        return
    final = summary_value(summary, ("final_error_m",))
    last5 = summary_value(summary, ("max_error_last_5s_m",))
    settle = summary_value(summary, ("settle_time_s",))
    max_err = summary_value(summary, ("max_error_on_path_m",))
    rms = summary_value(summary, ("rms_error_m",))
    check(final is not None and final < 0.01,
          f"b: closed loop over vcan: final position error {fmt(final)} m (< 0.01 m); max over the last 5 s "
          f"{fmt(last5)} m, settled below 1 cm at {fmt(settle)} s, max on path {fmt(max_err)} m, rms {fmt(rms)} m")


def summary_value(summary, keys):
    stack = [summary]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            for k in keys:
                if k in node and isinstance(node[k], (int, float)):
                    return float(node[k])
            stack.extend(node.values())
    return None


def fmt(v):
    return "n/a" if v is None else f"{v:.4f}"


def first_safe_stop_after(st, t_ref):
    for t, s, code, _ in st:
        if t > t_ref and s == 3:
            return t, code
    return None, None


def check_run2(dbc, d):
    frames = read_candump(os.path.join(d, "run2.candump"))
    st = statuses(dbc, frames)
    vs = [(t, data) for t, cid, data in frames if cid == ID["VEHICLE_STATE"]]
    bad = [(t, data) for t, data in vs if data[0] != crc8_j1850(ID["VEHICLE_STATE"], data)]
    check(len(bad) == 1, f"c: candump saw {len(bad)} injected VEHICLE_STATE frame(s) with a bad CRC")
    if not bad:
        return
    t_bad = bad[0][0]
    good = [t for t, data in vs if data[0] == crc8_j1850(ID["VEHICLE_STATE"], data)]
    if not good:
        check(False, "c: no valid VEHICLE_STATE frames")
        return
    t_last = good[-1]
    # between the bad frame and the end of the stream the ECU kept tracking, input healthy
    between = [(t, s, dd) for t, s, _, dd in st if t_bad < t <= t_last]
    kept = between and all(s == 2 and int(dd["VEHICLE_STATE_OK"]) == 1 for _, s, dd in between)
    check(kept, f"c: bad-CRC frame ignored: {len(between)} status frames after it stay TRACKING "
                f"with VEHICLE_STATE_OK=1 until the stream stops ({t_last - t_bad:.3f} s later)")
    ecu_txt = open(os.path.join(d, "run2_ecu.txt")).read()
    rejected = [int(x) for x in __import__("re").findall(r"rejected (\d+)", ecu_txt)]
    check(rejected and rejected[-1] >= 1,
          f"c: ztrack-ecu counted the bad-CRC frame as rejected (rx rejected {rejected[-1] if rejected else 'n/a'})")
    t_ss, code = first_safe_stop_after(st, t_last)
    if t_ss is None:
        check(False, "c: no SAFE_STOP status after the VEHICLE_STATE stream stopped")
        return
    dt = t_ss - t_last
    limit = dbc.timeout_s(ID["VEHICLE_STATE"], STATE_TIMEOUT_S) + 3 * ECU_PERIOD_S
    check(dt <= limit and FAULT_NAMES[code] == "VEHICLE_STATE_TIMEOUT",
          f"c: SAFE_STOP ({FAULT_NAMES[code]}) on the bus {dt * 1000:.1f} ms after the last VEHICLE_STATE "
          f"(timeout 50 ms + 3 periods = {limit * 1000:.0f} ms)")


def check_run3(dbc, d):
    frames = read_candump(os.path.join(d, "run3.candump"))
    st = statuses(dbc, frames)
    sim_ids = {ID[n] for n in ("ENGAGE_REQUEST", "POSE_XY", "POSE_HEADING", "VEHICLE_STATE")}
    sim_t = [t for t, cid, _ in frames if cid in sim_ids]
    if not sim_t:
        check(False, "d: no simulator frames recorded")
        return
    t_kill = sim_t[-1]
    tracking_before = any(s == 2 for t, s, _, _ in st if t <= t_kill)
    check(tracking_before, "d: ECU was TRACKING when the simulator was killed")
    t_ss, code = first_safe_stop_after(st, t_kill)
    if t_ss is None:
        check(False, "d: no SAFE_STOP status after the simulator was killed")
        return
    dt = t_ss - t_kill
    limit = dbc.timeout_s(ID["POSE_XY"], POSE_TIMEOUT_S) + 3 * ECU_PERIOD_S
    check(dt <= limit and FAULT_NAMES[code] in ("POSE_TIMEOUT", "VEHICLE_STATE_TIMEOUT", "ENGAGE_REQUEST_TIMEOUT"),
          f"d: SAFE_STOP ({FAULT_NAMES[code]}) on the bus {dt * 1000:.1f} ms after the simulator's last frame "
          f"(limit {limit * 1000:.0f} ms)")
    after = [(t, s, code) for t, s, code, _ in st if t > t_ss]
    stayed = all(s in (3, 4) and c != 0 for _, s, c in after)
    check(stayed, f"d: ECU never re-engaged after the stop ({len(after)} later status frames all SAFE_STOP/FAULT with a reason)")
    acc = [dbc.decode(cid, data) for t, cid, data in frames if cid == ID["ACCEL_CMD"] and t > t_ss]
    braking = acc and all(a["ACCEL_REQ"] < 0 or int(a["STANDSTILL_REQ"]) == 1 or int(a["ACCEL_REQ_ACTIVE"]) == 0
                          for a in acc)
    check(braking, f"d: every ACCEL_CMD after the stop brakes or holds ({len(acc)} frames)")


def check_run4(dbc, d):
    frames = read_candump(os.path.join(d, "run4.candump"))
    st = statuses(dbc, frames)
    t_track = [t for t, s, _, _ in st if s == 2]
    if not t_track:
        check(False, "e: ECU never TRACKING in the SIGTERM run")
        return
    t_ss, code = first_safe_stop_after(st, t_track[0])
    check(t_ss is not None and FAULT_NAMES[code] == "SHUTDOWN",
          f"e: after SIGTERM the status frames show SAFE_STOP with reason "
          f"{FAULT_NAMES[code] if code is not None else 'none'} (SHUTDOWN expected)")
    if t_ss is None:
        return
    later = [(t, s) for t, s, _, _ in st if t > t_ss]
    t_init = next((t for t, s in later if s == 0), None)
    speeds = [(t, dbc.decode(cid, data)["VEHICLE_SPEED"]) for t, cid, data in frames
              if cid == ID["VEHICLE_STATE"] and t >= t_ss]
    v0 = speeds[0][1] if speeds else float("nan")
    # the vehicle's last report before the ECU declared standstill and went to INIT
    v_init = ([v for t, v in speeds if t_init is not None and t <= t_init] or [float("nan")])[-1]
    check(t_init is not None and v_init <= 0.05,
          f"e: SAFE_STOP -> INIT after {(t_init - t_ss) if t_init else float('nan'):.2f} s, "
          f"vehicle speed {v0:.2f} -> {v_init:.3f} m/s at INIT")
    # safe-stop deceleration, reached through the ECU's jerk limit: the request only ever
    # decreases, then holds the brake level
    # (an ECU step sends ACCEL_CMD just before its CONTROLLER_STATUS: the window is
    # shifted by 2 ms so that each frame is judged with the state of its own step)
    acc = [(t, dbc.decode(cid, data)) for t, cid, data in frames
           if cid == ID["ACCEL_CMD"] and t_ss - 0.002 <= t < (t_init or t_ss) - 0.002]
    req = [a["ACCEL_REQ"] for _, a in acc]
    monotone = all(b <= a + 1e-9 for a, b in zip(req, req[1:]))
    active = all(int(a["ACCEL_REQ_ACTIVE"]) == 1 for _, a in acc)
    t_brake = next((t for t, a in acc if a["ACCEL_REQ"] <= req[-1] + 1e-9), None) if req else None
    check(req and monotone and active and req[-1] < 0,
          f"e: {len(acc)} ACCEL_CMD frames of the safe stop: {req[0] if req else float('nan'):.2f} -> "
          f"{req[-1] if req else float('nan'):.2f} m/s^2, never increasing, brake level reached after "
          f"{(t_brake - t_ss) if t_brake else float('nan'):.2f} s (jerk-limited)")
    tracking_after = [t for t, s, _, _ in st if t > t_ss and s == 2]
    check(not tracking_after, "e: no TRACKING after the stop request")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--dir", required=True, help="directory copied out of the VM")
    a = ap.parse_args()
    dbc = Dbc(a.dbc)
    for fn in (check_run1, check_run2, check_run3, check_run4):
        try:
            fn(dbc, a.dir)
        except (OSError, KeyError, ValueError, IndexError) as e:
            check(False, f"{fn.__name__}: {type(e).__name__}: {e}")
    n_pass = sum(results)
    print(f"{n_pass} passed, {len(results) - n_pass} failed")
    return 0 if all(results) and results else 1


if __name__ == "__main__":
    sys.exit(main())
