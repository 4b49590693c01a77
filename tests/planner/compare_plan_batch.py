#!/usr/bin/python3
"""compare_plan_batch.py REFERENCE CANDIDATE: compares two `ztrack-plan batch` outputs
(JSON lines, one plan per query) field by field.

Reports, over all lines: whether every line has the same keys, status and family choice
(the same segment types in the same order), and the largest absolute difference of every
numeric field (length_m and each segment's x0, y0, psi0, length_m, kappa_start, sigma).
Exit 0 if the structure is identical and every position/length difference is <= --tol-m
(default 1e-12 m) and every angle/curvature difference <= --tol (default 1e-12).
"""
import argparse
import json
import sys


def walk(ref, new, path, diffs, problems, line_no):
    """Accumulates max |ref - new| per numeric field path; records structural mismatches."""
    if isinstance(ref, dict):
        if not isinstance(new, dict) or set(ref) != set(new):
            problems.append(f"line {line_no}: keys differ at {path or '/'}")
            return
        for k in ref:
            walk(ref[k], new[k], f"{path}.{k}" if path else k, diffs, problems, line_no)
    elif isinstance(ref, list):
        if not isinstance(new, list) or len(ref) != len(new):
            problems.append(f"line {line_no}: list length differs at {path}")
            return
        for item_ref, item_new in zip(ref, new):
            walk(item_ref, item_new, f"{path}[]", diffs, problems, line_no)
    elif isinstance(ref, bool) or isinstance(ref, str) or ref is None:
        if ref != new:
            problems.append(f"line {line_no}: {path}: {ref!r} != {new!r}")
    elif isinstance(ref, (int, float)):
        if not isinstance(new, (int, float)) or isinstance(new, bool):
            problems.append(f"line {line_no}: {path}: number vs {new!r}")
            return
        d = abs(float(ref) - float(new))
        worst = diffs.get(path)
        if worst is None or d > worst[0]:
            diffs[path] = (d, line_no)
    else:
        problems.append(f"line {line_no}: {path}: unexpected value {ref!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("reference")
    ap.add_argument("candidate")
    ap.add_argument("--tol-m", type=float, default=1e-12)
    ap.add_argument("--tol", type=float, default=1e-12)
    a = ap.parse_args()
    with open(a.reference) as f:
        ref_lines = f.read().splitlines()
    with open(a.candidate) as f:
        new_lines = f.read().splitlines()
    problems = []
    if len(ref_lines) != len(new_lines):
        problems.append(f"{len(ref_lines)} reference lines, {len(new_lines)} candidate lines")
    diffs = {}
    same_words = 0
    for i, (lr, ln) in enumerate(zip(ref_lines, new_lines), start=1):
        r, n = json.loads(lr), json.loads(ln)
        wr = [s["type"] for s in r.get("segments", [])]
        wn = [s["type"] for s in n.get("segments", [])]
        if wr == wn:
            same_words += 1
        else:
            problems.append(f"line {i}: segment types {wr} != {wn}")
        walk(r, n, "", diffs, problems, i)
    print(f"lines: {len(ref_lines)} reference, {len(new_lines)} candidate; "
          f"identical segment-type sequence on {same_words} lines")
    ok = not problems
    for path in sorted(diffs):
        d, line_no = diffs[path]
        angular = path.split(".")[-1] in ("psi0", "kappa_start", "sigma")
        tol = a.tol if angular else a.tol_m
        flag = "" if d <= tol else "  > tolerance"
        ok = ok and d <= tol
        print(f"  max |diff| {path:<22} {d:.3e}  (line {line_no}){flag}")
    for p in problems[:20]:
        print("  " + p)
    if len(problems) > 20:
        print(f"  ... {len(problems) - 20} more")
    print("SAME" if ok else "DIFFERENT")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
