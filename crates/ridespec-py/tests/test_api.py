"""The package's surface: the stubs describe the compiled functions as they are, the docstrings
read in `help()`, and the engine runs with the GIL released."""

import ast
import inspect
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import ridespec

STUBS = Path(ridespec.__file__).with_name("_ridespec.pyi")


def stub_functions():
    """`name → [(parameter, default source or None)]` of every top-level def of the stubs."""
    tree = ast.parse(STUBS.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            defaults = [None] * (len(a.args) - len(a.defaults)) + [ast.unparse(d) for d in a.defaults]
            out[node.name] = [(p.arg, d) for p, d in zip(a.args, defaults)]
    return out


def runtime_parameters(f):
    sig = inspect.signature(f)
    return [
        (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
        for p in sig.parameters.values()
    ]


def test_the_stubs_name_every_exported_function_with_its_runtime_signature():
    stubs = stub_functions()
    exported = [n for n in ridespec.__all__ if inspect.isbuiltin(getattr(ridespec, n))]
    assert set(exported) == set(stubs), (sorted(exported), sorted(stubs))
    for name in exported:
        got = runtime_parameters(getattr(ridespec, name))
        # The stub writes defaults as source (`'consistent'` and "consistent" alike).
        want = [(p, None if d is None else repr(ast.literal_eval(d))) for p, d in stubs[name]]
        assert got == want, f"{name}: runtime {got}, stub {want}"


def test_the_issues_contract_names_exist_with_their_shapes(tmp_path):
    car = ridespec.FullCar.paper_ev(battery=(0.3, -0.2))
    M, C, K, F = car.matrices()
    assert (M.shape, C.shape, K.shape, F.shape) == ((7, 7), (7, 7), (7, 7), (7, 4))
    m = ridespec.modes(car)
    assert len(m.freq_hz) == len(m.damping_ratio) == len(m.dominant_dof) == m.shapes.shape[1]
    f = np.geomspace(0.01, 200, 2048)
    H = ridespec.frf(car, f, outputs=["heave_m", "roll_rad", "pitch_rad"])
    assert H.shape == (2048, 3, 4) and np.iscomplexobj(H)
    road = ridespec.Road.iso8608("A", coherence="isotropic")
    S = ridespec.response_psd(car, road, speed_mps=20.0, freq_hz=f, outputs=["heave_m", "seat_acc_m_s2"])
    assert S.shape == (2048, 2)
    prof = ridespec.synthesize(road, 2000.0, 0.05, seed=1)
    w = ridespec.welch(prof, segment_m=204.8)
    for a in (w.n_cpm, w.gll_m3, w.grr_m3, w.glr_m3, w.coherence):
        assert a.shape == w.n_cpm.shape
    assert set(ridespec.iso8608_fit(w)) == {"left", "right"}
    assert ridespec.iri(prof, segment_m=100.0).right_m_per_km > 0
    u = np.zeros((100, 4))
    assert ridespec.simulate(car, u, dt_s=1e-3, outputs=["heave_m"]).shape == (100, 1)
    assert prof.left_m.shape == prof.right_m.shape and prof.dx_m == 0.05


@pytest.mark.parametrize(
    "f",
    [ridespec.frf, ridespec.modes, ridespec.response_psd, ridespec.simulate, ridespec.welch, ridespec.read_profile],
)
def test_help_shows_the_signature_and_a_description(f):
    text = f.__doc__ or ""
    assert len(text.split()) >= 15, text
    assert inspect.signature(f).parameters


def test_the_gil_is_released_while_the_engine_computes(car):
    """A Python thread keeps running while another thread is inside `simulate`: if the call held
    the GIL, the watcher could not tick for the whole computation."""
    u = np.zeros((200_000, 4))
    t0 = time.perf_counter()
    ridespec.simulate(car, u, dt_s=1e-3)
    once = time.perf_counter() - t0
    # Enough rows for about half a second of computation (at most 4 million, 128 MB).
    n = int(min(4_000_000, max(200_000, 200_000 * 0.5 / max(once, 1e-6))))
    u = np.zeros((n, 4))
    for attempt in range(3):
        span = {}

        def work():
            span["start"] = time.perf_counter()
            ridespec.simulate(car, u, dt_s=1e-3)
            span["end"] = time.perf_counter()

        ticks = []
        t = threading.Thread(target=work)
        t.start()
        while t.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0.001)
        t.join()
        a, b = span["start"], span["end"]
        inside = [x for x in ticks if a < x < b]
        gaps = np.diff([a] + inside + [b])
        # Held, the GIL would leave one gap as long as the whole call.
        if b - a > 0.05 and gaps.max() < 0.5 * (b - a):
            return
    pytest.fail(f"the watcher thread stalled for {gaps.max():.3f} s of a {b - a:.3f} s call")
