"""Sec. IV.C.6: the flap + lag control at advance ratios 0.25 to 0.35 (Fig. 18)."""

from __future__ import annotations

from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_LAG_INPUTS,
    check_inflow,
    optimization,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_index_summary,
)
from aeroelastic.app.studies.runner import run_study

#: The paper's advance ratios, and the one whose baseline is J_z = 100 in Fig. 18.
ADVANCE_RATIOS, REFERENCE_MU = (0.25, 0.30, 0.35), 0.30


def forward_speed_study(
    rotor="bo105",
    mus=ADVANCE_RATIOS,
    inflow="free-wake",
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    max_workers=None,
    bounds=None,
):
    """Optimal flap + lag control at several advance ratios (Fig. 18).

    Parameters
    ----------
    rotor : Rotor or str
    mus : sequence of float
        Advance ratios (default 0.25, 0.30, 0.35); 0.30, the reference, is always included.
    inflow, settings, results_dir, executor, quick, max_workers, bounds
        As :func:`aeroelastic.app.studies.single_device.single_device_study`.

    Returns
    -------
    xarray.Dataset
        Dimension ``mu``: the optimisation results, ``J_z_final``, ``J_u_final``,
        ``J_z_reduction`` and, as Fig. 18, J_z normalised by the μ = 0.30 baseline
        (``J_z_baseline_common``, ``J_z_controlled_common``); the paper's values read from
        the text as ``paper_J_z_baseline`` and ``paper_J_z_reduction`` where it gives them.
    """
    check_inflow(inflow)
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    mus = sorted({REFERENCE_MU, *(float(m) for m in mus)})
    cases = [
        optimization(
            f"mu{mu:g}", rotor, mu, inflow, FLAP_LAG_INPUTS, settings, quick, bounds=bounds
        )
        for mu in mus
    ]
    results = run_study("forward_speed", cases, results_dir, executor, max_workers)
    ds = stack_optimizations(results, "mu", mus, {"units": "1", "long_name": "advance ratio"})
    ds = with_index_summary(ds, ds.sel(mu=REFERENCE_MU), f"mu = {REFERENCE_MU:.2f} baseline")
    paper = paper_tables()["forward_speed"]
    by_mu = {round(m, 6): i for i, m in enumerate(paper["mu"])}
    pick = [by_mu.get(round(m, 6)) for m in mus]
    nan = float("nan")
    ds = ds.assign(
        paper_J_z_baseline=(
            "mu",
            [nan if i is None else paper["baseline_J_z"][i] for i in pick],
            {"units": "1", "long_name": "uncontrolled J_z, paper's Fig. 18 (text)"},
        ),
        paper_J_z_reduction=(
            "mu",
            [nan if i is None else paper["controlled_reduction_pct"][i] for i in pick],
            {"units": "%", "long_name": "reduction of J_z by the control, paper's Fig. 18 (text)"},
        ),
    )
    ds.attrs.update(
        title="flap + lag control vs advance ratio (Fig. 18)",
        inflow_model=inflow,
        rotor=rotor.name,
        reference_mu=REFERENCE_MU,
    )
    return ds
