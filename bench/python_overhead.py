#!/usr/bin/env python3
"""The cost of the Python door: the package's calls against the same work through the Rust API.

Runs the divan benchmark `crates/ridespec/benches/python_parity.rs` (the Rust side), then times
the same calls from Python in the same sitting, and prints the ratio of medians:

- `ridespec.frf(car, np.geomspace(0.01, 200, 2048))` against `frf_2048` (target ≤ 1.2×);
- `ridespec.Study.paper().run()` against `paper_study` (target ≤ 1.2×);
- `ridespec.simulate(car, u, dt_s=1e-3, outputs=...)` over 100 000 samples against
  `simulate_100k_body` / `simulate_100k_all`, as steps per second (target ≥ 80 %).

Usage (from the repository root, with the package installed in the running Python):

    python bench/python_overhead.py            # runs cargo bench, then the Python side
    python bench/python_overhead.py --rust divan.txt   # reuse a saved `cargo bench` output

The machine is shared and noisy: compare ratios from one run of this script, not figures from
different runs.
"""

import argparse
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import ridespec

UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
STEPS = 100_000


def rust_medians(text, column=2):
    """Seconds per benchmark from divan's table (columns fastest │ slowest │ median …): the
    median (`column=2`) or the fastest sample (`column=0`)."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"^[├╰│ ─]*([a-z0-9_]+)\s+(\S.*│.*)$", line)
        if not m:
            continue
        cols = [c.strip() for c in m.group(2).split("│")]
        if len(cols) < 3:
            continue
        t = re.match(r"([0-9.]+)\s*(ns|µs|us|ms|s)$", cols[column])
        if t:
            out[m.group(1)] = float(t.group(1)) * UNITS[t.group(2)]
    return out


def sample_times(f, repeat, warmup=2):
    for _ in range(warmup):
        f()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return times


def inputs():
    k = np.arange(STEPS)[:, None]
    j = np.arange(4)[None, :]
    return 0.01 * np.sin(k * 1e-3 * (1.0 + j))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--rust", help="a saved output of `cargo bench -p ridespec --bench python_parity`")
    a = p.parse_args()
    if a.rust:
        text = Path(a.rust).read_text()
    else:
        root = Path(__file__).resolve().parents[1]
        r = subprocess.run(
            ["cargo", "bench", "-q", "-p", "ridespec", "--bench", "python_parity"],
            cwd=root, capture_output=True, text=True, check=True,
        )
        text = r.stdout
    rust = rust_medians(text)
    rust_fast = rust_medians(text, column=0)
    missing = {"frf_2048", "paper_study", "simulate_100k_body", "simulate_100k_all"} - rust.keys()
    if missing:
        sys.exit(f"no divan median for {sorted(missing)} in:\n{text}")

    car = ridespec.FullCar.paper_ev(battery=(0.3, -0.2))
    f = np.geomspace(0.01, 200, 2048)
    u = inputs()
    all_outputs = car.outputs
    samples = {
        "frf_2048": sample_times(lambda: ridespec.frf(car, f), 200),
        "paper_study": sample_times(lambda: ridespec.Study.paper().run(), 30),
        "simulate_100k_body": sample_times(lambda: ridespec.simulate(car, u, dt_s=1e-3), 30),
        "simulate_100k_all": sample_times(
            lambda: ridespec.simulate(car, u, dt_s=1e-3, outputs=all_outputs), 30
        ),
    }
    # Medians as the issue asks, and the fastest samples: on a shared machine the medians of
    # the two sides, taken a few seconds apart, can differ by 2x with the neighbours' load; the
    # fastest sample of each is what the work costs when nothing else runs.
    for label, r, pick in [("median", rust, statistics.median), ("fastest", rust_fast, min)]:
        py = {k: pick(v) for k, v in samples.items()}
        print(f"{'benchmark (' + label + ')':<22} {'Rust':>12} {'Python':>14}  ratio")
        for k in ["frf_2048", "paper_study"]:
            print(f"{k:<22} {r[k] * 1e3:>9.3f} ms {py[k] * 1e3:>11.3f} ms  {py[k] / r[k]:.3f}× (target ≤ 1.2×)")
        for k in ["simulate_100k_body", "simulate_100k_all"]:
            rs, ps = STEPS / r[k], STEPS / py[k]
            print(f"{k:<22} {rs / 1e6:>6.2f} Msteps/s {ps / 1e6:>8.2f} Msteps/s  {ps / rs:.1%} of Rust (target ≥ 80 %)")


if __name__ == "__main__":
    main()
