"""Time marching to periodicity and shooting against closed-form and spectral solutions."""

import numpy as np
import pytest

from aeroelastic.errors import ResponseConvergenceError
from aeroelastic.reference.analytical import forced_oscillator_response, fourier_collocation
from aeroelastic.reference.time_marching import march_to_periodic, shoot_periodic
from aeroelastic.response.temporal_fe import SecondOrderSystem
from tests.response.test_temporal_fe import (
    flap_damping,
    flap_forcing,
    flap_stiffness,
    flap_system,
)

OMEGA, ZETA = 1.3, 0.2
#: cos ψ + 0.5 sin 2ψ as (harmonic, amplitude, phase) terms of Σ a cos(nψ + φ)
FORCING = ((1, 1.0, 0.0), (2, 0.5, -0.5 * np.pi))


def oscillator(damping_ratio=ZETA):
    """x'' + 2ζω x' + ω² x = cos ψ + 0.5 sin 2ψ."""

    def force(psi, q, qd):
        p = psi[:, None]
        return np.cos(p) + 0.5 * np.sin(2 * p) - 2 * damping_ratio * OMEGA * qd - OMEGA**2 * q

    return SecondOrderSystem(np.eye(1), force)


def oscillator_exact(psi):
    """Steady-state response to the forcing of :func:`oscillator` (closed form)."""
    return forced_oscillator_response(psi, OMEGA, ZETA, FORCING)


@pytest.mark.parametrize("solver", [march_to_periodic, shoot_periodic])
def test_periodic_orbit_of_forced_oscillator_matches_closed_form(solver):
    solution = solver(oscillator())
    psi = np.linspace(0, 2 * np.pi, 33)
    q, _, qdd = solution.evaluate(psi)
    # Integrated at rtol ≤ 1e-11 and periodic to 1e-9: 1e-8 of a unit response is the bound.
    np.testing.assert_allclose(q[:, 0], oscillator_exact(psi), atol=1e-8)
    # q'' = M⁻¹F on the orbit equals the second derivative of the closed form.
    h = 1e-4
    exact_qdd = oscillator_exact(psi + h) - 2 * oscillator_exact(psi) + oscillator_exact(psi - h)
    np.testing.assert_allclose(qdd[:, 0], exact_qdd / h**2, atol=1e-6)  # O(h²) difference error
    harmonics = solution.harmonics(3)[:, :, 0]
    h1 = 1.0 / (OMEGA**2 - 1 + 2j * ZETA * OMEGA)
    # cos ψ forcing: x = Re(h1 e^{iψ}) = Re(h1) cos ψ − Im(h1) sin ψ.
    np.testing.assert_allclose(harmonics[1], [h1.real, -h1.imag], atol=1e-8)
    assert abs(harmonics[0, 0]) < 1e-9 and abs(harmonics[3]).max() < 1e-9


def test_marching_needs_more_revolutions_when_lightly_damped():
    heavy = march_to_periodic(oscillator(0.2), tol=1e-8)
    light = march_to_periodic(oscillator(0.05), tol=1e-8)
    # The transient decays as exp(−ζω·2π) per revolution: about 4× more revolutions at ζ/4
    # (the count is set by ln(tol)/(2πζω)): a physical check of the periodicity test itself.
    assert light.revolutions > 2.5 * heavy.revolutions
    assert light.periodicity_history[-1] <= 1e-8 * max(1, np.max(np.abs(light.initial_state)))


def test_shooting_matches_harmonic_balance_of_periodic_flap_equation():
    psi, beta = fourier_collocation(flap_damping, flap_stiffness, flap_forcing)
    solution = shoot_periodic(flap_system(), tol=1e-12)
    # Spectral reference exact to 1e-13; shooting integrated at rtol 1e-12.
    np.testing.assert_allclose(solution.evaluate(psi)[0][:, 0], beta, atol=1e-10)
    assert solution.revolutions <= 3  # linear system: one Newton step, plus the check


def test_unstable_system_raises_with_history():
    negative_damping = oscillator(-0.05)
    with pytest.raises(ResponseConvergenceError) as info:
        march_to_periodic(negative_damping, max_revolutions=5)
    assert info.value.iterations == 5
    # The growing transient is visible in the history.
    assert info.value.residual_history[-1] > info.value.residual_history[0]


def test_bad_initial_state_names_the_field():
    with pytest.raises(ValueError, match="initial_state"):
        march_to_periodic(oscillator(), initial_state=np.zeros(3))
