#!/usr/bin/env bash
# Instructions per planning iteration (callgrind; repeatable to the instruction, unlike wall clock):
#   bash scripts/callgrind_iteration.sh configs/walk.yaml [--set key=value ...]
# Runs `wbmppi bench --config CONFIG --threads 1 --iterations 15` under callgrind, counting only
# inside the planners' Iterate (5 warm-up + 15 measured iterations), and prints the total / 20.
# WBMPPI_BIN selects the binary (default build/wbmppi).
set -euo pipefail
config="$1"
shift
bin="${WBMPPI_BIN:-$(dirname "$0")/../build/wbmppi}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" \
  --toggle-collect='wbmppi::*::Iterate(*' \
  "$bin" bench --config "$config" --threads 1 --iterations 15 "$@" > "$out/log.txt" 2>&1 ||
  { cat "$out/log.txt"; exit 1; }
total=$(grep -m1 'Collected' "$out/log.txt" | awk '{print $4}' | tr -d ,)
awk -v t="$total" -v c="$config" 'BEGIN { printf "%s: %.2f M instructions per planning iteration\n", c, t / 20e6 }'
