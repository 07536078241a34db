#!/usr/bin/env bash
# `wbmppi sweep --executor slurm` against a real Slurm: munged, slurmctld and slurmd started here
# (scripts/local_slurm.sh) inside a private network namespace; a sweep submitted as one job array,
# one running array task cancelled on purpose (a pre-empted task), the rerun filling exactly that
# hole; the results identical (wall-clock column aside) to the same sweep run locally; Ctrl-C
# (SIGINT) of a Slurm sweep cancelling its array. Exit 77 (skipped) without root or Slurm.
#
#   tests/slurm_sweep_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail

build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
wbmppi="$build/wbmppi"
export PATH="$PATH:/usr/sbin"

[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root (slurmd)"; exit 77; }
for b in munged slurmctld slurmd sbatch squeue scancel unshare ip; do
  command -v "$b" >/dev/null || { echo "SKIP: $b not installed (scripts/setup.sh)"; exit 77; }
done

# A private network namespace: the daemons' ports never reach the host. Slurm resolves addresses
# with AI_ADDRCONFIG, which needs one configured non-loopback interface: a veth pair, both ends here.
# Where a namespace or veth cannot be made, the daemons use two free loopback ports of the host.
if [ -z "${WBMPPI_SLURM_NETNS:-}" ]; then
  if unshare -n bash -c 'ip link add wbslurm0 type veth peer name wbslurm1' 2>/dev/null; then
    exec unshare -n env WBMPPI_SLURM_NETNS=1 bash "$0" "$@"
  fi
  for _ in $(seq 100); do
    port=$((20000 + RANDOM % 10000))
    [ -z "$(ss -Hltn "( sport = :$port or sport = :$((port + 1)) )" 2>/dev/null)" ] && break
  done
  export WBMPPI_SLURM_PORT=$port
  echo "note: no private network namespace with a veth pair; Slurm on loopback ports $port, $((port + 1))"
else
  ip link set lo up
  ip link add wbslurm0 type veth peer name wbslurm1
  ip addr add 10.253.0.1/30 dev wbslurm0
  ip link set wbslurm0 up
  ip link set wbslurm1 up
fi

T=$(mktemp -d /tmp/wbmppi_slurm_test.XXXXXX)
chmod 755 "$T"
cleanup() {
  rc=$?
  bash "$src/scripts/local_slurm.sh" stop "$T/cluster" || true
  if [ $rc -eq 0 ]; then rm -rf "$T"; else echo "test folder kept: $T" >&2; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$T"/*.out "$T"/*.err; do [ -f "$f" ] && { echo "== $f" >&2; cat "$f" >&2; }; done
  exit 1
}

echo "== starting a one-node Slurm (munged, slurmctld, slurmd) in $T/cluster"
bash "$src/scripts/local_slurm.sh" start "$T/cluster" >/dev/null
export SLURM_CONF="$T/cluster/slurm.conf"
sinfo

# 2 grid values x 2 seeds of a 2 s walk: four runs of a few seconds each, two at a time.
cat >"$T/sweep.yaml" <<EOF
configs: {walk: $src/configs/walk.yaml}
seeds: 2
set: [run.duration_s=2, planner.samples=12]
grid: {planner.horizon: [30, 40]}
slurm: [--time=00:10:00]
EOF
runs=4

finished_runs() {  # the run folders of $1 holding a summary of an uninterrupted run
  for d in "$1"/runs/*/; do
    [ -f "$d/summary.json" ] && ! grep -q '"interrupted": true' "$d/summary.json" && basename "$d"
  done | sort
}

echo "== 1. the sweep on Slurm; one running array task cancelled on purpose"
"$wbmppi" sweep "$T/sweep.yaml" --executor slurm --out "$T/slurm" --poll 0.5 \
  --slurm-args "--comment=wbmppi-test --time=00:09:00" >"$T/first.out" 2>"$T/first.err" &
sweep_pid=$!
victim=""
for _ in $(seq 1200); do
  if [ -s "$T/slurm/slurm/job" ]; then
    job=$(head -n1 "$T/slurm/slurm/job")
    victim=$(squeue -h -r -j "$job" -t running -o "%K" 2>/dev/null | head -n1 || true)
    if [ -n "$victim" ]; then
      scancel "${job}_${victim}"
      # The sweep file's sbatch option and --slurm-args reached sbatch (the later --time wins).
      limits=$(squeue -h -r -j "$job" -o "%l|%k" | sort -u)
      break
    fi
  fi
  kill -0 "$sweep_pid" 2>/dev/null || break
  sleep 0.1
done
[ -n "$victim" ] || fail "no array task was seen running"
[ "$limits" = "9:00|wbmppi-test" ] || fail "sbatch options not applied: time|comment = '$limits'"
rc=0
wait "$sweep_pid" || rc=$?
cat "$T/first.err" "$T/first.out"
[ "$rc" -eq 1 ] || fail "the sweep with a cancelled task exited $rc, expected 1 (runs missing)"
# The victim's run folder: line $victim of the submitted array's RUNS list.
victim_dir=$(sed -n '/^RUNS=(/,/^)/p' "$T/slurm/slurm/array-1.sh" | sed -n "$((victim + 2))p" |
  grep -o "$T/slurm/runs/[^' ]*" | head -n1)
victim_id=$(basename "$victim_dir")
[ -n "$victim_id" ] || fail "cannot find array task $victim's run in array-1.sh"
grep -q "failed: .*$victim_id (Slurm task $victim ended CANCELLED" "$T/first.out" ||
  fail "the cancelled task is not reported as failed with its state"
[ "$(finished_runs "$T/slurm" | wc -l)" -eq $((runs - 1)) ] || fail "expected $((runs - 1)) finished runs"
finished_runs "$T/slurm" | grep -qx "$victim_id" && fail "the cancelled run counts as finished"
[ "$(tail -n +2 "$T/slurm/results.csv" | wc -l)" -eq $((runs - 1)) ] || fail "results.csv rows"
grep -q "$runs runs done, .* 1 failed" "$T/first.err" || fail "no progress line with the failure"

echo "== 2. the rerun submits exactly the hole"
stat -c '%n %Y' "$T"/slurm/runs/*/summary.json | grep -v "/$victim_id/" >"$T/before.txt"
"$wbmppi" sweep "$T/sweep.yaml" --executor slurm --out "$T/slurm" --poll 0.5 \
  >"$T/second.out" 2>"$T/second.err" || fail "the rerun exited $?"
cat "$T/second.err" "$T/second.out"
grep -q "$runs runs, $((runs - 1)) finished before, 1 to run" "$T/second.err" ||
  fail "the rerun did not plan exactly one run"
[ "$(sed -n '/^RUNS=(/,/^)/p' "$T/slurm/slurm/array-2.sh" | grep -c "$T/slurm/runs/")" -eq 1 ] ||
  fail "the second array does not hold exactly one run"
grep -q "$T/slurm/runs/$victim_id" "$T/slurm/slurm/array-2.sh" || fail "the second array is not the hole"
stat -c '%n %Y' "$T"/slurm/runs/*/summary.json | grep -v "/$victim_id/" | diff - "$T/before.txt" ||
  fail "the rerun touched finished runs"
[ "$(finished_runs "$T/slurm" | wc -l)" -eq "$runs" ] || fail "not every run finished"
[ "$(tail -n +2 "$T/slurm/results.csv" | wc -l)" -eq "$runs" ] || fail "results.csv is not complete"

echo "== 3. the same sweep locally: results.csv identical apart from planning_ms_mean (wall clock)"
"$wbmppi" sweep "$T/sweep.yaml" --out "$T/local" --jobs 2 >"$T/local.out" 2>"$T/local.err" ||
  fail "the local sweep exited $?"
drop_wall_clock() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "planning_ms_mean") c = i }
           { out = ""; for (i = 1; i <= NF; ++i) if (i != c) out = out (out == "" ? "" : ",") $i;
             print out }' "$1"
}
diff <(drop_wall_clock "$T/local/results.csv") <(drop_wall_clock "$T/slurm/results.csv") ||
  fail "Slurm and local results differ"
cat "$T/slurm/results.csv"

echo "== 4. SIGINT cancels the whole array and keeps what finished"
"$wbmppi" sweep "$T/sweep.yaml" --executor slurm --out "$T/interrupted" --poll 0.5 \
  >"$T/int.out" 2>"$T/int.err" &
sweep_pid=$!
for _ in $(seq 1200); do
  [ -s "$T/interrupted/slurm/job" ] && break
  sleep 0.1
done
job=$(head -n1 "$T/interrupted/slurm/job")
for _ in $(seq 1200); do
  [ -n "$(squeue -h -r -j "$job" -t running -o "%K" 2>/dev/null)" ] && break
  sleep 0.1
done
kill -INT "$sweep_pid"
rc=0
wait "$sweep_pid" || rc=$?
cat "$T/int.err" "$T/int.out"
[ "$rc" -eq 130 ] || fail "an interrupted Slurm sweep exited $rc, expected 130"
grep -q "cancelled job array $job" "$T/int.err" || fail "no cancellation message"
[ -z "$(squeue -h -r -j "$job" -o "%K" 2>/dev/null)" ] || fail "array tasks still queued or running"
[ "$(tail -n +2 "$T/interrupted/results.csv" | wc -l)" -eq "$(finished_runs "$T/interrupted" | wc -l)" ] ||
  fail "results.csv does not hold exactly the finished runs"

echo "PASS: Slurm sweep (cancelled task $victim refilled by the rerun, results identical to local)"
