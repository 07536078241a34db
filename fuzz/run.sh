#!/usr/bin/env bash
# Builds the libFuzzer targets with Debian's clang (ASan + UBSan on the target) against the Release
# libraries in build/ (bash scripts/build.sh first) and runs each for SECONDS (default 600) on its
# corpus in fuzz/corpus/<target>/, which it seeds first (real messages; the shipped configs).
#   bash fuzz/run.sh [SECONDS] [TARGET...]     TARGET: lcm_messages dds_messages config
# A crash, hang (-timeout=10 s per input) or sanitizer report stops that target with its input in
# fuzz/artifacts/ and a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(lcm_messages dds_messages config)
command -v clang++ > /dev/null || { echo "fuzz: clang++ is needed (apt-get install clang)"; exit 2; }
[ -f build/libwbmppi_bridge.so ] || { echo "fuzz: build/ has no libraries; run bash scripts/build.sh"; exit 2; }
out=build-fuzz
mkdir -p "$out" fuzz/artifacts
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -Iinclude -Ibuild -Ibuild/lcmtypes -Isrc/bridge -I/usr/include/eigen3
       -DWBMPPI_FUZZ_DIR="\"$(pwd)/$out\"")
libs=(-Lbuild -Wl,-rpath,"$(pwd)/build" -lwbmppi_bridge -lwbmppi_run_config -lwbmppi_config
      -lwbmppi_sweep -lwbmppi_loop -lwbmppi_eval -lwbmppi_safety -lwbmppi_estimation -lwbmppi_plant
      -lwbmppi_task -lwbmppi_planner -lwbmppi_robot -lddsc -llcm -lmujoco -lyaml-cpp)
status=0
for t in "${targets[@]}"; do
  echo "fuzz: building $t"
  clang++ "${flags[@]}" "fuzz/${t}_fuzz.cc" "${libs[@]}" -o "$out/${t}_fuzz"
  corpus=fuzz/corpus/$t
  mkdir -p "$corpus"
  case $t in
    config) cp configs/*.yaml "$corpus/" ;;
    *) WBMPPI_FUZZ_SEEDS="$corpus" "$out/${t}_fuzz" -runs=0 "$corpus" > /dev/null 2>&1 || true ;;
  esac
  echo "fuzz: $t for ${seconds} s"
  if ! "$out/${t}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
      -artifact_prefix=fuzz/artifacts/"$t"- -print_final_stats=1 "$corpus" 2> "$out/$t.log"; then
    echo "fuzz: $t FAILED (see $out/$t.log and fuzz/artifacts/)"; status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$out/$t.log" | tail -2 || true
done
exit $status
