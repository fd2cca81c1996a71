"""The trimmed elastic-blade solution against independent physics (issue 4 validation): the
vehicle balance, the hub loads of identical blades, plausible controls, device schedules.

Coarse settings keep each case well under a second; tolerances are stated case by case.
"""

import numpy as np
import pytest

from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.loads.harmonics import amplitude, harmonics
from aeroelastic.results.solution import stacked_loads
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.trim.solve import solve


def test_hub_loads_hold_only_multiples_of_the_blade_count(trimmed_035):
    # Identical blades, equally spaced: all other harmonics cancel in the sum to rounding; the
    # issue asks below 1e-8 of the N_b/rev level.
    _, _, state, _ = trimmed_035
    a = amplitude(harmonics(state.hub_loads, 17))  # (18, 6)
    nb_level = a[4]
    others = np.delete(a, [0, 4, 8, 12, 16], axis=0)
    assert np.all(others.max(axis=0) < 1e-8 * nb_level)


def test_trim_balances_the_vehicle_to_the_solver_tolerance(trimmed_035, bo105):
    problem, _, state, history = trimmed_035
    assert np.max(np.abs(state.residual)) < problem.settings.trim_tolerance
    assert history[-1] < history[0]
    # Weight: the steady rotor thrust carries the weight plus the fuselage/tail download;
    # within 6 % of W at μ = 0.35 (Table A2's F_z0 = 6042 lb is 4 % above the 5800 lb weight).
    thrust_lb = state.hub_loads[:, 2].mean() * bo105.force_scale_lb
    assert 5800 < thrust_lb < 5800 * 1.06


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.2, 0.35])
def test_trimmed_controls_are_plausible_for_a_bo105(mu, bo105):
    # Ranges of a light hingeless helicopter (BO-105 flight-test and comprehensive-analysis
    # trims): collective 6-13°, longitudinal cyclic from ~0 in hover to about -9° at μ = 0.35,
    # forward shaft tilt growing with μ² drag to ~5°, tail-rotor collective 2-15°.
    ds = solve(bo105, FlightCondition(mu=mu))
    c = ds.controls.to_series()
    assert 6.0 < c["theta0"] < 13.0
    assert -9.5 < c["theta1s"] < 1.0
    assert abs(c["theta1c"]) < 4.0
    assert 2.0 < c["theta_tr"] < 15.0
    assert -0.5 < c["alpha_s"] < 6.0
    assert abs(c["phi_s"]) < 5.0
    if mu >= 0.2:
        assert c["theta1s"] < -2.0 and c["alpha_s"] > 1.0  # forward cyclic and tilt


def test_zero_amplitude_schedule_reproduces_the_baseline_exactly(bo105, quick_drees):
    settings = SolverSettings(time_elements=6, time_order=4)
    assert settings == QUICK_SETTINGS  # so the session's quick baseline is this solve
    base = quick_drees(0.3)
    zero = StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.0, 30.0), 3: (0.0, 0.0)}})
    same = solve(bo105, FlightCondition(mu=0.3), stiffness=zero, settings=settings)
    np.testing.assert_array_equal(base.hub_vibration.values, same.hub_vibration.values)
    np.testing.assert_array_equal(base.controls.values, same.controls.values)


def test_flap_device_2_per_rev_changes_hub_loads_linearly_for_small_amplitudes(bo105):
    # ΔK enters Eq. 7 as Δk(ψ)q: for small amplitudes the N_b/rev hub loads change linearly.
    # Doubling a 1 % input doubles the change to within the quadratic remainder (checked at 2 %
    # of the change: the second-order term is O(ε) smaller at ε = 1 %).
    settings = SolverSettings(time_elements=6, time_order=4)
    flight = FlightCondition(mu=0.3)

    def nb_cos_sin(amplitude_fraction):
        schedule = StiffnessSchedule.from_amplitude_phase({"flap": {2: (amplitude_fraction, 40.0)}})
        ds = solve(bo105, flight, stiffness=schedule, settings=settings)
        return stacked_loads(ds).sel(harmonic=4).values.ravel()

    z0, z1, z2 = nb_cos_sin(0.0), nb_cos_sin(0.01), nb_cos_sin(0.02)
    change = np.abs(z1 - z0).max()
    assert change > 1e-3 * np.abs(z0).max()  # the device does change the hub loads
    np.testing.assert_allclose(z2 - z0, 2.0 * (z1 - z0), atol=0.02 * 2 * change)
