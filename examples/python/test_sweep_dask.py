"""The Dask sweep on a local cluster of two workers equals the single-process run exactly."""

import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

sys.path.insert(0, str(Path(__file__).parent))
import sweep_dask  # noqa: E402

distributed = pytest.importorskip("distributed")


def test_dask_sweep_equals_the_single_process_run(tmp_path):
    e_m = np.linspace(-0.6, 0.6, 4)
    f_m = np.array([-0.2, 0.0, 0.3])
    classes = ["A", "C"]
    speeds = [8.0, 25.0]
    local = sweep_dask.sweep(e_m, f_m, classes, speeds, chunk_size=5)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            remote = sweep_dask.sweep(e_m, f_m, classes, speeds, chunk_size=5, client=client)
            # Every worker runs the same package.
            versions = client.run(lambda: __import__("ridespec").__version__)
            assert set(versions.values()) == {sweep_dask.ridespec.__version__}
    assert remote.num_rows == 4 * 3 * 2 * 2
    assert remote.equals(local)
    # Written and read back as one Parquet data set, still exactly equal.
    path = tmp_path / "sweep.parquet"
    pq.write_table(remote, path)
    assert pq.read_table(path).equals(local)
    # Each row is the study of that one position alone (no mix-up of chunks and rows); a study
    # of one case at one speed shares its work differently, so to rounding, not bit for bit.
    import pyarrow.compute as pc

    row = local.filter(pc.equal(local["road_class"], "C")).to_pylist()[5]
    res = sweep_dask.run_chunk("C", [(row["e_m"], row["f_m"])], [row["speed_mps"]])
    alone = res.to_pylist()[0]
    assert alone.keys() == row.keys()
    for k, v in row.items():
        assert alone[k] == (pytest.approx(v, rel=1e-12) if isinstance(v, float) else v)
