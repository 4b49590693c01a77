#!/usr/bin/python3
"""Line and branch coverage of core/ + hal/ from gcov's JSON output (gcov -j), merged the way
scripts/coverage-gate's gcovr 5.2 merges its text output, for the record that text loses.

gcov 12's text output drops the branch records of some functions of templates instantiated
several times in one translation unit (TrackingController::step in tests/app/test_controllers.cpp:
no branch lines; gcov -j lists 344 outcomes there), and gcovr 5.2 reads only that text. This
script reads the JSON of every .gcda instead and applies the gate's rules:
  - a source line's branches are merged by branch index over every instantiation and every
    translation unit (an outcome counts as taken if any of them took it), as gcovr merges;
  - exception edges are left out (--exclude-throw-branches), and so are branches on lines that
    hold only braces or comments (--exclude-unreachable-branches, gcovr's own test);
  - a line counts as covered if any instantiation executed it.
scripts/coverage-gate gates its branch figure on this reading (docs/coverage.md has why: gcovr's
text reading drops the branch records of whole test units and counts one outcome of several
instantiations under several indices); gcovr still writes the HTML/text reports and the line figures.
--summary-json PATH writes {line_covered, line_total, branch_covered, branch_total, gcda, failed};
--gaps DIR writes one file per header with its untaken outcomes (line, merged counts, source).
Usage: scripts/lib/gcov_json_count.py BUILD_DIR [--per-file N] [--summary-json PATH] [--gaps DIR]
(GCOV: the gcov program); exit 2 if no .gcda could be read.
"""
import concurrent.futures
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PREFIXES = ("core/", "hal/")
_CPP_COMMENT = re.compile(r"//.*")
_C_COMMENT = re.compile(r"/\*.*?\*/")


def line_can_contain_branches(code):
    """gcovr 5.2's test (gcov_parser._line_can_contain_branches): not only braces/comments."""
    code = _C_COMMENT.sub("", _CPP_COMMENT.sub("", code)).strip().replace(" ", "")
    return code not in ("", "{", "}", "{}")


def gcov_json(gcda):
    """The parsed gcov -j output of one .gcda (None if gcov fails)."""
    r = subprocess.run([os.environ.get("GCOV", "gcov"), "-j", "-b", "-t", "-o", os.path.dirname(gcda), gcda],
                       cwd=os.path.dirname(gcda), capture_output=True, text=True, check=False)
    if r.returncode != 0 or not r.stdout.strip():
        return None
    return json.loads(r.stdout)


def option(name):
    """The value after `name` on the command line, or None."""
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else None


def write_gaps(directory, branches, sources):
    """One listing per file: every line with an outcome never taken, its merged counts and code."""
    os.makedirs(directory, exist_ok=True)
    per = {}
    for (path, line), m in branches.items():
        if any(c == 0 for c in m.values()):
            per.setdefault(path, []).append((line, [m[i] for i in sorted(m)]))
    for path, rows in per.items():
        missed = sum(1 for _, c in rows for v in c if v == 0)
        with open(os.path.join(directory, path.replace("/", "_") + ".txt"), "w", encoding="utf-8") as out:
            out.write(f"# {path}: {missed} branch outcomes never taken (gcov JSON, merged by branch index)\n")
            for line, counts in sorted(rows):
                out.write(f"{line:5d} counts={counts}\n      | {sources[path][line - 1].strip()}\n")


def main():
    build = os.path.abspath(sys.argv[1])
    per_file = int(option("--per-file") or 0)
    gcdas = [os.path.join(d, f) for d, _, fs in os.walk(build) for f in fs if f.endswith(".gcda")]
    lines = {}     # (file, line) -> executed count
    branches = {}  # (file, line) -> {index: count}
    sources = {}
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for doc in pool.map(gcov_json, gcdas):
            if doc is None:
                failed += 1
                continue
            for f in doc["files"]:
                path = os.path.relpath(os.path.realpath(f["file"]), ROOT) if os.path.isabs(f["file"]) else f["file"]
                if not path.startswith(PREFIXES):
                    continue
                if path not in sources:
                    with open(os.path.join(ROOT, path), encoding="utf-8") as src:
                        sources[path] = src.read().split("\n")
                for ln in f["lines"]:
                    key = (path, ln["line_number"])
                    lines[key] = lines.get(key, 0) + ln["count"]
                    code = sources[path][ln["line_number"] - 1] if ln["line_number"] <= len(sources[path]) else ""
                    if not ln["branches"] or not line_can_contain_branches(code):
                        continue
                    merged = branches.setdefault(key, {})
                    for i, b in enumerate(ln["branches"]):
                        if b.get("throw"):
                            continue
                        merged[i] = merged.get(i, 0) + b["count"]
    if not lines:
        print(f"gcov-json: no coverage of core/ + hal/ read from {len(gcdas)} .gcda ({failed} failed)", file=sys.stderr)
        return 2
    l_tot = len(lines)
    l_cov = sum(1 for c in lines.values() if c > 0)
    b_tot = sum(len(m) for m in branches.values())
    b_cov = sum(1 for m in branches.values() for c in m.values() if c > 0)
    print(f"gcov-json: {len(gcdas)} .gcda read ({failed} failed); core/ + hal/ lines "
          f"{100.0 * l_cov / l_tot:.1f} % ({l_cov}/{l_tot}), branches {100.0 * b_cov / b_tot:.1f} % ({b_cov}/{b_tot})")
    if per_file:
        miss = {}
        for (path, _), m in branches.items():
            t, c = miss.get(path, (0, 0))
            miss[path] = (t + len(m), c + sum(1 for v in m.values() if v > 0))
        for path, (t, c) in sorted(miss.items(), key=lambda kv: kv[1][1] - kv[1][0])[:per_file]:
            print(f"  {t - c:5d} missed of {t:5d}  {path}")
    if option("--summary-json"):
        with open(option("--summary-json"), "w", encoding="utf-8") as out:
            json.dump({"line_covered": l_cov, "line_total": l_tot, "branch_covered": b_cov, "branch_total": b_tot,
                       "gcda": len(gcdas), "failed": failed}, out, indent=1)
    if option("--gaps"):
        write_gaps(option("--gaps"), branches, sources)
    return 0


if __name__ == "__main__":
    sys.exit(main())
