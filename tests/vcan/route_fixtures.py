#!/usr/bin/python3
"""route_fixtures.py - the inputs of the route tests in the VM (run_route_tests.sh): route
files for ztrack-route, payloads made by scripts/make-route-payload (the documented layout,
independent of the project's code) for isotpsend / ztrack-route --payload, raw ISO-TP frame
lists for cansend (sequence error, sender stopping mid-message), bad_routes.txt (one row per
bad route: name|kind|input|route id|expected answer|what it is), the scenarios of the simulated
vehicle and the ECU's configuration (routes over CAN, no start-up route).

Freshness plan (the ECU's last accepted value only grows, across its restart): route A 1
(isotpsend, phase goal), then the planner's counter file provisioned at 1: route B 2, route C 3
(ztrack-route); the bad payloads 100 + k (fresh, so each reaches the check it is made to fail,
and rejected, so the ECU's value stays); the replay re-sends A's bytes (1); the infeasible route
and the loss test take 4, 5, ... from the counter file.
"""
import argparse
import json
import os
import subprocess

KEY = "route.key"


def route(route_id, wps, kappa=0.2, sigma=0.05, speed=5.0, profile=None):
    d = {"route_id": route_id,
         "limits": {"kappa_max_per_m": kappa, "sigma_max_per_m2": sigma, "speed_m_s": speed},
         "waypoints": wps, "key_file": KEY}
    if profile is not None:
        d["limits"]["profile"] = profile
    return d


# Route A (isotpsend, phase goal): 28.6 m from the vehicle's start, driven to its goal.
ROUTE_A = route(1, [[0, 0, 0], [15, 3, 0.4], [28, 5, 0]])
# Route B (ztrack-route, phase drive): the x axis; C joins it mid-drive with a 10 m lane change
# onto y = 10 (a CC-Dubins leg from the join point to (60, 10)); the loss test re-sends C's
# line under new ids (each one joined on the line, so the vehicle drives on straight).
ROUTE_B = route(2, [[0, 0, 0], [2000, 0, 0]])
ROUTE_C = route(3, [[60, 10, 0], [2000, 10, 0]])
# well formed and in range, but not joinable: cruise speed 8 m/s while tracking at 5 m/s (the
# join keeps the speed continuous, ecu/route_plan.hpp)
ROUTE_INFEASIBLE = route(40, [[60, 10, 0], [2000, 10, 0]], speed=8.0)


def scenario(base, wps, duration_s, name):
    d = json.load(open(base))
    d["name"] = name
    d["duration_s"] = duration_s
    d["trajectory"]["waypoints"] = wps
    d["trajectory"]["speed_m_s"] = 5.0
    d["initial_state"] = {"x_m": 0.0, "y_m": 0.0, "psi_rad": 0.0, "v_m_s": 5.0}
    return d


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--make-route-payload", required=True)
    ap.add_argument("--scenario", required=True, help="scenarios/paper.json (vehicle, controller, noise)")
    ap.add_argument("--sim", required=True, help="ztrack-sim (ecu-config)")
    a = ap.parse_args()
    o = a.out

    def dump(name, doc):
        with open(os.path.join(o, name), "w") as f:
            json.dump(doc, f, indent=1)

    def payload(name, doc_name, fv, *extra, route_id=None):
        cmd = [a.make_route_payload, os.path.join(o, doc_name), "--freshness", str(fv),
               "--out", os.path.join(o, name)] + list(extra)
        if route_id is not None:
            cmd += ["--route-id", str(route_id)]
        subprocess.run(cmd, check=True)
        return open(os.path.join(o, name)).read().split()

    dump("a_isotpsend.json", ROUTE_A)
    dump("b_second.json", ROUTE_B)
    dump("c_join.json", ROUTE_C)
    dump("loss.json", dict(ROUTE_C, route_id=1000))
    dump("scenario_goal.json", scenario(a.scenario, ROUTE_A["waypoints"], 20.0, "route-goal"))
    dump("scenario_drive.json", scenario(a.scenario, ROUTE_B["waypoints"], 300.0, "route-drive"))
    # the ECU of both runs: the scenario's vehicle and controller, no start-up route, routes
    # over CAN with the key and the freshness file the VM script provisions
    subprocess.run([a.sim, "ecu-config", os.path.join(o, "scenario_goal.json"), "--can", "vcan0",
                    "--out", os.path.join(o, "ecu.json")], check=True, stdout=subprocess.DEVNULL)
    ecu = json.load(open(os.path.join(o, "ecu.json")))
    ecu["name"] = "route-vm"
    ecu["route"] = {"waypoints": [], "tracking_s": 3600.0}
    ecu["routes"] = {"enabled": True, "key_file": "/tmp/ecu.key", "counter_file": "/tmp/ecu.counter"}
    dump("ecu.json", ecu)
    dump("infeasible.json", ROUTE_INFEASIBLE)
    wps17 = [[10.0 * i, 0, 0] for i in range(17)]
    dump("wp17.json", route(20, wps17))
    payload("a_isotpsend.hex", "a_isotpsend.json", 1)

    rows = []  # name, kind, input, id, expected answer, what

    def bad(name, fv, extra, rid, expected, what, doc="b_second.json"):
        payload(name + ".hex", doc, fv, *extra, route_id=rid)
        rows.append((name, "payload", name + ".hex", rid, expected, what))

    bad("bad_crc", 101, ["--corrupt-crc"], 21, "BAD_CRC", "CRC-32 bit 0 flipped")
    bad("bad_mac", 102, ["--corrupt-tag"], 22, "AUTH_FAILED", "CMAC tag bit flipped (CRC valid)")
    rows.append(("replayed", "payload", "a_isotpsend.hex", 1, "REPLAYED",
                 "route A's recorded bytes again (freshness 1)"))
    bad("truncated", 103, ["--truncate", "10"], 23, "BAD_LENGTH", "last 10 bytes missing")
    bad("too_many", 104, [], 20, "TOO_MANY_WAYPOINTS", "17 waypoints (CRC, tag valid)",
        doc="wp17.json")
    bad("speed_all_ones", 105, ["--set", "speed=0xffff"], 24, "OUT_OF_RANGE",
        "cruise speed 0xFFFF (not available)")
    bad("x_not_available", 106, ["--set", "x1=0x80000000"], 25, "OUT_OF_RANGE",
        "x of waypoint 1 = 0x80000000 (the NaN stand-in)")
    bad("kappa_all_ones", 107, ["--set", "kappa_max=0xffffffff"], 26, "OUT_OF_RANGE",
        "kappa_max 0xFFFFFFFF")
    bad("heading_beyond_pi", 108, ["--set", "heading0=0x7fff"], 27, "OUT_OF_RANGE",
        "heading 3.2767 rad > pi")
    bad("bad_version", 109, ["--set", "version=2"], 28, "BAD_VERSION", "format version 2")
    rows.append(("infeasible", "route", "infeasible.json", 40, "INFEASIBLE",
                 "cruise speed 8 m/s while tracking at 5 m/s (a join keeps the speed)"))

    # raw ISO-TP frames (classic CAN, padded with 0xCC) of a fresh valid route (id 30)
    msg = payload("frames_src.hex", "b_second.json", 110, route_id=30)
    b = [int(x, 16) for x in msg]
    n = len(b)

    def fr(data):
        data = data + [0xCC] * (8 - len(data))
        return "6A0#" + "".join("%02X" % x for x in data)

    ff = fr([0x10 | (n >> 8), n & 0xFF] + b[0:6])
    cf = [fr([0x20 | ((k + 1) & 0x0F)] + b[6 + 7 * k:13 + 7 * k]) for k in range((n - 6 + 6) // 7)]
    with open(os.path.join(o, "seq_error.frames"), "w") as f:  # CF 1, then CF 3: sequence error
        f.write("\n".join([ff, cf[0], cf[2]]) + "\n")
    rows.append(("isotp_sequence_error", "frames", "seq_error.frames", 30, "TRANSPORT_ERROR",
                 "FF, CF 1, CF 3 (CF 2 missing)"))
    with open(os.path.join(o, "sender_stops.frames"), "w") as f:  # FF + 2 CFs, then silence: N_Cr
        f.write("\n".join([ff, cf[0], cf[1]]) + "\n")
    rows.append(("sender_stops", "frames", "sender_stops.frames", 30, "TRANSPORT_ERROR",
                 "FF + 2 of %d CFs, then silence (N_Cr)" % len(cf)))
    # sequence error second (after BAD_CRC), sender stopping last (after INFEASIBLE): each answer
    # then differs from the status repeated before it, so ztrack-route --listen takes it at once
    order = ["bad_crc", "isotp_sequence_error", "bad_mac", "replayed", "truncated", "too_many", "speed_all_ones",
             "x_not_available", "kappa_all_ones", "heading_beyond_pi", "bad_version", "infeasible", "sender_stops"]
    rows.sort(key=lambda r: order.index(r[0]))
    with open(os.path.join(o, "bad_routes.txt"), "w") as f:
        f.write("# name|kind|input|route id|expected answer|what\n")
        for r in rows:
            f.write("|".join(str(x) for x in r) + "\n")


if __name__ == "__main__":
    main()
