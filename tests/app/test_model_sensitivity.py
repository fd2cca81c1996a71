"""The model-sensitivity study (issue 14, part 3) in quick mode with Drees inflow: its cases and
keys, labels, resumption, and its tables and figure (the physics of each optimum is tested in
tests/control/test_control_optimize.py, the options' in tests/response/test_model_options.py)."""

from __future__ import annotations

import io

import numpy as np
import pytest
from matplotlib.figure import Figure

from aeroelastic.app import paper_comparison as pc
from aeroelastic.app import plots
from aeroelastic.app.reproduce import STUDIES, markdown_table
from aeroelastic.app.studies import model_sensitivity_study
from aeroelastic.app.studies.cases import FLAP_LAG_INPUTS, optimization
from aeroelastic.app.studies.model_sensitivity import (
    QUICK_ITERATIONS,
    QUICK_OPTIONS,
    SENSITIVITY_DEVICES,
    SENSITIVITY_OPTIONS,
)
from aeroelastic.flight import SolverSettings
from aeroelastic.structure.rotor import load_rotor

#: Coarser than quick, to keep the module fast (as tests/app/test_studies.py): the study's
#: assembly does not depend on the resolution.
TEST_SETTINGS = SolverSettings(
    time_elements=4, time_order=4, modes=(("flap", 2), ("lag", 2), ("torsion", 1))
)
KWARGS = {"inflow": "drees", "quick": True, "settings": TEST_SETTINGS, "max_workers": 1}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """(results directory, the quick study's dataset): the paper's model and tip loss."""
    results = tmp_path_factory.mktemp("sensitivity_results")
    return results, model_sensitivity_study(results_dir=results, **KWARGS)


def test_cases_labels_and_keys(study):
    _, ds = study
    names = [f"{o}.{d}" for o in QUICK_OPTIONS for d in SENSITIVITY_DEVICES]
    assert list(ds.case.values) == names
    assert list(ds.option.values) == [o for o in QUICK_OPTIONS for _ in SENSITIVITY_DEVICES]
    assert list(ds.devices.values) == list(SENSITIVITY_DEVICES) * len(QUICK_OPTIONS)
    missing = [v for v in ds.variables if not {"units", "long_name"} <= set(ds[v].attrs)]
    assert not missing, f"variables without units/long_name: {missing}"
    assert int(ds.iterations_run.max()) <= QUICK_ITERATIONS
    # the paper's model ("none") is today's optimisation case: the same key as a case built
    # without options (its files are shared with the other studies' keys); tip loss another
    rotor = load_rotor("bo105")
    case = optimization(
        "x", rotor, 0.3, "drees", FLAP_LAG_INPUTS, TEST_SETTINGS, True, iterations=1
    )
    keys = dict(zip(ds.case.values, ds.case_key.values, strict=True))
    assert keys["none.flap+lag"] == case.key
    assert keys["tip_loss.flap+lag"] != case.key
    # the paper's values sit in their cases: Table 3's J_z at flap, Table 6's at flap + lag
    assert float(ds.paper_J_z.sel(case="none.flap")) == 69.25
    assert float(ds.paper_J_z.sel(case="tip_loss.flap+lag")) == 67.23
    # the option changes the optimum (tip loss: 4/rev M_x lower by 16 % at default settings)
    u = ds.u_optimal.sel(case=["none.flap+lag", "tip_loss.flap+lag"]).values
    assert np.linalg.norm(u[1] - u[0]) > 0.01 * np.linalg.norm(u[0])


def test_study_resumes_and_recomputes_only_a_lost_case(study):
    results, ds = study
    files = sorted((results / "model_sensitivity").glob("*.nc"))
    assert len(files) == len(ds.case)
    lost = next(f for f in files if f.name.startswith("tip_loss.lag-"))
    kept = {f: f.stat().st_mtime_ns for f in files if f != lost}
    lost.unlink()
    again = model_sensitivity_study(results_dir=results, **KWARGS)
    assert lost.is_file()  # recomputed
    assert {f: f.stat().st_mtime_ns for f in kept} == kept  # the others loaded, not rewritten
    # the same deterministic case, recomputed in this process (NaN: inputs a case lacks)
    assert np.allclose(again.u_optimal, ds.u_optimal, rtol=1e-12, atol=0.0, equal_nan=True)
    assert np.allclose(again.J_z, ds.J_z, rtol=1e-12, atol=0.0, equal_nan=True)


def test_tables_are_the_datasets_values_and_the_papers(study):
    _, ds = study
    baseline = pc.sensitivity_baseline_table(ds)
    assert list(baseline.index) == [*QUICK_OPTIONS, pc.PAPER_ROW]
    assert baseline.loc["tip_loss", "Mx [%]"] == float(
        ds.hub_vibration_baseline.sel(case="tip_loss.flap", component="Mx")
    )
    table = pc.sensitivity_table(ds)
    assert table.loc["none", "J_z reduction lag [%]"] == float(
        ds.J_z_reduction.sel(case="none.lag")
    )
    assert table.loc["tip_loss", "Fy change flap+lag [%]"] == float(
        ds.hub_vibration_change.sel(case="tip_loss.flap+lag", component="Fy")
    )
    assert table.loc[pc.PAPER_ROW, "J_z reduction flap+lag [%]"] == pytest.approx(100 - 67.23)
    assert table.loc[pc.PAPER_ROW, "Fx change flap+lag [%]"] == -100.0
    inputs = pc.sensitivity_inputs_table(ds)
    assert {c for c, _, _ in inputs.index} == {f"{o}.flap+lag" for o in QUICK_OPTIONS}
    conclusions = pc.sensitivity_conclusions_table(ds)
    assert len(conclusions) == len(pc.PAPER_CONCLUSIONS)
    assert set(conclusions["holds under"]) <= {"every", "some", "none"}
    # each verdict is its criterion applied to the table's value; the paper meets every
    # criterion it has a value for (the criteria are read from the paper's own numbers)
    for (statement, _, _, value, holds), (_, row) in zip(
        pc.PAPER_CONCLUSIONS, conclusions.iterrows(), strict=True
    ):
        for option in QUICK_OPTIONS:
            v = float(value(table.loc[option]))
            assert row[option] == f"{'yes' if holds(v) else 'no'} ({v:.1f})", statement
        paper = row["paper's value [the quantity's unit]"]
        assert np.isnan(paper) or holds(paper), statement
    for frame in (baseline, table, inputs, conclusions):
        text = markdown_table(frame)
        widths = {line.count("|") for line in text.splitlines()}
        assert len(widths) == 1, "a cell broke the markdown table"


def test_figure_renders_and_the_study_is_registered(study):
    _, ds = study
    fig = plots.plot_model_sensitivity(ds)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    fig.savefig(io.BytesIO(), format="png", dpi=40)
    registered = STUDIES["model_sensitivity"]
    assert registered.function is model_sensitivity_study and registered.fixed_inflow is None


def test_bad_option_and_device_names_are_clear_errors():
    with pytest.raises(ValueError, match="options = \\['wake'\\]"):
        model_sensitivity_study(inflow="drees", options=["wake"])
    with pytest.raises(ValueError, match="devices = \\('torsion',\\)"):
        model_sensitivity_study(inflow="drees", devices=("torsion",))
    assert set(QUICK_OPTIONS) <= set(SENSITIVITY_OPTIONS)


def test_tables_and_figure_of_the_flap_lag_optimum_alone(study):
    # The free-wake study runs the baseline and the flap + lag optimum alone (devices=...):
    # the tables keep the flap + lag columns equal to the full study's, give NaN for the
    # single-device ones, and the conclusions that need them are "not computed".
    _, ds = study
    subset = ds.isel(case=np.flatnonzero(ds.devices.values == "flap+lag"))
    full, part = pc.sensitivity_table(ds), pc.sensitivity_table(subset)
    both = [c for c in full.columns if "flap+lag" in c]
    assert np.allclose(part[both].drop(index=pc.PAPER_ROW), full[both].drop(index=pc.PAPER_ROW))
    assert part["J_z reduction flap [%]"].drop(index=pc.PAPER_ROW).isna().all()
    verdicts = pc.sensitivity_conclusions_table(subset)
    needs_singles = verdicts.index.str.startswith(("flap device", "flap + lag together", "each"))
    assert (verdicts.loc[needs_singles, "holds under"] == "-").all()
    assert (verdicts.loc[~needs_singles, "holds under"] != "-").all()
    assert isinstance(plots.plot_model_sensitivity(subset), Figure)


def test_leishman_beddoes_with_the_free_wake_counts_the_near_shed_wake_once():
    # The indicial lift deficiency is the near wake's shed vorticity: with the free wake its
    # cases turn the wake's own off; every other case keeps the rotor (and its keys).
    from aeroelastic.aero.free_wake import wake_settings_from_rotor
    from aeroelastic.app.studies.model_sensitivity import option_rotor

    rotor = load_rotor("bo105")
    assert wake_settings_from_rotor(rotor).shed_wake
    for label, (options, _) in SENSITIVITY_OPTIONS.items():
        wake_rotor = option_rotor(rotor, options, "free-wake")
        lb = label in ("leishman_beddoes", "kussner", "dynamic_stall", "all")
        assert wake_settings_from_rotor(wake_rotor).shed_wake is not lb, label
        if not lb:
            assert wake_rotor is rotor
        assert option_rotor(rotor, options, "drees") is rotor
    lb_rotor = option_rotor(rotor, SENSITIVITY_OPTIONS["all"][0], "free-wake")
    other = wake_settings_from_rotor(lb_rotor)
    assert other.dpsi_deg == wake_settings_from_rotor(rotor).dpsi_deg  # the rest of [wake] kept
    assert lb_rotor.name == rotor.name
