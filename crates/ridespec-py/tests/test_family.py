"""The model family from Python (docs/models.md): the full car with payloads, a mounted battery
and a seat, the quarter car, the half car and general TOML models.

Oracles: a direct solve of each model's own `matrices()` with numpy.linalg.solve; the mount
deflection and force written out from SPEC §10 (docs/conventions.md#mounted-battery); the
quarter car's closed-form receptances; scipy.signal.lsim of the state-space model; the
trapezoid integral of |H|²·G_road; the CLI's messages for the same bad files.
"""

from pathlib import Path

import numpy as np
import pytest
from scipy import signal

import ridespec

REPO = Path(__file__).resolve().parents[3]
MODELS = REPO / "examples" / "models"


def direct_frf(model, f):
    """H(f) = (K − ω²M + jωC)⁻¹(F + jωF_c) by numpy.linalg.solve, (len(f), n, m)."""
    M, C, K, F = model.matrices()
    Fc = model.input_damping() if hasattr(model, "input_damping") else np.zeros_like(F)
    w = 2 * np.pi * np.asarray(f)
    D = K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    rhs = F[None] + 1j * w[:, None, None] * Fc[None]
    return np.linalg.solve(D, rhs)


def mounted_car():
    """The 11-DoF car: paper-ev-mounted moved off centre, a seat and two payloads."""
    return (
        ridespec.FullCar.paper_ev_mounted(battery=(0.3, -0.2))
        .with_seat()
        .with_payload("driver", 75.0, 0.1, 0.37)
        .with_payload("cargo", 50.0, -2.0, 0.0)
    )


def members():
    return {
        "mounted": mounted_car(),
        "quarter": ridespec.QuarterCar(),
        "half": ridespec.HalfCar(battery_e_m=0.4),
        "general-full": ridespec.read_vehicle(MODELS / "full_car.toml"),
        "general-mounted": ridespec.GeneralModel.from_toml(MODELS / "mounted_battery.toml"),
        "general-quarter": ridespec.read_vehicle(MODELS / "quarter_car.toml"),
    }


@pytest.mark.parametrize("name", list(members()))
def test_frf_of_every_dof_is_the_direct_solve_of_its_matrices(name):
    model = members()[name]
    f = np.geomspace(0.1, 60.0, 300)
    dofs = model.dofs
    M = model.matrices()[0]
    assert M.shape == (len(dofs), len(dofs))
    # Every DoF's displacement, by its name with the unit the model gives it.
    names = [o for o in model.outputs if any(o in (d + "_m", d + "_rad") for d in dofs)]
    if isinstance(model, ridespec.FullCar):
        wheels = ["wheel_fr", "wheel_fl", "wheel_rr", "wheel_rl"]
        names = ["heave_m", "roll_rad", "pitch_rad", "pack_m", "pack_roll_rad", "pack_pitch_rad",
                 "seat_mass_m"] + [w + "_m" for w in wheels]
        index = [dofs.index(d) for d in ["heave", "roll", "pitch", "pack_heave", "pack_roll",
                                         "pack_pitch", "seat"] + wheels]
    else:
        index = [dofs.index(n.rsplit("_", 1)[0]) for n in names]
    assert len(names) == len(dofs)
    H = ridespec.frf(model, f, outputs=names)
    assert H.shape == (len(f), len(names), len(model.inputs))
    ref = direct_frf(model, f)[:, index, :]
    np.testing.assert_allclose(H, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    # The default outputs are the model's first DoFs' displacements.
    assert ridespec.frf(model, f[:3]).shape[2] == len(model.inputs)


def test_mount_deflection_and_force_are_the_pack_minus_the_body_point():
    car = mounted_car()
    f = np.linspace(0.5, 40.0, 200)
    Q = direct_frf(car, f)
    dofs = car.dofs
    body = Q[:, [dofs.index(d) for d in ("heave", "roll", "pitch")], :]
    pack = Q[:, [dofs.index(d) for d in ("pack_heave", "pack_roll", "pack_pitch")], :]
    e, f_ = car.battery
    w = 2 * np.pi * f
    mounts = car.battery_mounts["mounts"]
    assert len(mounts) == 4
    names = []
    refs = []
    for m in mounts:
        x, y = m["x_m"], m["y_m"]
        tb = np.array([1.0, y, -x])
        tc = np.array([1.0, f_ + y, -(e + x)])
        s = np.einsum("i,kij->kj", tb, pack) - np.einsum("i,kij->kj", tc, body)
        k, c = m["stiffness_n_per_m"], m["damping_n_s_per_m"]
        names += [f"mount_deflection_{m['name']}_m", f"mount_force_{m['name']}_n"]
        refs += [s, (k + 1j * w[:, None] * c) * s]
    H = ridespec.frf(car, f, outputs=names)
    for i, ref in enumerate(refs):
        np.testing.assert_allclose(H[:, i, :], ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_quarter_car_frf_is_the_closed_form():
    qc = ridespec.QuarterCar(sprung_mass_kg=380.0, tyre_damping_n_s_per_m=150.0)
    p = qc.to_dict()
    ms, mu = p["sprung_mass_kg"], p["unsprung_mass_kg"]
    ks, cs = p["spring_n_per_m"], p["damper_n_s_per_m"]
    kt, ct = p["tyre_stiffness_n_per_m"], p["tyre_damping_n_s_per_m"]
    assert (ms, ct) == (380.0, 150.0)
    f = np.geomspace(0.05, 100.0, 400)
    w = 2 * np.pi * f
    S = ks + 1j * w * cs
    T = kt + 1j * w * ct
    A = S - w**2 * ms
    delta = A * (S + T - w**2 * mu) - S**2
    H = ridespec.frf(qc, f, outputs=["body_m", "wheel_m", "body_acc_m_s2", "tyre_force_n"])
    zs, zu = T * S / delta, T * A / delta
    for i, ref in enumerate([zs, zu, -(w**2) * zs, T * (1 - zu)]):
        np.testing.assert_allclose(H[:, i, 0], ref, rtol=1e-9)


def test_quarter_car_rms_is_the_integral_of_the_road_through_the_closed_form():
    qc = ridespec.QuarterCar()
    road = ridespec.Road.iso8608("C")
    f = np.geomspace(0.05, 80.0, 3000)
    v = 20.0
    rms = ridespec.response_rms(qc, road, [v], freq_hz=f, outputs=["body_acc_m_s2"])
    H = ridespec.frf(qc, f, outputs=["body_acc_m_s2"])[:, 0, 0]
    grr, _, _ = road.spatial(f / v)
    g = np.abs(H) ** 2 * grr / v
    ref = np.sqrt(np.sum(0.5 * (g[1:] + g[:-1]) * np.diff(f)))
    assert rms.shape == (1, 1)
    np.testing.assert_allclose(rms[0, 0], ref, rtol=1e-9)
    psd = ridespec.response_psd(qc, road, v, freq_hz=f, outputs=["body_acc_m_s2"])
    np.testing.assert_allclose(psd[:, 0], g, rtol=1e-9, atol=1e-12 * g.max())


def test_half_car_modes_are_the_eigenvalues_of_its_state_matrix():
    hc = ridespec.HalfCar()
    M, C, K, _ = hc.matrices()
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    lam = np.linalg.eigvals(A)
    ref = np.sort(np.abs(lam[lam.imag > 0]) / (2 * np.pi))
    m = ridespec.modes(hc)
    assert len(m) == 4 and m.dofs == ["heave", "pitch", "wheel_f", "wheel_r"]
    np.testing.assert_allclose(m.freq_hz, ref, rtol=1e-9)


def test_simulate_of_the_mounted_car_is_lsim():
    car = mounted_car()
    M, C, K, F = car.matrices()
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, 4)), Minv @ F])
    dofs = car.dofs
    mount = car.battery_mounts["mounts"][1]
    e, f_ = car.battery
    x, y = mount["x_m"], mount["y_m"]
    # Outputs: pack heave, the body heave, the seat mass, mount fl's deflection and force
    # k·s + c·ṡ (s = t_bᵀ q_pack − t_cᵀ q_body), and the pack's acceleration from the equation
    # of motion.
    d = np.zeros(n)
    d[[dofs.index(k) for k in ("pack_heave", "pack_roll", "pack_pitch")]] = [1.0, y, -x]
    d[[dofs.index(k) for k in ("heave", "roll", "pitch")]] -= [1.0, f_ + y, -(e + x)]
    Cy = np.zeros((6, 2 * n))
    Cy[0, dofs.index("pack_heave")] = 1.0
    Cy[1, dofs.index("heave")] = 1.0
    Cy[2, dofs.index("seat")] = 1.0
    Cy[3, :n] = d
    Cy[4, :n] = mount["stiffness_n_per_m"] * d
    Cy[4, n:] = mount["damping_n_s_per_m"] * d
    Cy[5] = A[n + dofs.index("pack_heave")]
    Dy = np.zeros((6, 4))
    Dy[5] = B[n + dofs.index("pack_heave")]
    dt, steps = 1e-3, 2000
    rng = np.random.default_rng(7)
    t = np.arange(steps) * dt
    fr = rng.uniform(0.5, 30.0, size=(4, 6))
    amp = rng.uniform(0.001, 0.005, size=(4, 6))
    ph = rng.uniform(0, 2 * np.pi, size=(4, 6))
    u = np.stack([(amp[j, :, None] * np.sin(2 * np.pi * fr[j, :, None] * t + ph[j, :, None])).sum(0)
                  for j in range(4)], axis=1)
    x0 = np.concatenate([np.linalg.solve(K, F @ u[0]), np.zeros(n)])
    _, y_ref, _ = signal.lsim((A, B, Cy, Dy), u, t, X0=x0, interp=True)
    names = ["pack_m", "heave_m", "seat_mass_m", f"mount_deflection_{mount['name']}_m",
             f"mount_force_{mount['name']}_n", "pack_acc_m_s2"]
    out = ridespec.simulate(car, u, dt_s=dt, outputs=names)
    assert out.shape == (steps, 6)
    for i in range(6):
        scale = np.abs(y_ref[:, i]).max()
        np.testing.assert_allclose(out[:, i], y_ref[:, i], rtol=0, atol=1e-7 * scale, err_msg=names[i])


def test_simulate_takes_one_column_per_input_of_the_model():
    hc = ridespec.HalfCar()
    assert hc.inputs == ["u_f", "u_r"]
    y = ridespec.simulate(hc, np.full((300, 2), 0.01), dt_s=1e-3, outputs=["heave_m"])
    # A uniform 1 cm lift of both axles lifts the body by 1 cm and nothing moves.
    np.testing.assert_allclose(y, 0.01, rtol=1e-9)
    with pytest.raises(ridespec.Error, match=r"`u`.*\(n, 2\).*u_f, u_r"):
        ridespec.simulate(hc, np.zeros((10, 4)), dt_s=1e-3)


def test_payloads_add_their_mass_and_weight():
    base = ridespec.FullCar.paper_ev()
    car = base.with_payload("driver", 75.0, 0.1, 0.37)
    assert car.payloads == [("driver", 75.0, 0.1, 0.37)]
    dM = car.matrices()[0] - base.matrices()[0]
    t = np.array([1.0, 0.37, -0.1])
    np.testing.assert_allclose(dM[:3, :3], 75.0 * np.outer(t, t), atol=1e-12)
    np.testing.assert_allclose(car.gravity_load()[:3] - base.gravity_load()[:3], -75.0 * 9.81 * t, atol=1e-9)
    assert car.without_payloads() == base
    assert ridespec.FullCar.from_dict(car.to_dict()) == car


def test_the_mounted_family_has_its_dofs_and_stiff_mounts_tend_to_the_rigid_battery():
    car = ridespec.FullCar.paper_ev_mounted()
    assert car.model == "full-car-mounted-battery" and len(car.dofs) == 10
    assert car.with_seat().model == "full-car-mounted-battery-seat"
    assert car.with_seat().without_seat() == car
    assert ridespec.FullCar.preset("paper-ev-mounted") == car
    stiff = car.with_battery_mounts(
        mounts=[(m["name"], m["x_m"], m["y_m"], 1e4 * m["stiffness_n_per_m"], m["damping_n_s_per_m"])
                for m in car.battery_mounts["mounts"]]
    )
    rigid = car.rigid_battery()
    assert rigid.model == "full-car" and rigid.battery_mounts is None
    f = np.geomspace(0.2, 15.0, 40)
    a = ridespec.frf(stiff, f)
    b = ridespec.frf(rigid, f)
    np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-4 * np.abs(b).max())


def test_read_vehicle_gives_the_class_the_file_names(tmp_path):
    quarter = tmp_path / "quarter.toml"
    quarter.write_text('model = "quarter-car"\nsprung_mass_kg = 300.0\n')
    q = ridespec.read_vehicle(quarter)
    assert isinstance(q, ridespec.QuarterCar) and q == ridespec.QuarterCar(sprung_mass_kg=300.0)
    assert ridespec.QuarterCar.from_toml(quarter) == q
    half = tmp_path / "half.toml"
    half.write_text('[vehicle]\nmodel = "half-car"\nbattery_e_m = 0.5\n')
    assert ridespec.read_vehicle(half) == ridespec.HalfCar(battery_e_m=0.5)
    with pytest.raises(ridespec.Error, match="`model`"):
        ridespec.GeneralModel.from_toml(quarter)
    with pytest.raises(ridespec.Error, match="`model`"):
        ridespec.HalfCar.from_toml(quarter)
    assert isinstance(ridespec.read_vehicle(MODELS / "quarter_car.toml"), ridespec.GeneralModel)
    study = tmp_path / "study.toml"
    study.write_text('[vehicle]\npreset = "paper-ev"\nmodel = "full-car-seat"\n[speeds]\nlist_mps = [10.0]\n')
    car = ridespec.read_vehicle(study)
    assert isinstance(car, ridespec.FullCar) and car.model == "full-car-seat"
    assert car == ridespec.FullCar.paper_ev().with_seat()
    g = ridespec.read_vehicle(MODELS / "full_car_mounted.toml")
    assert isinstance(g, ridespec.GeneralModel) and g.model == "general"
    assert g.dofs[:6] == ["body_heave", "body_roll", "body_pitch", "pack_heave", "pack_roll", "pack_pitch"]
    assert "mount_force_fl_n" in g.outputs
    # The general description and the builder have the same modes (the same matrices, their
    # DoFs in another order).
    np.testing.assert_allclose(ridespec.modes(g).freq_hz,
                               ridespec.modes(ridespec.FullCar.paper_ev_mounted()).freq_hz, rtol=1e-9)


BAD_MODEL_FILES = [
    ('model = "quarter-car"\nsprung_mass_kg = -3.0\n', "sprung_mass_kg"),
    ('model = "half-car"\nspring_n_per_m = [25000.0]\n', None),
    ('model = "general"\n[[bodies]]\nname = "body"\nmass_kg = 0.0\nroll_inertia_kg_m2 = 1.0\n'
     'pitch_inertia_kg_m2 = 1.0\n', "bodies[0].mass_kg"),
]


@pytest.mark.parametrize("text,key", BAD_MODEL_FILES)
def test_bad_model_files_raise_the_clis_message(tmp_path, cli, text, key):
    path = tmp_path / "model.toml"
    path.write_text(text)
    with pytest.raises(ridespec.Error) as e:
        ridespec.read_vehicle(path)
    msg = str(e.value)
    r = cli("modes", "--vehicle", path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert msg == r.stderr[len("error: "):].strip()
    assert msg.startswith(f"{path}:")
    if key:
        assert f"`{key}`" in msg


@pytest.mark.parametrize(
    "call,key",
    [
        (lambda: ridespec.QuarterCar(sprung_mass_kg=-1.0), "sprung_mass_kg"),
        (lambda: ridespec.QuarterCar(sprung_mass=1.0), "sprung_mass"),
        (lambda: ridespec.HalfCar(a_m=-1.0), "a_m"),
        (lambda: ridespec.HalfCar(b_m=float("nan")), "b_m"),
        (lambda: ridespec.QuarterCar(spring_n_per_m="stiff"), "spring_n_per_m"),
        (lambda: ridespec.HalfCar(wheel_mass_kg=[45.0]), "wheel_mass_kg"),
        (lambda: ridespec.FullCar.from_dict({"preset": "paper-ev", "body_mass_kg": "heavy"}), "body_mass_kg"),
        (lambda: ridespec.FullCar.from_dict({"preset": "paper-ev", "a_m": float("inf")}), "a_m"),
        (lambda: ridespec.FullCar.paper_ev().with_payload("a b", 1.0, 0.0, 0.0), "payload[0].name"),
        (lambda: ridespec.FullCar.paper_ev().with_payload("p", 1.0, 0.0, 0.0).with_payload("p", 2.0, 0.0, 0.0),
         "payload[1].name"),
        (lambda: ridespec.FullCar.paper_ev().with_payload("p", -1.0, 0.0, 0.0), "payload[0].mass_kg"),
        (lambda: ridespec.FullCar.paper_ev().with_battery_mounts(mounts=[("a", 0, 0, 1e5), ("b", 1, 0, 1e5)]),
         "battery.mounts"),
        (lambda: ridespec.FullCar.paper_ev().with_battery_mounts(mounts=[("a", 0, 0, 1e5), ("b", 1, 0, 1e5), ("c", 0, 1, -1.0)]),
         "battery.mounts[2].stiffness_n_per_m"),
        (lambda: ridespec.FullCar.paper_ev().with_battery_mounts(mounts=[{"name": "a", "x_m": 0.0}]), "mounts[0]"),
        (lambda: ridespec.FullCar.paper_ev().with_battery_mounts(mounts=[3]), "mounts[0]"),
        (lambda: ridespec.FullCar.paper_ev().with_battery_mounts(roll_inertia_kg_m2=0.0), "battery.roll_inertia_kg_m2"),
        (lambda: ridespec.FullCar.paper_ev().with_seat(mass_kg=0.0), "seat.mass_kg"),
        (lambda: ridespec.frf(ridespec.QuarterCar(), [1.0], outputs=["heave_m"]), "outputs[0]"),
        (lambda: ridespec.frf(ridespec.QuarterCar(), [1.0], formulation="paper-as-printed"), "formulation"),
        (lambda: ridespec.modes("paper-ev"), "car"),
        (lambda: ridespec.QuarterCar.from_toml(MODELS / "full_car.toml"), "model"),
        (lambda: ridespec.GeneralModel.from_dict({"bodies": [{"name": "body"}]}), "mass_kg"),
    ],
)
def test_bad_arguments_raise_naming_the_key(call, key):
    with pytest.raises(ridespec.Error) as e:
        call()
    assert f"`{key}`" in str(e.value), str(e.value)
