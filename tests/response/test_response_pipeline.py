"""The trimmed elastic-blade solution against independent physics (issue 4 validation).

Coarse settings keep each case well under a second; tolerances are stated case by case.
"""

import numpy as np
import pytest

from aeroelastic.aero.inflow import InflowState, UniformInflow
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.loads.harmonics import amplitude, harmonics
from aeroelastic.reference.rigid_flap import RigidFlapBlade
from aeroelastic.response.blade_model import BladeModel, OperatingPoint
from aeroelastic.response.temporal_fe import solve_periodic
from aeroelastic.results.solution import stacked_loads
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.modes import modal_basis
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import build_problem, solve

BO105 = load_rotor("bo105")


@pytest.fixture(scope="module")
def trimmed_035():
    """The baseline Drees-inflow trim at μ = 0.35 (the paper's Appendix case)."""
    problem, blade, _ = build_problem(BO105, FlightCondition(mu=0.35))
    state, history = problem.solve()
    return problem, blade, state, history


def test_hub_loads_hold_only_multiples_of_the_blade_count(trimmed_035):
    # Identical blades, equally spaced: all other harmonics cancel in the sum to rounding; the
    # issue asks below 1e-8 of the N_b/rev level.
    _, _, state, _ = trimmed_035
    a = amplitude(harmonics(state.hub_loads, 17))  # (18, 6)
    nb_level = a[4]
    others = np.delete(a, [0, 4, 8, 12, 16], axis=0)
    assert np.all(others.max(axis=0) < 1e-8 * nb_level)


def test_trim_balances_the_vehicle_to_the_solver_tolerance(trimmed_035):
    problem, _, state, history = trimmed_035
    assert np.max(np.abs(state.residual)) < problem.settings.trim_tolerance
    assert history[-1] < history[0]
    # Weight: the steady rotor thrust carries the weight plus the fuselage/tail download;
    # within 6 % of W at μ = 0.35 (Table A2's F_z0 = 6042 lb is 4 % above the 5800 lb weight).
    thrust_lb = state.hub_loads[:, 2].mean() * BO105.force_scale_lb
    assert 5800 < thrust_lb < 5800 * 1.06


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.2, 0.35])
def test_trimmed_controls_are_plausible_for_a_bo105(mu):
    # Ranges of a light hingeless helicopter (BO-105 flight-test and comprehensive-analysis
    # trims): collective 6-13°, longitudinal cyclic from ~0 in hover to about -9° at μ = 0.35,
    # forward shaft tilt growing with μ² drag to ~5°, tail-rotor collective 2-15°.
    ds = solve(BO105, FlightCondition(mu=mu))
    c = ds.controls.to_series()
    assert 6.0 < c["theta0"] < 13.0
    assert -9.5 < c["theta1s"] < 1.0
    assert abs(c["theta1c"]) < 4.0
    assert 2.0 < c["theta_tr"] < 15.0
    assert -0.5 < c["alpha_s"] < 6.0
    assert abs(c["phi_s"]) < 5.0
    if mu >= 0.2:
        assert c["theta1s"] < -2.0 and c["alpha_s"] > 1.0  # forward cyclic and tilt


def test_zero_amplitude_schedule_reproduces_the_baseline_exactly():
    settings = SolverSettings(time_elements=6, time_order=4)
    base = solve(BO105, FlightCondition(mu=0.3), settings=settings)
    zero = StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.0, 30.0), 3: (0.0, 0.0)}})
    same = solve(BO105, FlightCondition(mu=0.3), stiffness=zero, settings=settings)
    np.testing.assert_array_equal(base.hub_vibration.values, same.hub_vibration.values)
    np.testing.assert_array_equal(base.controls.values, same.controls.values)


def test_flap_device_2_per_rev_changes_hub_loads_linearly_for_small_amplitudes():
    # ΔK enters Eq. 7 as Δk(ψ)q: for small amplitudes the N_b/rev hub loads change linearly.
    # Doubling a 1 % input doubles the change to within the quadratic remainder (checked at 2 %
    # of the change: the second-order term is O(ε) smaller at ε = 1 %).
    settings = SolverSettings(time_elements=6, time_order=4)
    flight = FlightCondition(mu=0.3)

    def nb_cos_sin(amplitude_fraction):
        schedule = StiffnessSchedule.from_amplitude_phase({"flap": {2: (amplitude_fraction, 40.0)}})
        ds = solve(BO105, flight, stiffness=schedule, settings=settings)
        return stacked_loads(ds).sel(harmonic=4).values.ravel()

    z0, z1, z2 = nb_cos_sin(0.0), nb_cos_sin(0.01), nb_cos_sin(0.02)
    change = np.abs(z1 - z0).max()
    assert change > 1e-3 * np.abs(z0).max()  # the device does change the hub loads
    np.testing.assert_allclose(z2 - z0, 2.0 * (z1 - z0), atol=0.02 * 2 * change)


def test_stiff_blade_on_a_soft_flexure_flaps_like_a_rigid_hinged_blade():
    # A very stiff blade outboard of a short, soft flexure (0.04-0.06 R) is a rigid blade on a
    # flap-hinge spring at the flexure's centre, e_h = 0.05 R. With the rigid model given the FE's
    # own first flap frequency, the flap harmonics must agree to the rigid-blade idealisation:
    # elastic bending of the stiff blade (EI × 240) and the hinge position (the flexure's
    # 0.02 R length) leave differences of a few 0.1 % (measured 0.2 %): tolerance 1 % of the
    # largest flap harmonic.
    rotor = BO105.with_changes(
        blade={
            "flap_stiffness_nd": 2.0,
            "lag_stiffness_nd": 2.0,  # isotropic sections: the control pitch, which rotates the
            "torsion_stiffness_nd": 2.0,  # principal axes, couples no flap-lag stiffness
            "aerodynamic_pretwist_deg": 0.0,
        },
        flexure={
            "outer_radius_nd": 0.06,
            "flap_stiffness_ratio": 0.0003,
            "lag_stiffness_ratio": 0.0003,
            "torsion_stiffness_ratio": 1.0,
        },
    ).scaled_devices(flap=0.0, lag=0.0, torsion=0.0)
    basis = modal_basis(rotor, n_elements=6, counts={"flap": 1})
    nu = basis.frequency[0]
    assert 1.05 < nu < 1.15  # hinge offset and spring of a stiff hingeless rotor

    mu, theta0, theta1s = 0.1, np.radians(8.0), np.radians(-2.0)
    inflow = UniformInflow().field(InflowState(0.006, mu, np.radians(2.0)))
    blade = BladeModel(basis)
    op = OperatingPoint(theta0, 0.0, theta1s, mu, inflow, StiffnessSchedule.baseline())
    elastic = solve_periodic(blade.system(op), 8, 5)
    slope = basis.shapes_at([1.0]).w_r[0]  # tip slope per modal coordinate = flapping angle
    elastic_beta = elastic.harmonics(2)[..., 0] * slope[0]

    b = rotor.blade
    rigid = RigidFlapBlade(
        flap_frequency=nu,
        air_density=blade.air_density,
        chord=b.chord_nd,
        lift_slope=b.lift_curve_slope_per_rad,
        cd0=b.drag_coefficient_cd0,
        cd2=b.drag_coefficient_cd2_per_rad2,
        advance_ratio=mu,
        inflow=inflow,
        collective=theta0,
        cyclic_sin=theta1s,
        hinge_offset=0.05,
        root_cutout=b.root_cutout_nd,
        n_span=24,
    )
    rigid_beta = solve_periodic(rigid.system(), 8, 5).harmonics(2)[..., 0]
    beta0, beta1c, beta1s = rigid_beta[0, 0], rigid_beta[1, 0], rigid_beta[1, 1]
    assert beta0 > 0.02  # coned up by ~2-3°
    scale = np.abs([beta0, beta1c, beta1s]).max()
    np.testing.assert_allclose(
        [elastic_beta[0, 0], elastic_beta[1, 0], elastic_beta[1, 1]],
        [beta0, beta1c, beta1s],
        atol=0.01 * scale,
    )
    print("elastic", elastic_beta[0, 0], elastic_beta[1], "rigid", rigid_beta[0, 0], rigid_beta[1])


def test_temporal_fe_hub_loads_agree_with_time_marching_on_the_full_blade(trimmed_035):
    # Independent method: shooting (Newton on the periodicity of a DOP853 integration, rtol 1e-12)
    # on the same 10-mode equations at the trimmed μ = 0.35 point. The default temporal mesh
    # (8 elements of order 5) is converged to 2e-4 in the N_b/rev hub loads (convergence study
    # in docs/validation.md); the issue asks 1 %, the test holds 0.1 %.
    from aeroelastic.loads.hub_loads import rotating_to_hub, sum_over_blades
    from aeroelastic.loads.root_loads import span_integral
    from aeroelastic.reference.time_marching import shoot_periodic

    problem, blade, state, _ = trimmed_035
    system = blade.system(state.operating_point)
    q0, qd0, _ = state.response.evaluate(np.array([0.0]))
    marched = shoot_periodic(system, np.r_[q0[0], qd0[0]] * 0.9, tol=1e-9)

    def nb_hub_loads(solution):
        q, qd, _ = solution.evaluate(problem.psi)
        loads = span_integral(
            blade.span.weights, *blade.distributed_loads(problem.psi, q, qd, state.operating_point)
        )
        hub = sum_over_blades(rotating_to_hub(loads, problem.psi), 4)
        return amplitude(harmonics(hub, 8))[4]

    tfe, reference = nb_hub_loads(state.response), nb_hub_loads(marched)
    np.testing.assert_allclose(tfe, reference, rtol=1e-3)
