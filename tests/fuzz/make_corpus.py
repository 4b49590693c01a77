#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz (corpus/<fuzzer>/): run from anywhere,
`tests/fuzz/make_corpus.py`; the output is deterministic and committed."""
import json
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(HERE, "corpus")


def put(name, key, data):
    d = os.path.join(OUT, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, key), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# ---- fuzz_ecu_step: header (h0, t0 u32), then steps (fuzz_ecu_step.cpp) --------------------
def ecu_header(h0=0, t0=0):
    return bytes([h0]) + struct.pack("<I", t0)


def synth(engage, speed_mode=0, skip_engage=False, invalid=False, pert=0, dxyz=(0, 0, 0), dt_code=0, raw=()):
    """One step with the synthesised vehicle/localisation frames (s0 bit 7) and raw frames."""
    s0 = 0x80 | (dt_code & 7) | ((len(raw) & 7) << 3)
    e0 = (engage & 3) | (4 if skip_engage else 0) | (8 if invalid else 0) | ((pert & 15) << 4)
    e1 = speed_mode & 3
    b = bytes([s0, e0, e1]) + struct.pack("<bbb", *dxyz)
    for r in raw:
        b += r
    return b


def actions(a, dt_code=0):
    return bytes([0x40 | (dt_code & 7), a])


def ecu_sequences():
    seqs = {}
    # engage and track for 3 s, then disengage and stop
    s = ecu_header()
    s += b"".join(synth(0) for _ in range(10))
    s += b"".join(synth(1) for _ in range(300))
    s += b"".join(synth(2, speed_mode=1) for _ in range(20))
    seqs["engage_track_disengage"] = s
    # engage, then the pose stream stops (raw VEHICLE_STATE only): POSE_TIMEOUT -> FAULT
    s = ecu_header(h0=4, t0=123456)
    s += b"".join(synth(0) for _ in range(10)) + b"".join(synth(1) for _ in range(50))
    vs = bytes([0x08 | 3]) + bytes(7)  # sealed VEHICLE_STATE, zero payload
    s += b"".join(bytes([(1 << 3)]) + vs for _ in range(300))
    seqs["engage_pose_lost"] = s
    # engage with perturbed pose, local stop, clear, re-engage; bus-off; reset
    s = ecu_header(h0=1)
    s += b"".join(synth(0, pert=3, dxyz=(20, -20, 5)) for _ in range(10))
    s += b"".join(synth(1, pert=3, dxyz=(-50, 30, -9)) for _ in range(100))
    s += actions(0x02) + b"".join(synth(1, speed_mode=1) for _ in range(20))
    s += actions(0x10) + b"".join(synth(0) for _ in range(10)) + b"".join(synth(1) for _ in range(50))
    s += actions(0x01) + b"".join(synth(1, speed_mode=1) for _ in range(300))
    s += actions(0x21) + b"".join(synth(0) for _ in range(10))
    seqs["local_stop_bus_off_reset"] = s
    # raw frames of every id, stamped, bad lengths, jittered times
    s = ecu_header(h0=2, t0=1000)
    for k in range(200):
        f0 = k % 8 | (0x08 if k % 3 else 0) | (0x20 if k % 17 == 0 else 0) | (0x40 if k % 5 == 0 else 0)
        body = bytes([f0])
        if f0 & 7 == 7:
            body += struct.pack("<H", (k * 37) & 0x7FF)
        if f0 & 0x20:
            body += bytes([k % 16])
        body += bytes((k * 11 + i) & 0xFF for i in range(7))
        if f0 & 0x40:
            body += bytes([k % 90])
        if not (f0 & 0x08 and f0 & 7 < 4):
            body += bytes([k & 0xFF])
        s += bytes([(k % 8) | (1 << 3)]) + body
    seqs["raw_frames"] = s
    # trajectory completes (2 s duration) then standstill
    s = ecu_header(h0=8)
    s += b"".join(synth(0) for _ in range(10)) + b"".join(synth(1) for _ in range(220))
    s += b"".join(synth(1, speed_mode=1) for _ in range(10))
    seqs["trajectory_complete"] = s
    return seqs


# ---- fuzz_scenario / fuzz_ecu_config: the committed files and a few edits ------------------
def config_seeds():
    for fn in sorted(os.listdir(os.path.join(ROOT, "scenarios"))):
        if fn.endswith(".json"):
            with open(os.path.join(ROOT, "scenarios", fn)) as f:
                put("fuzz_scenario", fn, f.read())
    with open(os.path.join(ROOT, "scenarios", "paper.json")) as f:
        sc = json.load(f)
    sc["noise"] = {"pos_m": 0.01, "psi_rad": 0.001, "v_m_s": 0.01, "steer_rad": 0.001, "seed": 7}
    sc["sim"] = {"substeps": 20}
    sc["controller"]["scalar"] = "float"
    put("fuzz_scenario", "paper_noise_float.json", json.dumps(sc))
    sc["trajectory"]["waypoints"] = [[0, 0, 0]]
    put("fuzz_scenario", "bad_waypoints.json", json.dumps(sc))
    put("fuzz_scenario", "not_json.json", "{\"name\": ")
    for fn in sorted(os.listdir(os.path.join(ROOT, "config", "ecu"))):
        if fn.endswith(".json"):
            with open(os.path.join(ROOT, "config", "ecu", fn)) as f:
                put("fuzz_ecu_config", fn, f.read())
    with open(os.path.join(ROOT, "config", "ecu", "paper.json")) as f:
        ec = json.load(f)
    ec["controller"]["type"] = "plain_eps"
    ec["controller"]["discretisation"] = "zoh"
    ec["rates"] = {"control_hz": 250, "status_every_n_steps": 5}
    put("fuzz_ecu_config", "plain_eps_250hz.json", json.dumps(ec))
    ec["timeouts"] = {"safe_stop_margin_s": 0.5, "shutdown_s": 1}
    ec["vehicle"]["brake_accel_m_s2"] = 4.0
    put("fuzz_ecu_config", "timeouts_brake.json", json.dumps(ec))
    ec["route"]["source"] = "can"
    put("fuzz_ecu_config", "bad_source.json", json.dumps(ec))
    put("fuzz_ecu_config", "array.json", "[1, 2]")


# ---- fuzz_plan_line: ztrack-plan batch lines ------------------------------------------------
def plan_line_seeds():
    lines = ["0 0 0 10 5 1.5 0.2 0.05", "0 0 0 0 0 0 0.2 0.05", "-3.5 2 3.14159 40 -20 -1 1 1",
             "0 0 0 1e3 1e3 0 0.01 0.0001", "0 0 0 10 5", "a b c d e f g h", "0 0 0 10 5 1.5 0 0.05",
             "0 0 0 10 5 1.5 0.2 -1", "0 0 0 1e20 0 0 0.2 0.05", "0 0 0 10 5 nan 0.2 0.05",
             "0 0 0 0.001 0 3.14159 5 10"]
    for i, l in enumerate(lines):
        put("fuzz_plan_line", "line%02d" % i, l)


# ---- fuzz_planner: 8 doubles (x0 y0 th0 x1 y1 th1 kappa sigma) + a selector byte ------------
def planner_seeds():
    qs = [(0, 0, 0, 10, 5, 1.5, 0.2, 0.05), (0, 0, 0, 0, 0, 0, 0.2, 0.05), (0, 0, 0, -10, 0, 3.14159, 0.2, 0.05),
          (5, 5, 1, 5.1, 5, 1, 1, 1), (0, 0, 0, 30, 5, 3.92699, 0.2, 0.05), (0, 0, 0, 100, 100, -2, 0.05, 0.001),
          (0, 0, 0, 1, 0, 0, 10, 100), (0, 0, 0, 0, 1, 3.14159, 0.5, 0.2)]
    for i, q in enumerate(qs):
        for sel in (2, 3):  # raw doubles
            put("fuzz_planner", "q%02d_%s" % (i, "rs" if sel & 1 else "dubins"), bytes([sel]) + struct.pack("<8d", *q))
    for i in range(8):  # scaled integers: span, x0 y0 th0 x1 y1 th1, kappa, sigma
        vals = [(i * 9001 + k * 7919) % 65536 for k in range(9)]
        put("fuzz_planner", "s%02d_%s" % (i, "rs" if i & 1 else "dubins"), bytes([i & 1]) + struct.pack("<9H", *vals))


def route_seeds():
    """fuzz_route_rx: byte 0 the receiver's block size; then events (op byte: bits 0-1 kind,
    genuine route 0 with bit 2 unsealed, bit 3 counter reused, bit 4 with transfer faults)."""
    def route(n, arbitrary=False):
        b = bytes([0x80 if arbitrary else 0]) + struct.pack("<HBIIH", 42, 0, 200000, 50000, 5000)
        b += struct.pack("<5H", 0, 0, 0, 0, 0) + bytes([n if arbitrary else n - 2])
        for i in range(n):
            b += struct.pack("<iihHB", i * 10000, (i % 2) * 5000, 0, 0, 0)
        return b
    seeds = {
        "clean_paper_route": bytes([0, 0x00]) + route(3),
        "clean_16_waypoints_bs4": bytes([4, 0x00]) + route(16),
        "two_routes_second_replayed": bytes([0, 0x08]) + route(3) + bytes([0x00]) + route(3),
        "faulty_drop_cf": bytes([0, 0x10]) + route(3) + bytes([0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0]),
        "unsealed_route": bytes([0, 0x04]) + route(5),
        "seventeen_waypoints": bytes([0, 0x00]) + route(17, True),
        "direct_message_crc_fixed": bytes([0, 0x07]) + struct.pack("<H", 76) + bytes([1, 0, 42, 0, 2, 0]) + bytes(70),
        "raw_frames_and_timeout": bytes([0, 0x01, 0x02, 8, 0x10, 0x20, 1, 2, 3, 4, 5, 6, 0, 0, 0x02])
        + struct.pack("<I", 1500000),
    }
    for k, v in seeds.items():
        put("fuzz_route_rx", k, v)


def main():
    # Regression inputs (regress_*: inputs that once violated a property) are kept; the rest is rewritten.
    if os.path.isdir(OUT):
        for d in os.listdir(OUT):
            for f in os.listdir(os.path.join(OUT, d)):
                if not f.startswith("regress_"):
                    os.remove(os.path.join(OUT, d, f))
    for k, v in ecu_sequences().items():
        put("fuzz_ecu_step", k, v)
    config_seeds()
    plan_line_seeds()
    planner_seeds()
    route_seeds()


if __name__ == "__main__":
    main()
