"""Sec. IV.C.4: the flap and lag devices together at μ = 0.3 (Tables 6, 7, Fig. 14)."""

from __future__ import annotations

import numpy as np

from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_LAG_INPUTS,
    check_inflow,
    optimization,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_paper_changes,
    with_paper_inputs,
)
from aeroelastic.app.studies.runner import run_study


def flap_lag_study(
    rotor="bo105",
    mu=0.3,
    inflow="free-wake",
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    bounds=None,
):
    """Optimal 2,3/rev flap and lag stiffness together (Tables 6, 7, Fig. 14).

    One case: it runs in this process, and its T-matrix columns run in parallel on
    ``executor`` (default a local spawn pool).

    Parameters
    ----------
    rotor : Rotor or str
    mu : float
        Advance ratio (paper: 0.3).
    inflow : str
        Inflow model (paper: the free wake).
    settings : SolverSettings, optional
    results_dir, executor
        See :func:`aeroelastic.app.studies.runner.run_study`.
    quick : bool
        Reduced resolution and fewer input iterations.
    bounds : (float, float), optional
        As :func:`aeroelastic.app.studies.single_device.single_device_study`.

    Returns
    -------
    xarray.Dataset
        Dimension ``case`` (one: ``flap+lag``): the optimisation result, the paper's Table 6
        inputs (``paper_amplitude``, ``paper_phase``), ``paper_J_z`` and Table 7's root-load
        changes ``paper_root_load_change`` (root_component, harmonic).
    """
    check_inflow(inflow)
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    case = optimization(
        "flap+lag", rotor, mu, inflow, FLAP_LAG_INPUTS, settings, quick, bounds=bounds
    )
    results = run_study("flap_lag", [case], results_dir, executor)
    ds = stack_optimizations(
        results, "case", ["flap+lag"], {"units": "1", "long_name": "devices varied together"}
    )
    ds = with_paper_changes(with_paper_inputs(ds, {"flap+lag": "table6"}), {"flap+lag": "table6"})
    t6, t7 = paper_tables()["table6"], paper_tables()["table7"]
    columns = [t7["harmonic"].index(int(n)) for n in ds.harmonic.values]
    table7 = np.array([np.asarray(t7[c])[columns] for c in ds.root_component.values])
    ds = ds.assign(
        paper_J_z=(
            "case",
            [t6["J_z"]],
            {"units": "1", "long_name": "optimal vibration index J_z, paper's Table 6"},
        ),
        paper_root_load_change=(
            ("root_component", "harmonic"),
            table7,
            {"units": "%", "long_name": "change of the root load harmonics, paper's Table 7"},
        ),
    )
    ds.attrs.update(
        title="flap and lag devices together (Tables 6, 7, Fig. 14)",
        mu=mu,
        inflow_model=inflow,
        rotor=rotor.name,
    )
    return ds
