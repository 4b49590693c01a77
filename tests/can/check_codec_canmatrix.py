#!/usr/bin/env python3
"""Cross-checks the core's codec (through ztrack-codec) against canmatrix on the DBC.

Usage: check_codec_canmatrix.py DBC CODEC_EXE [--float] [--iterations N] [--seed S]

1. codec -> canmatrix: random physical values (inside, at and beyond the DBC limits,
   and NaN) are encoded by the codec; canmatrix decodes the bytes. Expected: the value
   saturated to [min, max] and quantised to the nearest count (error <= factor/2, plus
   the Scalar's rounding for --float), NaN -> the signal's GenSigStartValue; byte 0 is
   the CRC-8/SAE-J1850 over id low, id high, data 1..7; the counter is the one asked.
2. canmatrix -> codec: random raw values (including raw min/max) are scaled and packed
   by canmatrix, CRC added here; the codec must report crc_ok=1 and decode the same
   physical value (to 1e-9 relative for double, one float ulp-ish for float).
Exit status 0 when every comparison holds; prints the figures measured.
"""
import argparse
import contextlib
import decimal
import io
import math
import random
import subprocess
import sys

with contextlib.redirect_stdout(io.StringIO()):
    import canmatrix.formats

D = decimal.Decimal


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def frame_crc(fid, data):
    return crc8_j1850(bytes([fid & 0xFF, (fid >> 8) & 0xFF]) + bytes(data[1:8]))


def raw_bounds(s):
    f, o = D(str(s.factor)), D(str(s.offset))
    lo = ((D(str(s.min)) - o) / f).to_integral_value(rounding=decimal.ROUND_CEILING)
    hi = ((D(str(s.max)) - o) / f).to_integral_value(rounding=decimal.ROUND_FLOOR)
    return int(lo), int(hi)


class Codec:
    def __init__(self, exe, use_float):
        args = [exe] + (["--float"] if use_float else [])
        self.p = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)

    def ask(self, line):
        self.p.stdin.write(line + "\n")
        self.p.stdin.flush()
        ans = self.p.stdout.readline().strip()
        if ans.startswith("error"):
            raise SystemExit("codec: %s (for %r)" % (ans, line))
        return ans

    def close(self):
        self.p.stdin.close()
        self.p.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dbc")
    ap.add_argument("codec")
    ap.add_argument("--float", action="store_true")
    ap.add_argument("--iterations", type=int, default=300)
    ap.add_argument("--seed", type=int, default=20261212)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    with contextlib.redirect_stdout(io.StringIO()):
        db = canmatrix.formats.loadp_flat(a.dbc)
    codec = Codec(a.codec, a.float)
    failures = []
    worst_lsb = 0.0
    n_cmp = 0
    rel_tol = 2e-7 if a.float else 1e-12

    for fr in sorted(db.frames, key=lambda x: x.arbitration_id.id):
        fid = fr.arbitration_id.id
        sigs = [s for s in fr.signals if s.name not in ("CRC8", "ALIVE_COUNTER")]
        for it in range(a.iterations):
            # ---- codec -> canmatrix
            values = {}
            for s in sigs:
                lo, hi = float(s.min), float(s.max)
                span = hi - lo
                pick = it % 6
                if pick == 0:
                    v = lo if rng.random() < 0.5 else hi
                elif pick == 1:
                    v = rng.uniform(lo - 0.2 * span - 1, lo) if rng.random() < 0.5 else rng.uniform(hi, hi + 0.2 * span + 1)
                elif pick == 2 and rng.random() < 0.3:
                    v = float("nan")
                else:
                    v = rng.uniform(lo, hi)
                values[s.name] = v
            counter = rng.randrange(16)
            line = "enc %s %d %s" % (fr.name, counter, " ".join("%s=%r" % (k, v) for k, v in values.items()))
            ans = codec.ask(line).split()
            assert ans[0] == "frame" and int(ans[1], 16) == fid, ans
            data = bytes.fromhex(ans[2])
            statuses = dict(t.split("=") for t in ans[3:])
            if data[0] != frame_crc(fid, data):
                failures.append("%s: CRC %02X != %02X" % (fr.name, data[0], frame_crc(fid, data)))
            if data[1] & 0x0F != counter:
                failures.append("%s: counter %d != %d" % (fr.name, data[1] & 0x0F, counter))
            dec = fr.decode(data)
            for s in sigs:
                v = values[s.name]
                got = float(dec[s.name].phys_value)
                lsb = float(s.factor)
                if math.isnan(v):
                    start = s.attributes.get("GenSigStartValue")
                    want = float(D(str(start)) * D(str(s.factor)) + D(str(s.offset))) if start is not None else 0.0
                    ok = got == want and statuses[s.name] == "not_finite"
                    err_lsb = 0.0
                else:
                    want = min(max(v, float(s.min)), float(s.max))
                    err_lsb = abs(got - want) / lsb
                    tol = 0.5 + 1e-6 + (abs(want) * rel_tol / lsb)
                    ok = err_lsb <= tol
                    saturated = v < float(s.min) - lsb / 2 or v > float(s.max) + lsb / 2
                    near_limit = min(abs(abs(v - float(s.min)) - lsb / 2), abs(abs(v - float(s.max)) - lsb / 2), abs(v - float(s.min)), abs(v - float(s.max))) <= 1e-6 * max(1.0, abs(v))
                    expect = "out_of_range" if saturated else "ok"
                    ok = ok and (statuses[s.name] == expect or (near_limit and statuses[s.name] in ("ok", "out_of_range")))
                    worst_lsb = max(worst_lsb, err_lsb)
                n_cmp += 1
                if not ok:
                    failures.append("%s.%s: sent %r got %r (want %r, %.3f LSB, status %s)" % (
                        fr.name, s.name, v, got, want, err_lsb, statuses[s.name]))
            # ---- canmatrix -> codec
            raws = {}
            for s in sigs:
                lo, hi = raw_bounds(s)
                r = (lo if it % 2 == 0 else hi) if it % 7 == 0 else rng.randint(lo, hi)
                phys = D(r) * D(str(s.factor)) + D(str(s.offset))
                raws[s.name] = s.phys2raw(phys)
                if raws[s.name] != r:
                    failures.append("%s.%s: canmatrix phys2raw(%s) = %s, not %d" % (fr.name, s.name, phys, raws[s.name], r))
            ctr = rng.randrange(16)
            raws["ALIVE_COUNTER"] = ctr
            raws["CRC8"] = 0
            data = bytearray(fr.encode(raws))
            data[0] = frame_crc(fid, data)
            ans = codec.ask("dec %03X %s" % (fid, data.hex().upper())).split()
            kv = dict(t.split("=", 1) for t in ans)
            if kv["crc_ok"] != "1" or int(kv["counter"]) != ctr:
                failures.append("%s: codec crc_ok=%s counter=%s (want 1, %d)" % (fr.name, kv["crc_ok"], kv["counter"], ctr))
            for s in sigs:
                val, st = kv[s.name].rsplit(":", 1)
                want = float(D(raws[s.name]) * D(str(s.factor)) + D(str(s.offset)))
                got = float(val)
                n_cmp += 1
                if st != "ok" or abs(got - want) > max(1.0, abs(want)) * rel_tol + 1e-12:
                    failures.append("%s.%s: raw %d decoded %r (%s), want %r" % (fr.name, s.name, raws[s.name], got, st, want))
        # A corrupted byte must fail the CRC as seen by the codec.
        bad = bytearray(data)
        bad[3] ^= 0x10
        ans = codec.ask("dec %03X %s" % (fid, bad.hex().upper())).split()
        if ans[0] != "crc_ok=0":
            failures.append("%s: flipped bit not detected by CRC" % fr.name)
    codec.close()
    print("scalar=%s frames=%d comparisons=%d worst quantisation error=%.4f LSB failures=%d" % (
        "float" if a.float else "double", len(db.frames), n_cmp, worst_lsb, len(failures)))
    for f in failures[:30]:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
