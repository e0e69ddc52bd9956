#!/usr/bin/env bash
# What the `parquet` dependency adds to a cold release build of the CLI:
#   bench/parquet_build_cost.sh [WITHOUT_REV] [WITH_REV]
# Exports the two revisions (default: the commit that added the dependency, whose only change is
# the dependency and the lock file, and its parent) with `git archive`, then runs a cold
# `cargo build --release -p ridespec-cli --offline` of each, one after the other in one sitting,
# each with its own fresh CARGO_TARGET_DIR. Prints, for each, the wall time and the CPU time
# (user + system of every compiler process): on a shared machine the wall time depends on the
# other load, the CPU time much less, and the CPU time added is an upper bound on the wall time
# added by crates that compile beside others. `NICE=19` runs the builds at low priority (CPU time
# is unaffected). `--timings` reports are kept beside the work dir to read per-crate times.
set -euo pipefail
cd "$(dirname "$0")/.."
with_rev=${2:-$(git log --format=%H -1 -S'parquet = { version' -- Cargo.toml)}
without_rev=${1:-$with_rev~1}
work=$(mktemp -d /tmp/parquet_cost.XXXXXX)
echo "work dir: $work"
build() { # label rev → "wall_s cpu_s"
  local label=$1 rev=$2
  mkdir -p "$work/$label/src"
  git archive "$rev" | tar -x -C "$work/$label/src"
  echo "$label ($rev): load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  (cd "$work/$label/src" && CARGO_TARGET_DIR="$work/$label/target" \
    /usr/bin/time -f "%e %U %S" -o "$work/$label.time" \
    nice -n "${NICE:-0}" cargo build --release -p ridespec-cli --offline --timings -q)
  cp "$work/$label/target/cargo-timings/cargo-timing.html" "$work/$label-timing.html" 2>/dev/null || true
  awk '{printf "%.1f %.1f\n", $1, $2 + $3}' "$work/$label.time"
}
read -r wa ca < <(build without "$without_rev")
read -r wb cb < <(build with "$with_rev")
echo "cold release build of ridespec-cli ($(nproc) cores, load after $(cut -d' ' -f1-3 /proc/loadavg)):"
echo "  without parquet: wall $wa s, CPU $ca s"
echo "  with parquet:    wall $wb s, CPU $cb s"
echo "  added:           wall $(echo "$wb - $wa" | bc) s, CPU $(echo "$cb - $ca" | bc) s"
