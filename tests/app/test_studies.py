"""The paper's studies in quick mode with Drees inflow: dataset shapes, labels and units, the
paper's numbers in the right places, and cross-checks between studies and against direct calls.

The physics of each solution and optimisation is validated where it is computed
(tests of aeroelastic.trim.solve and aeroelastic.control.optimize); here the checks are that a study
assembles the right cases, labels them, normalises them consistently, and resumes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from aeroelastic.app import plots
from aeroelastic.app.studies import (
    element_convergence_study,
    flap_lag_study,
    flap_mode_convergence_study,
    flexure_study,
    forward_speed_study,
    single_device_drees_study,
    single_device_study,
)
from aeroelastic.app.studies.cases import PERTURBATION, QUICK_ITERATIONS, stack
from aeroelastic.app.studies.convergence import CONVERGENCE_MODES
from aeroelastic.control.optimize import optimize_stiffness
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.results.netcdf_io import read_dataset, write_dataset
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.fe_convergence import fe_convergence

#: Coarser than quick, to keep the module fast: 4 x order-4 time elements, 2 flap, 2 lag and 1
#: torsion mode (the studies' logic does not depend on the resolution).
TEST_SETTINGS = SolverSettings(
    time_elements=4, time_order=4, modes=(("flap", 2), ("lag", 2), ("torsion", 1))
)
DREES = {"inflow": "drees", "quick": True, "settings": TEST_SETTINGS}

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """One results directory for the module: later studies reuse earlier cases from it."""
    return tmp_path_factory.mktemp("study_results")


@pytest.fixture(scope="module")
def pool(spawn_pool):
    """Two spawn workers shared by the module's studies (the session's: one start-up)."""
    return spawn_pool


@pytest.fixture(scope="module")
def drees_single(results, pool):
    return single_device_drees_study(
        results_dir=results, quick=True, settings=TEST_SETTINGS, executor=pool
    )


@pytest.fixture(scope="module")
def single(results, pool):
    return single_device_study(results_dir=results, executor=pool, **DREES)


@pytest.fixture(scope="module")
def flap_lag(results, pool):
    return flap_lag_study(results_dir=results, executor=pool, **DREES)


@pytest.fixture(scope="module")
def flexure(results, pool):
    return flexure_study(scales=(1.25,), results_dir=results, executor=pool, **DREES)


@pytest.fixture(scope="module")
def speed(results, pool):
    return forward_speed_study(mus=(0.35,), results_dir=results, executor=pool, **DREES)


def _assert_labelled(ds):
    missing = [v for v in ds.variables if not {"units", "long_name"} <= set(ds[v].attrs)]
    assert not missing, f"variables without units/long_name: {missing}"


def _files(results, study):
    return {p.name: p.stat().st_mtime_ns for p in (results / study).glob("*.nc")}


@pytest.mark.xdist_group("studies")
def test_element_convergence_study_is_fe_convergence_with_table1(results, bo105):
    ds = element_convergence_study(results_dir=results, quick=True)
    assert list(ds.n_elements.values) == [5, 11, 19]
    direct = fe_convergence(bo105, element_counts=[5, 11, 19])
    np.testing.assert_array_equal(ds.frequency, direct.frequency)  # the same computation
    # 5 elements vs Table 1: the validated 0.5 % (flap, lag) and 1.5 % (torsion, k_m not in
    # Table 1) of docs/validation.md; 19 elements move no frequency by 1.2 % (docs/model.md §2)
    error = np.abs(ds.frequency.sel(n_elements=5) / ds.paper_frequency - 1.0)
    assert float(error.where(ds.kind != "torsion").max()) < 5e-3
    assert float(error.where(ds.kind == "torsion").max()) < 1.5e-2
    assert float(np.abs(ds.relative_change).max()) < 1.2e-2
    _assert_labelled(ds)
    before = _files(results, "element_convergence")
    element_convergence_study(results_dir=results, quick=True)
    assert _files(results, "element_convergence") == before  # loaded, not rewritten


@pytest.mark.xdist_group("studies")
def test_tables_a1_a2_each_device_alone(drees_single, pool, bo105):
    ds = drees_single
    assert list(ds.case.values) == ["flap", "lag", "torsion"]
    assert ds.attrs["mu"] == 0.35 and ds.attrs["inflow_model"] == "drees"
    # Table A1 in its cells only: each case's own device row
    assert float(ds.paper_amplitude.sel(case="flap", device="flap", device_harmonic=2)) == 29.3
    assert float(ds.paper_phase.sel(case="torsion", device="torsion", device_harmonic=4)) == 134.9
    assert np.isnan(ds.paper_amplitude.sel(case="flap", device="lag", device_harmonic=2))
    assert float(ds.paper_hub_vibration_baseline.sel(component="My")) == 11.26
    # the same rotor and settings in every case: identical baselines
    base = ds.hub_vibration_baseline.values
    np.testing.assert_array_equal(base, np.broadcast_to(base[0], base.shape))
    # a case is a device's inputs alone: NaN amplitude on the other devices
    amp = ds.amplitude.sel(case="lag")
    assert np.isnan(amp.sel(device="flap")).all() and np.isfinite(amp.sel(device="lag")).sum() == 2
    # the stacked flap case is the direct optimisation with the same arguments
    direct = optimize_stiffness(
        bo105,
        FlightCondition(0.35),
        inputs={"flap": [2, 3]},
        inflow="drees",
        input_weight=1.0,
        iterations=QUICK_ITERATIONS,
        perturbation=PERTURBATION,
        settings=dataclasses.replace(TEST_SETTINGS, modes=CONVERGENCE_MODES),
        executor=pool,
    )
    # the input's labels depend on the label only: one coordinate of the joined index
    assert ds.input_device.dims == ("input",)
    assert list(ds.input_device.values) == ["flap"] * 4 + ["lag"] * 4 + ["torsion"] * 4
    stacked = ds.u_optimal.sel(case="flap", input=direct.input)
    np.testing.assert_allclose(stacked, direct.u_optimal, rtol=1e-12, atol=1e-15)
    _assert_labelled(ds)


@pytest.mark.xdist_group("studies")
def test_fig8_reuses_table_a1_flap_input_and_runs_in_two_workers(results, drees_single, pool):
    before = _files(results, "single_device_drees")
    ds = flap_mode_convergence_study(
        results_dir=results, quick=True, settings=TEST_SETTINGS, executor=pool
    )
    assert _files(results, "single_device_drees") == before  # Table A1 loaded, not recomputed
    assert list(ds.n_modes.values) == [2, 4]
    assert list(ds.component.values) == ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    # with 2 flap modes Fig. 8's case is Table A2's flap column: the same solution, the input
    # rebuilt from its amplitude (%) and phase (deg); round-off only (measured 2.4e-13)
    np.testing.assert_allclose(
        ds.hub_vibration.sel(n_modes=2),
        drees_single.hub_vibration_controlled.sel(case="flap"),
        rtol=1e-9,
    )
    np.testing.assert_allclose(
        ds.device_amplitude.sel(device="flap"),
        drees_single.amplitude.sel(case="flap", device="flap", device_harmonic=[2, 3]),
        rtol=1e-12,
    )
    _assert_labelled(ds)


def test_a_study_resumes_after_losing_a_case(tmp_path):
    schedule = StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.184, 44.4)}})
    kwargs = {
        "stiffness": schedule,
        "mode_counts": (2, 3, 4),
        "settings": TEST_SETTINGS,
        "results_dir": tmp_path,
        "max_workers": 1,
    }
    first = flap_mode_convergence_study(**kwargs)
    files = sorted((tmp_path / "flap_mode_convergence").glob("*.nc"))
    assert len(files) == 3
    stamps = {p: (p.stat().st_ino, p.stat().st_mtime_ns) for p in files}
    files[1].unlink()  # as if the study had been stopped before that case finished
    again = flap_mode_convergence_study(**kwargs)
    assert again.identical(first)
    assert files[1].exists()
    for p in (files[0], files[2]):  # the other cases were loaded, not recomputed
        assert (p.stat().st_ino, p.stat().st_mtime_ns) == stamps[p]


@pytest.mark.xdist_group("studies")
def test_tables_3_to_5_each_device_alone(single):
    ds = single
    assert list(ds.case.values) == [
        "flap",
        "lag",
        "torsion_W0.02",
        "torsion_W0.015",
        "torsion_2K_W0.015",
    ]
    assert list(ds.input_weight.values) == [1.0, 1.0, 0.02, 0.015, 0.015]
    assert float(ds.paper_amplitude.sel(case="flap", device="flap", device_harmonic=3)) == 47.1
    assert (
        float(ds.paper_phase.sel(case="torsion_2K_W0.015", device="torsion", device_harmonic=4))
        == 166.4
    )
    assert list(ds.paper_J_z.values[:2]) == [69.25, 84.23]
    assert float(ds.paper_hub_vibration_change.sel(case="flap", component="Fx")) == -80
    assert list(ds.paper_stiffness_min.values[:2]) == [35, 53]
    # W variants share the rotor (equal baselines); 2 K̄_phi is another rotor
    base = ds.hub_vibration_baseline
    np.testing.assert_array_equal(base.sel(case="torsion_W0.02"), base.sel(case="torsion_W0.015"))
    assert not np.allclose(
        base.sel(case="torsion_W0.015"), base.sel(case="torsion_2K_W0.015"), rtol=1e-6
    )
    # first update (same baseline T and z0): a ridge solution's norm falls as the weight grows
    norm = np.sqrt((ds.u.sel(iteration=1) ** 2).sum("input"))
    assert float(norm.sel(case="torsion_W0.015")) > float(norm.sel(case="torsion_W0.02"))
    assert (ds.J_z_final <= 100.0).all() and (ds.J_z_reduction == 100.0 - ds.J_z_final).all()
    _assert_labelled(ds)


@pytest.mark.xdist_group("studies")
def test_tables_6_7_flap_and_lag_together(flap_lag):
    ds = flap_lag
    assert list(ds.case.values) == ["flap+lag"]
    assert list(ds.device.values) == ["flap", "lag"]
    assert float(ds.paper_amplitude.sel(case="flap+lag", device="lag", device_harmonic=2)) == 32.2
    assert float(ds.paper_root_load_change.sel(root_component="Sx", harmonic=3)) == -40.02
    assert float(ds.paper_root_load_change.sel(root_component="Mbeta", harmonic=5)) == -23.13
    assert float(ds.paper_J_z.squeeze()) == 67.23
    assert ds.root_load_change.dims == ("case", "root_component", "harmonic")
    _assert_labelled(ds)


@pytest.mark.xdist_group("studies")
def test_bounded_study_keeps_the_stiffness_in_range_and_is_its_own_case(results, flap_lag, pool):
    ds = flap_lag_study(bounds=(0.8, 1.2), results_dir=results, executor=pool, **DREES)
    assert len(_files(results, "flap_lag")) == 2  # bounds are an input: a new case, a new file
    # bounds hold at 360 azimuths; between them (1 deg apart) K(psi) can pass a bound by
    # about A (n dpsi / 2)^2 / 2 < 1e-4 of K̄ for A < 1, n <= 3: 0.01 % points
    assert float(ds.stiffness_min.min()) > 80.0 - 0.01
    assert float(ds.stiffness_max.max()) < 120.0 + 0.01
    assert float(flap_lag.stiffness_max.max()) > 120.0  # the unbounded optimum goes beyond
    assert float(ds.J_z_final.squeeze()) > float(flap_lag.J_z_final.squeeze())


@pytest.mark.xdist_group("studies")
def test_flexure_sweep_shares_the_nominal_rotor_and_normalises_on_it(results, flexure):
    ds = flexure
    assert ds.J_z_final.dims == ("stiffness", "flexure_scale")
    assert list(ds.stiffness.values) == ["flap", "lag", "torsion"]
    assert list(ds.flexure_scale.values) == [1.0, 1.25]
    assert len(_files(results, "flexure")) == 4  # nominal once, plus one per stiffness
    assert len(set(ds.case_key.sel(flexure_scale=1.0).values)) == 1
    assert len(set(ds.case_key.sel(flexure_scale=1.25).values)) == 3
    nominal = ds.sel(flexure_scale=1.0)
    # the common index is the case's own at the nominal rotor (same W_z): round-off only
    np.testing.assert_allclose(nominal.J_z_baseline_common, 100.0, rtol=1e-12)
    np.testing.assert_allclose(nominal.J_z_controlled_common, nominal.J_z_final, rtol=1e-10)
    _assert_labelled(ds)


@pytest.mark.xdist_group("studies")
def test_forward_speed_normalises_on_the_mu_030_baseline(speed):
    ds = speed
    assert list(ds.mu.values) == [0.3, 0.35]  # the reference is added to the sweep
    assert list(ds.paper_J_z_baseline.values) == [100, 320]
    # independent path: the N_b/rev amplitudes in % of each case's own Fz0 / Mz0, to lb
    # and ft lb, against the mu = 0.3 ones: J = (100/6) sum (A_i / A_i,ref)^2; round-off only
    scale = np.stack([ds.Fz0_baseline_lb] * 3 + [ds.Mz0_baseline_ft_lb] * 3, axis=1)
    amplitude = ds.hub_vibration_baseline.values * scale
    expected = 100.0 / 6.0 * ((amplitude / amplitude[0]) ** 2).sum(axis=1)
    np.testing.assert_allclose(ds.J_z_baseline_common, expected, rtol=1e-10)
    _assert_labelled(ds)


def test_stacking_outer_joins_labels_and_keeps_conflicting_label_coordinates():
    def case(modes, frequency, key):
        return xr.Dataset(
            {"y": ("mode", np.ones(len(modes)), {"units": "1", "long_name": "y"})},
            coords={
                "mode": list(modes),
                "kind": ("mode", [m[0] for m in modes]),
                "frequency": ("mode", frequency),
            },
            attrs={"case_key": key},
        )

    a, b = case(["f1", "l1"], [1.1, 0.7], "a"), case(["f1", "t1"], [1.2, 4.6], "b")
    out = stack([a, b], "case", ["a", "b"], {"units": "1", "long_name": "case"})
    assert list(out.mode.values) == ["f1", "l1", "t1"]
    assert np.isnan(out.y.sel(case="a", mode="t1")) and float(out.y.sel(case="b", mode="f1")) == 1
    assert out.kind.dims == ("mode",) and list(out.kind.values) == ["f", "l", "t"]
    # f1's frequency differs between the cases (two rotors): it stays per case
    assert out.frequency.dims == ("case", "mode")
    assert list(out.case_key.values) == ["a", "b"]


@pytest.mark.xdist_group("studies")
def test_study_datasets_round_trip_through_netcdf(tmp_path, drees_single, flexure):
    for i, ds in enumerate((drees_single, flexure)):
        path = write_dataset(ds, tmp_path / f"study{i}.nc")
        xr.testing.assert_allclose(read_dataset(path), ds)


def test_unknown_inflow_is_refused_before_any_case(tmp_path):
    with pytest.raises(ValueError, match="inflow = 'vortex': unknown"):
        flap_lag_study(inflow="vortex", results_dir=tmp_path)
    assert not any(tmp_path.iterdir())


@pytest.mark.xdist_group("studies")
def test_figures_draw_from_the_study_datasets(
    tmp_path, results, drees_single, single, flap_lag, flexure, speed
):
    figures = [
        plots.plot_frequency_convergence(
            element_convergence_study(results_dir=results, quick=True)
        ),
        plots.plot_mode_shapes(
            element_convergence_study(results_dir=results, quick=True), "torsion"
        ),
        plots.plot_flap_mode_convergence(
            flap_mode_convergence_study(results_dir=results, quick=True, settings=TEST_SETTINGS)
        ),
        plots.plot_hub_vibration_bars(drees_single, "flap"),
        plots.plot_hub_vibration_bars(single, "lag"),
        plots.plot_stiffness_history(single, "flap"),
        plots.plot_hub_vibration_bars(flap_lag, "flap+lag"),
        plots.plot_jz_sweep(flexure, "lag"),
        plots.plot_jz_sweep(speed),
    ]
    for fig in figures:
        assert isinstance(fig, Figure) and fig.axes
    figures[-1].savefig(tmp_path / "fig18.png")
    assert (tmp_path / "fig18.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="stiffness: give"):
        plots.plot_jz_sweep(flexure)
