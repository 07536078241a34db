#!/usr/bin/env bash
# The module graph from CMake: `cmake --graphviz` on build/, reduced to the wbmppi_* libraries and
# what they link directly. Prints one line per module ("module: deps"), checks that the graph has
# no cycle and that the planner links nothing but config, MuJoCo, threads and Eigen; exit 1 if not.
#   bash scripts/module_graph.sh [BUILD_DIR]      (default build/, configured already)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
(cd "$OUT" && cmake --graphviz="$OUT/graph.dot" "$OLDPWD/$BUILD" > /dev/null)
python3 - "$OUT/graph.dot" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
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
print("no cycle; planner links only: " + ", ".join(sorted(edges.get("wbmppi_planner", ()))) if ok else "FAILED")
sys.exit(0 if ok else 1)
PY
