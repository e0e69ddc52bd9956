"""A battery-position × road-class sweep on Dask workers, gathered into one Parquet data set.

The sweep is a grid of battery positions (e, f) on the paper's car, each run as a study over the
speed sweep on every ISO 8608 road class asked for. It is split into chunks of positions; each
chunk × class is one task that a worker runs through the `ridespec` package (one `Study` with
that chunk's positions as its cases). The tasks' tables are gathered into one Arrow table of
per-case, per-speed RMS values and written as Parquet.

    python examples/python/sweep_dask.py --out sweep.parquet                 # a local cluster
    python examples/python/sweep_dask.py --scheduler tcp://host:8786 --out sweep.parquet
    python examples/python/sweep_dask.py --no-cluster --out sweep.parquet    # one process

Any Dask cluster does: a `distributed.Client` of a cluster whose workers have `ridespec`
installed (`pip install ./crates/ridespec-py`).
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

import ridespec

#: The columns of every chunk's table, in order; the quantities follow.
KEY_COLUMNS = ["road_class", "e_m", "f_m", "speed_mps"]


def positions(e_m, f_m):
    """Every (e, f) of the grid e_m × f_m, in m, e varying slowest."""
    return [(float(e), float(f)) for e, f in itertools.product(e_m, f_m)]


def chunks(items, size):
    """`items` in consecutive chunks of at most `size`."""
    return [items[i : i + size] for i in range(0, len(items), size)]


def run_chunk(road_class, cases, speeds_mps):
    """One task: the study of the positions `cases` on ISO 8608 class `road_class`, as an Arrow
    table with one row per case and speed (RMS about static equilibrium, SI units)."""
    study = (
        ridespec.Study.paper()
        .with_cases(cases)
        .with_road(ridespec.Road.iso8608(road_class, coherence="isotropic"))
        .with_speeds(speeds_mps)
    )
    res = study.run()
    nc, ns, nq = res.rms.shape
    cols = {
        "road_class": pa.array([road_class] * (nc * ns), pa.string()),
        "e_m": np.repeat([c[1] for c in res.cases], ns),
        "f_m": np.repeat([c[2] for c in res.cases], ns),
        "speed_mps": np.tile(res.speeds_mps, nc),
    }
    for q, name in enumerate(res.quantities):
        cols[name] = res.rms[:, :, q].reshape(-1)
    return pa.table(cols)


def tasks(e_m, f_m, classes, chunk_size):
    """The sweep as (road_class, chunk of positions) tasks, in a fixed order."""
    grid = positions(e_m, f_m)
    return [(c, chunk) for c in classes for chunk in chunks(grid, chunk_size)]


def sweep(e_m, f_m, classes, speeds_mps, chunk_size=8, client=None):
    """The whole sweep as one Arrow table, sorted by road class, position and speed.

    With a `distributed.Client` the chunks run on its workers; without, in this process.
    """
    work = tasks(e_m, f_m, classes, chunk_size)
    speeds = list(map(float, speeds_mps))
    if client is None:
        tables = [run_chunk(c, chunk, speeds) for c, chunk in work]
    else:
        futures = [client.submit(run_chunk, c, chunk, speeds, pure=False) for c, chunk in work]
        tables = client.gather(futures)
    table = pa.concat_tables(tables)
    return table.sort_by([(k, "ascending") for k in KEY_COLUMNS])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="sweep.parquet", help="the Parquet file to write")
    p.add_argument("--classes", default="A,B,C", help="ISO 8608 road classes, comma-separated")
    p.add_argument("--e-m", default="-0.6:0.6:13", help="battery e positions start:stop:count, m")
    p.add_argument("--f-m", default="-0.4:0.4:9", help="battery f positions start:stop:count, m")
    p.add_argument("--speeds-mps", default="5:40:8", help="speeds start:stop:count, m/s")
    p.add_argument("--chunk", type=int, default=16, help="positions per task")
    p.add_argument("--scheduler", help="address of a running Dask scheduler")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster")
    p.add_argument("--no-cluster", action="store_true", help="run in this process")
    a = p.parse_args(argv)

    def span(s):
        lo, hi, n = s.split(":")
        return np.linspace(float(lo), float(hi), int(n))

    args = (span(a.e_m), span(a.f_m), a.classes.split(","), span(a.speeds_mps), a.chunk)
    if a.no_cluster:
        table = sweep(*args)
    else:
        from distributed import Client, LocalCluster

        if a.scheduler:
            with Client(a.scheduler) as client:
                table = sweep(*args, client=client)
        else:
            with LocalCluster(n_workers=a.workers, threads_per_worker=1) as cluster, Client(cluster) as client:
                table = sweep(*args, client=client)
    pq.write_table(table, a.out)
    print(f"wrote {a.out}: {table.num_rows} rows × {table.num_columns} columns")


if __name__ == "__main__":
    main()
