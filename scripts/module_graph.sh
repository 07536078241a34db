#!/usr/bin/env bash
# The module graph from CMake: `cmake --graphviz` on build/, reduced to the wbmppi_* libraries and
# what they link directly. Prints one line per module ("module: deps"), checks that the graph has
# no cycle and that the planner links nothing but config, MuJoCo, threads and Eigen; then checks
# every #include "wbmppi/..." of the modules' sources and headers against that graph: a module may
# include its own headers and those of the modules it links, directly or through them. Exit 1 if
# anything fails.
#   bash scripts/module_graph.sh [BUILD_DIR]      (default build/, configured already)
#   WBMPPI_SOURCE_ROOT=DIR checks the sources under DIR instead (the test of the check uses it).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=$(cd "${1:-build}" && pwd)
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
(cd "$OUT" && cmake --graphviz="$OUT/graph.dot" "$BUILD" > /dev/null)
python3 - "$OUT/graph.dot" "${WBMPPI_SOURCE_ROOT:-.}" <<'PY'
import os, re, sys
text = open(sys.argv[1]).read()
root = sys.argv[2]
label = dict(re.findall(r'"(node\d+)" \[ label = "([^"]+)"', text))
edges = {}
for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text):
    edges.setdefault(label[a], set()).add(label[b])
mods = sorted(m for m in label.values() if m.startswith("wbmppi_") and m != "wbmppi_cli"
              and m != "wbmppi_lcmtypes")
ok = True
for m in mods:
    deps = sorted(edges.get(m, ()))
    print(f"{m}: {', '.join(d.replace('wbmppi_', '') for d in deps)}")
# Cycle check among modules (depth-first search).
state = {}
def visit(m, path):
    global ok
    if state.get(m) == 1:
        print("cycle: " + " -> ".join(path + [m])); ok = False; return
    if state.get(m) == 2: return
    state[m] = 1
    for d in edges.get(m, ()):
        if d in mods: visit(d, path + [m])
    state[m] = 2
for m in mods: visit(m, [])
allowed = {"wbmppi_config", "mujoco::mujoco", "Threads::Threads", "Eigen3::Eigen", "yaml-cpp"}
bad = sorted(edges.get("wbmppi_planner", set()) - allowed)
if bad:
    print("planner links more than config and MuJoCo: " + ", ".join(bad)); ok = False
if ok:
    print("no cycle; planner links only: " + ", ".join(sorted(edges.get("wbmppi_planner", ()))))

# Include edges. A source belongs to the module whose SOURCES name it (CMakeLists.txt); a header
# include/wbmppi/F/N.h to the module of src/F/N.cc, else (header only) to module F.
cmake = open(os.path.join(root, "CMakeLists.txt")).read()
owner = {}
for name, body in re.findall(r"wbmppi_module\((\w+)(.*?)\)", cmake, re.S):
    for src in re.findall(r"src/[\w/]+\.cc", body.split("DEPS")[0]):
        owner[src] = "wbmppi_" + name
def module_of(path):  # path relative to root
    if path.startswith("src/"):
        return owner.get(path)
    m = re.match(r"include/wbmppi/(\w+)/(\w+)\.h$", path)
    if not m: return None
    return owner.get(f"src/{m.group(1)}/{m.group(2)}.cc", "wbmppi_" + m.group(1))
closure = {}
def reach(m):
    if m not in closure:
        closure[m] = {m}
        for d in edges.get(m, ()):
            if d.startswith("wbmppi_"): closure[m] |= reach(d)
    return closure[m]
# Includes that break the rule, each named: RunConfig's header gathers every config section,
# including those of bridge and render, which sit above it (bridge's nodes and render's frames
# take the whole RunConfig), and the
# planner knows a task only through the abstract interface task/task.h, which the task module
# implements (by design, docs/ARCHITECTURE.md). Any other violation fails.
known = {
    ("wbmppi_run_config", "wbmppi/bridge/bridge_config.h"),
    ("wbmppi_run_config", "wbmppi/render/video_config.h"),
    ("wbmppi_planner", "wbmppi/task/task.h"),
}
violations, allowed_seen = [], set()
for top in ("src", "include"):
    for dirpath, _, files in os.walk(os.path.join(root, top)):
        for f in sorted(files):
            if not f.endswith((".h", ".cc")): continue
            rel = os.path.relpath(os.path.join(dirpath, f), root)
            m = module_of(rel)
            if m is None: continue
            for n, line in enumerate(open(os.path.join(root, rel)), 1):
                inc = re.match(r'\s*#\s*include\s+"(wbmppi/\w+/\w+\.h)"', line)
                if not inc: continue
                target = module_of("include/" + inc.group(1))
                if target is None or target in reach(m): continue
                if (m, inc.group(1)) in known:
                    allowed_seen.add((m, inc.group(1))); continue
                violations.append(f"{rel}:{n}: {m} includes {inc.group(1)} of {target}, "
                                  f"which {m} does not link")
for v in violations: print("include: " + v)
stale = known - allowed_seen
for m, t in sorted(stale): print(f"include: known exception {m} -> {t} no longer occurs: remove it")
if violations or stale: ok = False
else: print("includes: every #include \"wbmppi/...\" follows the graph (known exceptions: " +
            ", ".join(f"{a.replace('wbmppi_', '')} -> {b}" for a, b in sorted(known)) + ")")
print("OK" if ok else "FAILED")
sys.exit(0 if ok else 1)
PY
