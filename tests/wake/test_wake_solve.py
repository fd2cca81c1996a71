"""Free-wake solution: hover and μ = 0.3 physics against independent references, convergence,
errors and the result Dataset. Coarse lattices (Δψ = 10°) keep the whole file near 15 s."""

import pickle

import numpy as np
import pytest
import xarray as xr

from aeroelastic.aero.momentum import glauert_induced_inflow
from aeroelastic.reference.analytical import glauert_inflow_fixed_point
from wake import WakeConvergenceError, WakeInputError, WakeSettings, solve_wake
from wake.blade_vortices import span_edges
from wake.lattice import WakeLattice, landgrebe_coefficients, landgrebe_trajectory
from wake.solve import _start_geometry

N_BLADES = 4
R_STATIONS = np.linspace(0.05, 0.99, 30)
MU, ALPHA, CT_FF, CT_HOVER = 0.3, np.radians(5.0), 0.007, 0.005
#: The starting wake's momentum inflow, as the aeroelastic adapter gives it.
LAMBDA_FF, LAMBDA_HOVER = glauert_induced_inflow(CT_FF, MU, ALPHA), np.sqrt(CT_HOVER / 2)


def uniform_circulation(ct, n_psi=1):
    """Spanwise-uniform Γ whose blade-element thrust (N_b/π)∫Γ r dr over the panels is C_T."""
    inner = span_edges(R_STATIONS, 1.0)[0]
    gamma = np.pi * ct / (N_BLADES * (1.0 - inner**2) / 2.0)
    psi = np.arange(n_psi) * 2 * np.pi / n_psi
    return xr.DataArray(
        np.full((n_psi, R_STATIONS.size), gamma),
        dims=("psi", "r"),
        coords={"psi": psi, "r": R_STATIONS},
    )


def disk_mean(lam, r_min=None, r_max=None):
    """Area-weighted mean of λ(ψ, r) over the annulus r_min ≤ r ≤ r_max of the stations."""
    part = lam.sel(r=slice(r_min, r_max))
    r = part["r"]
    return float((part * r).mean("psi_blade").integrate("r") / ((r[-1] ** 2 - r[0] ** 2) / 2))


def forward_flight(dpsi=10.0, turns=3):
    settings = WakeSettings(dpsi_deg=dpsi, n_free_turns=turns, progress=False)
    return solve_wake(
        settings,
        n_blades=N_BLADES,
        mu=MU,
        alpha_disk=ALPHA,
        ct=CT_FF,
        momentum_inflow=LAMBDA_FF,
        gamma_bound=uniform_circulation(CT_FF, 36),
    )


@pytest.fixture(scope="module")
def hover():
    settings = WakeSettings(dpsi_deg=10.0, n_free_turns=4, progress=False)
    return solve_wake(
        settings,
        n_blades=N_BLADES,
        mu=0.0,
        alpha_disk=0.0,
        ct=CT_HOVER,
        momentum_inflow=LAMBDA_HOVER,
        gamma_bound=uniform_circulation(CT_HOVER),
        psi_blade=np.radians(np.arange(0.0, 360.0, 10.0)),
    )


@pytest.fixture(scope="module")
def cruise():
    return forward_flight()


def test_hover_is_axisymmetric(hover):
    # Identical blades in hover: λ must not depend on azimuth (the blade shifts are exact
    # rotations), to round-off accumulated over the relaxation.
    lam = hover.lambda_induced.values
    assert np.abs(lam - lam[:1]).max() < 1e-10 * np.abs(lam).max()


def test_hover_mean_inflow_against_momentum_theory(hover):
    # Uniform Γ is the ideal loading, for which momentum theory gives λ_h = √(C_T/2). 10 %
    # allows for what the actuator disk lacks: discrete blades and tip vortices (measured 2.1 %).
    lam_h = np.sqrt(CT_HOVER / 2)
    assert disk_mean(hover.lambda_induced) == pytest.approx(lam_h, rel=0.10)


def test_hover_contraction_against_landgrebe_and_momentum(hover):
    # Landgrebe's r(ζ) is a fit to smoke visualisations of model rotors (scatter of a few % R):
    # within 0.06 R over the first two turns (measured 0.051 R, near ζ = 120°: the tip vortex
    # stays at the tip in the rigid 30° near wake, so it starts contracting late; the bound was
    # 0.05 R with the 0.02 R core, widened with the 0.05 R default core, which measured 0.048 and
    # 0.051). Far downstream the slipstream of momentum theory has half the disk area,
    # r = 1/√2: the wake's last free turn within 0.03 R.
    zeta = hover.zeta.values
    xyz = hover.geometry.isel(blade=0, psi=0)
    radius = np.hypot(xyz.sel(xyz="x"), xyz.sel(xyz="y")).values
    landgrebe, _ = landgrebe_trajectory(zeta, CT_HOVER, 0.1, 0.0, N_BLADES)
    two_turns = zeta <= 4 * np.pi + 1e-9
    assert np.abs(radius - landgrebe)[two_turns].max() < 0.06
    assert radius[-1] == pytest.approx(1 / np.sqrt(2), abs=0.03)


def test_hover_descent_against_momentum_and_landgrebe(hover):
    # Past the first blade passage the tip vortices form a sheet between the slipstream (2λ far
    # downstream) and still air, so they descend at about the disk's mean λ per radian (within
    # 25 %, measured 16 % slower). Landgrebe's k2 = −1.41√(C_T/2) comes from twisted, non-uniformly
    # loaded model rotors whose inboard wake adds downwash; the uniform-Γ tip vortex descends
    # slower but at the same order: k2 ratio in [0.5, 1] (measured 0.61).
    zeta = hover.zeta.values
    z = hover.geometry.isel(blade=0, psi=0).sel(xyz="z").values
    n = round(2 * np.pi / (zeta[1] - zeta[0]))
    rate = (z[2 * n] - z[n]) / (2 * np.pi)
    assert -rate == pytest.approx(disk_mean(hover.lambda_induced), rel=0.25)
    k2 = landgrebe_coefficients(CT_HOVER, 0.1, 0.0, N_BLADES)["k2"]
    assert 0.5 <= rate / k2 <= 1.0


def test_forward_flight_mean_inflow_against_glauert(cruise):
    # Glauert's momentum theory gives the mean λ_i of a uniformly loaded disk: within 10 % over
    # the whole disk (discrete blades and tip vortices; measured +7.7 %) and away from the root
    # vortex and the tip region, 0.25 ≤ r ≤ 0.8 (measured −2.6 %).
    glauert = glauert_inflow_fixed_point(CT_FF, MU, ALPHA)
    assert cruise.attrs["momentum_inflow"] == pytest.approx(glauert, rel=1e-9)
    assert disk_mean(cruise.lambda_induced) == pytest.approx(glauert, rel=0.10)
    assert disk_mean(cruise.lambda_induced, 0.25, 0.8) == pytest.approx(glauert, rel=0.10)


def test_forward_flight_fore_aft_gradient_against_linear_models(cruise):
    # Linear inflow λ = λ0(1 + k_x r cos ψ + k_y r sin ψ), ψ = 0 aft: Drees' k_x =
    # (4/3)(1 − cos χ − 1.8μ²)/sin χ, χ = atan(μ/λ) the wake skew. Same sign and order:
    # the fitted k_x within a factor 2 of Drees' (measured 1.20 against 0.96).
    lam = cruise.lambda_induced
    r, psi = np.meshgrid(lam.r.values, lam.psi_blade.values)
    basis = np.stack([np.ones(r.size), (r * np.cos(psi)).ravel(), (r * np.sin(psi)).ravel()], 1)
    weight = np.sqrt(r.ravel())  # area weighting of the least-squares fit
    coef = np.linalg.lstsq(basis * weight[:, None], lam.values.ravel() * weight, rcond=None)[0]
    glauert = glauert_inflow_fixed_point(CT_FF, MU, ALPHA)
    chi = np.arctan(MU / (glauert + MU * np.tan(ALPHA)))
    drees = 4 / 3 * (1 - np.cos(chi) - 1.8 * MU**2) / np.sin(chi)
    k_x = coef[1] / coef[0]
    assert k_x > 0
    assert 0.5 <= k_x / drees <= 2.0


def test_inflow_converges_with_azimuth_step_and_turns(cruise):
    # Halving Δψ (10° → 5°) and doubling the free turns (2 → 4, i.e. 3.8 R → 7.5 R of wake)
    # must each change the mean inflow and its fore-aft part by under 3 % (measured < 1 %).
    coarse = forward_flight(10.0, 2)
    fine = forward_flight(5.0, 2)
    longer = forward_flight(10.0, 4)
    for other in (fine, longer):
        for r_range in ((None, None), (0.25, 0.8)):
            a, b = (
                disk_mean(coarse.lambda_induced, *r_range),
                disk_mean(other.lambda_induced, *r_range),
            )
            assert a == pytest.approx(b, rel=0.03)
    fore_aft = [
        float((ds.lambda_induced * np.cos(ds.psi_blade)).mean()) for ds in (coarse, fine, longer)
    ]
    assert fore_aft[0] == pytest.approx(fore_aft[1], rel=0.03)
    assert fore_aft[0] == pytest.approx(fore_aft[2], rel=0.03)


def test_warm_start_converges_at_once(cruise):
    # Restarting from a converged wake, the first PIPC update moves it by less than the tolerance.
    settings = WakeSettings(dpsi_deg=10.0, n_free_turns=3, progress=False)
    again = solve_wake(
        settings,
        n_blades=N_BLADES,
        mu=MU,
        alpha_disk=ALPHA,
        ct=CT_FF,
        momentum_inflow=LAMBDA_FF,
        gamma_bound=uniform_circulation(CT_FF, 36),
        initial=cruise,
    )
    assert again.attrs["start"] == "initial"
    assert again.iterations <= 2
    np.testing.assert_allclose(again.lambda_induced, cruise.lambda_induced, atol=2e-4)


def test_a_relaxation_split_into_budgets_is_the_same_iteration():
    # The inexact solves of the coupling (budget = 1 per outer iteration) are the PIPC
    # iteration cut into pieces: for the same Γ, relaxations of one iteration each, each
    # warm-started from the last, reach the geometry of one full relaxation after as many
    # iterations (only round-off apart: the same arithmetic), say "not converged" until the
    # last, which meets the tolerances, and never raise before max_iterations.
    settings = WakeSettings(dpsi_deg=30.0, n_free_turns=2, progress=False, tolerance=2e-3)
    kwargs = dict(n_blades=N_BLADES, mu=MU, alpha_disk=ALPHA, ct=CT_FF)
    kwargs.update(momentum_inflow=LAMBDA_FF, gamma_bound=uniform_circulation(CT_FF, 12))
    full = solve_wake(settings, **kwargs)
    assert full.attrs["converged"] == 1 and full.attrs["iterations"] > 2
    wake, flags = None, []
    for _ in range(full.attrs["iterations"]):
        wake = solve_wake(settings, initial=wake, budget=1, **kwargs)
        flags.append(wake.attrs["converged"])
        assert wake.attrs["iterations"] == 1
    assert flags == [0] * (len(flags) - 1) + [1]
    np.testing.assert_allclose(wake.geometry, full.geometry, rtol=0, atol=1e-12)
    np.testing.assert_allclose(wake.lambda_induced, full.lambda_induced, rtol=0, atol=1e-12)
    with pytest.raises(WakeInputError, match="budget"):
        solve_wake(settings, budget=0, **kwargs)


def test_a_coarse_wake_interpolated_onto_a_fine_lattice():
    # Grid sequencing's warm start: a 10 deg wake's markers onto the 5 deg lattice. Nodes the
    # lattices share keep their markers; the others are the means of their neighbours in ψ
    # (periodic: ψ = 355° lies between 350° and 0°) and in ζ; and the fine relaxation from it
    # converges to the fine wake of a prescribed start (same fixed point, fewer iterations).
    coarse = forward_flight(dpsi=10.0, turns=2)
    settings = WakeSettings(dpsi_deg=5.0, n_free_turns=2, progress=False)
    kwargs = dict(n_blades=N_BLADES, mu=MU, alpha_disk=ALPHA, ct=CT_FF)
    kwargs.update(momentum_inflow=LAMBDA_FF, gamma_bound=uniform_circulation(CT_FF, 36))
    lattice = WakeLattice.from_settings(settings, N_BLADES, np.hypot(MU, LAMBDA_FF))
    markers = _start_geometry(coarse, lattice)
    old = coarse.geometry.isel(blade=0).transpose("psi", "zeta", "xyz").values
    np.testing.assert_allclose(markers[::2, ::2], old, rtol=0, atol=1e-15)
    np.testing.assert_allclose(markers[-1, ::2], 0.5 * (old[-1] + old[0]), atol=1e-15)
    np.testing.assert_allclose(markers[::2, 1::2], 0.5 * (old[:, :-1] + old[:, 1:]), atol=1e-15)
    cold = solve_wake(settings, **kwargs)
    warm = solve_wake(settings, initial=coarse, **kwargs)
    assert warm.attrs["start"] == "initial" and warm.attrs["iterations"] < cold.attrs["iterations"]
    # the same converged wake where the relaxation tests it (the first turn, the inflow at
    # the blade; older markers keep moving, WakeSettings.convergence_turns): each stops
    # within about its tolerance of the fixed point (1e-3 R per iteration, inflow change
    # 2e-3 of Glauert's), so 5e-3 R and 2e-3 allow the two paths. Measured 2.4e-3 R, 5e-5.
    first_turn = {"zeta": slice(0, lattice.n_psi)}
    difference = np.abs(warm.geometry - cold.geometry).isel(first_turn).max()
    assert float(difference) < 5e-3
    inflow = np.sqrt(((warm.lambda_induced - cold.lambda_induced) ** 2).mean()) / LAMBDA_FF
    assert float(inflow) < 2e-3
    with pytest.raises(WakeInputError, match="free length"):
        _start_geometry(forward_flight(dpsi=10.0, turns=3), lattice)


def test_non_convergence_and_divergence_raise_with_history():
    gamma = uniform_circulation(CT_FF, 12)
    kwargs = dict(n_blades=N_BLADES, mu=MU, alpha_disk=ALPHA, ct=CT_FF, gamma_bound=gamma)
    kwargs["momentum_inflow"] = LAMBDA_FF
    # the relaxation named: under "auto" a failed relaxation hands over to the time march
    # (tests/wake/test_wake_low_speed.py)
    short = WakeSettings(
        dpsi_deg=30.0,
        n_free_turns=1,
        max_iterations=2,
        tolerance=1e-9,
        scheme="relaxation",
        progress=False,
    )
    with pytest.raises(WakeConvergenceError, match="did not converge") as err:
        solve_wake(short, **kwargs)
    assert err.value.iterations == 2 and len(err.value.residual_history) == 2
    assert err.value.tolerance == 1e-9
    strict = WakeSettings(
        dpsi_deg=30.0, n_free_turns=1, divergence_limit=1e-6, scheme="relaxation", progress=False
    )
    with pytest.raises(WakeConvergenceError, match="diverged") as err:
        solve_wake(strict, **kwargs)
    assert err.value.iterations == 1


def test_backends_agree_on_a_wake():
    # The whole solution through the NumPy reference: the same to round-off amplified by a
    # few relaxation iterations (1e-9 relative is far above it and far below any physics).
    gamma = uniform_circulation(CT_FF, 12)
    kwargs = dict(n_blades=2, mu=MU, alpha_disk=ALPHA, ct=CT_FF, gamma_bound=gamma)
    kwargs["momentum_inflow"] = LAMBDA_FF
    runs = [
        solve_wake(
            WakeSettings(dpsi_deg=30.0, n_free_turns=1, backend=b, tolerance=0.01, progress=False),
            **kwargs,
        )
        for b in ("taichi", "numpy")
    ]
    lam = [ds.lambda_induced.values for ds in runs]
    assert np.abs(lam[0] - lam[1]).max() < 1e-9 * np.abs(lam[1]).max()


def test_dataset_has_units_long_names_and_shapes(cruise):
    for name, var in {**cruise.data_vars, **cruise.coords}.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    n_psi, n_zeta = cruise.sizes["psi"], cruise.sizes["zeta"]
    assert cruise.geometry.dims == ("blade", "psi", "zeta", "xyz")
    assert cruise.geometry.shape == (N_BLADES, n_psi, n_zeta, 3)
    assert cruise.lambda_induced.dims == ("psi_blade", "r")
    np.testing.assert_allclose(cruise.gamma_tip, uniform_circulation(CT_FF).max())
    np.testing.assert_allclose(
        cruise.inflow, cruise.lambda_induced + MU * np.tan(ALPHA), rtol=1e-14
    )
    assert cruise.residual.size == cruise.attrs["iterations"]
    assert float(cruise.residual[-1]) < cruise.attrs["wake_tolerance"]
    # the release point is the blade tip of each blade at its own azimuth
    tips = cruise.geometry.isel(zeta=0)
    expected_angle = cruise.psi + 2 * np.pi * cruise.blade / N_BLADES
    expected_x = np.cos(expected_angle).transpose(*tips.sel(xyz="x").dims)
    np.testing.assert_allclose(tips.sel(xyz="x"), expected_x, atol=1e-14)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("dpsi_deg", 7.0),
        ("dpsi_deg", 0.0),
        ("n_free_turns", 0),
        ("n_free_turns", 2.5),
        ("core", "scully"),
        ("core_radius0", 0.0),
        ("sheet_core_radius", 0.0),
        ("station_core_radius", 0.0),
        ("station_core_radius", 0.3),
        ("relaxation", 1.5),
        ("tolerance", -1.0),
        ("far_wake", "infinite"),
        ("backend", "cuda"),
        ("convergence_turns", 9.0),
        ("scheme", "pc2b"),
        ("root_wake", "diffuse"),
        ("marching_below_mu", 1.5),
        ("average_tolerance", 0.0),
        ("max_revolutions", 1),
    ],
)
def test_settings_reject_bad_values_naming_the_field(field, value):
    with pytest.raises(WakeInputError, match=field):
        WakeSettings(**{field: value})


def test_solve_rejects_bad_inputs_naming_them():
    settings = WakeSettings(dpsi_deg=30.0, n_free_turns=1, progress=False)
    good = dict(
        n_blades=4,
        mu=0.3,
        alpha_disk=0.0,
        ct=0.007,
        momentum_inflow=glauert_induced_inflow(0.007, 0.3, 0.0),
        gamma_bound=uniform_circulation(0.007),
    )
    bad = (("mu", -0.1), ("ct", 0.2), ("alpha_disk", 1.0), ("n_blades", 5), ("momentum_inflow", -1))
    for field, value in bad:
        with pytest.raises(WakeInputError, match=field):
            solve_wake(settings, **{**good, field: value})
    with pytest.raises(WakeInputError, match="gamma_bound"):
        solve_wake(settings, **{**good, "gamma_bound": np.ones((3, 3))})
    bad_psi = uniform_circulation(0.007, 4).assign_coords(psi=[0.0, 1.0, 2.0, 7.0])
    with pytest.raises(WakeInputError, match="psi"):
        solve_wake(settings, **{**good, "gamma_bound": bad_psi})


def test_progress_bar_and_netcdf_round_trip(tmp_path, capsys):
    # The progress bar reports the iterations on stderr; the Dataset and its attributes
    # (the settings) are netCDF-safe and survive a round trip through h5netcdf unchanged.
    settings = WakeSettings(dpsi_deg=30.0, n_free_turns=1, progress=True)
    ds = solve_wake(
        settings,
        n_blades=N_BLADES,
        mu=MU,
        alpha_disk=ALPHA,
        ct=CT_FF,
        momentum_inflow=LAMBDA_FF,
        gamma_bound=uniform_circulation(CT_FF, 12),
    )
    assert "wake relaxation" in capsys.readouterr().err
    path = tmp_path / "wake.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        xr.testing.assert_identical(back.load(), ds)


def test_marker_strength_is_zero_before_the_roll_up(cruise):
    # The sheet rolls up at the near-wake age (30° by default): younger tip-vortex markers carry
    # no circulation, older ones the peak bound circulation of their release azimuth.
    zeta_deg = np.degrees(cruise.zeta.values)
    gamma = cruise.gamma.values
    assert np.all(gamma[:, zeta_deg < 30.0 - 1e-9] == 0.0)
    np.testing.assert_allclose(gamma[:, zeta_deg >= 30.0 - 1e-9], float(cruise.gamma_tip[0]))


def test_wake_errors_pickle_back_from_a_worker():
    # a worker process sends its exception to the parent by pickling it
    error = WakeConvergenceError("relaxation stalled", 3, [1e-2, 2e-2, 3e-2], 1e-3, [0.1])
    again = pickle.loads(pickle.dumps(error))
    assert type(again) is type(error) and str(again) == str(error)
    marched = WakeConvergenceError("march", 3, [1e-2] * 3, 5e-3, [0.1] * 3, "of the inflow")
    assert str(pickle.loads(pickle.dumps(marched))) == str(marched)
    assert "5.0e-03 of the inflow" in str(marched)
    assert again.residual_history == error.residual_history
