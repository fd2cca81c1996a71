"""Blade-element section loads and section kinematics against hand results and exact geometry."""

import math

import numpy as np
import pytest

from aeroelastic.aero.sections import (
    air_density_parameter,
    angle_of_attack,
    section_load_derivatives,
    section_loads,
    section_velocities,
)
from aeroelastic.reference.analytical import rigid_blade_velocities, section_loads_by_inflow_angle

AIRFOIL = dict(chord=0.08, lift_slope=5.73, cd0=0.0095, cd2=0.2)  # Table 1
RHO = air_density_parameter(6.34, 5.73, 0.08, (1 - 0.04**3) / 3)


def test_air_density_from_lock_number_is_sea_level_for_table1():
    # docs/model.md §3: γ = 6.34 with Table 1's m0, c, a, R implies ρ ≈ 0.00237 slug/ft³.
    m0, radius = 0.135, 16.2  # slug/ft, ft
    rho = RHO * m0 / radius**2
    assert rho == pytest.approx(0.00237, rel=0.01)  # 1 %: the 3-digit value of docs/model.md §3
    with pytest.raises(ValueError, match="lock_number"):
        air_density_parameter(-1.0, 5.73, 0.08)


def test_angle_of_attack_linear_limit_and_wrapping():
    ut, theta = 0.7, 0.1
    for up in (1e-2, 2e-2, 4e-2):
        error = angle_of_attack(ut, up, theta) - (theta - up / ut)
        # atan x = x − x³/3 + ...: the deviation from the linear α is (U_P/U_T)³/3.
        assert error == pytest.approx((up / ut) ** 3 / 3, rel=3 * (up / ut) ** 2)
    # Reverse flow: the air meets the trailing edge; α is the flat-plate angle in [−π/2, π/2).
    assert angle_of_attack(-0.2, 0.0, theta) == pytest.approx(theta, abs=1e-15)
    assert angle_of_attack(-0.2, 0.01, 0.0) == pytest.approx(math.atan(0.01 / 0.2), abs=1e-15)
    alpha = angle_of_attack(np.linspace(-1, 1, 41), np.linspace(-0.5, 0.7, 41), 0.3)
    assert np.all((alpha >= -0.5 * np.pi) & (alpha < 0.5 * np.pi))


@pytest.mark.parametrize(
    ("ut", "up", "ur", "theta"), [(0.75, 0.05, 0.1, 0.15), (0.3, -0.02, -0.3, 0.05)]
)
def test_section_forces_match_hand_computation(ut, up, ur, theta):
    loads = section_loads(ut, up, ur, theta, air_density=RHO, **AIRFOIL)
    normal, inplane, radial = section_loads_by_inflow_angle(
        ut, up, ur, theta, air_density=RHO, **AIRFOIL
    )
    # Same physics in another form (angles instead of velocity components): round-off only.
    assert loads.normal == pytest.approx(normal, rel=1e-13)
    assert loads.inplane == pytest.approx(inplane, rel=1e-13)
    assert loads.radial == pytest.approx(radial, rel=1e-13)
    # Lift ⟂ and drag ∥ to the in-section relative wind (−U_T, −U_P) in the (y, z) plane.
    wind = np.array([-ut, -up]) / math.hypot(ut, up)
    force = np.array([loads.inplane, loads.normal])
    assert force @ wind == pytest.approx(loads.drag, rel=1e-13)
    assert loads.drag > 0


def test_drag_polar_and_zero_lift():
    ut = 0.6
    loads = section_loads(ut, 0.0, 0.0, 0.0, air_density=RHO, **AIRFOIL)
    q = 0.5 * RHO * AIRFOIL["chord"] * ut**2
    assert loads.lift == 0.0 and loads.normal == 0.0
    assert loads.drag == pytest.approx(q * AIRFOIL["cd0"], rel=1e-14)
    loads = section_loads(ut, 0.0, 0.0, 0.2, air_density=RHO, **AIRFOIL)
    assert loads.drag == pytest.approx(q * (AIRFOIL["cd0"] + AIRFOIL["cd2"] * 0.04), rel=1e-14)
    # Still air on the section: no load, no division by zero.
    still = section_loads(0.0, 0.0, 0.3, 0.2, air_density=RHO, **AIRFOIL)
    assert still.normal == 0.0 and still.inplane == 0.0 and still.radial == 0.0


def test_reverse_flow_signs():
    # A nose-up section in reverse flow is loaded downward (flat plate seen from behind),
    # and so is a section in downflow, in forward and in reverse flow alike.
    nose_up = section_loads(-0.2, 0.0, 0.0, 0.1, air_density=RHO, **AIRFOIL)
    assert nose_up.normal < 0
    for ut in (0.2, -0.2):
        assert section_loads(ut, 0.01, 0.0, 0.0, air_density=RHO, **AIRFOIL).normal < 0
    # Drag always pushes the section along the wind: aft (−y) in forward flow, forward in reverse.
    assert section_loads(0.2, 0.0, 0.0, 0.0, air_density=RHO, **AIRFOIL).inplane < 0
    assert section_loads(-0.2, 0.0, 0.0, 0.0, air_density=RHO, **AIRFOIL).inplane > 0


def test_symmetries():
    rng = np.random.default_rng(1)
    ut, up = rng.uniform(-1, 1, 50), rng.uniform(-0.2, 0.2, 50)
    ur, theta = rng.uniform(-0.4, 0.4, 50), rng.uniform(-0.3, 0.3, 50)
    base = section_loads(ut, up, ur, theta, air_density=RHO, **AIRFOIL)
    # Mirror in the chord plane (θ, U_P → −θ, −U_P): the normal force flips, in-plane does not.
    mirror = section_loads(ut, -up, ur, -theta, air_density=RHO, **AIRFOIL)
    np.testing.assert_allclose(mirror.normal, -base.normal, atol=1e-15)
    np.testing.assert_allclose(mirror.inplane, base.inplane, atol=1e-15)
    # Rotate the symmetric section 180° about its span axis: the wind reverses, the force too.
    rotated = section_loads(-ut, -up, -ur, theta, air_density=RHO, **AIRFOIL)
    np.testing.assert_allclose(rotated.normal, -base.normal, atol=1e-15)
    np.testing.assert_allclose(rotated.inplane, -base.inplane, atol=1e-15)
    np.testing.assert_allclose(rotated.radial, -base.radial, atol=1e-15)
    # Linear in the density and in the chord (the forces are ½ρ̂cU²C).
    double = section_loads(ut, up, ur, theta, air_density=2 * RHO, **AIRFOIL)
    np.testing.assert_allclose(double.normal, 2 * base.normal, rtol=1e-14)


def test_analytic_derivatives_match_finite_differences():
    rng = np.random.default_rng(2)
    args = {
        "tangential": rng.uniform(0.2, 1.0, 30),
        "perpendicular": rng.uniform(-0.1, 0.1, 30),
        "radial": rng.uniform(-0.4, 0.4, 30),
        "theta": rng.uniform(-0.2, 0.3, 30),
    }
    args["tangential"][:5] *= -1  # reverse flow too
    derivatives = section_load_derivatives(**args, air_density=RHO, **AIRFOIL)
    for variable in args:
        step = 1e-6
        plus = dict(args, **{variable: args[variable] + step})
        minus = dict(args, **{variable: args[variable] - step})
        lp = section_loads(*plus.values(), air_density=RHO, **AIRFOIL)
        lm = section_loads(*minus.values(), air_density=RHO, **AIRFOIL)
        for component in ("normal", "inplane", "radial"):
            numeric = (getattr(lp, component) - getattr(lm, component)) / (2 * step)
            # Central difference: truncation O(step²) ≈ 1e-12, round-off ≈ 1e-16/step ≈ 1e-10.
            np.testing.assert_allclose(
                derivatives[(component, variable)],
                numeric,
                atol=1e-9,
                err_msg=f"{component}/{variable}",
            )


def test_velocities_of_the_undeformed_blade_are_classical():
    psi = np.linspace(0, 2 * np.pi, 13)[:, None]
    r = np.linspace(0.1, 1, 5)[None, :]
    mu, lam, precone = 0.3, 0.04, 0.05
    vel = section_velocities(psi, r, mu, lam)
    np.testing.assert_allclose(vel.tangential, r + mu * np.sin(psi), atol=1e-15)
    np.testing.assert_allclose(vel.perpendicular, np.full(vel.tangential.shape, lam), atol=1e-15)
    np.testing.assert_allclose(
        vel.radial, np.broadcast_to(mu * np.cos(psi), vel.radial.shape), atol=1e-15
    )
    # Precone: the coned blade sees the free stream's component μ sin β_p cos ψ through it.
    coned = section_velocities(psi, r, mu, lam, precone=precone)
    expected = lam * np.cos(precone) + mu * np.sin(precone) * np.cos(psi)
    np.testing.assert_allclose(
        coned.perpendicular, np.broadcast_to(expected, coned.radial.shape), atol=1e-15
    )


def test_velocities_of_rigidly_displaced_blade_are_second_order_accurate():
    psi, rho, mu, lam = 0.7, 0.8, 0.3, 0.04
    errors = []
    for scale in (0.1, 0.05):
        beta, zeta, beta_rate, zeta_rate = 1.0 * scale, -0.6 * scale, 0.4 * scale, 0.3 * scale
        exact = rigid_blade_velocities(psi, rho, mu, lam, beta, beta_rate, zeta, zeta_rate)
        # Moderate-deflection description of the same motion (second order in the angles).
        w, v = rho * beta, rho * zeta
        u = -0.5 * rho * (beta**2 + zeta**2)
        vel = section_velocities(
            psi,
            rho,
            mu,
            lam,
            w=w,
            w_slope=beta,
            w_rate=rho * beta_rate,
            v=v,
            v_slope=zeta,
            v_rate=rho * zeta_rate,
            u=u,
            u_rate=-rho * (beta * beta_rate + zeta * zeta_rate),
        )
        errors.append(
            max(
                abs(vel.tangential - exact[0]),
                abs(vel.perpendicular - exact[1]),
                abs(vel.radial - exact[2]),
            )
        )
    # All first- and second-order terms are right, so the error is third order in the angles:
    # halving them divides it by about 8 (measured ratio asserted to be within 6–10).
    ratio = errors[0] / errors[1]
    assert 6.0 < ratio < 10.0, errors
    assert errors[0] < 5e-4  # third order of 0.1-rad angles: measured 2.1e-4 (ratio 7.5)


def test_lift_blend_is_linear_then_joins_the_flat_plate_smoothly():
    # aα exactly up to 25°; beyond, C¹ and odd, reaching 0 with slope −a at ±90°, so that C_l
    # is continuous with a continuous slope across the wrap of α (flow normal to the chord).
    from aeroelastic.aero.sections import LINEAR_LIFT_LIMIT, lift_coefficient

    a = 5.73
    alpha = np.linspace(-LINEAR_LIFT_LIMIT, LINEAR_LIFT_LIMIT, 11)
    np.testing.assert_array_equal(lift_coefficient(alpha, a)[0], a * alpha)
    eps = 1e-7
    for point in (LINEAR_LIFT_LIMIT, -LINEAR_LIFT_LIMIT):
        below, above = lift_coefficient(np.array([point - eps, point + eps]), a)
        assert abs(below[1] - below[0]) < 1e-5 and abs(above[1] - above[0]) < 1e-5
    edge = lift_coefficient(np.array([np.pi / 2 - eps, -np.pi / 2 + eps]), a)
    np.testing.assert_allclose(edge[0], 0.0, atol=1e-5)
    np.testing.assert_allclose(edge[1], -a, rtol=1e-5)
    # the analytic slope is the derivative of C_l (central differences, truncation 1e-8)
    x = np.linspace(-1.5, 1.5, 61)
    cl_p, cl_m = lift_coefficient(x + 1e-6, a)[0], lift_coefficient(x - 1e-6, a)[0]
    np.testing.assert_allclose((cl_p - cl_m) / 2e-6, lift_coefficient(x, a)[1], atol=1e-6)
