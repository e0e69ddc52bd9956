#!/usr/bin/env python3
"""The battery-position map the plain way, in NumPy, against the Rust engine.

    /work/venv-bench/bin/python bench/map_numpy.py [SUBSET]   (needs numpy and scipy)

For each battery position (e, f) of the paper study (paper-ev, ISO 8608 class A, isotropic
coherence, 46 speeds, 2,048 log-spaced frequencies 0.01-200 Hz) it builds M, C, K, F of SPEC §2
(consistent formulation), solves the 7x7 system H = (K - w^2 M + jwC)^-1 F with numpy.linalg.solve
at every frequency (one batched call per position), forms the 4x4 input matrix of SPEC §5 at
every speed, the quadratic form h G_uu h^H for heave, roll and pitch, the trapezoidal integral,
the RMS, and their mean over the speeds. Nothing is shared between positions: the plain way.

It then
  1. checks its RMS values against the Rust engine's (`map_once 3 2 paper rows`) at the same six
     positions (relative agreement printed; two independent implementations);
  2. times SUBSET positions (default 12), extrapolates per position to the 121 x 61 map, and prints
     the ratio to the Rust engine's time per position measured in the same sitting, both on one
     thread (RAYON_NUM_THREADS=1; OPENBLAS/MKL/OMP threads 1), and the Rust 2-thread wall time.
"""
import os
import subprocess
import sys
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import numpy as np  # noqa: E402
from scipy.special import k1  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
G = 9.81

# paper-ev (SPEC §2)
MC, MB, IXX, IYY, MW = 1500.0, 300.0, 733.5, 1806.0, 45.0
A, B, CR, DL = 1.4, 1.7, 0.8, 0.8
KS = [25000.0, 25000.0, 24000.0, 24000.0]
CS = [1800.0, 1800.0, 1600.0, 1600.0]
KT = 180000.0
CORNERS = [(A, -CR), (A, DL), (-B, -CR), (-B, DL)]  # FR, FL, RR, RL
FRONT = [True, True, False, False]
TRACK = [0, 1, 0, 1]  # right, left
L = A + B
TW = CR + DL

FREQS = np.exp(np.linspace(np.log(0.01), np.log(200.0), 2048))
FREQS[0], FREQS[-1] = 0.01, 200.0
OMEGA = 2 * np.pi * FREQS
SPEEDS = np.arange(1.0, 47.0)
DF = np.diff(FREQS)
TRAP = np.zeros_like(FREQS)
TRAP[:-1] += DF / 2
TRAP[1:] += DF / 2


def matrices(e, f):
    m = np.zeros((7, 7))
    m[0, 0] = MC + MB
    m[1, 1] = IXX + MB * f * f
    m[2, 2] = IYY + MB * e * e
    m[1, 2] = m[2, 1] = -MB * e * f
    m[0, 1] = m[1, 0] = MB * f
    m[0, 2] = m[2, 0] = -MB * e
    for i in range(4):
        m[3 + i, 3 + i] = MW
    k = np.zeros((7, 7))
    c = np.zeros((7, 7))
    for i, (x, y) in enumerate(CORNERS):
        t = np.array([1.0, y, -x])
        for mat, s, tyre in ((k, KS[i], KT), (c, CS[i], 0.0)):
            mat[:3, :3] += s * np.outer(t, t)
            mat[:3, 3 + i] = -s * t
            mat[3 + i, :3] = -s * t
            mat[3 + i, 3 + i] = s + tyre
    fm = np.zeros((7, 4))
    for i in range(4):
        fm[3 + i, i] = KT
    return m, c, k, fm


def road_spatial(n):
    """Class A mean, w = 2, band 0.011-2.83 cycles/m, isotropic coherence kappa K1(kappa)."""
    gd = np.where((n >= 0.011) & (n <= 2.83), 16e-6 * (n / 0.1) ** -2.0, 0.0)
    kappa = 2 * np.pi * n * TW
    rho = kappa * k1(kappa)
    return gd, rho * gd


def input_matrices(v):
    """G_uu[k, i, j] at speed v (SPEC §5)."""
    gd, glr = road_spatial(FREQS / v)
    gd, glr = gd / v, glr / v
    tau = L / v
    guu = np.zeros((len(FREQS), 4, 4), dtype=complex)
    for i in range(4):
        for j in range(4):
            g = gd if TRACK[i] == TRACK[j] else glr  # G_LR real here, so G_RL = G_LR
            p = np.ones_like(FREQS, dtype=complex)
            if FRONT[i] and not FRONT[j]:
                p = np.exp(2j * np.pi * FREQS * tau)
            elif FRONT[j] and not FRONT[i]:
                p = np.exp(-2j * np.pi * FREQS * tau)
            guu[:, i, j] = g * p
    return guu


GUU = None  # built per position: the plain way shares nothing


def position_rms(e, f):
    m, c, k, fm = matrices(e, f)
    d = k[None] - OMEGA[:, None, None] ** 2 * m[None] + 1j * OMEGA[:, None, None] * c[None]
    h = np.linalg.solve(d, np.broadcast_to(fm.astype(complex), (len(FREQS), 7, 4)))
    rows = h[:, :3, :]  # heave, roll, pitch: [k, q, input]
    out = np.zeros((len(SPEEDS), 3))
    for s, v in enumerate(SPEEDS):
        guu = input_matrices(v)
        gy = np.einsum("kqi,kij,kqj->kq", rows, guu, rows.conj()).real
        out[s] = np.sqrt(np.maximum(TRAP @ gy, 0.0))
    return out.mean(axis=0)


def rust(args, threads):
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    exe = os.path.join(
        os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")),
        "release", "examples", "map_once",
    )
    return subprocess.run([exe, *args], env=env, check=True, capture_output=True, text=True).stdout


def main():
    subset = int(sys.argv[1]) if len(sys.argv) > 1 else 12
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "ridespec", "--example", "map_once"],
        cwd=ROOT, check=True,
    )
    # 1. Agreement at six positions.
    worst = 0.0
    for line in rust(["3", "2", "paper", "rows"], 1).splitlines():
        if line.startswith("row,"):
            vals = [float(x) for x in line.split(",")[1:]]
            e, f, want = vals[0], vals[1], np.array(vals[2:5])
            got = position_rms(e, f)
            worst = max(worst, float(np.max(np.abs(got - want) / np.abs(want))))
    print(f"NumPy vs Rust mean RMS (heave, roll, pitch) at 6 positions: worst relative difference {worst:.2e}")
    # 2. Timing.
    es = np.linspace(-1.5, 1.5, 121)
    fs = np.linspace(-0.75, 0.75, 61)
    rng = np.random.default_rng(1)
    picks = [(es[rng.integers(121)], fs[rng.integers(61)]) for _ in range(subset)]
    t0 = time.perf_counter()
    for e, f in picks:
        position_rms(e, f)
    numpy_per = (time.perf_counter() - t0) / subset
    one = rust(["121", "61", "paper"], 1)
    two = rust(["121", "61", "paper"], 2)

    def per_position(out):
        return float(out.split("(")[1].split(" ")[0]) * 1e-6

    def positions_s(out):
        return float(out.split("positions ")[1].split(" s")[0])

    rust_per = per_position(one)
    print(f"NumPy, 1 thread: {numpy_per * 1e3:.1f} ms per position ({subset} positions), "
          f"extrapolated to 7,381: {numpy_per * 7381:.0f} s")
    print(f"Rust,  1 thread: {rust_per * 1e6:.1f} us per position, 7,381 positions {positions_s(one):.2f} s")
    print(f"Rust,  2 threads: 7,381 positions {positions_s(two):.2f} s wall")
    print(f"ratio NumPy / Rust per position, one thread each: {numpy_per / rust_per:.0f}x")


if __name__ == "__main__":
    main()
