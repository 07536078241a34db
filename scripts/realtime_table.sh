#!/usr/bin/env bash
# The real-time table of docs/PERFORMANCE.md: `wbmppi run C --realtime --seed S` for each config
# and seed, then one row per config with the medians over its seeds.
#
#   bash scripts/realtime_table.sh [--seeds N] [--sync] [--set key=value ...] CONFIG...
#
# Runs go to $WBMPPI_RT_DIR (default /tmp/wbmppi-realtime)/<config>/seed<S>/. Configs are run
# seed by seed in turn (config A seed 1, config B seed 1, ...), so a change of the machine's speed
# spreads over all of them. Columns: successes, median time to goal [s], achieved planning rate [Hz]
# (median, range), overruns (% of iterations, median), stale plans (% of control steps with no new
# plan since the step before, median), latency p50 / p99 [ms] (medians), planning mean [ms],
# samples not run for planner.time_budget (% of all, median).
# --sync: after all real-time runs, `wbmppi eval C --trials N --seed0 1` of each config in lock
# step on the same seeds (into <config>/sync/), and two more columns: its successes, and the
# two-sided p-value of Fisher's exact test that both modes succeed equally often (small p: real
# time differs; at 5 seeds even 2/5 against 5/5 gives p = 0.17).
# Pause other jobs first: the numbers are the machine's.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${WBMPPI_BIN:-build/wbmppi}
OUT=${WBMPPI_RT_DIR:-/tmp/wbmppi-realtime}
SEEDS=5
SYNC=0
SETS=()
CONFIGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) SEEDS=$2; shift 2 ;;
    --sync) SYNC=1; shift ;;
    --set) SETS+=(--set "$2"); shift 2 ;;
    *) CONFIGS+=("$1"); shift ;;
  esac
done
[ ${#CONFIGS[@]} -gt 0 ] || { echo "usage: $0 [--seeds N] [--sync] [--set k=v ...] CONFIG..." >&2; exit 2; }
for s in $(seq 1 "$SEEDS"); do
  for c in "${CONFIGS[@]}"; do
    name=$(basename "$c" .yaml)
    dir="$OUT/$name/seed$s"
    rm -rf "$dir"
    "$BIN" run "$c" --realtime --seed "$s" --quiet --out "$dir" ${SETS[@]+"${SETS[@]}"} > /dev/null 2>&1 ||
      echo "note: $name seed $s exited $?" >&2
  done
done
if [ "$SYNC" = 1 ]; then
  for c in "${CONFIGS[@]}"; do
    dir="$OUT/$(basename "$c" .yaml)/sync"
    rm -rf "$dir"
    "$BIN" eval "$c" --trials "$SEEDS" --seed0 1 --jobs 2 --out "$dir" --set planner.threads=1 \
      ${SETS[@]+"${SETS[@]}"} > /dev/null 2>&1 || echo "note: $c in lock step exited $?" >&2
  done
fi
python3 - "$OUT" "$SEEDS" "$SYNC" "${CONFIGS[@]}" <<'PY'
import json, math, os, statistics, sys
out, seeds, sync, configs = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4:]


def fisher_two_sided(a, n1, b, n2):
    """p of Fisher's exact test: a of n1 against b of n2 successes."""
    k = a + b
    lo, hi = max(0, k - n2), min(k, n1)
    prob = lambda x: math.comb(n1, x) * math.comb(n2, k - x) / math.comb(n1 + n2, k)
    p0 = prob(a)
    return min(1.0, sum(prob(x) for x in range(lo, hi + 1) if prob(x) <= p0 * (1 + 1e-9)))


extra = " lock step successes | p (Fisher) |" if sync else ""
print("| config | successes | median time to goal [s] | achieved rate [Hz] (median, range) | "
      "overruns (median) | stale plans (median) | latency p50 / p99 [ms] | planning mean [ms] | "
      "samples not run (median) |" + extra)
print("|---|---|---|---|---|---|---|---|---|" + ("---|---|" if sync else ""))
med = statistics.median
for c in configs:
    name = os.path.splitext(os.path.basename(c))[0]
    runs = []
    for s in range(1, seeds + 1):
        p = os.path.join(out, name, "seed%d" % s, "summary.json")
        if os.path.exists(p):
            runs.append(json.load(open(p)))
    if not runs:
        print("| %s | no summary | | | | | | | |%s" % (name, " | |" if sync else ""))
        continue
    ok = [r for r in runs if r.get("success")]
    ttg = [r["time_to_goal_s"] for r in ok if r.get("time_to_goal_s") is not None]
    rate = [r["achieved_rate_hz"] for r in runs]
    over = [100.0 * r["overruns"] / max(1, r["iterations"]) for r in runs]
    stale = [100.0 * r.get("stale_plan_fraction", 0.0) for r in runs]
    cut = [100.0 * r.get("samples_not_run_fraction", 0.0) for r in runs]
    row = "| %s | %d/%d | %s | %.1f (%.1f–%.1f) | %.1f %% | %.1f %% | %.1f / %.1f | %.2f | %.1f %% |" % (
        name, len(ok), len(runs), "%.2f" % med(ttg) if ttg else "—", med(rate), min(rate),
        max(rate), med(over), med(stale), med([r["latency_ms_p50"] for r in runs]),
        med([r["latency_ms_p99"] for r in runs]), med([r["planning_ms_mean"] for r in runs]),
        med(cut))
    if sync:
        p = os.path.join(out, name, "sync", "eval.json")
        trials = json.load(open(p))["per_trial"] if os.path.exists(p) else []
        if trials:
            good = sum(1 for t in trials if t["summary"].get("success"))
            row += " %d/%d | %.2f |" % (good, len(trials),
                                        fisher_two_sided(len(ok), len(runs), good, len(trials)))
        else:
            row += " no eval | |"
    print(row)
PY
