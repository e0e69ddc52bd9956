"""`simulate` against scipy.signal.lsim of the state-space model built from `car.matrices()`."""

import numpy as np
import pytest
from scipy import signal

import ridespec


def state_space(car):
    M, C, K, F = car.matrices()
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, 4)), Minv @ F])
    return A, B, M, C, K, F


def road_inputs(n, dt, seed=1):
    """Smooth, seeded four-corner inputs: a few sines per corner, m."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    f = rng.uniform(0.5, 15.0, size=(4, 5))
    a = rng.uniform(0.001, 0.01, size=(4, 5))
    ph = rng.uniform(0, 2 * np.pi, size=(4, 5))
    return np.stack([(a[j, :, None] * np.sin(2 * np.pi * f[j, :, None] * t + ph[j, :, None])).sum(0) for j in range(4)], axis=1)


@pytest.mark.parametrize("dt", [1e-3, 5e-3])
def test_simulate_is_lsim_with_a_first_order_hold(car, dt):
    n = 3000
    u = road_inputs(n, dt)
    A, B, M, C, K, F = state_space(car)
    # Outputs: heave, roll, pitch (displacements) and the seat's vertical acceleration
    # z̈ + y·φ̈ − x·θ̈ at (0.1, 0.37), whose q̈ comes from the equation of motion.
    Minv = np.linalg.inv(M)
    t3 = np.array([1.0, 0.37, -0.1])
    Cy = np.zeros((4, 14))
    Cy[:3, :3] = np.eye(3)
    Cy[3, :] = t3 @ np.hstack([-Minv @ K, -Minv @ C])[:3]
    Dy = np.zeros((4, 4))
    Dy[3] = t3 @ (Minv @ F)[:3]
    # The quasi-static start of u[0]: q = K⁻¹F u0, q̇ = 0.
    x0 = np.concatenate([np.linalg.solve(K, F @ u[0]), np.zeros(7)])
    t = np.arange(n) * dt
    _, y_ref, _ = signal.lsim((A, B, Cy, Dy), u, t, X0=x0, interp=True)
    y = ridespec.simulate(car, u, dt_s=dt, outputs=["heave_m", "roll_rad", "pitch_rad", "seat_acc_m_s2"])
    assert y.shape == (n, 4)
    for i in range(4):
        scale = np.abs(y_ref[:, i]).max()
        np.testing.assert_allclose(y[:, i], y_ref[:, i], rtol=0, atol=1e-7 * scale)


def test_a_constant_road_leaves_the_car_at_rest(car):
    u = np.full((500, 4), 0.02)
    y = ridespec.simulate(car, u, dt_s=1e-3)
    # Quasi-static: heave is the static share of a uniform 2 cm lift, and nothing moves.
    np.testing.assert_allclose(y, np.broadcast_to(y[0], y.shape), atol=1e-15)
    assert np.isclose(y[0, 0], 0.02, rtol=1e-9)


def test_simulate_reads_a_fortran_ordered_or_integer_array(car):
    u = np.asfortranarray(road_inputs(200, 1e-3))
    a = ridespec.simulate(car, u, dt_s=1e-3)
    b = ridespec.simulate(car, np.ascontiguousarray(u), dt_s=1e-3)
    np.testing.assert_array_equal(a, b)
    assert ridespec.simulate(car, np.zeros((10, 4), dtype=int), dt_s=1e-3).shape == (10, 3)
    assert ridespec.simulate(car, np.zeros((0, 4)), dt_s=1e-3).shape == (0, 3)
