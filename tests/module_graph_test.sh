#!/usr/bin/env bash
# scripts/module_graph.sh on the tree as it is (must pass), then on a copy of its sources with one
# deliberately bad include (the planner including the plant's header): must fail, naming the file,
# the line and both modules.
#   bash tests/module_graph_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
cd "$src"
bash scripts/module_graph.sh "$build" > /dev/null || { bash scripts/module_graph.sh "$build"; exit 1; }
copy=$(mktemp -d)
trap 'rm -rf "$copy"' EXIT
cp -r CMakeLists.txt include src "$copy"/
sed -i 's|#include "wbmppi/planner/plan.h"|#include "wbmppi/planner/plan.h"\n#include "wbmppi/plant/simulated_plant.h"|' \
  "$copy/src/planner/plan.cc"
grep -q 'wbmppi/plant/simulated_plant.h' "$copy/src/planner/plan.cc"
if out=$(WBMPPI_SOURCE_ROOT="$copy" bash scripts/module_graph.sh "$build"); then
  echo "FAIL: the bad include was accepted"; echo "$out"; exit 1
fi
echo "$out" | grep -q 'src/planner/plan.cc:[0-9]*: wbmppi_planner includes wbmppi/plant/simulated_plant.h of wbmppi_plant' ||
  { echo "FAIL: the rejection does not name the file and modules"; echo "$out"; exit 1; }
echo "$out" | grep 'include:'
echo "module graph check: the tree passes; the bad include is rejected"
