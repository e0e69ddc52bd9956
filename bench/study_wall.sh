#!/usr/bin/env bash
# Wall time of the whole process for the paper study, default files written:
#   bench/study_wall.sh [RUNS]
# Builds the release binary, runs `ridespec study paper --out DIR` RUNS times (default 30) after
# two warm-up runs, and prints the times. Uses hyperfine when it is installed (both into a fresh
# directory, as a first run does, and over the previous run's files, which also costs the kernel
# the time to free the replaced pages), otherwise a plain loop with nanosecond timestamps.
set -euo pipefail
runs=${1:-30}
cd "$(dirname "$0")/.."
cargo build --release -q -p ridespec-cli
bin=target/release/ridespec
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
if command -v hyperfine >/dev/null 2>&1; then
  hyperfine -N --warmup 2 --runs "$runs" --prepare "rm -rf $out/fresh" \
    -n "into a fresh directory" "$bin study paper --out $out/fresh --quiet" \
    -n "over the previous files" "$bin study paper --out $out/again --quiet"
  exit 0
fi
for _ in 1 2; do "$bin" study paper --out "$out" --quiet; done
times=()
for _ in $(seq "$runs"); do
  t0=$(date +%s%N)
  "$bin" study paper --out "$out" --quiet
  t1=$(date +%s%N)
  times+=($(( (t1 - t0) / 1000 )))
done
sorted=($(printf '%s\n' "${times[@]}" | sort -n))
median=${sorted[$(( runs / 2 ))]}
printf 'paper study, whole process, %d runs: median %.1f ms, fastest %.1f ms\n' \
  "$runs" "$(echo "$median / 1000" | bc -l)" "$(echo "${sorted[0]} / 1000" | bc -l)"
