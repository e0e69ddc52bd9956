"""`frf` and `modes` against a direct solve of the matrices `car.matrices()` returns."""

import numpy as np
import pytest

import ridespec


def direct_frf(car, f, formulation="consistent"):
    """H(f) = (K − ω²M + jωC)⁻¹F by numpy.linalg.solve, (len(f), 7, 4)."""
    M, C, K, F = car.matrices(formulation)
    w = 2 * np.pi * np.asarray(f)
    D = K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    return np.linalg.solve(D, np.broadcast_to(F, D.shape[:1] + F.shape).astype(complex))


@pytest.mark.parametrize("formulation", ["consistent", "paper-as-printed"])
def test_frf_of_the_body_dofs_is_the_direct_solve(car, formulation):
    f = np.geomspace(0.01, 200, 2048)
    H = ridespec.frf(car, f, outputs=["heave_m", "roll_rad", "pitch_rad"], formulation=formulation)
    assert H.shape == (2048, 3, 4) and H.dtype == np.complex128
    ref = direct_frf(car, f, formulation)[:, :3, :]
    np.testing.assert_allclose(H, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_frf_of_derived_quantities_is_the_rows_applied_to_the_direct_solve(car):
    f = np.linspace(0.5, 30.0, 300)
    names = ["seat_acc_m_s2", "suspension_travel_fl_m", "tyre_force_rr_n", "wheel_acc_fr_m_s2"]
    H = ridespec.frf(car, f, outputs=names)
    Q = direct_frf(car, f)
    w = 2 * np.pi * f
    x, y = 0.1, 0.37  # the default seat point
    t = np.array([1.0, y, -x])
    seat = -(w**2)[:, None] * np.einsum("i,kij->kj", t, Q[:, :3, :])
    # FL is corner 2: body side t_2·[z, φ, θ] (a = 1.4, d = 0.8) minus wheel 2.
    t2 = np.array([1.0, 0.8, -1.4])
    travel = np.einsum("i,kij->kj", t2, Q[:, :3, :]) - Q[:, 4, :]
    kt = car.to_dict()["tyre_stiffness_n_per_m"][2]
    unit = np.zeros(4)
    unit[2] = 1.0
    tyre = kt * (unit[None, :] - Q[:, 5, :])
    wheel_acc = -(w**2)[:, None] * Q[:, 3, :]
    for i, ref in enumerate([seat, travel, tyre, wheel_acc]):
        np.testing.assert_allclose(H[:, i, :], ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_frf_takes_lists_and_returns_the_default_outputs(car):
    H = ridespec.frf(car, [1.0, 2.0, 3.0])
    assert H.shape == (3, 3, 4)


def test_modes_are_the_eigenvalues_of_the_state_matrix(car):
    M, C, K, _ = car.matrices()
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 0]
    ref = np.sort(np.abs(lam) / (2 * np.pi))
    m = ridespec.modes(car)
    assert len(m) == 7
    np.testing.assert_allclose(m.freq_hz, ref, rtol=1e-9)
    np.testing.assert_allclose(np.sort(m.damping_ratio), np.sort(-lam.real / np.abs(lam)), rtol=1e-9)
    # Each shape solves (λ²M + λC + K)v = 0 and has its largest component 1.
    for i, l in enumerate(m.eigenvalues):
        v = m.shapes[:, i]
        r = (l**2 * M + l * C + K) @ v
        assert np.abs(r).max() <= 1e-8 * np.abs(K).max()
        assert np.isclose(np.abs(v).max(), 1.0)
    assert m.dominant_dof[:3] == ["heave", "roll", "pitch"]
    assert np.allclose(np.polyval(m.charpoly, m.eigenvalues), 0, atol=1e-6 * np.abs(m.charpoly).max())


def test_matrices_are_symmetric_and_static_equilibrium_balances_the_weights(car):
    M, C, K, F = car.matrices()
    assert M.shape == C.shape == K.shape == (7, 7) and F.shape == (7, 4)
    for X in (M, C, K):
        np.testing.assert_array_equal(X, X.T)
    q = car.static_equilibrium()
    np.testing.assert_allclose(K @ q, car.gravity_load(), rtol=1e-12, atol=1e-9)
    assert car.dofs == ["heave", "roll", "pitch", "wheel_fr", "wheel_fl", "wheel_rr", "wheel_rl"]
    assert len(car.inputs) == 4
    assert "seat_acc_m_s2" in car.outputs


def test_with_battery_moves_the_battery_mass_terms():
    a = ridespec.FullCar.paper_ev()
    b = a.with_battery(0.6, 0.0)
    assert b.battery == (0.6, 0.0) and a.battery == (0.0, 0.0)
    Ma, Mb = a.matrices()[0], b.matrices()[0]
    mb = a.battery_mass_kg
    # docs/conventions.md#battery: M[z,θ] = −Mb·e, M[θ,θ] = Iyy + Mb·e².
    assert np.isclose(Mb[0, 2] - Ma[0, 2], -mb * 0.6)
    assert np.isclose(Mb[2, 2] - Ma[2, 2], mb * 0.36)
    assert ridespec.FullCar.paper_ev(battery=(0.6, 0.0)) == b
    assert ridespec.FullCar.from_dict(b.to_dict()) == b
