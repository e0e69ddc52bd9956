#!/usr/bin/env bash
# What the figures and the report cost a study, whole process, release build:
#   bench/figures_cost.sh [RUNS]
# Runs `ridespec study paper --quiet` RUNS times (default 21) each with `--no-figures` and with
# the default figures (SVG and PNG) and report, alternating the two so that load from other
# processes falls on both alike, after two warm-up runs of each; prints the medians and their
# difference.
set -euo pipefail
runs=${1:-21}
cd "$(dirname "$0")/.."
cargo build --release -q -p ridespec-cli
bin=target/release/ridespec
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for _ in 1 2; do
  "$bin" study paper --out "$out/a" --quiet --no-figures
  "$bin" study paper --out "$out/b" --quiet
done
ms() { # command... → elapsed µs
  local t0 t1
  t0=$(date +%s%N)
  "$@"
  t1=$(date +%s%N)
  echo $(( (t1 - t0) / 1000 ))
}
without=() with=()
for _ in $(seq "$runs"); do
  without+=("$(ms "$bin" study paper --out "$out/a" --quiet --no-figures)")
  with+=("$(ms "$bin" study paper --out "$out/b" --quiet)")
done
median() { printf '%s\n' "$@" | sort -n | sed -n "$(( ($# + 1) / 2 ))p"; }
a=$(median "${without[@]}")
b=$(median "${with[@]}")
printf 'paper study, %d runs each: --no-figures median %.1f ms, with figures and report median %.1f ms, difference %.1f ms\n' \
  "$runs" "$(echo "$a / 1000" | bc -l)" "$(echo "$b / 1000" | bc -l)" "$(echo "($b - $a) / 1000" | bc -l)"
