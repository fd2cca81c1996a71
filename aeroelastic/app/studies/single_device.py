"""Sec. IV.C.1–3: each device alone at μ = 0.3 (Tables 3–5, Figs. 9–13).

Cases: the 2,3/rev flap device and the 2,3/rev lag device with the input weight W = I
(Tables 3, 4); the 3,4/rev torsion device with W = 0.02 I and 0.015 I (Tables 5a, 5b), and
with W = 0.015 I on a rotor whose torsion device is twice as stiff, 2 K̄_φ (Table 5c).
"""

from __future__ import annotations

from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_INPUTS,
    LAG_INPUTS,
    TORSION_INPUTS,
    check_inflow,
    optimization,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_paper_changes,
    with_paper_inputs,
)
from aeroelastic.app.studies.runner import run_study

#: case -> (inputs, input weight, torsion device factor, paper table).
SINGLE_DEVICE_CASES = {
    "flap": (FLAP_INPUTS, 1.0, 1.0, "table3"),
    "lag": (LAG_INPUTS, 1.0, 1.0, "table4"),
    "torsion_W0.02": (TORSION_INPUTS, 0.02, 1.0, "table5a"),
    "torsion_W0.015": (TORSION_INPUTS, 0.015, 1.0, "table5b"),
    "torsion_2K_W0.015": (TORSION_INPUTS, 0.015, 2.0, "table5c"),
}


def single_device_study(
    rotor="bo105",
    mu=0.3,
    inflow="free-wake",
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    max_workers=None,
    bounds=None,
):
    """Optimal multicyclic stiffness of each device alone (Tables 3–5, Figs. 9–13).

    Parameters
    ----------
    rotor : Rotor or str
    mu : float
        Advance ratio (paper: 0.3).
    inflow : str
        Inflow model (paper: the free wake).
    settings : SolverSettings, optional
        Default paper resolution (quick: :data:`~aeroelastic.app.studies.cases.QUICK_SETTINGS`).
    results_dir, executor, max_workers
        See :func:`aeroelastic.app.studies.runner.run_study`.
    quick : bool
        Reduced resolution and fewer input iterations.
    bounds : (float, float), optional
        Keep each device's K(ψ)/K̄ within (lo, hi) (the paper's optima are unbounded; see
        :func:`aeroelastic.control.optimize.optimize_stiffness`).

    Returns
    -------
    xarray.Dataset
        Dimension ``case`` (:data:`SINGLE_DEVICE_CASES`): the optimisation results of
        :func:`~aeroelastic.control.optimize.optimize_stiffness` (devices and harmonics
        outer-joined, NaN
        where a case has no such input), ``input_weight`` and ``torsion_device_factor``
        (case), the paper's inputs (``paper_amplitude``, ``paper_phase``) and ``paper_J_z``.
        Amplitudes of the 2 K̄_φ case are in % of its own (doubled) K̄_φ, as Table 5c's.
    """
    check_inflow(inflow)
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    cases = [
        optimization(
            name,
            rotor if factor == 1.0 else rotor.scaled_devices(torsion=factor),
            mu,
            inflow,
            inputs,
            settings,
            quick,
            input_weight=weight,
            bounds=bounds,
        )
        for name, (inputs, weight, factor, _) in SINGLE_DEVICE_CASES.items()
    ]
    results = run_study("single_device", cases, results_dir, executor, max_workers)
    names = list(SINGLE_DEVICE_CASES)
    ds = stack_optimizations(
        results, "case", names, {"units": "1", "long_name": "device varied (alone)"}
    )
    tables = {name: spec[3] for name, spec in SINGLE_DEVICE_CASES.items()}
    only = {name: next(iter(spec[0])) for name, spec in SINGLE_DEVICE_CASES.items()}
    ds = with_paper_changes(with_paper_inputs(ds, tables, only), tables)
    ds = ds.assign(
        input_weight=(
            "case",
            [spec[1] for spec in SINGLE_DEVICE_CASES.values()],
            {"units": "1", "long_name": "input weight W (W_u = W I)"},
        ),
        torsion_device_factor=(
            "case",
            [spec[2] for spec in SINGLE_DEVICE_CASES.values()],
            {"units": "1", "long_name": "torsion device stiffness / Kbar_phi"},
        ),
        paper_J_z=(
            "case",
            [paper_tables()[t].get("J_z", float("nan")) for t in tables.values()],
            {"units": "1", "long_name": "optimal vibration index J_z, the paper's table"},
        ),
    )
    ds.attrs.update(
        title="each device alone (Tables 3-5, Figs. 9-13)",
        mu=mu,
        inflow_model=inflow,
        rotor=rotor.name,
    )
    return ds
