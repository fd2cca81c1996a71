"""Rigid blade on a flap-hinge spring: blade-element aerodynamics + TFE vs classical flapping.

The classical linear flap equation (uniform inflow, small angles, C_l = aα, no drag) of a blade
hinged on the axis with a lifting span [r0, 1] is, with K_a = ½ρ̂ca, I_b = 1/3 and
I_k = ∫_{r0}^1 r^k dr,

    I_b(β'' + ν²β) = K_a[θ_c(I3 + 2μs I2 + μ²s² I1) + θ_tw(I4 + 2μs I3 + μ²s² I2)
                        − λ(I2 + μs I1) − β'(I3 + μs I2) − μcβ(I2 + μs I1)],

s = sin ψ, c = cos ψ, θ_c = θ0 + θ1c c + θ1s s; for r0 = 0 it is the textbook
β'' + (γ/8)(1 + (4/3)μ s)β' + (ν² + (γ/8)((4/3)μc + μ² sin2ψ/2))β = (γ/8)(...). It is solved
by Fourier collocation (spectrally exact) in ``aeroelastic.reference.analytical``, which also
has its coning in closed form; the nonlinear model must approach it as the angles shrink, with
a difference quadratic in the angles.
"""

import numpy as np
import pytest

from aeroelastic.aero.inflow import DreesInflow, InflowState
from aeroelastic.aero.sections import air_density_parameter
from aeroelastic.reference.analytical import classical_coning, classical_flap_harmonics
from aeroelastic.reference.rigid_flap import RigidFlapBlade
from aeroelastic.reference.time_marching import shoot_periodic
from aeroelastic.response.temporal_fe import solve_periodic

LOCK, A, CHORD = 6.34, 5.73, 0.08
RHO = air_density_parameter(LOCK, A, CHORD)  # blade hinged on the axis: I_b = 1/3
AIRFOIL = dict(air_density=RHO, chord=CHORD, lift_slope=A)
CONTROLS = dict(collective=0.25, twist=-0.14, cyclic_cos=0.02, cyclic_sin=-0.08)
INFLOW = 0.05


def fixed_inflow(value):
    """A prescribed uniform λ field (the momentum models' interface with a test-chosen value)."""
    return lambda psi, r: np.full((np.size(psi), np.size(r)), value)


def blade(scale, mu, nu, cutout, drag=False):
    """Rigid blade with all angles (controls and inflow) multiplied by ``scale``."""
    controls = {key: scale * value for key, value in CONTROLS.items()}
    return RigidFlapBlade(
        flap_frequency=nu,
        air_density=RHO,
        chord=CHORD,
        lift_slope=A,
        cd0=0.0095 if drag else 0.0,
        cd2=0.2 if drag else 0.0,
        advance_ratio=mu,
        inflow=fixed_inflow(scale * INFLOW),
        root_cutout=cutout,
        n_span=16,
        **controls,
    )


def classical_harmonics(scale, mu, nu, cutout, n_harmonics=3):
    """Harmonics (K+1, 2) of the classical linear flap equation with all angles scaled."""
    controls = {key: scale * value for key, value in CONTROLS.items()}
    return classical_flap_harmonics(
        mu, nu, cutout, inflow=scale * INFLOW, n_harmonics=n_harmonics, **AIRFOIL, **controls
    )


def tfe_harmonics(model, n_harmonics=3):
    solution = solve_periodic(model.system(), 8, 5, tol=1e-12)
    return solution.harmonics(n_harmonics)[:, :, 0]


@pytest.mark.parametrize(("mu", "nu"), [(0.1, 1.0), (0.1, 1.15), (0.3, 1.1)])
def test_small_angle_limit_is_the_classical_flap_equation(mu, nu):
    scale, cutout = 1e-3, 0.3  # cutout > μ: no reverse flow, as the classical equation assumes
    ours = tfe_harmonics(blade(scale, mu, nu, cutout)) / scale
    reference = classical_harmonics(scale, mu, nu, cutout) / scale
    # What remains is quadratic in the angles: the 0.84 % difference at the real angles
    # (next test) scaled by 1e-6 is 8e-9, measured 5e-9–8e-9; plus the TFE error of 8 order-5
    # elements on the harmonics (< 1e-10). Bound 5e-8 of the response.
    np.testing.assert_allclose(ours, reference, atol=5e-8 * np.abs(reference).max())


def test_nonlinear_difference_is_quadratic_in_the_angles():
    mu, nu, cutout = 0.1, 1.1, 0.3
    differences = []
    for scale in (1.0, 0.5):
        ours = tfe_harmonics(blade(scale, mu, nu, cutout))
        reference = classical_harmonics(scale, mu, nu, cutout)
        differences.append(np.abs(ours - reference).max() / np.abs(reference).max())
    # At the real angles the exact inflow angle, the U² = U_T² + U_P² dynamic pressure and
    # sin β cos β change the flapping by about 1 % (measured 0.84 %), and the change scales as
    # the angles squared: halving them divides it by ≈ 4 (measured 4.00).
    assert differences[0] < 0.02
    assert 3.5 < differences[0] / differences[1] < 4.5, differences


def test_hover_closed_form():
    nu, cutout, scale = 1.0, 0.2, 1e-3
    h = tfe_harmonics(blade(scale, 0.0, nu, cutout)) / scale
    i2, i3, i4 = ((1 - cutout ** (k + 1)) / (k + 1) for k in (2, 3, 4))
    ka = 0.5 * RHO * CHORD * A
    beta0 = 3 * ka / nu**2 * (CONTROLS["collective"] * i3 + CONTROLS["twist"] * i4 - INFLOW * i2)
    # Hover at ν = 1: the flap response lags the cyclic pitch by exactly 90°, β1c = −θ1s,
    # β1s = θ1c, whatever the Lock number and cutout (aerodynamic damping = forcing weight).
    # Tolerance: the angle-squared remainder at 1e-3 rad (measured 5e-9–2.4e-8 relative).
    assert h[0, 0] == pytest.approx(beta0, rel=1e-6)
    assert h[1, 0] == pytest.approx(-CONTROLS["cyclic_sin"], rel=1e-6)
    assert h[1, 1] == pytest.approx(CONTROLS["cyclic_cos"], rel=1e-6)
    assert np.abs(h[2:]).max() < 1e-6 * abs(beta0)  # no higher harmonics in hover


def coning_closed_form(mu, nu, cutout, beta2s):
    """β0 of the classical equation, exact (harmonic balance), at the unscaled angles."""
    controls = {key: CONTROLS[key] for key in ("collective", "twist", "cyclic_sin")}
    return classical_coning(mu, nu, cutout, beta2s, inflow=INFLOW, **AIRFOIL, **controls)


def test_coning_closed_form_in_forward_flight():
    mu, nu, scale = 0.1, 1.1, 1e-3
    # Lifting from r0 = 0.3: no reverse flow; exact to the angle-squared remainder (7e-9).
    h = tfe_harmonics(blade(scale, mu, nu, 0.3)) / scale
    assert h[0, 0] == pytest.approx(coning_closed_form(mu, nu, 0.3, h[2, 1]), rel=1e-6)
    assert abs(h[2, 1]) > 1e-5 * abs(h[0, 0])  # the β2s term is present, and checked
    # Johnson's case r0 = 0 (the printed formula, γ from the Lock number).
    h = tfe_harmonics(blade(scale, mu, nu, 0.0)) / scale
    theta0, twist, t1s = CONTROLS["collective"], CONTROLS["twist"], CONTROLS["cyclic_sin"]
    johnson = LOCK / nu**2 * (
        theta0 * (1 + mu**2) / 8 + twist * (1 + 5 * mu**2 / 6) / 10 + mu * t1s / 6 - INFLOW / 6
    ) - LOCK * mu**2 * h[2, 1] / (16 * nu**2)
    assert johnson == pytest.approx(coning_closed_form(mu, nu, 0.0, h[2, 1]), rel=1e-14)
    # Lifting to the root, the span includes the reverse-flow circle r < −μ sin ψ, where the
    # nonlinear model's loads have the opposite sign to the classical ones and the integrand
    # kinks between Gauss points; measured 3e-4 of β0 (the circle's weight is O(μ³)).
    assert h[0, 0] == pytest.approx(johnson, rel=1e-3)


def test_tfe_matches_shooting_with_drees_inflow_drag_and_precone():
    # Full nonlinear model at μ = 0.35 with drag, precone and Drees inflow, lifting from
    # r0 = 0.36 > μ: the loads are smooth in ψ. (With a reverse-flow region in the lifting span
    # the force is only piecewise smooth in ψ and both solvers converge slowly: measured
    # 1.7e-6 at 12 × 5 elements, 2.4e-7 at 24 × 5, and 10 s of shooting; docs/validation.md.)
    inflow = DreesInflow().field(InflowState(0.007, 0.35, 0.08))
    model = RigidFlapBlade(
        flap_frequency=1.12,
        air_density=RHO,
        chord=CHORD,
        lift_slope=A,
        cd0=0.0095,
        cd2=0.2,
        advance_ratio=0.35,
        inflow=inflow,
        root_cutout=0.36,
        n_span=8,
        precone=0.04,
        **CONTROLS,
    )
    tfe = solve_periodic(model.system(), 12, 5, tol=1e-12)
    reference = shoot_periodic(model.system(), tol=1e-10, rtol=1e-10, atol=1e-12)
    psi = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    # TFE error of 12 order-5 elements measured 1.0e-8 (2.3e-10 at 24 elements); the shooting
    # orbit at rtol 1e-10 differs from one at 1e-12 by 6e-12. 3e-8 of a 0.03 rad response.
    np.testing.assert_allclose(tfe.evaluate(psi)[0], reference.evaluate(psi)[0], atol=3e-8)


def test_bad_flap_frequency_names_the_field():
    with pytest.raises(ValueError, match="flap_frequency"):
        RigidFlapBlade(
            flap_frequency=1.0,
            air_density=RHO,
            chord=CHORD,
            lift_slope=A,
            cd0=0.0,
            cd2=0.0,
            advance_ratio=0.1,
            inflow=fixed_inflow(0.05),
            hinge_offset=0.1,
        )
