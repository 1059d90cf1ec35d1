#!/bin/sh
# Builds the libFuzzer harnesses (tests/fuzz, FLEXID_FUZZ=ON, clang-14) in build/fuzz and runs each
# for SECONDS (default 20) from its seed corpus in tests/fuzz/corpus/ (the inputs it finds kept in
# build/fuzz/corpus/). Fails on the first harness that crashes: the input is in build/fuzz/findings/.
# FUZZ_JOBS=N runs N harnesses at a time (default 2); FUZZ_RUNS=N stops each after N executions
# instead; FUZZ_BUILD=DIR builds elsewhere.
set -eu
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-20}"
BUILD="${FUZZ_BUILD:-build/fuzz}"
CXX_CLANG="$(command -v clang++-14 || command -v clang++)"
cmake -S . -B "$BUILD" -DFLEXID_FUZZ=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$CXX_CLANG" >/dev/null
cmake --build "$BUILD" -j2 >/dev/null
mkdir -p "$BUILD/findings"
HARNESSES="track_csv experiment_yaml calibration_yaml photron image_folder report_json"
run_one() {
  h="$1"
  mkdir -p "$BUILD/corpus/$h"
  limit="-max_total_time=$SECONDS_EACH"
  if [ -n "${FUZZ_RUNS:-}" ]; then limit="-runs=$FUZZ_RUNS"; fi
  # 2 GB resident and 512 MB in one allocation: a reader that allocates what a header claims is a finding.
  if "$BUILD/tests/fuzz/fuzz_$h" "$BUILD/corpus/$h" "tests/fuzz/corpus/$h" $limit -rss_limit_mb=2048 \
       -malloc_limit_mb=512 -timeout=10 -max_len=16384 -artifact_prefix="$BUILD/findings/$h-" \
       >"$BUILD/findings/$h.log" 2>&1; then
    echo "fuzz $h: $(grep -o 'Done [0-9]* runs' "$BUILD/findings/$h.log" | tail -1)"
  else
    echo "fuzz $h: FAILED (see $BUILD/findings/$h.log)" >&2
    tail -30 "$BUILD/findings/$h.log" >&2
    return 1
  fi
}
status=0
jobs="${FUZZ_JOBS:-2}"
set -- $HARNESSES
while [ $# -gt 0 ]; do
  pids=""
  n=0
  while [ $# -gt 0 ] && [ $n -lt "$jobs" ]; do
    run_one "$1" & pids="$pids $!"
    shift
    n=$((n + 1))
  done
  for p in $pids; do wait "$p" || status=1; done
done
exit $status
