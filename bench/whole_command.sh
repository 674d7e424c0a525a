#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The whole command as a user times it: process wall time of `meshmrf label`
# from reading the mesh to writing --labels, --report and --out, on a
# generated big mesh in two vertex orders, with the report's stage split.
#
#   bench/whole_command.sh [MESH] [LEVELS] [C] [REPEATS] [THREADS]   (default: armadillo.off 3 3 3 0)
#
# MESH is Loop-subdivided LEVELS times (bench_subdivide: new vertices appended,
# so the order has little locality already) and its vertices shuffled
# (bench_shuffle_vertices, seed 1). Each order is labelled REPEATS times with
# `-k C -q --threads THREADS` (0: all cores), the orders alternating; the table gives, per order, the run of
# least process wall time: its wall time and peak RSS (/usr/bin/time) and the
# stages of its report (`seconds`). Environment: MESHMRF_BUILD (build folder,
# default build), MESHMRF_BENCH_WORK (generated meshes and outputs, default
# /tmp/meshmrf-whole-command; the meshes are kept and reused).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MESHMRF_BUILD:-$ROOT/build}"
WORK="${MESHMRF_BENCH_WORK:-/tmp/meshmrf-whole-command}"
MESH="${1:-$ROOT/_data/meshes/armadillo.off}"
LEVELS="${2:-3}"
C="${3:-3}"
REPEATS="${4:-3}"
THREADS="${5:-0}"
MESHMRF="$BUILD/cli/meshmrf"
for tool in "$MESHMRF" "$BUILD/bench/bench_subdivide" "$BUILD/bench/bench_shuffle_vertices"; do
  [ -x "$tool" ] || { echo "whole_command.sh: $tool missing (build it first)" >&2; exit 2; }
done
command -v jq >/dev/null || { echo "whole_command.sh: jq missing" >&2; exit 2; }
mkdir -p "$WORK"
name="$(basename "${MESH%.*}")-x$LEVELS"
ordered="$WORK/$name.off"
shuffled="$WORK/$name-shuffled.off"
[ -s "$ordered" ] || "$BUILD/bench/bench_subdivide" "$MESH" "$LEVELS" "$ordered"
[ -s "$shuffled" ] || "$BUILD/bench/bench_shuffle_vertices" "$ordered" 1 "$shuffled"

declare -A best_wall best_line
for ((r = 0; r < REPEATS; ++r)); do
  for order in ordered shuffled; do
    input="$ordered"; [ $order = shuffled ] && input="$shuffled"
    out="$WORK/$order"
    /usr/bin/time -f "%e %M" -o "$out.time" "$MESHMRF" label "$input" -k "$C" -q --threads "$THREADS" \
      --labels "$out.labels" --report "$out.json" --out "$out.ply"
    read -r wall rss < "$out.time"
    stages=$(jq -r '.seconds | [.read, .attribute, .order // 0, .kmeans, .filter + .estimate, .anneal, .write, .total]
                    | map(. * 100 | round / 100 | tostring) | join(" | ")' "$out.json")
    if [ -z "${best_wall[$order]:-}" ] || awk "BEGIN { exit !($wall < ${best_wall[$order]}) }"; then
      best_wall[$order]=$wall
      best_line[$order]="| $order | $(stat -c %s "$input" | awk '{ printf "%.0f", $1 / 1e6 }') MB | $wall | $stages | $((rss / 1024)) MB |"
    fi
  done
done
vertices=$(head -c 200 "$ordered" | awk 'NR == 2 || (NR == 1 && NF > 1) { print $1; exit }')
echo "$name: $vertices vertices, C = $C, threads $THREADS, best of $REPEATS, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| vertex order | OFF size | process wall s | read | attribute | site order | k-means | filter + estimate | anneal | write | report total | peak RSS |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
echo "${best_line[ordered]}"
echo "${best_line[shuffled]}"
