"""The labelled result of an optimal stiffness control: the paper's Tables 3–7 and Fig. 10 data.

Physical and report units at this edge: amplitudes in % of K̄, phases in degrees, hub loads in %
of the baseline F_z⁰ / M_z⁰, root-load changes in % of the baseline harmonic amplitude.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from aeroelastic import __version__
from aeroelastic.control.law import INDEX_SCALE, quadratic_index
from aeroelastic.loads.hub_loads import HUB_COMPONENTS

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


def _var(dims, data, units, long_name):
    return (dims, data, {"units": units, "long_name": long_name})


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
        name: np.hypot(*np.moveaxis(s.root_loads.sel(harmonic=ROOT_HARMONICS).values, 2, 0))
        for name, s in (("base", baseline), ("ctrl", controlled))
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

    z_units = "% of baseline Fz0 (forces) or Mz0 (moments)"
    iteration = np.arange(len(u_history))
    data_vars = {
        "T": _var(
            ("output", "input"),
            transfers[-1],
            "% per unit fraction of Kbar",
            "transfer matrix dz/du of Eq. 8 (last identified)",
        ),
        "u_optimal": _var(
            "input", u_final, "1", "optimal input: device stiffness cos/sin parts, fraction of Kbar"
        ),
        "u": _var(("iteration", "input"), u_history, "1", "input per iteration, fraction of Kbar"),
        "z": _var(("iteration", "output"), z_history, z_units, "N_b/rev hub loads per iteration"),
        "z_baseline": _var("output", z_history[0], z_units, "baseline N_b/rev hub loads"),
        "z_controlled": _var("output", z_history[-1], z_units, "controlled N_b/rev hub loads"),
        "amplitude": _var(
            ("device", "device_harmonic"),
            100.0 * amplitude,
            "%",
            "optimal stiffness variation amplitude dK^n (% of Kbar), Tables 3-6",
        ),
        "phase": _var(
            ("device", "device_harmonic"),
            phase,
            "deg",
            "optimal stiffness variation phase phi_n of dK^n sin(n psi + phi_n)",
        ),
        "J_z": _var("iteration", j_z, "1", "vibration index J_z (100 at baseline)"),
        "J_u": _var("iteration", j_u, "1", "input index J_u = 100 u^T W_k u"),
        "J": _var("iteration", j_z + j_u, "1", "objective J = J_z + J_u (Eq. 10)"),
        "J_z_predicted": _var(
            "iteration", J_z_predicted, "1", "J_z predicted by the linear model (Eq. 8)"
        ),
        "z_change": _var(
            "iteration",
            z_change,
            "1",
            "RMS change of z from the previous iteration, relative to the baseline per component",
        ),
        "hub_vibration_baseline": _var(
            "component",
            baseline.hub_vibration.values,
            "%",
            "baseline N_b/rev hub load amplitude (forces % of Fz0, moments % of Mz0)",
        ),
        "hub_vibration_controlled": _var(
            "component",
            controlled.hub_vibration.values,
            "%",
            "controlled N_b/rev hub load amplitude (forces % of Fz0, moments % of Mz0)",
        ),
        "hub_vibration_change": _var(
            "component",
            _percent_change(
                np.hypot(*z_history[-1].reshape(6, 2).T), np.hypot(*z_history[0].reshape(6, 2).T)
            ),
            "%",
            "change of each N_b/rev hub load amplitude from the baseline (Figs. 9, 11, 14)",
        ),
        "stiffness_ratio": _var(
            ("device", "psi"), 100.0 * ratio, "%", "device stiffness K(psi) in % of Kbar (Fig. 10)"
        ),
        "stiffness_min": _var(
            "device", 100.0 * ratio_fine.min(axis=1), "%", "minimum of K(psi) over a revolution"
        ),
        "stiffness_max": _var(
            "device", 100.0 * ratio_fine.max(axis=1), "%", "maximum of K(psi) over a revolution"
        ),
        "bound_active": _var(
            ("device", "bound"), active, "1", "1 where K(psi) reaches that bound (bounded mode)"
        ),
        "root_load_change": _var(
            ("root_component", "harmonic"),
            _percent_change(root["ctrl"], root["base"]),
            "%",
            "change of the blade root load harmonic amplitudes from the baseline (Table 7)",
        ),
        "controls_baseline": _var("control", baseline.controls.values, "deg", "baseline trim"),
        "controls_controlled": _var(
            "control", controlled.controls.values, "deg", "trim with the optimal input"
        ),
    }
    coords = {
        "input": _var("input", layout.labels, "1", "control input (Eq. 9 order)"),
        "input_device": _var("input", [d for d, _, _ in entries], "1", "device of the input"),
        "input_harmonic": _var("input", [n for _, n, _ in entries], "1/rev", "input harmonic"),
        "input_part": _var("input", [p for _, _, p in entries], "1", "Fourier part of the input"),
        "output": _var("output", [f"{c} {p}" for c, p in outputs], "1", "vibration output"),
        "output_component": _var("output", [c for c, _ in outputs], "1", "hub load component"),
        "output_part": _var("output", [p for _, p in outputs], "1", "Fourier part"),
        "iteration": _var("iteration", iteration, "1", "control iteration (0: baseline)"),
        "device": _var("device", list(layout.devices), "1", "controlled device"),
        "device_harmonic": _var(
            "device_harmonic", list(layout.all_harmonics), "1/rev", "stiffness harmonic"
        ),
        "bound": _var("bound", ["lower", "upper"], "1", "side of the stiffness bounds"),
        "psi": _var("psi", np.rad2deg(psi), "deg", "azimuth of the reference blade"),
        "component": baseline.component,
        "root_component": baseline.root_component,
        "harmonic": _var("harmonic", ROOT_HARMONICS, "1/rev", "root load harmonic"),
        "control": baseline.control,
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
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
