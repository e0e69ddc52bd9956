"""The study's RMS against the CLI's rms.csv for the same study: the same engine, another door."""

import csv

import numpy as np
import pytest

import ridespec


def read_rms_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return header, body


def check_against_cli(res, out_dir):
    header, body = read_rms_csv(out_dir / "rms.csv")
    assert header[:4] == ["case", "e_m", "f_m", "speed_mps"]
    assert header[4:] == res.quantities
    nc, ns, nq = res.rms.shape
    assert body.shape == (nc * ns, 4 + nq)
    np.testing.assert_array_equal(body[:, 0], np.repeat(np.arange(1, nc + 1), ns))
    np.testing.assert_array_equal(body[:, 3], np.tile(res.speeds_mps, nc))
    # rms.csv holds shortest round-trip decimals: the same doubles, so exact equality.
    np.testing.assert_array_equal(body[:, 4:].reshape(nc, ns, nq), res.rms)
    df = res.to_pandas("rms")
    np.testing.assert_array_equal(df.to_numpy(), body)
    assert list(df.columns) == header


def test_paper_study_rms_is_the_clis(tmp_path, cli):
    res = ridespec.Study.paper().run()
    assert res.rms.shape == (9, 46, len(res.quantities))
    assert res.quantities[:3] == ["heave_m", "roll_rad", "pitch_rad"]
    assert [c[1:] for c in res.cases][:2] == [(0.0, 0.0), (0.3, -0.2)]
    r = cli("study", "paper", "--out", tmp_path / "out", "--no-figures")
    assert r.returncode == 0, r.stderr
    check_against_cli(res, tmp_path / "out")
    # The paper's index (docs/conventions.md#vibration-index) recomputed from the RMS table:
    # mean over speeds, min–max normalised across cases, summed over heave, roll and pitch.
    idx = res.index()
    mean = res.rms[:, :, :3].mean(axis=1)
    norm = (mean - mean.min(axis=0)) / (mean.max(axis=0) - mean.min(axis=0))
    assert idx["set"] == "paper" and idx["quantities"] == res.quantities[:3]
    np.testing.assert_allclose(idx["index"], norm.sum(axis=1), rtol=1e-12, atol=1e-15)
    assert list(idx["rank"]).index(1) == int(np.argmin(norm.sum(axis=1)))


def test_a_study_file_runs_the_same_through_both_doors(tmp_path, cli):
    study = tmp_path / "s.toml"
    study.write_text(
        'name = "small"\n'
        "[vehicle]\npreset = \"paper-ev\"\nbody_mass_kg = 1550.0\n"
        '[road]\niso8608_class = "C"\ncoherence = "independent"\n'
        "[speeds]\nlist_mps = [5.0, 12.5, 30.0]\nreport_mps = [12.5]\n"
        "[[cases]]\nname = \"front\"\ne_m = 0.4\nf_m = 0.1\n"
        "[[cases]]\nname = \"rear\"\ne_m = -0.5\nf_m = 0.0\n"
    )
    s = ridespec.Study.from_toml(study)
    assert s.name == "small" and len(s.cases) == 2
    np.testing.assert_array_equal(s.speeds_mps, [5.0, 12.5, 30.0])
    assert ridespec.FullCar.from_toml(study).to_dict()["body_mass_kg"] == 1550.0
    res = s.run()
    r = cli("study", study, "--out", tmp_path / "out", "--no-figures")
    assert r.returncode == 0, r.stderr
    check_against_cli(res, tmp_path / "out")


def test_with_cases_and_road_is_the_study_of_those_cases():
    base = ridespec.Study.paper().with_speeds([10.0, 20.0])
    road = ridespec.Road.iso8608("B")
    s = base.with_cases([(0.3, -0.2), ("rear", -0.6, 0.0)]).with_road(road)
    res = s.run()
    assert res.rms.shape[:2] == (2, 2)
    # The same quantities from the response-RMS door, case by case.
    for i, (e, f) in enumerate([(0.3, -0.2), (-0.6, 0.0)]):
        car = ridespec.FullCar.paper_ev(battery=(e, f))
        rms = ridespec.response_rms(car, road, [10.0, 20.0], outputs=res.quantities)
        np.testing.assert_allclose(res.rms[i], rms, rtol=1e-12)


def test_to_pandas_index_table():
    res = ridespec.Study.paper().with_speeds([10.0]).run()
    df = res.to_pandas("index")
    assert list(df.columns) == ["case", "name", "e_m", "f_m", "index", "rank"]
    assert len(df) == 9
