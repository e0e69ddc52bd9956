"""Every error path raises ridespec.Error (a ValueError) naming the argument or key; file errors
carry the same located message as the CLI's for the same file."""

import math

import numpy as np
import pytest

import ridespec


def cli_message(result):
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert result.stderr.startswith("error: ")
    return result.stderr[len("error: "):].strip()


def test_error_is_a_value_error():
    assert issubclass(ridespec.Error, ValueError)


BAD_VEHICLES = [
    # (file text, the key the message must name)
    ("[vehicle]\npreset = \"paper-ev\"\nbody_mass_kg = -3.0\n", "vehicle.body_mass_kg"),
    ("[vehicle]\npreset = \"paper-ev\"\nspring_n_per_m = [1.0, 2.0, 3.0, -4.0]\n", "vehicle.spring_n_per_m[3]"),
    ("preset = \"paper-ev\"\nwheel_mass_kg = [45.0, 45.0]\n", "wheel_mass_kg"),
    # An unknown key in [vehicle]: located and named by its path, as the CLI names it.
    ("[vehicle]\npreset = \"paper-ev\"\nbody_mass = 1500.0\n", "vehicle.body_mass"),
    ("[vehicle\npreset = 1\n", None),
]


@pytest.mark.parametrize("text,key", BAD_VEHICLES)
def test_vehicle_file_errors_are_the_clis(tmp_path, cli, text, key):
    path = tmp_path / "car.toml"
    path.write_text(text)
    with pytest.raises(ridespec.Error) as e:
        ridespec.FullCar.from_toml(path)
    msg = str(e.value)
    assert msg == cli_message(cli("modes", "--vehicle", path))
    assert msg.startswith(f"{path}:")
    if key:
        assert f"`{key}`" in msg


BAD_STUDIES = [
    ("[vehicle]\npreset = \"paper-ev\"\nroll_inertia_kg_m2 = 0.0\n[speeds]\nlist_mps = [1.0]\n", "vehicle.roll_inertia_kg_m2"),
    ("[road]\niso8608_class = \"Q\"\n", "road.iso8608_class"),
    ("[speeds]\nlist_mps = [5.0, -1.0]\n", "speeds.list_mps[1]"),
    ("[[cases]]\ne_m = 0.1\nf_m = nan\n", "cases[0].f_m"),
    ("[road]\nprofile = \"missing.erd\"\n", None),
    ("name = 3\n", "name"),
]


@pytest.mark.parametrize("text,key", BAD_STUDIES)
def test_study_file_errors_are_the_clis(tmp_path, cli, text, key):
    path = tmp_path / "study.toml"
    path.write_text(text)
    with pytest.raises(ridespec.Error) as e:
        ridespec.Study.from_toml(path)
    msg = str(e.value)
    assert msg == cli_message(cli("study", path, "--out", tmp_path / "out", "--no-figures"))
    if key:
        assert f"`{key}`" in msg
        # line:column of the key in the file
        assert msg.split(":")[1].isdigit() and msg.split(":")[2].isdigit()
    assert not (tmp_path / "out").exists()


def test_the_vehicle_of_a_bad_study_file_raises_the_studys_message(tmp_path, cli):
    path = tmp_path / "study.toml"
    path.write_text(BAD_STUDIES[0][0])
    with pytest.raises(ridespec.Error) as e:
        ridespec.FullCar.from_toml(path)
    assert str(e.value) == cli_message(cli("study", path, "--out", tmp_path / "out"))


@pytest.mark.parametrize(
    "text,where",
    [
        ("ERDFILEV2.00\n2,3,0,0,0,0.1\nEND\n0.0 0.0\n0.1 x\n0.2 0.2\n", ":5:"),
        ("distance_m,left_m,right_m\n0,0,0\n0.1,0.1\n", ":3:"),
        ("", None),
    ],
)
def test_profile_file_errors_are_the_clis(tmp_path, cli, text, where):
    path = tmp_path / ("p.erd" if text.startswith("ERD") or not text else "p.csv")
    path.write_text(text)
    with pytest.raises(ridespec.Error) as e:
        ridespec.read_profile(path)
    msg = str(e.value)
    assert msg == cli_message(cli("road", "iri", path, cwd=tmp_path))
    assert msg.startswith(str(path))
    if where:
        assert where in msg


@pytest.fixture(scope="module")
def things():
    car = ridespec.FullCar.paper_ev()
    road = ridespec.Road.iso8608("A")
    profile = ridespec.synthesize(road, 300.0, 0.1, seed=1)
    return car, road, profile


CALLS = [
    ("battery.e_m", lambda c, r, p: ridespec.FullCar.paper_ev(battery=(math.nan, 0.0))),
    ("preset", lambda c, r, p: ridespec.FullCar.preset("nope")),
    ("body_mass_kg", lambda c, r, p: ridespec.FullCar.from_dict({"preset": "paper-ev", "body_mass_kg": -1})),
    ("bogus", lambda c, r, p: ridespec.FullCar.from_dict({"bogus": 1})),
    ("formulation", lambda c, r, p: c.matrices("nope")),
    ("formulation", lambda c, r, p: ridespec.frf(c, [1.0], formulation="nope")),
    ("freq_hz[1]", lambda c, r, p: ridespec.frf(c, [2.0, 1.0])),
    ("freq_hz[0]", lambda c, r, p: ridespec.frf(c, [-1.0])),
    ("freq_hz", lambda c, r, p: ridespec.frf(c, [])),
    ("freq_hz", lambda c, r, p: ridespec.frf(c, np.ones((2, 2)))),
    ("freq_hz", lambda c, r, p: ridespec.frf(c, ["a"])),
    ("outputs[1]", lambda c, r, p: ridespec.frf(c, [1.0], outputs=["heave_m", "nope"])),
    ("outputs[0]", lambda c, r, p: ridespec.response_psd(c, r, 10.0, outputs=["nope"])),
    ("outputs[0]", lambda c, r, p: ridespec.simulate(c, np.zeros((3, 4)), dt_s=1e-3, outputs=["nope"])),
    ("road_class", lambda c, r, p: ridespec.Road.iso8608("Z")),
    ("coherence", lambda c, r, p: ridespec.Road.iso8608("A", coherence="bogus")),
    ("coherence", lambda c, r, p: ridespec.Road.iso8608("A", coherence=2.0)),
    ("coherence", lambda c, r, p: ridespec.Road.iso8608("A", coherence=[1])),
    ("bound", lambda c, r, p: ridespec.Road.iso8608("A", bound="x")),
    ("band_cpm", lambda c, r, p: ridespec.Road.iso8608("A", band_cpm=(2.0, 1.0))),
    ("track_spacing_m", lambda c, r, p: ridespec.Road.iso8608("A", track_spacing_m=-1.0)),
    ("gd_n0_m3", lambda c, r, p: ridespec.Road.power_law(-1.0)),
    ("foo", lambda c, r, p: ridespec.Road.from_dict({"iso8608_class": "B", "foo": 1})),
    ("speed_mps", lambda c, r, p: ridespec.response_psd(c, r, speed_mps=-1.0)),
    ("speeds_mps[1]", lambda c, r, p: ridespec.response_rms(c, r, [1.0, -2.0])),
    ("band_hz", lambda c, r, p: ridespec.response_rms(c, r, [1.0], band_hz=(5.0, 1.0))),
    ("u", lambda c, r, p: ridespec.simulate(c, np.zeros((10, 3)), dt_s=1e-3)),
    ("u[2, 1]", lambda c, r, p: ridespec.simulate(c, np.where(np.arange(40).reshape(10, 4) == 9, np.nan, 0.0), dt_s=1e-3)),
    ("dt_s", lambda c, r, p: ridespec.simulate(c, np.zeros((10, 4)), dt_s=-1.0)),
    ("segment_m", lambda c, r, p: ridespec.welch(p, segment_m=1000.0)),
    ("overlap", lambda c, r, p: ridespec.welch(p, segment_m=10.0, overlap=1.0)),
    ("detrend", lambda c, r, p: ridespec.welch(p, detrend="x")),
    ("band_cpm", lambda c, r, p: ridespec.iso8608_fit(ridespec.welch(p, segment_m=20.0), band_cpm=(3.0, 1.0))),
    ("segment_m", lambda c, r, p: ridespec.iri(p, segment_m=-1.0)),
    ("length_m", lambda c, r, p: ridespec.synthesize(r, -1.0, 0.1)),
    ("dx_m", lambda c, r, p: ridespec.synthesize(r, 100.0, 0.0)),
    ("method", lambda c, r, p: ridespec.synthesize(r, 100.0, 0.1, method="x")),
    ("profile", lambda c, r, p: ridespec.Profile([1.0, 2.0], [1.0], 0.1)),
    ("dx_m", lambda c, r, p: ridespec.Profile([1.0, 2.0], None, -0.1)),
    ("channels", lambda c, r, p: ridespec.read_profile("x.erd", channels="x")),
    ("cases[0]", lambda c, r, p: ridespec.Study.paper().with_cases([(1,)])),
    ("cases[0].e_m", lambda c, r, p: ridespec.Study.paper().with_cases([(math.inf, 0.0)])),
    ("speeds_mps[0]", lambda c, r, p: ridespec.Study.paper().with_speeds([-1.0])),
    ("report_mps[0]", lambda c, r, p: ridespec.Study.paper().with_speeds([1.0], report_mps=[3.0])),
    ("psd_speeds", lambda c, r, p: ridespec.Study.paper().run("x")),
    ("road.iso8608_class", lambda c, r, p: ridespec.Study.from_dict({"road": {"iso8608_class": "Q"}})),
    # A value of the wrong type in a dict names its key, as in a file (the JSON position the
    # dict was turned into means nothing to the caller).
    ("road.iso8608_class", lambda c, r, p: ridespec.Road.from_dict({"iso8608_class": 3})),
    ("battery.e_m", lambda c, r, p: ridespec.FullCar.from_dict({"preset": "paper-ev", "battery": {"e_m": "far"}})),
    ("body_mass_kg", lambda c, r, p: ridespec.FullCar.from_dict({"body_mass_kg": "heavy", "preset": "paper-ev"})),
    ("cases[1].e_m", lambda c, r, p: ridespec.Study.from_dict({"cases": [{"name": "a", "e_m": 0.0, "f_m": 0.0}, {"name": "b", "e_m": "x", "f_m": 0.0}]})),
    ("speeds.list_mps[1]", lambda c, r, p: ridespec.Study.from_dict({"speeds": {"list_mps": [1.0, "fast"]}})),
    ("cases[0]", lambda c, r, p: ridespec.Study.from_dict({"cases": [{"name": "a", "e_m": 0.0}]})),
    ("table", lambda c, r, p: ridespec.Study.paper().with_speeds([5.0]).run().to_pandas("x")),
    ("set", lambda c, r, p: ridespec.Study.paper().with_speeds([5.0]).run().index("x")),
]


@pytest.mark.parametrize("key,call", CALLS, ids=[f"{i}-{k}" for i, (k, _) in enumerate(CALLS)])
def test_bad_arguments_raise_naming_the_argument(things, key, call):
    with pytest.raises(ridespec.Error) as e:
        call(*things)
    assert f"`{key}`" in str(e.value)


def test_a_dict_error_carries_no_json_position():
    with pytest.raises(ridespec.Error) as e:
        ridespec.Study.from_dict({"speeds": {"list_mps": [1.0, "fast"]}})
    assert "column" not in str(e.value) and "line" not in str(e.value), str(e.value)


def test_a_missing_file_names_the_file(tmp_path, cli):
    missing = tmp_path / "missing.toml"
    # The CLI's own message for the same missing study file is the oracle.
    expected = cli_message(cli("study", missing, "--out", tmp_path / "out", "--no-figures"))
    assert str(missing) in expected
    for f in (ridespec.read_profile, ridespec.FullCar.from_toml, ridespec.Study.from_toml):
        with pytest.raises(ridespec.Error) as e:
            f(missing)
        assert str(e.value) == expected
