#!/usr/bin/env bash
# Peak memory of `ridespec simulate` for a run of T and of 10·T: memory must not grow with the
# duration.
#   bench/simulate_rss.sh [T_SECONDS]
# Builds the release binary and runs, for T (default 700 s) and 10·T, at 30 m/s on a
# synthesised class C road:
#   - a constant speed (time.csv, time_stats.csv), and
#   - a speed ramp 20 → 40 m/s over T, then held (also running_rms.csv, 10 s window),
# writing every 1000th sample to time.csv (the statistics use every step). T = 700 s takes the
# front axle past 20 km, the longest synthesised road, so both runs hold the same road period in
# memory and wrap around it. Peak RSS is read from /usr/bin/time -v (VmHWM of the process).
set -euo pipefail
t=${1:-700}
cd "$(dirname "$0")/.."
cargo build --release -q -p ridespec-cli
bin=target/release/ridespec
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf 'time_s,speed_mps\n0,20\n%s,40\n' "$t" > "$out/ramp.csv"
peak() { # prints "peak_kib wall_s"
  /usr/bin/time -v "$@" 2> "$out/time.txt" > /dev/null
  local kib wall
  kib=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$out/time.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$out/time.txt")
  echo "$kib $wall"
}
printf '%-10s %10s %12s %14s %12s\n' run duration_s steps peak_rss_MiB wall
for kind in constant ramp; do
  for mult in 1 10; do
    d=$(( t * mult ))
    if [ "$kind" = constant ]; then speed=(--speed-mps 30); else speed=(--speed-profile "$out/ramp.csv"); fi
    read -r kib wall < <(peak "$bin" simulate --class C "${speed[@]}" --duration-s "$d" \
      --every 1000 --quiet --out "$out/$kind-$mult")
    steps=$(grep -o '"steps": [0-9]*' "$out/$kind-$mult/simulate.json" | grep -o '[0-9]*$')
    printf '%-10s %10s %12s %14.1f %12s\n' "$kind" "$d" "$steps" "$(echo "$kib / 1024" | bc -l)" "$wall"
  done
done
