#!/usr/bin/python3
"""route_check.py - judges the route tests of the VM (route_vm.sh) on the host and writes the
table (docs/routes-vm.md). Every check prints PASS/FAIL; the last line is "N passed, M failed".
The table's pass/fail columns depend only on the results, never on timing figures.
"""
import argparse
import collections
import os
import re
import sys

EXIT = {"ACCEPTED": 0, "BAD_CRC": 11, "BAD_LENGTH": 12, "TOO_MANY_WAYPOINTS": 13, "OUT_OF_RANGE": 14,
        "INFEASIBLE": 15, "BUSY": 16, "AUTH_FAILED": 17, "REPLAYED": 18, "BAD_VERSION": 19,
        "TRANSPORT_ERROR": 20, "SECURITY_UNAVAILABLE": 21}
LOCAL = {2: "usage", 3: "secrets", 4: "sender transfer failed (no FC within N_Bs)", 5: "no answer"}


class Judge:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        print(("PASS: " if ok else "FAIL: ") + what)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok


def tool_result(path):
    """(result name, exit status, fields) of one ztrack-route output file ending in rc=N."""
    if not os.path.exists(path):
        return None, None, {}
    text = open(path).read()
    rc = re.search(r"^rc=(\d+)", text, re.M)
    m = re.search(r"result=(\S+)(.*)", text)
    fields = dict(re.findall(r"(\w+)=(\"[^\"]*\"|\S+)", m.group(0))) if m else {}
    return (m.group(1) if m else None), (int(rc.group(1)) if rc else None), fields


def read_rows(rt):
    rows = []
    for line in open(os.path.join(rt, "bad_routes.txt")):
        if line.startswith("#") or not line.strip():
            continue
        name, kind, inp, rid, exp_peer, exp_ecu, what = line.rstrip("\n").split("|")
        rows.append(dict(name=name, kind=kind, input=inp, id=int(rid), peer=exp_peer, ecu=exp_ecu, what=what))
    return rows


def loss_counts(path):
    tries = []
    for line in open(path) if os.path.exists(path) else []:
        m = re.match(r"try=(\d+) rc=(\d+) (.*)", line)
        if not m:
            continue
        res = re.search(r"result=(\S+)", m.group(3))
        tries.append(dict(i=int(m.group(1)), rc=int(m.group(2)), result=res.group(1) if res else "?",
                          text=m.group(3)))
    return tries


def describe_rc(t):
    if t["result"] != "NONE":
        return t["result"]
    return "no answer: " + LOCAL.get(t["rc"], "exit %d" % t["rc"])


def peer_phase(j, d, rt, n_loss, lines):
    p = os.path.join(d, "peer")
    res, rc, _ = tool_result(os.path.join(p, "a_isotpsend.txt"))
    j.check(res == "ACCEPTED" and rc == 0, "peer (a): isotpsend with make-route-payload's bytes ACCEPTED "
            "(ztrack-route --listen: %s, exit %s)" % (res, rc))
    res, rc, f = tool_result(os.path.join(p, "b_second.txt"))
    j.check(res == "ACCEPTED" and rc == 0 and f.get("active_route_id") == "2",
            "peer (b): ztrack-route route 2 ACCEPTED, active route 2 (%s, exit %s)" % (res, rc))
    lines.append("| input | what | expected | answer | exit | pass |")
    lines.append("|---|---|---|---|---:|---|")
    for r in read_rows(rt):
        res, rc, f = tool_result(os.path.join(p, "bad_%s.txt" % r["name"]))
        ok = res == r["peer"] and rc == EXIT[r["peer"]]
        j.check(ok, "peer (c) %s: %s -> %s (exit %s), expected %s" % (r["name"], r["what"], res, rc, r["peer"]))
        lines.append("| %s | %s | %s | %s | %s | %s |" % (r["name"], r["what"], r["peer"], res, rc,
                                                            "yes" if ok else "NO"))
    tries = loss_counts(os.path.join(p, "loss.txt"))
    j.check(len(tries) == n_loss, "peer (d): %d of %d loss tries ran" % (len(tries), n_loss))
    accepted_tool = {1000 + t["i"] for t in tries if t["result"] == "ACCEPTED"}
    peer_acc = set()
    for line in open(os.path.join(p, "loss_peer.txt")) if os.path.exists(os.path.join(p, "loss_peer.txt")) else []:
        m = re.match(r"peer: result=ACCEPTED route_id=(\d+)", line)
        if m:
            peer_acc.add(int(m.group(1)))
    whole = all(t["rc"] == EXIT.get(t["result"], t["rc"]) for t in tries)
    counts = collections.Counter(describe_rc(t) for t in tries)
    j.check(accepted_tool == peer_acc and whole and len(tries) == n_loss,
            "peer (d): 2 %% loss, %d tries: every ACCEPTED answer is a route the receiver verified whole and "
            "vice versa (%d = %d); counts %s" % (len(tries), len(accepted_tool), len(peer_acc), dict(counts)))
    relay = open(os.path.join(p, "loss_relay.txt")).read() if os.path.exists(os.path.join(p, "loss_relay.txt")) else ""
    m = re.search(r"dropped=(\d+).*selected=(\d+)", relay)
    dropped, selected = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
    return counts, dropped, selected


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--rt", required=True)
    ap.add_argument("--loss-tries", type=int, default=200)
    ap.add_argument("--vm-wall-s", default="?")
    ap.add_argument("--table", required=True)
    ap.add_argument("--doc")
    a = ap.parse_args()
    j = Judge()
    lines = []
    counts, dropped, selected = peer_phase(j, a.dir, a.rt, a.loss_tries, lines)
    md = ["# Routes over CAN in the VM (generated by tests/vcan/run_route_tests.sh)", "",
          "## ztrack-route against the kernel ISO-TP receiver (ztrack-route-peer)", ""] + lines + [
          "", "2 %% loss on the upload path (ztrack-fault-relay loss=0.02 on 0x6A0/0x6A8, seed 7): "
          "%d of %d ISO-TP frames dropped; results by code: %s." % (
              dropped, selected, ", ".join("%s %d" % kv for kv in sorted(counts.items()))),
          "", "VM wall time %s s." % a.vm_wall_s, ""]
    open(a.table, "w").write("\n".join(md))
    if a.doc:
        open(a.doc, "w").write("\n".join(md))
    print("%d passed, %d failed" % (j.passed, j.failed))
    return 0 if j.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
