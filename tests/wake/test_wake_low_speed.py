"""Low speed, 0 < μ ≤ 0.15: the periodic relaxation fails there, the time-accurate march
converges; the march against the relaxation where the wake is periodic, and its kinematics.

Γ(ψ, r) is the BO-105's own, from a Drees-inflow trim at the studies' quick settings; the
wake is the coarse lattice (Δψ = 10°, 4 free turns) on which the relaxation failed.
"""

import numpy as np
import pytest
import xarray as xr

from aeroelastic.aero.momentum import glauert_induced_inflow
from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.flight import FlightCondition
from aeroelastic.trim.solve import build_problem
from wake import WakeConvergenceError, WakeSettings, solve_wake

COARSE = dict(dpsi_deg=10.0, n_free_turns=4, progress=False)
#: The test's tolerance on the standard error of the averaged inflow: 1 % instead of the
#: default 0.5 %, which takes 24 revolutions at μ = 0.1 (the revolution-to-revolution
#: scatter there is ~2 % RMS of the mean inflow) against 13 (8 and 12 at μ = 0.05).
TEST_AVERAGE = 1e-2


@pytest.fixture(scope="module")
def drees_wake_inputs(bo105):
    """``inputs(mu)``: solve_wake's keyword arguments for the Drees-trimmed BO-105 at μ."""
    cache = {}

    def inputs(mu):
        if mu not in cache:
            flight = FlightCondition(mu=mu)
            problem, blade, _ = build_problem(bo105, flight, "drees", settings=QUICK_SETTINGS)
            state, _ = problem.solve()
            x = state.unknowns
            q, qd, _ = state.response.evaluate(problem.psi)
            r, gamma = blade.bound_circulation(problem.psi, q, qd, state.operating_point)
            ct, mu_d, alpha = float(x[6]), problem.mu * np.cos(x[4]), float(x[4])
            cache[mu] = dict(
                n_blades=problem.n_blades,
                mu=mu_d,
                alpha_disk=alpha,
                ct=ct,
                momentum_inflow=glauert_induced_inflow(ct, mu_d, alpha),
                gamma_bound=xr.DataArray(
                    gamma, dims=("psi", "r"), coords={"psi": problem.psi, "r": r}
                ),
            )
        return cache[mu]

    return inputs


def disk_mean(ds):
    """Area-weighted mean over the stations of the azimuth-mean induced inflow."""
    lam = ds.lambda_induced.mean("psi_blade").values
    r = ds.r.values
    return np.trapezoid(lam * r, r) / np.trapezoid(r, r)


@pytest.mark.parametrize("mu", [0.10])
def test_relaxation_fails_at_low_speed(drees_wake_inputs, mu):
    # The state before the march: the PIPC relaxation of this wake does not converge in its
    # default 60 iterations (measured last RMS change 0.24 R at μ = 0.05, 0.068 R at 0.10,
    # inflow changes 82 % and 26 % of the momentum inflow; docs/model.md). One μ is tested,
    # for the time it takes.
    settings = WakeSettings(scheme="relaxation", **COARSE)
    with pytest.raises(WakeConvergenceError, match="did not converge") as err:
        solve_wake(settings, **drees_wake_inputs(mu))
    assert err.value.iterations == settings.max_iterations


@pytest.mark.parametrize("mu", [0.05, 0.10])
def test_low_speed_marches_and_converges(drees_wake_inputs, mu):
    # The default ("auto") marches in time below μ = 0.24 and converges on the averaged
    # inflow; its area-weighted mean within 15 % of Glauert's momentum inflow, as at μ = 0.3
    # (discrete blades and tip vortices, the blade's peaked loading where momentum theory has
    # a uniform disk; measured −3.0 % at μ = 0.05, +2.8 % at 0.10 with the distributed inboard
    # wake of the default root_wake; −1.0 % and +5.8 % with the concentrated root vortex, and
    # with it the same to 0.1 % at the default tolerance).
    settings = WakeSettings(average_tolerance=TEST_AVERAGE, **COARSE)
    inputs = drees_wake_inputs(mu)
    ds = solve_wake(settings, **inputs)
    assert ds.attrs["method"] == "time_marching"
    errors = ds.inflow_residual.values
    assert errors[-1] < TEST_AVERAGE and np.all(np.isnan(errors[: COARSE["n_free_turns"] + 2]))
    assert disk_mean(ds) == pytest.approx(inputs["momentum_inflow"], rel=0.15)


def test_march_agrees_with_relaxation_where_the_wake_is_periodic(drees_wake_inputs):
    # At μ = 0.2 both converge: the periodic wake is stable, and the march must settle on it
    # (its revolutions repeat: scatter ~1e-4 of the mean). The two solutions differ only by the
    # far wake (momentum 2λ_i in the march, the last turn's velocity in the relaxation) and by
    # their iteration errors: mean inflow within 0.5 % (measured 0.11 %), the map within 2 %
    # RMS of the mean (measured 0.24 %; 0.10 % and 0.38 % with the concentrated root vortex).
    inputs = drees_wake_inputs(0.2)
    relaxed = solve_wake(WakeSettings(scheme="relaxation", **COARSE), **inputs)
    marched = solve_wake(WakeSettings(scheme="time_marching", **COARSE), **inputs)
    mean = disk_mean(relaxed)
    assert disk_mean(marched) == pytest.approx(mean, rel=5e-3)
    difference = marched.lambda_induced - relaxed.lambda_induced
    assert float(np.sqrt((difference**2).mean())) < 0.02 * mean


def test_march_without_circulation_convects_with_the_free_stream(drees_wake_inputs):
    # Γ = 0: no induced velocity, so each free marker moves by Δψ·V∞ per step along its
    # characteristic, X(ψ+Δψ, ζ+Δζ) = X(ψ, ζ) + Δψ V∞ exactly (round-off 1e-13 R), and the
    # averaged inflow is zero with zero scatter (converged after 3 averaged revolutions).
    inputs = {**drees_wake_inputs(0.1)}
    inputs["gamma_bound"] = inputs["gamma_bound"] * 0.0
    settings = WakeSettings(dpsi_deg=30.0, n_free_turns=1, scheme="time_marching", progress=False)
    ds = solve_wake(settings, **inputs)
    assert ds.attrs["iterations"] == 1 + 3
    x = ds.geometry.isel(blade=0).values
    n_near = round(settings.near_wake_deg / settings.dpsi_deg)
    step = x[:, n_near + 1 :] - np.roll(x, 1, axis=0)[:, n_near:-1]
    v_inf = np.array([inputs["mu"], 0.0, -inputs["mu"] * np.tan(inputs["alpha_disk"])])
    np.testing.assert_allclose(
        step, np.broadcast_to(np.radians(30.0) * v_inf, step.shape), atol=1e-13
    )
    assert np.all(ds.lambda_induced.values == 0.0)


def test_march_raises_with_history_when_it_does_not_settle(drees_wake_inputs):
    settings = WakeSettings(
        scheme="time_marching", max_revolutions=3, average_tolerance=1e-9, **COARSE
    )
    with pytest.raises(WakeConvergenceError, match="did not settle") as err:
        solve_wake(settings, **drees_wake_inputs(0.1))
    assert err.value.iterations == 3 and len(err.value.residual_history) == 3


def test_auto_marches_where_the_relaxation_finds_no_periodic_wake(drees_wake_inputs):
    # Under "auto", a relaxation that fails (here: μ = 0.1 relaxed, as marching_below_mu = 0
    # asks, with 5 iterations, far from converging) hands over to the march from the same
    # start: the result is the march's own, bitwise, and says why it marched. With the scheme
    # named ("relaxation") the failure is the caller's (test_relaxation_fails_at_low_speed).
    inputs = drees_wake_inputs(0.1)
    # the root wake named: "auto" would follow marching_below_mu (wake/settings.py)
    common = dict(average_tolerance=TEST_AVERAGE, root_wake="concentrated", **COARSE)
    fallback = solve_wake(WakeSettings(marching_below_mu=0.0, max_iterations=5, **common), **inputs)
    marched = solve_wake(WakeSettings(scheme="time_marching", **common), **inputs)
    assert fallback.attrs["method"] == "time_marching"
    assert "did not converge" in fallback.attrs["relaxation_failure"]
    assert "relaxation_failure" not in marched.attrs
    np.testing.assert_array_equal(fallback.lambda_induced, marched.lambda_induced)


def test_station_core_lets_the_march_settle_with_a_physical_core(drees_wake_inputs):
    # A physical tip-vortex core, 0.1 c = 0.008 R: a vortex passing within a core radius of a
    # blade station moves the inflow there by several times the mean, so the revolution-to-
    # revolution scatter of the inflow at the stations is large and the march's standard error
    # falls too slowly (here, Δψ = 15°, 2 turns for the time, μ = 0.15: 2.0e-2 after 20
    # revolutions, scatter ~8 %). With the tip vortices seen by the stations through a core of
    # at least c/2 = 0.04 R (station_core_radius) the scatter is ~3 % and the test's 1.2e-2 is
    # met after 12 revolutions (measured); the wake's own motion is the same physical core.
    # Measured with the near wake's shed vorticity off (the default before issue 11): at this
    # coarse resolution its shed vortices smooth the bare core's scatter enough for 1.2e-2 in
    # 20 revolutions, so the contrast is a setting of the test, not of the wake.
    coarse = dict(dpsi_deg=15.0, n_free_turns=2, core_radius0=0.008, progress=False)
    common = dict(scheme="time_marching", max_revolutions=20, shed_wake=False, **coarse)
    inputs = drees_wake_inputs(0.15)
    with pytest.raises(WakeConvergenceError, match="did not settle"):
        solve_wake(WakeSettings(average_tolerance=1.2e-2, **common), **inputs)
    ds = solve_wake(
        WakeSettings(station_core_radius=0.04, average_tolerance=1.2e-2, **common), **inputs
    )
    assert ds.inflow_residual.values[-1] < 1.2e-2
    # the floor smooths the near passages only: the disk-mean inflow is the bare physical
    # core's (averaged to a loose 3 %) within 10 % (measured −3.7 %; both are 17–22 % above
    # the numerical core's, which is Glauert's within 0.4 %: a thin core induces more)
    bare = solve_wake(WakeSettings(average_tolerance=3e-2, **common), **inputs)
    assert disk_mean(ds) == pytest.approx(disk_mean(bare), rel=0.1)


def test_station_core_below_the_vortex_core_changes_nothing(drees_wake_inputs):
    # station_core_radius is a lower bound on the core the stations see: below every tip-vortex
    # core (0.05 R here, growing with age) the inflow is the plain wake's, bitwise, by either
    # scheme (the relaxation at μ = 0.3 evaluates the stations in a pass of their own then).
    common = dict(dpsi_deg=30.0, n_free_turns=2, progress=False)
    for mu in (0.15, 0.3):
        inputs = drees_wake_inputs(mu)
        plain = solve_wake(WakeSettings(**common), **inputs)
        floored = solve_wake(WakeSettings(station_core_radius=0.04, **common), **inputs)
        np.testing.assert_array_equal(floored.lambda_induced, plain.lambda_induced)
        np.testing.assert_array_equal(floored.geometry, plain.geometry)


def test_sheet_core_sets_the_blade_vortices_core_only(drees_wake_inputs):
    # sheet_core_radius is the core of the blades' own vortices (bound, near wake, roll-up,
    # root wake); None is core_radius0's, so naming that value changes nothing, bitwise, and
    # another value leaves the tip vortex's core (Squire growth from core_radius0) as it was
    # while moving the inflow (the near-wake trailers lie half a panel from the stations).
    # (a few revolutions: the march's average need not settle for a bitwise comparison)
    common = dict(dpsi_deg=30.0, n_free_turns=2, core_radius0=0.008, progress=False)
    common.update(scheme="time_marching", average_tolerance=1.0)
    inputs = drees_wake_inputs(0.15)
    plain = solve_wake(WakeSettings(**common), **inputs)
    named = solve_wake(WakeSettings(sheet_core_radius=0.008, **common), **inputs)
    np.testing.assert_array_equal(named.lambda_induced, plain.lambda_induced)
    sheet = solve_wake(WakeSettings(sheet_core_radius=0.05, **common), **inputs)
    np.testing.assert_array_equal(sheet.core_radius, plain.core_radius)
    change = float(np.sqrt(((sheet.lambda_induced - plain.lambda_induced) ** 2).mean()))
    assert change > 0.01 * float(plain.lambda_induced.mean())
