"""The results layer: every dataset variable is labelled from the one registry, with one unit,
and docs/glossary.md is the page the registry generates."""

from pathlib import Path

import pytest

from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.control.optimize import optimize_stiffness
from aeroelastic.flight import FlightCondition
from aeroelastic.results.glossary import glossary_markdown
from aeroelastic.results.variables import VARIABLES
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.fe_convergence import fe_convergence
from aeroelastic.structure.modes import natural_modes
from aeroelastic.trim.solve import solve

GLOSSARY = Path(__file__).resolve().parents[2] / "docs" / "glossary.md"


def assert_labelled_from_registry(ds, leading=()):
    for name, var in ds.variables.items():
        assert name in VARIABLES, f"{name} is not in the registry"
        spec = VARIABLES[name]
        assert var.attrs == spec.attrs(), name
        extra = tuple(d for d in var.dims[: len(var.dims) - len(spec.dims)] if d in leading)
        assert var.dims == (*extra, *spec.dims), name


@pytest.fixture(scope="module")
def solutions(bo105, quick_drees):
    flight = FlightCondition(0.35)
    schedule = StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.05, 30.0)}})
    # the session's solve(bo105, flight, "drees", settings=QUICK_SETTINGS)
    baseline = quick_drees(0.35)
    return baseline, solve(bo105, flight, "drees", schedule, QUICK_SETTINGS)


def test_solution_variables_come_from_the_registry(solutions, bo105):
    baseline, scheduled = solutions
    for ds in solutions:
        assert_labelled_from_registry(ds)
    # no empty dimension: the baseline has no device schedule to report
    assert all(size > 0 for size in baseline.sizes.values())
    assert "device_amplitude" not in baseline and "device_amplitude" in scheduled
    # the mode coordinate is the mode number in both the modes and the solution files
    modes = natural_modes(bo105)
    assert baseline.mode.dtype == modes.mode.dtype and list(baseline.label) == list(modes.label)


def test_control_and_modes_variables_come_from_the_registry(bo105, spawn_pool):
    control = optimize_stiffness(
        bo105,
        FlightCondition(0.35),
        {"flap": [2]},
        iterations=1,
        settings=QUICK_SETTINGS,
        executor=spawn_pool,  # the default, a local spawn pool: the session's
    )
    assert_labelled_from_registry(control)
    assert_labelled_from_registry(natural_modes(bo105))
    assert_labelled_from_registry(fe_convergence(bo105, [5, 7]), leading=("n_elements",))


def test_one_unit_per_variable():
    # CF: the units attribute is one unit, e.g. not "lb (forces), ft lb (moments)"
    for name, spec in VARIABLES.items():
        assert not any(mark in spec.units for mark in ("(", ",", " or ")), (name, spec.units)


def test_the_glossary_page_is_the_generated_one():
    assert GLOSSARY.read_text(encoding="utf-8") == glossary_markdown(), (
        "docs/glossary.md is stale: run python -m aeroelastic.results.glossary"
    )
