#!/usr/bin/env bash
# Instructions per iteration of the four core workloads, counted by callgrind (deterministic, so
# it compares commits on a noisy machine where wall-clock medians scatter by 20 % or more):
#   bench/instructions.sh [BIN]
# BIN defaults to this checkout's `crates/ridespec/examples/bench_workloads.rs`, built here. Each
# workload runs N times and 0 times on one thread; the difference over N is the cost of one
# iteration without the setup. To compare with another commit, copy bench_workloads.rs into a
# worktree of it (adjusting its `use` lines to that commit's paths), build it there, and pass
# the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-}
if [ -z "$bin" ]; then
  cargo build --release -q -p ridespec --example bench_workloads
  bin=${CARGO_TARGET_DIR:-target}/release/examples/bench_workloads
fi
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)"; exit 1; }
export RAYON_NUM_THREADS=1
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 |
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
for w in frf_one_case:20 spectral_sweep_one_case:20 whole_paper_study:3 step_all_quantities:5; do
  n=${w#*:}; w=${w%:*}
  full=$(count "$w" "$n"); setup=$(count "$w" 0)
  printf '%-26s %12d instructions per iteration\n' "$w" $(((full - setup) / n))
done
