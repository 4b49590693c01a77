#!/usr/bin/python3
"""Who includes whom, from the source tree (docs/architecture.md, "Dependencies").

Reads every #include of core/, hal/, platform/, sim/ and tests/ (not tests/arch/planted,
the deliberate violations of the include-rule test) and every target_link_libraries() of
the CMake files, maps files and targets to the units of the architecture (UNITS below),
and prints the edges between units.

  scripts/arch_graph.py            edges: "A -> B  [include|link|include+link]", and the
                                   external headers each unit includes (std, Eigen, OS, ...)
  scripts/arch_graph.py --mermaid  the diagram of docs/architecture.md (the include edges,
                                   transitively reduced: an edge implied by a longer path is
                                   left out; a link without an include would be dashed)
  scripts/arch_graph.py --check docs/architecture.md
                                   exit 1 if the doc's mermaid block differs from --mermaid
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (path prefix, unit), first match wins. Paths relative to the repository root.
UNITS = [
    ("core/include/ztrack/status.hpp", "core/math"),  # Status: with the seam, the root of the core
    ("core/include/ztrack/", None),                   # core/include/ztrack/<dir>/ -> core/<dir>
    ("core/instances/", "core/instances"),
    ("hal/", "hal"),
    ("platform/linux/cli/", "linux/cli"),
    ("platform/linux/config/", "linux/config"),
    ("platform/linux/ecu_program/", "linux/ecu_program"),
    ("platform/linux/ecu_main.cpp", "ztrack-ecu"),
    ("platform/linux/replay_main.cpp", "ztrack-replay"),
    ("platform/linux/route_tool/", "linux/route_tool"),
    ("platform/linux/route_main.cpp", "ztrack-route"),
    ("platform/linux/", "linux/platform"),
    ("platform/cortex-m/m3/", "fw/m3 images"),
    ("platform/cortex-m/src/paper_main.cpp", "ztrack-fw-paper"),
    ("platform/cortex-m/include/ztrack_fw/paper_", "fw/paper loop"),  # loop + generated scenario
    ("platform/cortex-m/src/ecu_main.cpp", "ztrack-fw-ecu"),
    ("platform/cortex-m/include/ztrack_fw/ecu_", "ztrack-fw-ecu"),
    ("platform/cortex-m/src/profile_main.cpp", "ztrack-fw-profile"),
    ("platform/cortex-m/src/actuator_bench_main.cpp", "ztrack-fw-actuator-bench"),
    ("platform/cortex-m/src/selftest_main.cpp", "fw/self-tests"),
    ("platform/cortex-m/src/heap_probe.cpp", "fw/self-tests"),
    ("platform/cortex-m/", "fw/runtime"),
    ("sim/plan/", "ztrack-plan"),
    ("sim/vehicle_can_node.", "ztrack_sim_can"),
    ("sim/src/main.cpp", "ztrack-sim"),
    ("sim/src/cmd_ecu_config.cpp", "ztrack-sim"),
    ("sim/src/cmd_identify.cpp", "ztrack-sim"),
    ("sim/vehicle_can.cpp", "ztrack-sim"),
    ("sim/sitl.cpp", "ztrack-sim"),
    ("sim/", "ztrack_sim"),
    ("tests/arch/planted/", ""),  # deliberate violations: not part of the tree
    ("tests/", "tests"),
]

# CMake target -> unit (targets not listed are test programs and checks: "tests").
TARGETS = {
    "ztrack_core": "core", "ztrack_app_instances": "core/instances", "ztrack_hal": "hal",
    "ztrack_platform_linux": "linux/platform", "ztrack_cli": "linux/cli",
    "ztrack_ecu_config": "linux/config", "ztrack_ecu_program": "linux/ecu_program",
    "ztrack-ecu": "ztrack-ecu", "ztrack-replay": "ztrack-replay",
    "ztrack_route_tool": "linux/route_tool", "ztrack-route": "ztrack-route", "ztrack_sim": "ztrack_sim", "ztrack_sim_can": "ztrack_sim_can",
    "ztrack-sim": "ztrack-sim", "ztrack-plan": "ztrack-plan",
    "ztrack-fw-paper": "ztrack-fw-paper", "ztrack-fw-ecu": "ztrack-fw-ecu",
    "ztrack-fw-ecu-stale": "ztrack-fw-ecu", "ztrack-fw-profile": "ztrack-fw-profile",
    "ztrack_fw_runtime": "fw/runtime",
}
EXTERNAL_TARGETS = {"Eigen3::Eigen": "Eigen", "CLI11::CLI11": "CLI11",
                    "nlohmann_json::nlohmann_json": "nlohmann_json", "CppUTest::CppUTest": "CppUTest"}

# Include directories, searched in this order after the including file's own directory.
INCLUDE_DIRS = ["core/include", "core/instances/include", "hal/include", "platform/linux/include",
                "platform/linux/cli/include", "platform/linux/config/include",
                "platform/linux/ecu_program/include", "platform/linux/route_tool/include", "platform/cortex-m/include",
                "platform/cortex-m/m3/include", "sim/include", "sim", "sim/plan", "tests/support"]

STD = set("""algorithm any array atomic bitset cassert cctype cerrno cfloat charconv chrono cinttypes
climits clocale cmath complex condition_variable csignal cstdarg cstddef cstdint cstdio cstdlib
cstring ctime cwchar deque exception filesystem fstream functional initializer_list iomanip ios
iosfwd iostream istream iterator limits list locale map memory mutex new numeric optional ostream
queue random ratio regex set sstream stack stdexcept streambuf string string_view system_error
thread tuple type_traits typeinfo unordered_map unordered_set utility valarray variant vector""".split())

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
SOURCE_EXT = (".hpp", ".h", ".cpp", ".c")


def unit_of(rel):
    """The unit of a repository-relative path, or None if it is outside the units."""
    for prefix, unit in UNITS:
        if rel.startswith(prefix):
            if unit is None:  # core/include/ztrack/<dir>/...
                parts = rel[len(prefix):].split("/")
                return "core/" + parts[0] if len(parts) > 1 else "core/math"
            return unit or None
    return None


def external_of(name):
    """The family of a <...> header that is no file of the tree."""
    if name.startswith("Eigen/"):
        return "Eigen"
    if name.startswith("CLI/"):
        return "CLI11"
    if name.startswith("nlohmann/"):
        return "nlohmann_json"
    if name.startswith(("CppUTest", "benchmark/")):
        return "test frameworks"
    if name in STD:
        return "std"
    return "OS"  # POSIX, Linux, libc-only headers (<sys/...>, <linux/can.h>, <unistd.h>, <time.h> ...)


def resolve(src_rel, name):
    """The repository-relative path an include names, or None if no file of the tree."""
    for d in [os.path.dirname(src_rel)] + INCLUDE_DIRS:
        cand = os.path.normpath(os.path.join(d, name))
        if os.path.isfile(os.path.join(ROOT, cand)):
            return cand
    return None


def source_files():
    for top in ("core", "hal", "platform", "sim", "tests"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for f in sorted(files):
                if f.endswith(SOURCE_EXT):
                    rel = os.path.relpath(os.path.join(dirpath, f), ROOT)
                    if unit_of(rel):
                        yield rel


def include_edges():
    """{(from unit, to unit)}, {unit: set of external header families}."""
    edges, ext = set(), {}
    for rel in source_files():
        u = unit_of(rel)
        with open(os.path.join(ROOT, rel), encoding="utf-8") as fh:
            text = fh.read()
        for kind, name in INCLUDE_RE.findall(text):
            target = resolve(rel, name)
            if target is None:
                if kind == "<":
                    ext.setdefault(u, set()).add(external_of(name))
                continue
            v = unit_of(target)
            if v and v != u:
                edges.add((u, v))
    return edges, ext


def link_edges():
    """{(from unit, to unit)} of target_link_libraries and ztrack_add_firmware(... LIBS ...)."""
    edges = set()
    for dirpath, _, files in os.walk(ROOT):
        rel_dir = os.path.relpath(dirpath, ROOT)
        if rel_dir.startswith(("build", ".git", "tests/arch/planted")):
            continue
        for f in files:
            if f != "CMakeLists.txt":
                continue
            with open(os.path.join(dirpath, f), encoding="utf-8") as fh:
                text = re.sub(r"#[^\n]*", "", fh.read())
            calls = [(m.group(1), m.group(2)) for m in
                     re.finditer(r"target_link_libraries\(\s*(\S+)\s+([^)]*)\)", text)]
            for m in re.finditer(r"ztrack_add_firmware\(\s*(\S+)\s[^)]*?LIBS\s+([^)]*?)(?:DEFINITIONS|\))", text):
                calls.append((m.group(1), m.group(2)))
            for m in re.finditer(r"foreach\(img\s+([^)]*)\)\s*ztrack_add_firmware\(\$\{img\}[^)]*?LIBS\s+([^)]*?)"
                                 r"(?:DEFINITIONS|\))", text):
                calls.extend((img, m.group(2)) for img in m.group(1).split())
            for tgt, libs in calls:
                u = TARGETS.get(tgt, "tests" if rel_dir.startswith("tests") else None)
                if u is None:
                    continue
                for lib in libs.split():
                    if lib in ("PUBLIC", "PRIVATE", "INTERFACE"):
                        continue
                    v = TARGETS.get(lib)
                    if v == "core":  # the header-only core: its directories are the units
                        v = "core/*"
                    if v and v != u:
                        edges.add((u, v))
    return edges


def reduce(edges):
    """The transitive reduction of an acyclic edge set."""
    succ = {}
    for a, b in edges:
        succ.setdefault(a, set()).add(b)

    def reachable(a, skip):
        seen, todo = set(), [n for n in succ.get(a, ()) if (a, n) != skip]
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo.extend(succ.get(n, ()))
        return seen

    return {(a, b) for a, b in edges if b not in reachable(a, (a, b))}


def node_id(u):
    """A mermaid id for unit u (ztrack-sim and ztrack_sim stay apart)."""
    return "u_" + u.replace("-", "D").replace("/", "__").replace(" ", "_")


GROUPS = [("core", "core/ (std + Eigen only)"), ("hal", "hal/"), ("linux", "platform/linux/"),
          ("fw", "platform/cortex-m/"), ("sim", "sim/")]


def group_of(u):
    if u.startswith("core/"):
        return "core"
    if u == "hal":
        return "hal"
    if u.startswith("linux/") or u in ("ztrack-ecu", "ztrack-replay"):
        return "linux"
    if u.startswith(("fw/", "ztrack-fw")):
        return "fw"
    if u.startswith(("ztrack_sim", "ztrack-sim", "ztrack-plan")):
        return "sim"
    return None


def expand_links(lnk, inc):
    """Link edges with a link to the header-only ztrack_core ("core/*") standing for the core
    directories the unit includes."""
    out = set()
    for a, b in lnk:
        if b == "core/*":
            out |= {(x, c) for (x, c) in inc if x == a and c.startswith("core/")}
        else:
            out.add((a, b))
    return out


def mermaid(inc, lnk):
    """The mermaid diagram: include edges of the units (tests left out), transitively reduced;
    a link edge without an include edge (none today) is drawn dashed."""
    edges = reduce({(a, b) for a, b in inc if "tests" not in (a, b)})
    link_only = sorted((a, b) for a, b in lnk - inc if "tests" not in (a, b))
    nodes = sorted({n for e in list(edges) + link_only for n in e})
    out = ["```mermaid", "%% generated by scripts/arch_graph.py --mermaid; an arrow A --> B: A includes B",
           "flowchart BT"]
    for g, title in GROUPS:
        members = [n for n in nodes if group_of(n) == g]
        if members:
            out.append(f'  subgraph g_{g}["{title}"]')
            out += [f'    {node_id(n)}["{n}"]' for n in members]
            out.append("  end")
    out += [f"  {node_id(a)} --> {node_id(b)}" for a, b in sorted(edges)]
    out += [f"  {node_id(a)} -. links .-> {node_id(b)}" for a, b in link_only]
    out.append("```")
    return "\n".join(out)


def main(argv):
    inc, ext = include_edges()
    lnk = expand_links(link_edges(), inc)
    if len(argv) > 1 and argv[1] == "--mermaid":
        print(mermaid(inc, lnk))
        return 0
    if len(argv) > 2 and argv[1] == "--check":
        with open(argv[2], encoding="utf-8") as fh:
            doc = fh.read()
        m = re.search(r"```mermaid\n%% generated by scripts/arch_graph.py.*?```", doc, re.S)
        want = mermaid(inc, lnk)
        if not m or m.group(0) != want:
            sys.stderr.write(f"{argv[2]}: the dependency diagram differs from the tree; replace it with the "
                             "output of scripts/arch_graph.py --mermaid:\n" + want + "\n")
            return 1
        print(f"{argv[2]}: dependency diagram matches the tree")
        return 0
    for a, b in sorted(inc | lnk):
        kind = "+".join(k for k, s in (("include", inc), ("link", lnk)) if (a, b) in s)
        print(f"{a} -> {b}  [{kind}]")
    print()
    for u in sorted(ext):
        print(f"{u} includes external: {', '.join(sorted(ext[u]))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
