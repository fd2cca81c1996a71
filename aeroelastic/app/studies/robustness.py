"""Sec. IV.C.5: the flap + lag control when the flexure's stiffness changes (Figs. 15–17).

The flexure's flap, lag and torsion stiffness are each scaled by 0.75 to 1.25 (devices
unchanged), and the optimal 2,3/rev flap and lag inputs are found again for each rotor.
"""

from __future__ import annotations

import xarray as xr

from aeroelastic.app.paper import paper_tables
from aeroelastic.app.studies.cases import (
    FLAP_LAG_INPUTS,
    OUTER,
    check_inflow,
    optimization,
    stack_optimizations,
    study_rotor,
    study_settings,
    with_index_summary,
)
from aeroelastic.app.studies.runner import run_study

#: Flexure stiffness factors (full, quick): the paper's ±25 %.
FLEXURE_SCALES, QUICK_FLEXURE_SCALES = (0.75, 0.875, 1.0, 1.125, 1.25), (0.75, 1.0, 1.25)
#: The flexure stiffness varied, one at a time (Figs. 15, 16, 17).
FLEXURE_STIFFNESS = ("flap", "lag", "torsion")


def _factors(kind, scale):
    """(flap, lag, torsion) flexure factors with ``kind`` scaled."""
    return tuple(scale if k == kind else 1.0 for k in FLEXURE_STIFFNESS)


def flexure_study(
    rotor="bo105",
    scales=None,
    mu=0.3,
    inflow="free-wake",
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    max_workers=None,
    bounds=None,
):
    """Robustness of the optimal flap + lag control to the flexure's stiffness (Figs. 15–17).

    Parameters
    ----------
    rotor : Rotor or str
        The nominal rotor.
    scales : sequence of float, optional
        Flexure stiffness factors (default 0.75, 0.875, 1, 1.125, 1.25; quick 0.75, 1, 1.25);
        1 (the nominal rotor, the reference of the common J_z) is always included.
    mu, inflow, settings, results_dir, executor, quick, max_workers, bounds
        As :func:`aeroelastic.app.studies.single_device.single_device_study`.

    Returns
    -------
    xarray.Dataset
        Dimensions ``stiffness`` (flap, lag, torsion: which flexure stiffness is scaled) and
        ``flexure_scale``: the optimisation results with ``J_z_final``, ``J_u_final``,
        ``J_z_reduction`` (each case against its own baseline) and J_z against the nominal
        rotor's baseline (``J_z_baseline_common``, ``J_z_controlled_common``). The nominal
        rotor (all factors 1) is computed once and shared by the three rows.
    """
    check_inflow(inflow)
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    scales = scales or (QUICK_FLEXURE_SCALES if quick else FLEXURE_SCALES)
    scales = sorted({1.0, *(float(f) for f in scales)})  # the nominal rotor is the reference
    grid = {kind: [_factors(kind, f) for f in scales] for kind in FLEXURE_STIFFNESS}
    unique = list(dict.fromkeys(t for row in grid.values() for t in row))
    cases = [
        optimization(
            "flexure-" + "-".join(f"{f:g}" for f in t),
            rotor.scaled_flexure(*t),
            mu,
            inflow,
            FLAP_LAG_INPUTS,
            settings,
            quick,
            bounds=bounds,
        )
        for t in unique
    ]
    results = dict(
        zip(unique, run_study("flexure", cases, results_dir, executor, max_workers), strict=True)
    )
    scale_attrs = {"units": "1", "long_name": "flexure stiffness / nominal"}
    rows = [
        stack_optimizations([results[t] for t in row], "flexure_scale", scales, scale_attrs)
        for row in grid.values()
    ]
    ds = xr.concat(rows, "stiffness", **OUTER)
    ds = ds.assign_coords(
        stiffness=(
            "stiffness",
            list(FLEXURE_STIFFNESS),
            {"units": "1", "long_name": "flexure stiffness scaled (flap, lag, torsion)"},
        )
    )
    nominal = ds.sel(stiffness=FLEXURE_STIFFNESS[0], flexure_scale=1.0)
    ds = with_index_summary(ds, nominal, "nominal rotor's baseline")
    ds.attrs.update(
        paper_J_z_reduction_range_pct=paper_tables()["robustness"]["J_z_reduction_pct"],
        title="flap + lag control vs flexure stiffness (Figs. 15-17)",
        mu=mu,
        inflow_model=inflow,
        rotor=rotor.name,
    )
    return ds
