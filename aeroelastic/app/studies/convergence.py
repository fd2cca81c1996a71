"""Sec. IV.B: finite-element and modal convergence (Figs. 5–8, Tables A1 and A2).

- :func:`element_convergence_study`: frequencies and mode shapes for 5 to 19 elements
  (Figs. 5–7), one case (the whole mesh sweep takes well under a second).
- :func:`single_device_drees_study`: with 2 flap, 2 lag and 2 torsion modes, Drees inflow at
  μ = 0.35, the optimal inputs of each device alone and the hub vibration with each (Tables A1,
  A2).
- :func:`flap_mode_convergence_study`: the 4/rev hub loads with an increasing number of flap
  modes at the fixed optimal flap input of Table A1 (Fig. 8).
"""

from __future__ import annotations

import numpy as np

from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_INPUTS,
    LAG_INPUTS,
    TORSION_INPUTS,
    optimization,
    stack,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_paper_inputs,
)
from aeroelastic.app.studies.runner import Case, run_study
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.fe_convergence import PAPER_ELEMENT_COUNTS, fe_convergence
from aeroelastic.trim.solve import solve

#: Sec. IV.B's operating point and reduced modal basis.
CONVERGENCE_MU = 0.35
CONVERGENCE_MODES = (("flap", 2), ("lag", 2), ("torsion", 2))
#: Flap-mode counts of Fig. 8 (full, quick); the paper's curve is flat beyond four.
FLAP_MODE_COUNTS, QUICK_FLAP_MODE_COUNTS = (2, 3, 4, 5, 6), (2, 4)
QUICK_ELEMENT_COUNTS = (5, 11, 19)
#: Tables A1/A2's cases: each device alone, with the paper's input weight W = I.
SINGLE_DEVICE_CASES = {"flap": FLAP_INPUTS, "lag": LAG_INPUTS, "torsion": TORSION_INPUTS}


def element_convergence_study(
    rotor="bo105", element_counts=None, results_dir=None, executor=None, quick=False
):
    """Figs. 5–7: rotating frequencies and mode shapes for meshes of 5 to 19 elements.

    Parameters
    ----------
    rotor : Rotor or str
    element_counts : sequence of int, optional
        Default the paper's 5, 7, …, 19 (quick: 5, 11, 19).
    results_dir, executor
        See :func:`aeroelastic.app.studies.runner.run_study`.
    quick : bool

    Returns
    -------
    xarray.Dataset
        That of :func:`~aeroelastic.structure.fe_convergence.fe_convergence` (dimensions
        ``n_elements``,
        ``mode``, ``r``), with the paper's Table 1 frequencies as ``paper_frequency`` (mode).
    """
    rotor = study_rotor(rotor)
    if element_counts is None:
        element_counts = QUICK_ELEMENT_COUNTS if quick else PAPER_ELEMENT_COUNTS
    counts = [int(n) for n in element_counts]
    case = Case(
        "meshes-" + "-".join(map(str, counts)),
        fe_convergence,
        {"rotor": rotor, "element_counts": counts},
    )
    (ds,) = run_study("element_convergence", [case], results_dir, executor)
    table1 = paper_tables()["table1"]["frequencies_per_rev"]
    paper = [
        _nth(table1.get(label.split()[0], []), int(label.split()[1])) for label in ds.label.values
    ]
    return ds.assign(
        paper_frequency=(
            "mode",
            paper,
            {"units": "1/rev", "long_name": "rotating natural frequency, paper's Table 1"},
        )
    )


def _nth(values, n):
    """The n-th (1-based) of ``values``, NaN past its end."""
    return values[n - 1] if n <= len(values) else np.nan


def single_device_drees_study(
    rotor="bo105", settings=None, results_dir=None, executor=None, quick=False, max_workers=None
):
    """Tables A1 and A2: each device alone, 2+2+2 modes, Drees inflow at μ = 0.35.

    Parameters
    ----------
    rotor : Rotor or str
    settings : SolverSettings, optional
        Its mode counts are replaced by 2 flap, 2 lag, 2 torsion.
    results_dir, executor, max_workers
        See :func:`aeroelastic.app.studies.runner.run_study`.
    quick : bool
        Reduced resolution and fewer input iterations.

    Returns
    -------
    xarray.Dataset
        Dimension ``case`` (flap, lag, torsion): the optimisation results
        (:func:`aeroelastic.control.optimize.optimize_stiffness`), with ``paper_amplitude``,
        ``paper_phase`` (Table A1) and ``paper_hub_vibration`` (Table A2, with ``baseline``
        beside the cases).
    """
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick, modes=CONVERGENCE_MODES)
    cases = [
        optimization(name, rotor, CONVERGENCE_MU, "drees", inputs, settings, quick)
        for name, inputs in SINGLE_DEVICE_CASES.items()
    ]
    results = run_study("single_device_drees", cases, results_dir, executor, max_workers)
    ds = stack_optimizations(
        results,
        "case",
        list(SINGLE_DEVICE_CASES),
        {"units": "1", "long_name": "device varied (alone)"},
    )
    ds = _with_table_a(ds)
    ds.attrs.update(
        title="each device alone, 2 flap + 2 lag + 2 torsion modes (Tables A1, A2)",
        mu=CONVERGENCE_MU,
        inflow_model="drees",
        paper_inflow_model="drees",  # Sec. IV.B: Drees in the paper too, not a stand-in
        rotor=rotor.name,
    )
    return ds


def _with_table_a(ds):
    """Attach Table A1's inputs and Table A2's hub vibration to the single-device dataset.

    Table A2's columns are attached as extracted; its notes in ``paper_tables.toml`` doubt the
    row order of the flap column (a near-zero F_z), so compare magnitudes, not digits.
    """
    cases = list(ds.case.values)
    ds = with_paper_inputs(ds, dict.fromkeys(cases, "tableA1"), {c: c for c in cases})
    t = paper_tables()["tableA2"]
    order = [t["components"].index(c) for c in ds.component.values]
    hub = np.array([np.asarray(t[f"{c}_control"])[order] for c in cases])
    return ds.assign(
        paper_hub_vibration_controlled=(
            ("case", "component"),
            hub,
            {"units": "%", "long_name": "4/rev hub loads with control, paper's Table A2"},
        ),
        paper_hub_vibration_baseline=(
            "component",
            np.asarray(t["baseline"])[order],
            {"units": "%", "long_name": "4/rev hub loads, baseline, paper's Table A2"},
        ),
    )


def schedule_from_result(ds):
    """The optimal stiffness schedule of an optimisation result (its ``amplitude`` in % of K̄
    and ``phase`` in deg, over device × harmonic; NaN entries are not inputs)."""
    amp, phase = ds["amplitude"], ds["phase"]
    terms = {}
    for device in amp.device.values:
        for n in amp.device_harmonic.values:
            a = float(amp.sel(device=device, device_harmonic=n))
            if np.isfinite(a):
                p = float(phase.sel(device=device, device_harmonic=n))
                terms.setdefault(str(device), {})[int(n)] = (a / 100.0, p)
    return StiffnessSchedule.from_amplitude_phase(terms)


def flap_mode_convergence_study(
    rotor="bo105",
    stiffness=None,
    mode_counts=None,
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    max_workers=None,
):
    """Fig. 8: 4/rev hub loads with an increasing number of flap modes, input held fixed.

    Parameters
    ----------
    rotor : Rotor or str
    stiffness : StiffnessSchedule, optional
        The fixed input; default the optimal 2,3/rev flap input of
        :func:`single_device_drees_study` (computed, or loaded from ``results_dir``).
    mode_counts : sequence of int, optional
        Flap modes (default 2–6; quick 2 and 4), with 2 lag and 2 torsion modes.
    settings, results_dir, executor, quick, max_workers
        As :func:`single_device_drees_study`.

    Returns
    -------
    xarray.Dataset
        Dimension ``n_modes`` (flap modes): ``hub_vibration`` (% of Fz0 / Mz0),
        ``hub_force_amplitude`` (lb), ``hub_moment_amplitude`` (ft lb), ``Fz0``, ``Mz0``,
        ``controls``; the input's amplitudes and phases as ``device_amplitude`` / ``device_phase``.
    """
    rotor = study_rotor(rotor)
    if stiffness is None:
        flap = single_device_drees_study(
            rotor, settings, results_dir, executor, quick, max_workers
        ).sel(case="flap")
        stiffness = schedule_from_result(flap)
    if mode_counts is None:
        mode_counts = QUICK_FLAP_MODE_COUNTS if quick else FLAP_MODE_COUNTS
    mode_counts = [int(n) for n in mode_counts]
    cases = [
        Case(
            f"flap-modes-{n}",
            solve,
            {
                "rotor": rotor,
                "flight": FlightCondition(CONVERGENCE_MU),
                "inflow": "drees",
                "settings": study_settings(
                    settings, quick, modes=(("flap", n), *CONVERGENCE_MODES[1:])
                ),
                "stiffness": stiffness,
            },
        )
        for n in mode_counts
    ]
    results = run_study("flap_mode_convergence", cases, results_dir, executor, max_workers)
    variables = [
        "hub_vibration",
        "hub_force_amplitude",
        "hub_moment_amplitude",
        "Fz0",
        "Mz0",
        "controls",
    ]
    ds = stack(
        results,
        "n_modes",
        mode_counts,
        {"units": "1", "long_name": "number of flap modes (2 lag, 2 torsion)"},
        variables,
    )
    ds = ds.assign(
        device_amplitude=results[0].device_amplitude, device_phase=results[0].device_phase
    )
    ds.attrs.update(
        title="4/rev hub loads vs number of flap modes, fixed flap input (Fig. 8)",
        mu=CONVERGENCE_MU,
        inflow_model="drees",
        paper_inflow_model="drees",  # Sec. IV.B: Drees in the paper too, not a stand-in
        rotor=rotor.name,
    )
    return ds
