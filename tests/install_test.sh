#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds examples/cpp against the installed CMake
# package (find_package(wbmppi)), runs it, checks the pkg-config file, and runs the installed
# `wbmppi run configs/walk.yaml` from a folder outside the source tree; then builds the Debian
# package (cpack), unpacks it (dpkg -x) and runs the packaged command the same way.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d /tmp/wbmppi_install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
test -x "$tmp/prefix/bin/wbmppi"
test -f "$tmp/prefix/lib/cmake/wbmppi/wbmppiConfig.cmake"
test -f "$tmp/prefix/share/wbmppi/configs/walk.yaml"
test -f "$tmp/prefix/include/wbmppi/planner/planner.h"

cmake -S "$src/examples/cpp" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$tmp/example.log"
# Only the installed tree may be used: the example's cache must not point into the build tree.
if grep -q "$build" "$tmp/example/CMakeCache.txt"; then echo "example sees the build tree"; exit 1; fi
cmake --build "$tmp/example" -j2 > "$tmp/example-build.log"
"$tmp/example/plan_once" "$tmp/prefix/share/wbmppi/configs/walk.yaml" planner.threads=1 | tee "$tmp/plan.txt"
grep -q "rollouts 30" "$tmp/plan.txt"

PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig" pkg-config --cflags --libs wbmppi | grep -q -- "-lwbmppi_planner"

# The installed Python module, with the installed config.
PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import sys, wbmppi
p = wbmppi.Planner(wbmppi.load_config(sys.argv[1], ['planner.threads=1']))
q, v, t = p.initial_state()
assert p.iterate(q, v, t).knots.shape == (4, 12)
print('installed python module: ok')" "$tmp/prefix/share/wbmppi/configs/walk.yaml"

mkdir -p "$tmp/elsewhere"
cd "$tmp/elsewhere"
"$tmp/prefix/bin/wbmppi" run configs/walk.yaml --set run.duration_s=0.5 --threads 1 --quiet --out out
test -f out/summary.json && test -f out/log.csv && test -f out/config.yaml
grep -q '"iterations": 50' out/summary.json

(cd "$build" && cpack -G DEB -B "$tmp/deb" > "$tmp/cpack.log")
deb=$(ls "$tmp"/deb/wbmppi_*_amd64.deb)
dpkg-deb -f "$deb" Depends | grep -q libmujoco2.2.2
dpkg -x "$deb" "$tmp/root"
mkdir -p "$tmp/elsewhere2"
cd "$tmp/elsewhere2"
"$tmp/root/usr/bin/wbmppi" run configs/walk.yaml --set run.duration_s=0.5 --threads 1 --quiet --out out
grep -q '"iterations": 50' out/summary.json
echo "install test: ok"
