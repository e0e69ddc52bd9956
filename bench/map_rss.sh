#!/usr/bin/env bash
# Peak memory and CPU time of a battery-position map, for 7,381 and 73,810 positions: memory
# must not grow with the number of positions (target: under 200 MB, at most 10 % more for 10x).
#   bench/map_rss.sh
# Runs `crates/ridespec/examples/map_once.rs` (the paper study, 46 speeds x 2,048 frequencies,
# heave, roll and pitch; positions and the optimum) on a 121 x 61 and a 1210 x 61 grid, on two
# threads and on one, and prints peak RSS (/usr/bin/time -v, VmHWM of the process), user CPU
# time and wall time. On a shared machine quote the one-thread CPU time per position: the wall
# time of the two-thread run depends on what else runs.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p ridespec --example map_once
bin=${CARGO_TARGET_DIR:-target}/release/examples/map_once
out=$(mktemp)
trap 'rm -f "$out"' EXIT
printf '%-8s %-10s %14s %12s %10s  %s\n' threads positions peak_rss_MiB user_cpu_s wall_s engine
for threads in 2 1; do
  for ne in 121 1210; do
    RAYON_NUM_THREADS=$threads /usr/bin/time -v "$bin" "$ne" 61 paper 2> "$out" > "$out.stdout"
    kib=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$out")
    user=$(awk -F': ' '/User time/ {print $2}' "$out")
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$out")
    engine=$(sed -n 's/.*setup \([0-9.]*\) s, positions \([0-9.]*\) s (\([0-9.]*\) µs per position).*/setup \1 s, positions \2 s, \3 µs\/position/p' "$out.stdout")
    printf '%-8s %-10s %14.1f %12s %10s  %s\n' "$threads" $((ne * 61)) "$(echo "$kib / 1024" | bc -l)" "$user" "$wall" "$engine"
  done
done
rm -f "$out.stdout"
