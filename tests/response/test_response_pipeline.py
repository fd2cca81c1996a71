"""The elastic-blade response against independent physics (issue 4 validation): a stiff blade
on a soft flexure against the rigid hinged blade, and the temporal finite elements against
time marching on the full blade at the trimmed μ = 0.35 point.
"""

import numpy as np

from aeroelastic.aero.inflow import InflowState, UniformInflow
from aeroelastic.loads.harmonics import amplitude, harmonics
from aeroelastic.reference.rigid_flap import RigidFlapBlade
from aeroelastic.response.blade_model import BladeModel, OperatingPoint
from aeroelastic.response.temporal_fe import solve_periodic
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.modes import modal_basis


def test_stiff_blade_on_a_soft_flexure_flaps_like_a_rigid_hinged_blade(bo105):
    # A very stiff blade outboard of a short, soft flexure (0.04-0.06 R) is a rigid blade on a
    # flap-hinge spring at the flexure's centre, e_h = 0.05 R. With the rigid model given the FE's
    # own first flap frequency, the flap harmonics must agree to the rigid-blade idealisation:
    # elastic bending of the stiff blade (EI × 240) and the hinge position (the flexure's
    # 0.02 R length) leave differences of a few 0.1 % (measured 0.2 %): tolerance 1 % of the
    # largest flap harmonic.
    rotor = bo105.with_changes(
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
