"""The linear algebra of the control law (Eqs. 8, 10, 11), the bounded QP and the T differences."""

import numpy as np
import pytest

from aeroelastic.control.inputs import ControlInputs
from aeroelastic.control.law import (
    bounded_optimal_input,
    input_weights,
    optimal_input,
    perturbed_inputs,
    quadratic_index,
    transfer_matrix,
    vibration_weights,
)
from aeroelastic.errors import InputError

RNG = np.random.default_rng(20261213)


def _problem(n_u, n_z=12):
    z0 = RNG.normal(size=n_z) * np.repeat([1.0, 2.0, 0.5, 40.0, 40.0, 55.0], 2)[:n_z]
    return RNG.normal(size=(n_z, n_u)) * np.abs(z0)[:, None], z0


def test_baseline_index_is_100_in_any_units():
    z0 = RNG.normal(size=12)
    w_z = vibration_weights(z0)
    assert quadratic_index(z0, w_z) == pytest.approx(100.0, rel=1e-14)  # rounding only
    # per-component normalisation: rescaling a component (a change of units) changes nothing
    scale = np.repeat([4.45, 1.0, 3.0, 1.36, 0.2, 7.0], 2)
    z = RNG.normal(size=12)
    assert quadratic_index(scale * z, vibration_weights(scale * z0)) == pytest.approx(
        quadratic_index(z, w_z), rel=1e-13
    )
    # one component halved in amplitude leaves 100/6 (3/4) less
    half = z0.copy()
    half[4:6] *= 0.5
    assert quadratic_index(half, w_z) == pytest.approx(100.0 - 100.0 / 6.0 * 0.75, rel=1e-13)


def test_zero_baseline_component_is_a_clear_error():
    z0 = np.ones(12)
    z0[2:4] = 0.0
    with pytest.raises(InputError, match=r"baseline outputs \[1\]"):
        vibration_weights(z0)


def test_zero_weight_and_square_invertible_T_zeroes_z():
    transfer, z0 = _problem(12)
    u = optimal_input(transfer, z0, vibration_weights(z0), np.zeros((12, 12)))
    # exact solution of T u = -z0; the residual is rounding amplified by cond(T)
    tolerance = 1e-12 * np.linalg.cond(transfer) * np.abs(z0).max()
    assert np.abs(z0 + transfer @ u).max() < tolerance
    assert np.allclose(u, -np.linalg.solve(transfer, z0), rtol=1e-8, atol=0.0)


def test_optimum_is_eq_11_and_the_minimum_of_J():
    transfer, z0 = _problem(8)
    w_z, w_u = vibration_weights(z0), input_weights(0.3, 8)
    u = optimal_input(transfer, z0, w_z, w_u)
    explicit = -np.linalg.solve(transfer.T @ w_z @ transfer + w_u, transfer.T @ w_z @ z0)
    assert np.allclose(u, explicit, rtol=1e-10, atol=0.0)  # same equations, different algorithm

    def objective(v):
        return quadratic_index(z0 + transfer @ v, w_z) + quadratic_index(v, w_u)

    # the optimum never raises J: below the baseline and below any perturbation of itself
    assert objective(u) < objective(np.zeros(8)) == pytest.approx(100.0)
    for step in RNG.normal(size=(20, 8)) * 1e-3:
        assert objective(u + step) > objective(u)


def test_input_weight_matrix_and_scaling():
    assert np.array_equal(input_weights(0.02, 3), 100.0 * 0.02 * np.eye(3))
    matrix = np.diag([1.0, 2.0])
    assert np.array_equal(input_weights(matrix, 2), 100.0 * matrix)
    with pytest.raises(InputError, match="input_weight = -1"):
        input_weights(-1.0, 2)
    with pytest.raises(InputError, match="shape"):
        input_weights(np.eye(3), 2)
    with pytest.raises(InputError, match="positive semi-definite"):
        input_weights(np.array([[1.0, 0.0], [0.0, -1.0]]), 2)


def test_bounded_optimum_of_one_harmonic_is_the_projection_on_the_amplitude_circle():
    # z = z0 + u with W_z ∝ I: the unconstrained optimum u = -z0 (amplitude 0.5) asks for
    # K(ψ) = 1 + 0.5 sin(2ψ + φ); the bounds 0.7..1.3 allow amplitude 0.3 at any phase, so the
    # constrained optimum is -z0 scaled to amplitude 0.3 (a projection on the disk).
    layout = ControlInputs.from_mapping({"flap": [2]})
    z0 = np.array([0.3, -0.4])
    psi = 2 * np.pi * np.arange(360) / 360
    delta = layout.delta_matrix(psi).reshape(-1, 2)
    u = bounded_optimal_input(
        np.eye(2), z0, np.eye(2), np.zeros((2, 2)), delta, (0.7, 1.3), np.zeros(2)
    )
    # the 360 samples of 2ψ are 180 distinct angles: the constraints form a 180-gon around the
    # circle, whose radius exceeds the circle's by at most a factor 1/cos(π/180)
    assert 0.3 - 1e-9 <= np.hypot(*u) <= 0.3 / np.cos(np.pi / 180) + 1e-9
    # ... and points along -z0 to within half a side of the 180-gon (a vertex may be nearest)
    cosine = -(u @ z0) / (np.hypot(*u) * np.hypot(*z0))
    assert np.arccos(min(cosine, 1.0)) <= np.pi / 180 + 1e-9


def test_inactive_bounds_give_the_unconstrained_optimum():
    layout = ControlInputs.from_mapping({"flap": [2, 3], "lag": [2]})
    transfer, z0 = _problem(layout.size)
    w_z, w_u = vibration_weights(z0), input_weights(1.0, layout.size)
    free = optimal_input(transfer, z0, w_z, w_u)
    delta = layout.delta_matrix(2 * np.pi * np.arange(360) / 360).reshape(-1, layout.size)
    loose = 1.0 + 2.0 * np.abs(free).sum()  # K never reaches it
    bounded = bounded_optimal_input(
        transfer, z0, w_z, w_u, delta, (0.0, loose), np.zeros(layout.size)
    )
    assert np.allclose(bounded, free, atol=1e-6)  # SLSQP's tolerance on a ~100 objective


def test_finite_differences_of_a_quadratic_map():
    # z(u) = A u + ½ (u·u) b: forward differences err by h/2 b, central ones are exact
    a, b = RNG.normal(size=(12, 3)), RNG.normal(size=12)

    def z(u):
        return a @ u + 0.5 * (u @ u) * b

    u0, h = np.array([0.1, -0.2, 0.05]), 0.01
    jacobian = a + np.outer(b, u0)
    for difference in ("forward", "central"):
        points = perturbed_inputs(u0, h, difference)
        assert points.shape == ((3 if difference == "forward" else 6), 3)
        t = transfer_matrix([z(p) for p in points], z(u0), h, difference)
        error = 0.5 * h * np.repeat(b[:, None], 3, axis=1) if difference == "forward" else 0.0
        assert np.allclose(t, jacobian + error, atol=1e-12)
    with pytest.raises(InputError, match="difference = 'backward'"):
        perturbed_inputs(u0, h, "backward")
