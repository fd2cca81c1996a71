"""The labelled result of an optimal stiffness control: the paper's Tables 3–7 and Fig. 10 data.

Physical and report units at this edge: amplitudes in % of K̄, phases in degrees, hub loads in %
of the baseline F_z⁰ / M_z⁰, root-load changes in % of the baseline harmonic amplitude.
"""

from __future__ import annotations

import json

import numpy as np

from aeroelastic.control.inputs import ControlInputs
from aeroelastic.control.law import INDEX_SCALE, quadratic_index
from aeroelastic.errors import InputError
from aeroelastic.loads.hub_loads import HUB_COMPONENTS
from aeroelastic.results.solution import stacked_loads
from aeroelastic.results.variables import labelled_dataset
from aeroelastic.version import __version__

#: Azimuths per revolution at which bounds are imposed and K(ψ) is reported (1° apart).
BOUND_SAMPLES = 360

#: Root-load harmonics of Table 7.
ROOT_HARMONICS = np.arange(1, 6)

#: K(ψ) extremes are searched on a grid this much finer than the bound samples, to show what
#: happens between them.
FINE_FACTOR = 10

_J_SCALING = (
    "J_z = (100/6) sum_i |z_i|^2/|z0_i|^2 (100 at baseline); J_u = 100 u^T W_k u with u in "
    "fractions of Kbar and W_k the paper's input weight (input_weight): both are 100 x the "
    "paper's Eq. 10 with its W_z = (1/6)[z0^T z0]^-1 (see aeroelastic.control.law)"
)


def _percent_change(new, old):
    """100 (new/old − 1), NaN where old is zero."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(old != 0.0, 100.0 * (new / old - 1.0), np.nan)


def control_dataset(
    layout,
    *,
    baseline,
    controlled,
    transfers,
    u_history,
    z_history,
    output_weight,
    input_weight,
    J_z_predicted,
    z_change,
    converged,
    options,
):
    """Assemble the Dataset of :func:`aeroelastic.control.optimize.optimize_stiffness`.

    Parameters
    ----------
    layout : ControlInputs
    baseline, controlled : xarray.Dataset
        Trimmed solutions at u = 0 and at the final input.
    transfers : list of ndarray, each (12, n_u)
        Transfer matrices identified, oldest first; the last is reported as ``T``.
    u_history : ndarray, shape (n_it + 1, n_u)
        Inputs per iteration, row 0 the baseline (zero).
    z_history : ndarray, shape (n_it + 1, 12)
        Outputs per iteration (% of the baseline F_z⁰ / M_z⁰).
    output_weight, input_weight : ndarray
        W_z (12, 12) and W_u (n_u, n_u) of J = zᵀW_z z + uᵀW_u u.
    J_z_predicted : ndarray, shape (n_it + 1,)
        J_z the linear model predicted for each iterate.
    z_change : ndarray, shape (n_it + 1,)
        RMS relative change of z from the previous iterate.
    converged : bool
    options : dict
        The optimisation's arguments, stored as attributes.

    Returns
    -------
    xarray.Dataset
    """
    u_final = u_history[-1]
    j_z = quadratic_index(z_history, output_weight)
    j_u = quadratic_index(u_history, input_weight)
    amplitude, phase = layout.amplitude_phase(u_final)
    psi = 2.0 * np.pi * np.arange(BOUND_SAMPLES) / BOUND_SAMPLES
    fine = 2.0 * np.pi * np.arange(FINE_FACTOR * BOUND_SAMPLES) / (FINE_FACTOR * BOUND_SAMPLES)
    ratio = 1.0 + layout.delta_matrix(psi) @ u_final  # (n_dev, n_psi)
    ratio_fine = 1.0 + layout.delta_matrix(fine) @ u_final
    root = {
        name: np.hypot(*np.moveaxis(root_loads.sel(harmonic=ROOT_HARMONICS).values, 2, 0))
        for name, root_loads in (
            ("base", stacked_loads(baseline, "root")),
            ("ctrl", stacked_loads(controlled, "root")),
        )
    }
    entries = layout.entries
    outputs = [(c, p) for c in HUB_COMPONENTS for p in ("cos", "sin")]
    bounds = options["bounds"]
    if bounds == "none":
        active = np.zeros((len(layout.devices), 2), dtype=np.int8)
    else:
        # active: the extreme sits on the bound (to the QP's tolerance at the sampled azimuths)
        extremes = np.stack([ratio.min(axis=1), ratio.max(axis=1)], axis=1)
        active = (np.abs(extremes - np.asarray(bounds)) < 1e-6).astype(np.int8)

    iteration = np.arange(len(u_history))
    data_vars = {
        "T": transfers[-1],
        "u_optimal": u_final,
        "u": u_history,
        "z": z_history,
        "z_baseline": z_history[0],
        "z_controlled": z_history[-1],
        "amplitude": 100.0 * amplitude,
        "phase": phase,
        "J_z": j_z,
        "J_u": j_u,
        "J": j_z + j_u,
        "J_z_predicted": J_z_predicted,
        "z_change": z_change,
        "hub_vibration_baseline": baseline.hub_vibration.values,
        "hub_vibration_controlled": controlled.hub_vibration.values,
        "hub_vibration_change": _percent_change(
            np.hypot(*z_history[-1].reshape(6, 2).T), np.hypot(*z_history[0].reshape(6, 2).T)
        ),
        "stiffness_ratio": 100.0 * ratio,
        "stiffness_min": 100.0 * ratio_fine.min(axis=1),
        "stiffness_max": 100.0 * ratio_fine.max(axis=1),
        "bound_active": active,
        "root_load_change": _percent_change(root["ctrl"], root["base"]),
        "controls_baseline": baseline.controls.values,
        "controls_controlled": controlled.controls.values,
    }
    coords = {
        "input": layout.labels,
        "input_device": [d for d, _, _ in entries],
        "input_harmonic": [n for _, n, _ in entries],
        "input_part": [p for _, _, p in entries],
        "output": [f"{c} {p}" for c, p in outputs],
        "output_component": [c for c, _ in outputs],
        "output_part": [p for _, p in outputs],
        "iteration": iteration,
        "device": list(layout.devices),
        "device_harmonic": list(layout.all_harmonics),
        "bound": None,
        "psi": np.rad2deg(psi),
        "component": None,
        "root_component": None,
        "harmonic": ROOT_HARMONICS,
        "control": None,
    }
    settings_attrs = {k: v for k, v in baseline.attrs.items() if k.startswith("settings_")}
    attrs = {
        "title": f"rotorvib optimal stiffness control, mu = {baseline.attrs['mu']}, "
        f"{options['inflow_model']} inflow, inputs {layout.as_mapping()}",
        "rotor": baseline.attrs["rotor"],
        "rotor_file": baseline.attrs["rotor_file"],
        "n_blades": baseline.attrs["n_blades"],
        "mu": baseline.attrs["mu"],
        "weight_lb": baseline.attrs["weight_lb"],
        "inputs": json.dumps(layout.as_mapping()),
        **options,
        "index_scaling": _J_SCALING,
        "index_scale": INDEX_SCALE,
        "iterations_run": len(u_history) - 1,
        "transfer_identifications": len(transfers),
        "converged": int(converged),
        "Fz0_baseline_lb": float(baseline.Fz0),
        "Mz0_baseline_ft_lb": float(baseline.Mz0),
        "rotorvib_version": __version__,
        **settings_attrs,
    }
    return labelled_dataset(data_vars, coords, attrs)


def optimal_schedule(ds):
    """The device stiffness schedule of an optimal control's final input.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset of :func:`control_dataset` (``inputs`` attribute, ``u_optimal``).

    Returns
    -------
    StiffnessSchedule
        The schedule whose trimmed solution is the dataset's controlled one.

    Raises
    ------
    InputError
        If ``ds`` is not an optimal-control dataset.
    """
    if "u_optimal" not in ds or "inputs" not in ds.attrs:
        raise InputError(
            "not an optimal-control dataset (no u_optimal): give a schedule TOML file, or the "
            "dataset rotorvib optimize --out wrote"
        )
    layout = ControlInputs.from_mapping(json.loads(ds.attrs["inputs"]))
    return layout.schedule(ds.u_optimal.values)
