#!/usr/bin/env bash
# Peak memory of `ridespec study` as its output grows tenfold: it must stay flat.
#   bench/output_memory.sh [BIN]
# Builds the release binary (or takes BIN, e.g. an older build to compare with) and runs a
# study of 20 and of 200 battery cases (positions on a grid over the body), every quantity
# (`outputs = ["all"]`, 39 columns), the paper's 46 speeds, `--full-psd` (psd.csv and stats.csv
# at every speed), `--no-figures`, on a 256-point frequency grid so that the 200-case psd.csv
# stays near 1 GB. Peak RSS is read from /usr/bin/time -v (VmHWM of the process); the size of
# the output folder from du.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ge 1 ]; then
  bin=$1
else
  cargo build --release -q -p ridespec-cli
  bin=${CARGO_TARGET_DIR:-target}/release/ridespec
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" init --out "$work/base.toml" >/dev/null
study() { # study N FILE: the init study with N cases, every quantity, a 256-point grid
  python3 - "$1" "$work/base.toml" > "$2" <<'EOF'
import re, sys
n, base = int(sys.argv[1]), open(sys.argv[2]).read()
base = re.sub(r'(?m)^outputs = .*$', 'outputs = ["all"]', base)
base = re.sub(r'(?m)^points = .*$', 'points = 256', base)
# Drop the [[cases]] tables; keep everything else.
out, skip = [], False
for line in base.splitlines():
    if line.strip() == '[[cases]]':
        skip = True
        continue
    if skip and line.startswith('['):
        skip = False
    if not skip:
        out.append(line)
text = '\n'.join(out) + '\n'
cols = 20
for k in range(n):
    e = -0.6 + 1.2 * (k % cols) / (cols - 1)
    f = -0.2 + 0.4 * (k // cols) / max(1, (n - 1) // cols)
    text += f'\n[[cases]]\nname = "p{k + 1}"\ne_m = {e:.4f}\nf_m = {f:.4f}\n'
print(text)
EOF
}
printf '%-6s %14s %16s %12s\n' cases output_MiB peak_rss_MiB wall
for n in 20 200; do
  study "$n" "$work/s$n.toml"
  /usr/bin/time -v "$bin" study "$work/s$n.toml" --full-psd --no-figures --quiet \
    --out "$work/out$n" 2> "$work/time$n.txt" > /dev/null
  kib=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time$n.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$work/time$n.txt")
  size=$(du -sk "$work/out$n" | cut -f1)
  printf '%-6s %14.1f %16.1f %12s\n' "$n" "$(echo "$size / 1024" | bc -l)" \
    "$(echo "$kib / 1024" | bc -l)" "$wall"
  rm -rf "$work/out$n"
done
