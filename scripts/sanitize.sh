#!/usr/bin/env bash
# Sanitizer builds and tests: `scripts/sanitize.sh address` (ASan + UBSan) or `scripts/sanitize.sh thread` (TSan).
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-address}"
shift || true
bash scripts/setup.sh
cmake -S . -B "build-$kind" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWBMPPI_SANITIZE="$kind" > /dev/null
cmake --build "build-$kind" -j"$(nproc)"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$(pwd)/scripts/tsan.supp"
export ASAN_OPTIONS="detect_leaks=1"
ctest --test-dir "build-$kind" --output-on-failure --no-tests=error -L "${WBMPPI_SANITIZE_LABEL:-unit}" "$@"
