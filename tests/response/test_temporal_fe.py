"""Temporal finite elements against independent periodic solutions.

References: a Fourier-collocation (harmonic-balance) solution of the periodic-coefficient rigid
flap equation, spectrally accurate because its coefficients are trigonometric polynomials; and
shooting with an adaptive Runge–Kutta integrator on a nonlinear flap-lag system.
"""

import itertools

import numpy as np
import pytest

from aeroelastic.errors import ResponseConvergenceError
from aeroelastic.reference.analytical import fourier_collocation
from aeroelastic.reference.time_marching import shoot_periodic
from aeroelastic.response.temporal_fe import (
    SecondOrderSystem,
    TemporalMesh,
    lagrange_basis,
    lobatto_nodes,
    solve_periodic,
)

LOCK, MU, NU = 6.34, 0.3, 1.15


def flap_damping(psi):
    return LOCK / 8.0 * (1.0 + 4.0 / 3.0 * MU * np.sin(psi))


def flap_stiffness(psi):
    return NU**2 + LOCK / 8.0 * (4.0 / 3.0 * MU * np.cos(psi) + MU**2 * np.sin(2 * psi) / 2.0)


def flap_forcing(psi):
    # Collective, cyclic and a 2/rev input: the response has all harmonics.
    return LOCK / 8.0 * (0.15 * (1 + MU**2) + 0.08 * np.sin(psi) + 0.05 * np.cos(2 * psi))


def flap_system():
    def force(psi, q, qd):
        p = psi[:, None]
        return flap_forcing(p) - flap_damping(p) * qd - flap_stiffness(p) * q

    def jacobians(psi, q, qd):
        return (-flap_stiffness(psi)[:, None, None], -flap_damping(psi)[:, None, None])

    return SecondOrderSystem(np.eye(1), force, jacobians)


@pytest.fixture(scope="module")
def flap_reference():
    psi, beta = fourier_collocation(flap_damping, flap_stiffness, flap_forcing)
    harmonics = np.fft.rfft(beta) / psi.size * 2.0
    return psi, beta, harmonics


def test_lagrange_basis_is_interpolating_and_exact_for_polynomials():
    nodes = lobatto_nodes(5)
    values, _, _ = lagrange_basis(nodes, nodes)
    # Cardinal property N_a(x_b) = δ_ab up to round-off of the Vandermonde solve.
    np.testing.assert_allclose(values, np.eye(6), atol=1e-12)
    x = np.linspace(-1, 1, 7)
    v, d1, d2 = lagrange_basis(nodes, x)
    poly = nodes**5 - 2 * nodes**3
    # A degree-5 polynomial is represented exactly: derivatives to round-off.
    np.testing.assert_allclose(v @ poly, x**5 - 2 * x**3, atol=1e-12)
    np.testing.assert_allclose(d1 @ poly, 5 * x**4 - 6 * x**2, atol=1e-11)
    np.testing.assert_allclose(d2 @ poly, 20 * x**3 - 12 * x, atol=1e-10)


@pytest.mark.parametrize("order", [3, 4, 5])
def test_tfe_converges_to_harmonic_balance_in_elements(order, flap_reference):
    psi, beta, harmonics = flap_reference
    max_errors, harmonic_errors = [], []
    for n_elements in (4, 8, 16):
        solution = solve_periodic(flap_system(), n_elements, order)
        q = solution.evaluate(psi)[0][:, 0]
        max_errors.append(np.max(np.abs(q - beta)))
        h = solution.harmonics(3)[:, :, 0]
        ref = np.stack([harmonics[:4].real, -harmonics[:4].imag], axis=1)
        ref[0, 0] *= 0.5
        harmonic_errors.append(np.max(np.abs(h - ref)))
    rate_max = np.log2(max_errors[-2] / max_errors[-1])
    rate_harm = np.log2(harmonic_errors[-2] / harmonic_errors[-1])
    # Galerkin theory: the pointwise error of degree-p elements falls as h^(p+1) and functionals
    # of the solution (the harmonics) superconverge as h^(2p). Measured between 8 and 16
    # elements: 3.90, 5.07, 5.81 (p = 3, 4, 5) pointwise; 5.93, 7.88, 9.87 for the harmonics.
    # Allow half an order of pre-asymptotic slack.
    assert rate_max > order + 0.5, (order, max_errors)
    assert rate_harm > 2 * order - 0.5 or harmonic_errors[-1] < 1e-12, (order, harmonic_errors)
    # At 16 elements, order 3 is already good to 1e-5 of a response of order 0.1 rad.
    assert max_errors[-1] < 1e-5


def test_tfe_converges_in_polynomial_order(flap_reference):
    psi, beta, _ = flap_reference
    errors = []
    for order in (2, 3, 4, 5, 6):
        q = solve_periodic(flap_system(), 6, order).evaluate(psi)[0][:, 0]
        errors.append(np.max(np.abs(q - beta)))
    # p-refinement of a smooth solution converges faster than geometrically at fixed mesh:
    # each order gains at least a factor 3 (measured 9.4–12).
    assert all(later < earlier / 3.0 for earlier, later in itertools.pairwise(errors))
    assert errors[-1] < 1e-6  # measured 2.5e-7 with 6 elements of order 6


def test_evaluate_derivatives_are_consistent(flap_reference):
    solution = solve_periodic(flap_system(), 8, 5)
    psi = np.linspace(0.1, 6.2, 40)
    q, qd, qdd = solution.evaluate(psi)
    step = 1e-6
    qp, _, _ = solution.evaluate(psi + step)
    qm, _, _ = solution.evaluate(psi - step)
    # Central difference of the element polynomial (O(step²) ≈ 1e-12, away from element ends).
    interior = np.abs(np.mod(psi, solution.mesh.h)) > 2 * step
    np.testing.assert_allclose(((qp - qm) / (2 * step))[interior], qd[interior], atol=1e-8)
    # q'' of the converged polynomial satisfies the equation to the discretisation error
    # (one order below q: measured 1.1e-4 with 8 elements of order 5).
    residual = qdd - flap_system().force(psi, q, qd)
    assert np.max(np.abs(residual)) < 3e-4
    # Periodic wrap: ψ and ψ + 2π are the same point.
    np.testing.assert_allclose(solution.evaluate(psi + 2 * np.pi)[0], q, atol=1e-14)


# ---- nonlinear flap-lag system (rigid hinged blade with Coriolis and quadratic coupling) ----

LAG_FREQ, LAG_DAMP = 0.75, 0.15


def flap_lag_force(psi, q, qd):
    p = psi[:, None]
    beta, zeta = q[:, :1], q[:, 1:]
    bd, zd = qd[:, :1], qd[:, 1:]
    flap = flap_forcing(p) - flap_damping(p) * bd - flap_stiffness(p) * beta - 2.0 * beta * zd
    lag = (
        0.02 * np.sin(p)
        + 0.01 * np.cos(2 * p)
        - LAG_DAMP * zd
        - LAG_FREQ**2 * zeta
        + 2.0 * beta * bd
        + 0.5 * beta**2
    )
    return np.concatenate([flap, lag], axis=1)


def flap_lag_jacobians(psi, q, qd):
    nt = psi.size
    beta, bd, zd = q[:, 0], qd[:, 0], qd[:, 1]
    dq = np.zeros((nt, 2, 2))
    dqd = np.zeros((nt, 2, 2))
    dq[:, 0, 0] = -flap_stiffness(psi) - 2.0 * zd
    dq[:, 1, 0] = 2.0 * bd + beta
    dq[:, 1, 1] = -(LAG_FREQ**2)
    dqd[:, 0, 0] = -flap_damping(psi)
    dqd[:, 0, 1] = -2.0 * beta
    dqd[:, 1, 0] = 2.0 * beta
    dqd[:, 1, 1] = -LAG_DAMP
    return dq, dqd


MASS = np.array([[1.0, 0.05], [0.05, 1.0]])  # a small inertial coupling: M is not diagonal


@pytest.fixture(scope="module")
def flap_lag_shooting():
    system = SecondOrderSystem(MASS, flap_lag_force)
    return shoot_periodic(system, tol=1e-12)


def test_tfe_matches_time_marching_on_nonlinear_flap_lag(flap_lag_shooting):
    system = SecondOrderSystem(MASS, flap_lag_force, flap_lag_jacobians)
    solution = solve_periodic(system, 24, 5, tol=1e-12)
    psi = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    q_tfe, qd_tfe, _ = solution.evaluate(psi)
    q_ref, qd_ref, _ = flap_lag_shooting.evaluate(psi)
    # Pointwise TFE error of 24 elements of order 5 measured 6e-10 (h^6: 4e-8 at 12 elements);
    # the shooting orbit is integrated to rtol 1e-12. 2e-9 of a 0.05 rad response is tight.
    np.testing.assert_allclose(q_tfe, q_ref, atol=2e-9)
    # q' is continuous only inside elements; at the element ends (ψ = 0 is one) the one-sided
    # derivative is least accurate: measured 5e-8 there, 1e-9 inside.
    np.testing.assert_allclose(qd_tfe, qd_ref, atol=1e-7)
    # Harmonics superconverge (h^10): measured 3e-14; the integrator's 1e-12 sets the bound.
    np.testing.assert_allclose(solution.harmonics(4), flap_lag_shooting.harmonics(4), atol=1e-11)
    # The nonlinear terms matter: the lag response differs from the linear one by > 1e-3.
    linear = SecondOrderSystem(
        MASS,
        lambda p, q, qd: (
            flap_lag_force(p, q, qd)
            - np.concatenate(
                [-2 * q[:, :1] * qd[:, 1:], 2 * q[:, :1] * qd[:, :1] + 0.5 * q[:, :1] ** 2], axis=1
            )
        ),
    )
    q_lin = solve_periodic(linear, 12, 5).evaluate(psi)[0]
    assert np.max(np.abs(q_lin[:, 1] - q_ref[:, 1])) > 1e-3


def test_modified_newton_and_finite_differences_agree_with_full_newton(flap_lag_shooting):
    analytic = SecondOrderSystem(MASS, flap_lag_force, flap_lag_jacobians)
    numeric = SecondOrderSystem(MASS, flap_lag_force)
    full = solve_periodic(analytic, 10, 4, modified_newton=False, tol=1e-12)
    modified = solve_periodic(analytic, 10, 4, modified_newton=True, tol=1e-12)
    differenced = solve_periodic(numeric, 10, 4, tol=1e-12)
    # Same discrete equations, so the same root to the Newton tolerance.
    np.testing.assert_allclose(modified.nodal, full.nodal, atol=1e-11)
    np.testing.assert_allclose(differenced.nodal, full.nodal, atol=1e-11)
    # Full Newton converges quadratically (≤ 6 steps); modified Newton factorises less often.
    assert full.iterations <= 6
    assert modified.jacobian_evaluations < full.jacobian_evaluations
    # Warm start from the converged solution (a different mesh) and its factorisation.
    warm = solve_periodic(analytic, 10, 4, initial=full, jacobian=full.factorization, tol=1e-12)
    assert warm.iterations <= 2 and warm.jacobian_evaluations == 0


def test_finite_difference_jacobians_match_analytic():
    rng = np.random.default_rng(3)
    psi = rng.uniform(0, 2 * np.pi, 25)
    q, qd = 0.1 * rng.standard_normal((25, 2)), 0.1 * rng.standard_normal((25, 2))
    numeric = SecondOrderSystem(MASS, flap_lag_force).evaluate_jacobians(psi, q, qd)
    exact = flap_lag_jacobians(psi, q, qd)
    # Quadratic force: central differences are exact up to round-off (~ε/ε^(1/3) ≈ 1e-11).
    for fd, an in zip(numeric, exact, strict=True):
        np.testing.assert_allclose(fd, an, atol=1e-9)


def test_non_convergence_raises_with_history():
    system = SecondOrderSystem(MASS, flap_lag_force, flap_lag_jacobians)
    with pytest.raises(ResponseConvergenceError) as info:
        solve_periodic(system, 8, 4, max_iterations=1, modified_newton=False)
    assert info.value.iterations == 1
    assert len(info.value.residual_history) == 1 and info.value.residual_history[0] > 0


def test_bad_input_names_the_field():
    with pytest.raises(ValueError, match="n_elements"):
        TemporalMesh(0, 4)
    with pytest.raises(ValueError, match="order"):
        TemporalMesh(4, 11)
    with pytest.raises(ValueError, match="n_quadrature"):
        TemporalMesh(4, 4, 2)
    with pytest.raises(ValueError, match="mass"):
        SecondOrderSystem(np.ones((2, 3)), flap_lag_force)
    with pytest.raises(ValueError, match="initial guess"):
        solve_periodic(flap_system(), 4, 3, initial=np.zeros((5, 1)))
