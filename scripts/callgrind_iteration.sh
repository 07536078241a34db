#!/usr/bin/env bash
# Instructions per planning iteration (callgrind; repeatable to the instruction, unlike wall clock):
#   bash scripts/callgrind_iteration.sh configs/walk.yaml [--set key=value ...]
#   bash scripts/callgrind_iteration.sh configs/box_push_forward.yaml --states RUN_DIR --every 10
# Runs `wbmppi bench --config CONFIG --threads 1` under callgrind, counting only inside the
# planners' Iterate, and prints the total / the number of Iterate calls: from the keyframe 5
# warm-up + 15 measured iterations; with --states RUN_DIR (a run of this config) one iteration
# from each (every K-th) state of its log, with the whole task program.
# WBMPPI_BIN selects the binary (default build/wbmppi).
set -euo pipefail
config="$1"
shift
bin="${WBMPPI_BIN:-$(dirname "$0")/../build/wbmppi}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
warmup=5
for a in "$@"; do [[ "$a" == --states ]] && warmup=0; done
valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" \
  --toggle-collect='wbmppi::*::Iterate(*' \
  "$bin" bench --config "$config" --threads 1 --iterations 15 --json "$@" > "$out/log.txt" 2>&1 ||
  { cat "$out/log.txt"; exit 1; }
total=$(grep -m1 'Collected' "$out/log.txt" | awk '{print $4}' | tr -d ,)
measured=$(grep -o '"iterations":[0-9]*' "$out/log.txt" | head -1 | cut -d: -f2)
awk -v t="$total" -v n="$((measured + warmup))" -v c="$config" \
  'BEGIN { printf "%s: %.2f M instructions per planning iteration (%d iterations)\n", c, t / n / 1e6, n }'
