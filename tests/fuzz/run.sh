#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each in turn
# for SECONDS (default 60) on its seed corpus, one job at a time.
#
#   tests/fuzz/run.sh [SECONDS] [TARGET...]     TARGET: read_off, read_ply, ... (default: all)
#
# Environment: MESHMRF_FUZZ_BUILD (build folder, default build-fuzz),
# MESHMRF_FUZZ_WORK (working corpora and findings, default $MESHMRF_FUZZ_BUILD/work).
# The committed seeds in tests/fuzz/corpus/TARGET are only read; inputs that
# libFuzzer finds interesting go to WORK/TARGET, crashes to WORK/findings/.
# Exits non-zero if any target found a crash, leak, timeout or out-of-memory.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECONDS_EACH="${1:-60}"
shift || true
BUILD="${MESHMRF_FUZZ_BUILD:-$ROOT/build-fuzz}"
WORK="${MESHMRF_FUZZ_WORK:-$BUILD/work}"
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(read_off read_ply read_obj read_stl read_matrix read_cliques read_pgm)

command -v clang++ >/dev/null || { echo "run.sh: clang++ missing (apt-get install clang)" >&2; exit 2; }
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DMESHMRF_BUILD_FUZZERS=ON -DMESHMRF_BUILD_TESTS=OFF -DMESHMRF_BUILD_CLI=OFF -DMESHMRF_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "${MESHMRF_JOBS:-2}" --target "${TARGETS[@]/#/fuzz_}"

mkdir -p "$WORK/findings"
status=0
for t in "${TARGETS[@]}"; do
  mkdir -p "$WORK/$t"
  log="$WORK/$t.log"
  echo "== fuzz_$t: ${SECONDS_EACH} s"
  # -rss_limit_mb: no parser may need 2 GB for inputs of a few kB;
  # -timeout: 10 s for one input is a hang.
  # One in-process job (libFuzzer's default, like -jobs=1 without the fork), at low priority.
  if nice -n "${MESHMRF_FUZZ_NICE:-10}" "$BUILD/tests/fuzz/fuzz_$t" "$WORK/$t" "$ROOT/tests/fuzz/corpus/$t" \
       -max_total_time="$SECONDS_EACH" \
       -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
       -artifact_prefix="$WORK/findings/$t-" >"$log" 2>&1; then
    tail -n 12 "$log" | grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done)" || true
  else
    status=1
    echo "fuzz_$t: FOUND A PROBLEM, see $log and $WORK/findings/" >&2
    grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -5 >&2 || true
  fi
done
exit $status
