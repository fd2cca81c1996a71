"""The free wake coupled to the trimmed response (issue 5), on a coarse wake (Δψ = 10°, 3 turns).

The full resolution (Δψ = 5°, 4 turns) is in benchmarks/bench_free_wake_trim.py and
docs/validation.md ("Free-wake coupled solution").
"""

import pickle
from dataclasses import replace
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest
import xarray as xr

from aeroelastic.aero.free_wake import FreeWake, WakeRelaxation, wake_settings_from_rotor
from aeroelastic.aero.free_wake_coupling import (
    PREVIOUS_SCHEME,
    CouplingSettings,
    adapted_relaxation,
    solve_with_free_wake,
)
from aeroelastic.aero.momentum import glauert_induced_inflow
from aeroelastic.app.cli import _root_load_report, main
from aeroelastic.app.wake_plots import (
    plot_hub_vibration_beside_paper,
    plot_inflow_map,
    plot_wake_geometry,
)
from aeroelastic.errors import WakeCouplingError, WakeRelaxationError
from aeroelastic.flight import FlightCondition
from aeroelastic.results.variables import VARIABLES
from aeroelastic.trim.solve import solve
from wake.errors import WakeConvergenceError
from wake.settings import WakeSettings
from wake.solve import solve_wake

matplotlib.use("Agg")

pytestmark = pytest.mark.slow

COARSE = {"dpsi_deg": 10.0, "n_free_turns": 3, "progress": False}


@pytest.fixture(scope="module")
def coupled(bo105):
    """``coupled(mu, coupling=None, **wake)``: the coarse free-wake solution of the BO-105 (the
    rotor file's [wake] table otherwise), solved once per module and worker for each input."""
    solutions = {}

    def solution(mu, coupling=None, **wake):
        key = (mu, coupling, tuple(sorted(wake.items())))
        if key not in solutions:
            settings = wake_settings_from_rotor(bo105, **{**COARSE, **wake})
            model = FreeWake(settings, CouplingSettings() if coupling is None else coupling)
            solutions[key] = solve(bo105, FlightCondition(mu=mu), inflow=model)
        return solutions[key]

    return solution


def disk_mean(ds):
    """Area-weighted mean of the induced inflow over the blade stations (trapezoid in r)."""
    lam = ds.lambda_induced.mean("wake_psi_blade").values
    r = ds.wake_r.values
    return np.trapezoid(lam * r, r) / np.trapezoid(r, r)


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
@pytest.mark.parametrize("mu", [0.25, 0.30, 0.35])
def test_converges_on_inflow_and_controls(mu, coupled):
    ds = coupled(mu)
    limits = CouplingSettings()
    assert float(ds.coupling_inflow_error[-1]) < limits.inflow_tolerance
    assert float(ds.coupling_controls_change[-1]) < limits.controls_tolerance_deg
    # the iteration contracts: the last change is a small fraction of the first (Drees → wake)
    assert float(ds.coupling_inflow_change[-1]) < 0.02 * float(ds.coupling_inflow_change[0])
    assert abs(float(ds.trim_residual[-1])) < 1e-6
    # the fixed point converges on its inflow error (with Anderson: the circulation residual)
    np.testing.assert_array_equal(ds.coupling_residual, ds.coupling_inflow_error)


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_anderson_mixing_finds_the_fixed_point_of_the_under_relaxed_iteration(coupled):
    # Two methods, two paths (Anderson mixing on the circulation residual; the under-relaxed
    # fixed point of the inflow map), one fixed point: the answers may differ by the two
    # remaining iteration errors (the fixed point's about twice its last RMS inflow change,
    # ≤ 2 % of the mean inflow). Issue 11 asks for 0.2 points of the 4/rev hub loads (% Fz0 /
    # Mz0) and 0.02° of the controls. Measured at μ = 0.3 (10° wake): 0.055 points (Mz),
    # 0.002° (θ_tr).
    a = coupled(0.30)
    b = coupled(0.30, coupling=CouplingSettings(method="anderson"))
    assert b.attrs["coupling_method"] == "anderson"
    assert np.all(np.isnan(b.coupling_relaxation)) and np.all(np.isnan(b.coupling_inflow_error))
    assert float(b.coupling_residual[-1]) < CouplingSettings().circulation_tolerance
    assert float(b.coupling_residual[-1]) < 0.02 * float(b.coupling_residual[0])
    assert np.max(np.abs(a.hub_vibration.values - b.hub_vibration.values)) < 0.2
    assert np.max(np.abs(a.controls.values - b.controls.values)) < 0.02


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_inexact_inner_solves_find_the_fixed_point_of_full_relaxations(coupled):
    # The default scheme relaxes a warm wake by one PIPC iteration per outer iteration (and
    # reuses the trim's Jacobian); the scheme before relaxed every wake to its tolerances.
    # Both end at the fixed point of fully relaxed wakes, each within its own iteration error
    # (≤ about twice the last RMS inflow change, 2 % of the mean inflow): issue 11's 0.2
    # points of the 4/rev hub loads (% Fz0 / Mz0) and 0.02° of the controls. Measured at
    # μ = 0.3 (10° wake, 3 turns): 0.029 points, 0.0009°; 23 relaxation iterations against 60.
    new = coupled(0.30)
    old = coupled(0.30, coupling=CouplingSettings(**PREVIOUS_SCHEME))
    assert np.max(np.abs(new.hub_vibration.values - old.hub_vibration.values)) < 0.2
    assert np.max(np.abs(new.controls.values - old.controls.values)) < 0.02
    # the old scheme relaxed every wake to its tolerances; the new one its cold start, and
    # after an outer iteration that met the outer tests; one iteration otherwise
    assert np.all(old.coupling_wake_converged == 1)
    limits = CouplingSettings()
    outer = (new.coupling_inflow_error.values < limits.inflow_tolerance) & (
        new.coupling_controls_change.values < limits.controls_tolerance_deg
    )
    iterations = new.coupling_wake_iterations.values
    assert np.all(iterations[1:][~outer[:-1]] == 1)
    assert iterations.sum() < 0.6 * old.coupling_wake_iterations.values.sum()
    # it stops at the first outer iteration that meets every test, the wake's own included
    met = outer & (new.coupling_wake_converged.values == 1)
    assert np.flatnonzero(met)[0] == new.sizes["coupling_iteration"] - 1


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_a_fine_wake_started_from_the_coarse_geometry_finds_the_same_fixed_point(coupled):
    # Grid sequencing at reduced resolution (a 15° stage before the 10° wake): the fine
    # stage's wake starts from the coarse geometry, interpolated, and is relaxed inexactly
    # after a coarse stage stopped at 5 %; the scheme before started it from the rigid wake
    # after a coarse stage converged to 1 %. The same fixed point within the two iteration
    # errors (issue 11's bounds, as above). (Each scheme's answer with the coarse stage is
    # 0.3 points of Mx from its answer without: the paths differ from the first outer
    # iteration, and the inflow tolerance allows that, docs/validation.md.) Measured 0.012
    # points, 0.0006°.
    staged = CouplingSettings(coarse_dpsi_deg=15.0)
    new = coupled(0.30, coupling=staged)
    old = coupled(0.30, coupling=replace(staged, **PREVIOUS_SCHEME))
    stages = new.coupling_wake_dpsi_deg.values
    assert stages[0] == 15.0 and stages[-1] == 10.0
    first_fine = np.flatnonzero(stages == 10.0)[0]
    assert int(new.coupling_wake_iterations[first_fine]) == 1  # a warm, inexact start
    old_fine = old.coupling_wake_iterations.values[old.coupling_wake_dpsi_deg.values == 10.0]
    assert old_fine[0] > 1  # from the rigid wake
    assert np.max(np.abs(new.hub_vibration.values - old.hub_vibration.values)) < 0.2
    assert np.max(np.abs(new.controls.values - old.controls.values)) < 0.02


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
@pytest.mark.parametrize(("mu", "tolerance"), [(0.25, 0.15), (0.30, 0.10), (0.35, 0.10)])
def test_mean_inflow_against_glauert(mu, tolerance, coupled):
    # Area mean over the aerodynamic span of the converged wake against Glauert's λ_i for the
    # same C_T, μ and shaft angle (issue 5: within 10 %, a peaked Γ(r) and discrete tip
    # vortices make the wake's mean a few % higher). At μ = 0.25 the coarse 10° wake of the
    # test is +12.8 %, the paper's 5° wake +8.8 % (docs/validation.md): 15 % for that case.
    ds = coupled(mu)
    reference = glauert_induced_inflow(
        ds.attrs["wake_ct"], ds.attrs["wake_mu"], ds.attrs["wake_alpha_disk_rad"]
    )
    assert disk_mean(ds) == pytest.approx(reference, rel=tolerance)


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_inflow_features(coupled):
    ds = coupled(0.25)
    lam = ds.lambda_induced.transpose("wake_psi_blade", "wake_r")
    psi = np.rad2deg(lam.wake_psi_blade.values)
    r = lam.wake_r.values
    mean = disk_mean(ds)
    front = (np.abs(psi - 180.0) <= 30.0)[:, None] & (r > 0.8)[None, :]
    rear = (np.abs(psi - 0.0) <= 30.0) | (np.abs(psi - 360.0) <= 30.0)
    rear = rear[:, None] & (r > 0.5)[None, :]
    # upwash at the leading edge of the disk: the tip vortices trail behind and below it
    assert np.min(lam.values[front]) < 0.0
    # and the fore-aft gradient of the linear models: more inflow at the rear
    assert np.mean(lam.values[rear]) > 1.15 * mean  # measured 1.30 (μ = 0.25)
    # tip-vortex interaction: on both sides, a blade passing over a vortex sees the inflow
    # change within a few core radii; measured as the largest spanwise jump between adjacent
    # stations outboard of 0.6 R, compared with the whole map's mean (a smooth linear map
    # changes by under 0.1 mean over one station)
    jump = np.abs(np.diff(lam.values, axis=1))[:, r[1:] > 0.6]
    for side in ((psi > 30) & (psi < 150), (psi > 210) & (psi < 330)):
        assert np.max(jump[side]) > 0.5 * mean


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_hub_loads_converge_with_wake_resolution_and_turns(coupled):
    # Coarse ladder here (15° → 10°, 2 → 3 free turns); 10° → 5° with 4 turns is in the docs
    # (largest change 0.7 % of Mz0 there). The N_b/rev loads are in % of Fz0 / Mz0; the change
    # from 15° to 10° is measured 1.65 (Mx), halving the step from 10° to 5° gives 0.55–0.7:
    # the first-order convergence of the straight-segment wake. Bound 2 points (5 % of Table
    # 2a's Mx, My) for the coarse step, 0.2 point for one more free turn (its far end is > 5 R
    # behind the disk at μ = 0.3).
    base = coupled(0.30)
    step = coupled(0.30, dpsi_deg=15.0).hub_vibration - base.hub_vibration
    turns = coupled(0.30, n_free_turns=2).hub_vibration - base.hub_vibration
    assert float(np.max(np.abs(step))) < 2.0
    assert float(np.max(np.abs(turns))) < 0.2  # measured 0.02


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_dataset_contents(coupled):
    ds = coupled(0.30)
    assert ds.wake_geometry.dims == ("blade", "wake_psi", "wake_zeta", "xyz")
    assert ds.wake_geometry.sizes["blade"] == 4 and ds.wake_geometry.sizes["wake_psi"] == 36
    assert ds.gamma_tip.dims == ("wake_psi",) and float(ds.gamma_tip.mean()) > 0.0
    n = ds.sizes["coupling_iteration"]
    for name in (
        "coupling_residual",
        "coupling_inflow_change",
        "coupling_controls_change",
        "coupling_wake_iterations",
        "coupling_wake_converged",
        "coupling_wake_seconds",
        "coupling_trim_seconds",
    ):
        assert ds[name].sizes["coupling_iteration"] == n
    for name, var in ds.variables.items():  # every one labelled from the one registry
        assert var.attrs == VARIABLES[name].attrs() and var.dims == VARIABLES[name].dims, name
    assert ds.attrs["wake_near_wake_deg"] == 60.0  # the rotor file's [wake] table was used
    # relaxed, not marched: no hand-over to the march to report (wake/solve.py)
    assert ds.attrs["wake_method"] == "relaxation" and ds.attrs["wake_relaxation_failure"] == ""
    # from μ = 0.24 up the default root wake is the concentrated root vortex (wake/settings.py)
    assert ds.attrs["wake_root_wake_model"] == "concentrated"


def test_non_convergence_raises_with_history(coupled):
    with pytest.raises(WakeCouplingError) as info:
        coupled(0.30, coupling=CouplingSettings(max_iterations=2))
    assert len(info.value.residual_history) == 2
    assert len(info.value.history["controls_change_deg"]) == 2
    assert len(info.value.history["wake_converged"]) == 2  # the inexact wakes' state too


def test_the_fine_stage_does_not_converge_without_the_wakes_own_tolerances(monkeypatch, bo105):
    # The inexact scheme's answer is the fixed point of full relaxations only because the last
    # wake must meet its own tolerances: with every wake reported short of them the outer tests
    # alone (met by the 14th outer iteration here, the default's count at 10°) must not end
    # it, and the budget runs out in WakeCouplingError with the whole history.
    relax = WakeRelaxation.relax

    def never_relaxed(self, *args, **kwargs):
        inflow = relax(self, *args, **kwargs)
        self.wake.attrs["converged"] = 0
        return inflow

    monkeypatch.setattr(WakeRelaxation, "relax", never_relaxed)
    settings = wake_settings_from_rotor(bo105, **COARSE)
    model = FreeWake(settings, CouplingSettings(max_iterations=16))
    with pytest.raises(WakeCouplingError) as info:
        solve(bo105, FlightCondition(mu=0.30), inflow=model)
    history, limits = info.value.history, CouplingSettings()
    assert len(info.value.residual_history) == 16 and not any(history["wake_converged"])
    assert history["residual"][-1] < limits.inflow_tolerance
    assert history["controls_change_deg"][-1] < limits.controls_tolerance_deg


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_root_load_report_beside_table_2b(coupled):
    lines = _root_load_report(coupled(0.30))
    assert sum(line.startswith("Mbeta") for line in lines) == 1
    assert sum("T.2b" in line for line in lines) == 6  # the paper's row under each of ours


@pytest.mark.xdist_group("free_wake")  # one worker shares the solutions
def test_figures(coupled):
    ds = coupled(0.30)
    for fig, n_axes in (
        (plot_wake_geometry(ds), 2),
        (plot_inflow_map(ds), 2),
        (plot_hub_vibration_beside_paper(ds), 1),
    ):
        assert len(fig.axes) == n_axes


def test_wake_relaxation_also_converges_on_the_inflow_at_the_blade():
    # The relaxation stops only when the RMS change of λ at the stations (over Glauert's
    # inflow) is below inflow_tolerance too; a tighter inflow tolerance needs more iterations
    # and leaves a smaller last change; an unreachable one raises with both histories.
    r = np.linspace(0.25, 0.95, 8)
    gamma = xr.DataArray(
        np.full((36, r.size), 0.02),
        dims=("psi", "r"),
        coords={"psi": np.arange(36) * np.pi / 18, "r": r},
    )
    args = dict(n_blades=4, mu=0.3, alpha_disk=np.radians(4.0), ct=0.007, gamma_bound=gamma)
    args["momentum_inflow"] = glauert_induced_inflow(0.007, 0.3, np.radians(4.0))
    base = WakeSettings(dpsi_deg=10.0, n_free_turns=2, progress=False, tolerance=0.05)
    loose = solve_wake(replace(base, inflow_tolerance=0.5), **args)
    tight = solve_wake(replace(base, inflow_tolerance=1e-4), **args)
    assert tight.sizes["iteration"] > loose.sizes["iteration"]
    assert float(tight.inflow_residual[-1]) < 1e-4
    assert tight.inflow_residual.sizes["iteration"] == tight.residual.sizes["iteration"]
    with pytest.raises(WakeConvergenceError) as info:
        solve_wake(
            replace(base, inflow_tolerance=1e-12, max_iterations=3, scheme="relaxation"), **args
        )
    assert len(info.value.inflow_history) == 3


def test_cli_solve_offers_the_free_wake(capsys):
    # the full `rotorvib solve --inflow free-wake` run (5° wake, ~25-45 s) is in the docs
    with pytest.raises(SystemExit) as info:
        main(["solve", "--help"])
    assert info.value.code == 0
    assert "free-wake" in capsys.readouterr().out


def test_relaxation_is_halved_only_when_the_iteration_stalls():
    coupling = CouplingSettings()

    def omegas(changes):
        out, omega, cut = [], coupling.relaxation, 0
        for n in range(len(changes) + 1):
            omega, cut = adapted_relaxation(omega, changes[:n], cut, coupling)
            out.append(omega)
        return out

    # measured converging histories, never halved: the baseline's 10 deg stage (about 0.65
    # per iteration), and a control iterate's 5 deg stage with a vortex-passage bump
    baseline = [1.63, 0.95, 0.31, 0.20, 0.12, 0.088, 0.076, 0.054, 0.032, 0.023, 0.016]
    bump = [0.1912, 0.0918, 0.0508, 0.0341, 0.0243, 0.0357, 0.019, 0.012]
    assert set(omegas(baseline)) == set(omegas(bump)) == {coupling.relaxation}
    # the cycle of the flexure case that failed (RMS change 2.8 % for ever): halved once
    # four changes are in, then not again until four more have passed; floor min_relaxation
    cycle = [0.028, 0.0281] * 6
    assert omegas(cycle) == [0.5] * 5 + [0.25] * 4 + [0.125] * 4
    assert adapted_relaxation(0.5, cycle, 0, replace(coupling, stall_ratio=1.0))[0] == 0.5
    with pytest.raises(ValueError, match="min_relaxation"):
        CouplingSettings(relaxation=0.2, min_relaxation=0.3)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("method", "newton"),
        ("circulation_tolerance", 0.0),
        ("anderson_memory", 0),
        ("mixing", 1.5),
        ("near_wake_feedback", "yes"),
    ],
)
def test_coupling_settings_name_a_bad_value(field, value):
    with pytest.raises(ValueError, match=field):
        CouplingSettings(**{field: value})


def test_a_coarse_stage_that_does_not_converge_hands_its_state_to_the_fine_stage(
    monkeypatch, bo105
):
    # The coarse wake only supplies the start (the answer is the fine wake's fixed point), so
    # its failure must not end the solution; a failure of the fine stage still raises, with an
    # error that pickles (a study's worker process sends it back to the parent).
    fine = wake_settings_from_rotor(bo105)  # 5 deg: the default coupling adds a 10 deg stage
    calls = []

    def fake_iterate(problem, relaxation, state, settings, coupling, history, bar):
        calls.append((settings.dpsi_deg, state))
        history["residual"].append(0.03)
        converged = settings.dpsi_deg != 10.0 and not problem.fine_fails
        return converged, problem, f"after {settings.dpsi_deg:g}", [0.0]

    monkeypatch.setattr("aeroelastic.aero.free_wake_coupling._iterate", fake_iterate)
    problem = SimpleNamespace(solve=lambda: ("drees start", []), fine_fails=False, n_blades=4)
    relaxation = SimpleNamespace(settings=fine, wake=None)
    solution = solve_with_free_wake(problem, relaxation)
    assert calls == [(10.0, "drees start"), (5.0, "after 10")] and solution.state == "after 5"
    assert solution.outer_history["coarse_converged"] is False
    problem.fine_fails = True
    with pytest.raises(WakeCouplingError, match="dpsi = 5 deg") as info:
        solve_with_free_wake(problem, relaxation)
    again = pickle.loads(pickle.dumps(info.value))
    assert again.residual_history == [0.03, 0.03] and again.history["coarse_converged"] is False


def test_a_wake_relaxation_that_fails_in_the_coarse_stage_leaves_the_fine_stage_to_solve(
    monkeypatch, bo105
):
    # measured: a large IBC input at mu = 0.3 made the 10 deg relaxation fail; the coarse stage
    # only supplies a start, so the fine stage must go on from the state before it, and a
    # relaxation failure in the fine stage still raises
    fine = wake_settings_from_rotor(bo105)
    calls = []

    def fake_iterate(problem, relaxation, state, settings, coupling, history, bar):
        calls.append((settings.dpsi_deg, state))
        if settings.dpsi_deg == 10.0 or problem.fine_fails:
            raise WakeRelaxationError("wake relaxation did not converge", 60, [5e-3])
        history["residual"].append(1e-3)
        return True, problem, f"after {settings.dpsi_deg:g}", [0.0]

    monkeypatch.setattr("aeroelastic.aero.free_wake_coupling._iterate", fake_iterate)
    problem = SimpleNamespace(solve=lambda: ("drees start", []), fine_fails=False, n_blades=4)
    relaxation = SimpleNamespace(settings=fine, wake=None)
    solution = solve_with_free_wake(problem, relaxation)
    assert calls == [(10.0, "drees start"), (5.0, "drees start")]
    assert solution.state == "after 5" and solution.outer_history["coarse_converged"] is False
    assert solution.outer_history["coarse_failure"].startswith("WakeRelaxationError")
    problem.fine_fails = True
    with pytest.raises(WakeRelaxationError):
        solve_with_free_wake(problem, relaxation)


@pytest.mark.parametrize("omega", [0.5, 0.25, 0.125])
def test_error_of_an_under_relaxed_noisy_map_is_the_change_over_sqrt_2_omega(omega):
    # Independent check of the error estimate the coupling converges on: iterate
    # x <- x + omega (G(x) - x) with G = x* + noise (the inflow map's vortex-passage noise,
    # no gain) and compare the iterate's RMS error with the RMS change per iteration.
    rng = np.random.default_rng(7)
    noise = rng.standard_normal((20_000, 64))  # 64 independent stations
    x, errors, changes = np.zeros(64), [], []
    for k, n in enumerate(noise):
        step = omega * (n - x)  # G(x) - x with x* = 0
        x = x + step
        if k >= 200:  # past the transient (ω = 0.125: (1 - ω)^200 ≈ 1e-12)
            errors.append(np.sqrt(np.mean(x**2)))
            changes.append(np.sqrt(np.mean(step**2)))
    estimate = np.mean(changes) * np.sqrt(0.5 / omega)  # what the coupling tests
    # the estimate assumes the change's RMS over the error's equals sqrt(2ω); the sampled
    # means carry ~0.2 % noise (1.3 M samples, correlated over 1/ω iterations): 2 % allowed
    assert np.mean(errors) == pytest.approx(estimate, rel=0.02)
