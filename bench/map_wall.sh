#!/usr/bin/env bash
# Whole-process wall time of `ridespec map` on the 121 x 61 grid (7,381 positions, 46 speeds x
# 2,048 frequencies, figures, report, rank stability with its 200 draws and the sensitivities),
# for the paper index set alone (bench/map_paper_index.toml) and for the default study (two
# index sets), RUNS times each, with user CPU time and peak RSS.
#   bench/map_wall.sh [RUNS] [OTHER_BINARY]
# With OTHER_BINARY (an older build of `ridespec`), its runs alternate with this tree's in the
# same sitting: on a shared machine compare the two, not figures from different days.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
cargo build --release -q -p ridespec-cli
bins=("${CARGO_TARGET_DIR:-target}/release/ridespec")
[ $# -ge 2 ] && bins+=("$2")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
grid=(--e-m -1.5,1.5,121 --f-m -0.75,0.75,61)
printf '%-12s %-40s %8s %8s %9s\n' study binary wall_s user_s rss_MiB
for study in bench/map_paper_index.toml paper; do
  for _ in $(seq "$runs"); do
    for b in "${bins[@]}"; do
      /usr/bin/time -f '%e %U %M' -o "$out/t" "$b" map "$study" "${grid[@]}" --out "$out/m" -q
      read -r wall user rss < "$out/t"
      printf '%-12s %-40s %8s %8s %9.1f\n' "$(basename "$study" .toml)" "$b" "$wall" "$user" "$(echo "$rss / 1024" | bc -l)"
    done
  done
done
