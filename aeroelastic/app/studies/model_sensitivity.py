"""Issue 14, part 3: how the paper's conclusions of Sec. IV.C depend on the model options.

For each model option of :mod:`aeroelastic.response.options` alone, and for all of them
together, at μ = 0.3: the baseline (Table 2a) and the optimal 2,3/rev stiffness of the flap
device alone, the lag device alone (Tables 3, 4) and both together (Table 6, Fig. 14). The
paper's conclusions are tested per option in
:func:`aeroelastic.app.paper_comparison.sensitivity_conclusions_table`.
"""

from __future__ import annotations

import numpy as np

from aeroelastic.aero.compressibility import Compressibility
from aeroelastic.aero.dynamic_stall import DynamicStall
from aeroelastic.aero.unsteady import LeishmanBeddoes
from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_INPUTS,
    FLAP_LAG_INPUTS,
    LAG_INPUTS,
    check_inflow,
    optimization,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_paper_changes,
    with_paper_inputs,
)
from aeroelastic.app.studies.runner import run_study
from aeroelastic.response.options import ModelOptions
from aeroelastic.structure.damping import ModalDamping
from aeroelastic.structure.rotor import rotor_from_dict

#: The structural damping of the damping option: 2 % of critical in every mode (a typical
#: hingeless-rotor blade figure; the paper gives none). The same in "all".
DAMPING = ModalDamping(0.02)

#: option label -> (the options, in words). "none": every option off, the paper's model (None:
#: the paper's cases keep their keys, :func:`~aeroelastic.app.studies.cases.optimization`).
#: "all": every option of the attached-flow model (dynamic stall is its own row, on top of
#: Leishman-Beddoes).
SENSITIVITY_OPTIONS = {
    "none": (None, "none: the paper's model"),
    "radial_inertia": (ModelOptions(radial_inertia=True), "radial inertia"),
    "pitch_rate": (ModelOptions(pitch_rate=True), "pitch rate (3/4-chord angle)"),
    "apparent_mass": (ModelOptions(apparent_mass=True), "apparent mass"),
    "damping": (ModelOptions(damping=DAMPING), "modal damping 2 %"),
    "tip_loss": (ModelOptions(tip_loss=True), "Prandtl tip loss"),
    "compressibility": (ModelOptions(compressibility=Compressibility()), "compressibility"),
    "leishman_beddoes": (ModelOptions(aerodynamics=LeishmanBeddoes()), "Leishman-Beddoes"),
    "kussner": (
        ModelOptions(aerodynamics=LeishmanBeddoes(inflow_response="kussner")),
        "Leishman-Beddoes, Kussner inflow",
    ),
    "dynamic_stall": (
        ModelOptions(aerodynamics=LeishmanBeddoes(dynamic_stall=DynamicStall())),
        "Leishman-Beddoes with dynamic stall",
    ),
    "all": (
        ModelOptions(
            aerodynamics=LeishmanBeddoes(),
            pitch_rate=True,
            apparent_mass=True,
            tip_loss=True,
            compressibility=Compressibility(),
            damping=DAMPING,
            radial_inertia=True,
        ),
        "all of them (attached flow)",
    ),
}

#: The quick study's options: the paper's model and the cheapest option that moves the loads
#: (tip loss: about as fast as the paper's model; Leishman-Beddoes makes a solve about 8 times
#: slower), each optimum with one control update (:data:`QUICK_ITERATIONS`).
QUICK_OPTIONS = ("none", "tip_loss")
QUICK_ITERATIONS = 1

#: devices -> (inputs, the paper's table).
SENSITIVITY_DEVICES = {
    "flap": (FLAP_INPUTS, "table3"),
    "lag": (LAG_INPUTS, "table4"),
    "flap+lag": (FLAP_LAG_INPUTS, "table6"),
}


def model_sensitivity_study(
    rotor="bo105",
    mu=0.3,
    inflow="free-wake",
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    options=None,
    max_workers=None,
    devices=None,
):
    """The baseline and the flap, lag and flap + lag optima under each model option.

    Parameters
    ----------
    rotor : Rotor or str
    mu : float
        Advance ratio (paper: 0.3).
    inflow : str
        Inflow model (paper: the free wake).
    settings : SolverSettings, optional
    results_dir, executor, max_workers
        See :func:`aeroelastic.app.studies.runner.run_study`.
    quick : bool
        Reduced resolution, :data:`QUICK_OPTIONS` and one control update per optimum.
    options : sequence of str, optional
        Keys of :data:`SENSITIVITY_OPTIONS` (default all, or :data:`QUICK_OPTIONS` if quick).
    devices : sequence of str, optional
        Keys of :data:`SENSITIVITY_DEVICES` (default all; the tables and the figure need all).

    Returns
    -------
    xarray.Dataset
        Dimension ``case`` (``<option>.<devices>``, one per option and device set) with the
        optimisation results of :func:`~aeroelastic.control.optimize.optimize_stiffness`
        stacked (:func:`~aeroelastic.app.studies.cases.stack_optimizations`), the coordinates
        ``option``, ``option_name`` and ``devices`` (case), and the paper's inputs and changes
        of each device set (Tables 3, 4, 6).
    """
    check_inflow(inflow)
    labels = list(QUICK_OPTIONS if quick and options is None else options or SENSITIVITY_OPTIONS)
    unknown = sorted(set(labels) - set(SENSITIVITY_OPTIONS))
    if unknown or not labels or len(set(labels)) != len(labels):
        raise ValueError(f"options = {options!r}: distinct names from {list(SENSITIVITY_OPTIONS)}")
    sets = list(devices or SENSITIVITY_DEVICES)
    if not set(sets) <= set(SENSITIVITY_DEVICES) or len(set(sets)) != len(sets):
        raise ValueError(f"devices = {devices!r}: distinct names from {list(SENSITIVITY_DEVICES)}")
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    grid = [(o, d) for o in labels for d in sets]
    cases = [
        optimization(
            f"{option}.{devices}",
            option_rotor(rotor, SENSITIVITY_OPTIONS[option][0], inflow),
            mu,
            inflow,
            SENSITIVITY_DEVICES[devices][0],
            settings,
            quick,
            options=SENSITIVITY_OPTIONS[option][0],
            iterations=QUICK_ITERATIONS if quick else None,
        )
        for option, devices in grid
    ]
    results = run_study("model_sensitivity", cases, results_dir, executor, max_workers)
    names = [c.name for c in cases]
    ds = stack_optimizations(
        results, "case", names, {"units": "1", "long_name": "model option and devices varied"}
    )
    ds = ds.assign_coords(
        option=("case", [o for o, _ in grid], {"units": "1", "long_name": "model option"}),
        option_name=(
            "case",
            [SENSITIVITY_OPTIONS[o][1] for o, _ in grid],
            {"units": "1", "long_name": "model option in words"},
        ),
        devices=("case", [d for _, d in grid], {"units": "1", "long_name": "devices varied"}),
    )
    tables = {name: SENSITIVITY_DEVICES[d][1] for name, (_, d) in zip(names, grid, strict=True)}
    ds = with_paper_changes(with_paper_inputs(ds, tables), tables)
    ds = ds.assign(
        paper_J_z=(
            "case",
            [_paper_j_z(tables[n]) for n in names],
            {"units": "1", "long_name": "optimal vibration index J_z, paper's Tables 3, 4, 6"},
        )
    )
    ds.attrs.update(
        title="sensitivity of the flap, lag and flap + lag optima to the model options",
        mu=mu,
        inflow_model=inflow,
        rotor=rotor.name,
    )
    return ds


def option_rotor(rotor, options, inflow):
    """The rotor an option's cases use: with Leishman-Beddoes and the free wake, the wake's
    near shed vorticity off (``[wake] shed_wake = false``), since the indicial lift deficiency
    already is the near wake's shed vorticity (docs/model.md §12); otherwise ``rotor`` itself,
    so that the other cases keep their keys.

    Parameters
    ----------
    rotor : Rotor
    options : ModelOptions or None
    inflow : str

    Returns
    -------
    Rotor
    """
    if inflow != "free-wake" or options is None:
        return rotor
    if not isinstance(options.aerodynamics, LeishmanBeddoes):
        return rotor
    data = rotor.to_dict()
    data["wake"] = {**data.get("wake", {}), "shed_wake": False}
    return rotor_from_dict(data, source="model_sensitivity")


def _paper_j_z(table):
    return float(paper_tables()[table].get("J_z", np.nan))
