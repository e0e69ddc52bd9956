"""`welch` against scipy.signal.welch and csd with the same settings; profiles, synthesis, IRI."""

import numpy as np
import pytest
from scipy import signal

import ridespec


@pytest.fixture(scope="module")
def profile():
    road = ridespec.Road.iso8608("B", coherence="isotropic")
    return ridespec.synthesize(road, 1000.0, 0.05, seed=8608)


@pytest.mark.parametrize("segment_m,overlap,detrend", [(51.2, 0.5, "linear"), (40.0, 0.25, "mean"), (25.6, 0.0, "none")])
def test_welch_is_scipy_welch_and_csd(profile, segment_m, overlap, detrend):
    w = ridespec.welch(profile, segment_m=segment_m, overlap=overlap, detrend=detrend)
    dx = profile.dx_m
    m = int(round(segment_m / dx))
    step = int(round(m * (1 - overlap)))
    kw = dict(fs=1 / dx, window="hann", nperseg=m, noverlap=m - step, detrend={"linear": "linear", "mean": "constant", "none": False}[detrend])
    n, gll = signal.welch(profile.left_m, **kw)
    _, grr = signal.welch(profile.right_m, **kw)
    # scipy's csd(x, y) averages conj(X)·Y; ridespec's G_LR ∝ E[L·R*] is csd(right, left).
    _, glr = signal.csd(profile.right_m, profile.left_m, **kw)
    np.testing.assert_allclose(w.n_cpm, n, rtol=1e-12)
    for mine, ref in [(w.gll_m3, gll), (w.grr_m3, grr), (w.glr_m3, glr)]:
        np.testing.assert_allclose(mine, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    # The coherence is a ratio of spectra: compare it where the road has power (the synthesised
    # road is band-limited to 0.011–2.83 cycles/m; beyond, both are rounding noise).
    band = (n > 0.011) & (n < 2.83)
    np.testing.assert_allclose(w.coherence[band], (glr / np.sqrt(gll * grr))[band], rtol=1e-8)
    _, msc = signal.coherence(profile.right_m, profile.left_m, **kw)
    np.testing.assert_allclose(w.msc[band], msc[band], rtol=1e-8)
    assert w.segment_samples == m


def test_profile_round_trips_through_an_erd_file_and_the_cli_reads_it_the_same(tmp_path, cli):
    erd = tmp_path / "b.erd"
    r = cli("road", "synth", "--class", "B", "--length-m", "500", "--dx-m", "0.1", "--seed", "3", "--out", erd)
    assert r.returncode == 0, r.stderr
    p = ridespec.read_profile(erd)
    assert p.dx_m == pytest.approx(0.1) and len(p) == 5000 and not p.single_track
    assert len(p.sha256) == 64
    # The CLI's IRI of the same file (iri.csv: per segment, then whole-track rows) against the
    # package's: the same engine through the other door, so the values are the same.
    r = cli("road", "iri", erd, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    import csv

    rows = list(csv.DictReader(open(tmp_path / "iri.csv")))
    iri = ridespec.iri(p, segment_m=100.0)
    whole = {row["track"]: float(row["iri_m_per_km"]) for row in rows[-2:]}
    assert whole == {"right": iri.right_m_per_km, "left": iri.left_m_per_km}
    right = [float(row["iri_m_per_km"]) for row in rows[:-2] if row["track"] == "right"]
    np.testing.assert_array_equal(right, iri.right_segments_m_per_km)


def test_synthesis_is_seeded_and_realises_its_class():
    road = ridespec.Road.iso8608("C")
    a = ridespec.synthesize(road, 2000.0, 0.05, seed=1)
    b = ridespec.synthesize(road, 2000.0, 0.05, seed=1)
    c = ridespec.synthesize(road, 2000.0, 0.05, seed=2)
    np.testing.assert_array_equal(a.left_m, b.left_m)
    assert not np.array_equal(a.left_m, c.left_m)
    fit = ridespec.iso8608_fit(ridespec.welch(a, segment_m=204.8))
    assert fit["left"].iso_class == "C" and fit["right"].iso_class == "C"
    assert fit["left"].waviness == pytest.approx(2.0, abs=0.15)


def test_iri_of_a_straight_ramp_is_its_slope_change_free_zero():
    # A constant slope excites nothing: the Golden Car's rectified slope is zero.
    x = np.arange(0, 400, 0.25)
    p = ridespec.Profile(0.01 * x, 0.01 * x, 0.25)
    r = ridespec.iri(p, segment_m=100.0)
    assert abs(r.right_m_per_km) < 1e-9 and abs(r.left_m_per_km) < 1e-9
    assert len(r.start_m) == len(r.right_segments_m_per_km) >= 3


def test_road_spectra_follow_iso8608():
    road = ridespec.Road.iso8608("A", coherence="independent")
    n = np.array([0.05, 0.1, 1.0, 5.0])
    grr, gll, glr = road.spatial(n)
    # Class A mean: Gd(n0) = 16e-6 m³ at n0 = 0.1 cycles/m, w = 2; zero outside 0.011–2.83.
    np.testing.assert_allclose(grr[:3], 16e-6 * (n[:3] / 0.1) ** -2, rtol=1e-12)
    assert grr[3] == 0.0 and np.all(glr == 0)
    np.testing.assert_array_equal(grr, gll)


def test_response_psd_integrates_to_response_rms(car):
    road = ridespec.Road.iso8608("A", coherence="isotropic")
    f = np.geomspace(0.01, 200, 2048)
    S = ridespec.response_psd(car, road, speed_mps=20.0, freq_hz=f, outputs=["heave_m", "seat_acc_m_s2"])
    assert S.shape == (2048, 2)
    rms = ridespec.response_rms(car, road, [20.0], freq_hz=f, outputs=["heave_m", "seat_acc_m_s2"])
    np.testing.assert_allclose(np.sqrt(np.trapezoid(S, f, axis=0)), rms[0], rtol=1e-10)


def test_response_psd_is_h_guu_h_from_the_direct_frf(car):
    """G_y = Σ_ij h_i G_uu[i, j] conj(h_j) with G_uu written from the road's spatial spectra
    (docs/conventions.md#input-matrix): the rear inputs see the front ones delayed by L/v."""
    road = ridespec.Road.iso8608("B", coherence="isotropic")
    v = 15.0
    f = np.geomspace(0.05, 40, 400)
    S = ridespec.response_psd(car, road, speed_mps=v, freq_hz=f, outputs=["pitch_rad"])[:, 0]
    H = ridespec.frf(car, f, outputs=["pitch_rad"])[:, 0, :]
    grr, gll, glr = road.spatial(f / v)
    grr, gll, glr = grr / v, gll / v, glr / v
    tau = car.wheelbase_m / v
    track = ["R", "L", "R", "L"]  # FR, FL, RR, RL
    front = [True, True, False, False]
    G = {("R", "R"): grr, ("L", "L"): gll, ("L", "R"): glr, ("R", "L"): np.conj(glr)}
    ref = np.zeros(len(f))
    for i in range(4):
        for j in range(4):
            g = G[(track[i], track[j])].astype(complex)
            if front[i] and not front[j]:
                g = g * np.exp(2j * np.pi * f * tau)
            elif front[j] and not front[i]:
                g = g * np.exp(-2j * np.pi * f * tau)
            ref += (H[:, i] * g * np.conj(H[:, j])).real
    np.testing.assert_allclose(S, ref, rtol=1e-8, atol=1e-12 * ref.max())
