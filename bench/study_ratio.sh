#!/usr/bin/env bash
# What adding every quantity costs the paper study (the budget is at most 2x):
#   bench/study_ratio.sh [RUNS]
# Runs the library's paper study (`crates/ridespec/examples/study_once.rs`) with the paper's
# quantities and with every catalogue quantity, and prints three ratios, all on one thread:
#   1. instructions, counted by callgrind (deterministic: the figure to compare commits by);
#   2. CPU time (user + system) and page faults from `perf stat`, median of RUNS interleaved
#      runs of 20 studies each (default 7);
# Wall-clock medians of the two-thread study are in `cargo bench -p ridespec --bench study --
# whole_paper_study paper_study_all_quantities`; on a shared VM they scatter by ±20 % or more.
set -euo pipefail
runs=${1:-7}
cd "$(dirname "$0")/.."
cargo build --release -q -p ridespec --example study_once
bin=target/release/examples/study_once
export RAYON_NUM_THREADS=1
if command -v valgrind >/dev/null 2>&1; then
  declare -A ir
  for w in paper all; do
    ir[$w]=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$w" 2 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
  done
  printf 'instructions (2 studies): paper %d M, all %d M, ratio %.2f\n' \
    $((ir[paper] / 1000000)) $((ir[all] / 1000000)) "$(echo "${ir[all]} / ${ir[paper]}" | bc -l)"
else
  echo "valgrind not installed: no instruction counts"
fi
if command -v perf >/dev/null 2>&1; then
  declare -A cpu faults
  for _ in $(seq "$runs"); do
    for w in paper all; do
      out=$(perf stat -x, -e task-clock,page-faults "$bin" "$w" 20 2>&1 >/dev/null)
      cpu[$w]+="$(echo "$out" | awk -F, '/task-clock/ {printf "%.0f", $1 * 1000 / 20}') "
      faults[$w]+="$(echo "$out" | awk -F, '/page-faults/ {printf "%d", $1 / 20}') "
    done
  done
  median() { tr ' ' '\n' | grep . | sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
  p=$(echo "${cpu[paper]}" | median); a=$(echo "${cpu[all]}" | median)
  printf 'CPU per study (median of %d): paper %.1f ms, all %.1f ms, ratio %.2f\n' \
    "$runs" "$(echo "$p / 1000" | bc -l)" "$(echo "$a / 1000" | bc -l)" "$(echo "$a / $p" | bc -l)"
  printf 'page faults per study: paper %d, all %d\n' \
    "$(echo "${faults[paper]}" | median)" "$(echo "${faults[all]}" | median)"
else
  echo "perf not installed: no CPU times"
fi
