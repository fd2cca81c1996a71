"""The labelled result of a trimmed solution: loads, controls, response and inflow in one Dataset.

Physical units at this edge: forces in lb, moments in ft·lb, angles in degrees, deflections in
ft; the nondimensional root loads are kept beside the physical ones for comparison with the
paper's Table 2b (which is printed in m0Ω²R² and m0Ω²R³ units).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from aeroelastic import __version__
from aeroelastic.loads.harmonics import amplitude, harmonics
from aeroelastic.loads.hub_loads import HUB_COMPONENTS, HUB_LONG_NAMES
from aeroelastic.loads.root_loads import ROOT_LOAD_LONG_NAMES, ROOT_LOAD_NAMES, named_root_loads
from aeroelastic.structure.devices import DEVICES
from aeroelastic.trim.vehicle import CONTROL_LONG_NAMES, CONTROL_NAMES

FORCE_UNITS, MOMENT_UNITS = "lb", "ft lb"
COMPONENT_UNITS = [FORCE_UNITS] * 3 + [MOMENT_UNITS] * 3


def _var(dims, data, units, long_name, **extra):
    return (dims, data, {"units": units, "long_name": long_name, **extra})


def load_scales(rotor):
    """Physical scale (lb or ft·lb) of each of six force/moment components, shape (6,)."""
    return np.array([rotor.force_scale_lb] * 3 + [rotor.moment_scale_ft_lb] * 3)


def nb_vibration_percent(hub_harmonics, n_blades):
    """N_b/rev hub-load amplitudes in % of the steady thrust (forces) and torque (moments).

    Parameters
    ----------
    hub_harmonics : ndarray, shape (n_h + 1, 2, 6)
        Harmonics of the total hub loads (any consistent units).
    n_blades : int

    Returns
    -------
    ndarray, shape (6,)
    """
    thrust, torque = hub_harmonics[0, 0, 2], -hub_harmonics[0, 0, 5]
    reference = np.array([thrust] * 3 + [torque] * 3)
    return 100.0 * amplitude(hub_harmonics)[n_blades] / reference


def solution_dataset(blade, flight, inflow_name, settings, solution):
    """Assemble the Dataset of a trimmed solution.

    Parameters
    ----------
    blade : BladeModel
    flight : FlightCondition
    inflow_name : str
    settings : SolverSettings
    solution : aeroelastic.aero.inflow.CoupledSolution
        The converged coupled state (:class:`aeroelastic.trim.coupled.RotorState`), the trim
        residual max-norm per iteration and, for the free wake, the wake and the outer
        iteration's history (:func:`free_wake_variables`).

    Returns
    -------
    xarray.Dataset
        See ``docs/conventions.md`` for frames and signs; every variable has units and
        long_name.
    """
    state, trim_history = solution.state, solution.trim_history
    rotor = blade.rotor
    n_h, n_b = settings.n_harmonics, rotor.main_rotor.n_blades
    scale = load_scales(rotor)
    hub_h = harmonics(state.hub_loads, n_h)
    root_h = harmonics(named_root_loads(state.root_loads), n_h)
    psi = state.psi
    op = state.operating_point
    q, qd, _ = state.response.evaluate(psi)
    tip = blade.basis.shapes_at([1.0])
    r_aero = blade.span.r[blade.aero_weights > 0.0]
    inflow = op.inflow(psi, r_aero)
    motion = blade.motion(q, qd, np.zeros_like(q))
    alpha = blade.aerodynamic_loads(psi, motion, op).alpha[:, blade.aero_weights > 0.0]
    controls = np.rad2deg(state.unknowns[:6])
    amplitudes, phases = op.schedule.amplitude_phase(degrees=True)

    part, harmonic = ["cos", "sin"], np.arange(n_h + 1)
    loads_dims = ("component", "harmonic", "part")
    root_dims = ("root_component", "harmonic", "part")
    ds = xr.Dataset(
        {
            "controls": _var("control", controls, "deg", "trim controls"),
            "hub_vibration": _var(
                "component",
                nb_vibration_percent(hub_h, n_b),
                "%",
                f"{n_b}/rev hub load amplitude (forces in % of Fz0, moments in % of Mz0)",
            ),
            "hub_vibration_amplitude": _var(
                "component",
                amplitude(hub_h)[n_b] * scale,
                "lb (forces), ft lb (moments)",
                f"{n_b}/rev hub load amplitude",
            ),
            "Fz0": _var((), hub_h[0, 0, 2] * scale[2], FORCE_UNITS, "steady hub vertical force"),
            "Mz0": _var((), -hub_h[0, 0, 5] * scale[5], MOMENT_UNITS, "steady rotor torque"),
            "hub_loads": _var(
                loads_dims,
                np.moveaxis(hub_h * scale, 2, 0),
                "lb (forces), ft lb (moments)",
                "harmonics of the total hub loads, hub frame",
            ),
            "root_loads": _var(
                root_dims,
                np.moveaxis(root_h * scale, 2, 0),
                "lb (forces), ft lb (moments)",
                "harmonics of the blade root loads at r = e, rotating frame",
            ),
            "root_loads_nd": _var(
                root_dims,
                np.moveaxis(root_h, 2, 0),
                "m0 Omega^2 R^2 (forces), m0 Omega^2 R^3 (moments)",
                "harmonics of the blade root loads at r = e, nondimensional",
            ),
            "modal_response": _var(("psi", "mode"), q, "1", "modal coordinates of the blade"),
            "tip_flap": _var(
                "psi", (q @ tip.w.T)[:, 0] * rotor.radius_ft, "ft", "tip flap deflection w"
            ),
            "tip_lag": _var(
                "psi", (q @ tip.v.T)[:, 0] * rotor.radius_ft, "ft", "tip lag deflection v (lead)"
            ),
            "tip_twist": _var(
                "psi", np.rad2deg(q @ tip.phi.T)[:, 0], "deg", "tip elastic twist (nose up)"
            ),
            "inflow": _var(("psi", "r"), inflow, "1", "total inflow ratio (positive down)"),
            "angle_of_attack": _var(
                ("psi", "r"), np.rad2deg(alpha), "deg", "section angle of attack"
            ),
            "device_amplitude": _var(
                ("device", "device_harmonic"),
                100.0 * amplitudes,
                "%",
                "device stiffness variation amplitude (% of Kbar)",
            ),
            "device_phase": _var(
                ("device", "device_harmonic"), phases, "deg", "device stiffness variation phase"
            ),
            "trim_residual": _var(
                "trim_iteration",
                np.asarray(trim_history),
                "1",
                "max equilibrium residual over the weight",
            ),
        },
        coords={
            "control": _var(
                "control",
                list(CONTROL_NAMES),
                "1",
                "trim control",
                description=json.dumps(CONTROL_LONG_NAMES),
            ),
            "component": _var(
                "component",
                list(HUB_COMPONENTS),
                "1",
                "hub load component",
                description=json.dumps(HUB_LONG_NAMES),
            ),
            "component_units": _var("component", COMPONENT_UNITS, "1", "unit of each component"),
            "root_component": _var(
                "root_component",
                list(ROOT_LOAD_NAMES),
                "1",
                "blade root load component",
                description=json.dumps(ROOT_LOAD_LONG_NAMES),
            ),
            "root_component_units": _var(
                "root_component", COMPONENT_UNITS, "1", "unit of each root load component"
            ),
            "harmonic": _var("harmonic", harmonic, "1/rev", "harmonic number"),
            "part": _var("part", part, "1", "Fourier part"),
            "psi": _var("psi", np.rad2deg(psi), "deg", "azimuth of the reference blade"),
            "mode": _var("mode", list(blade.basis.label), "1", "mode label"),
            "mode_frequency": _var("mode", blade.basis.frequency, "1/rev", "natural frequency"),
            "r": _var("r", r_aero, "R", "aerodynamic span station"),
            "device": _var("device", list(DEVICES), "1", "controllable device"),
            "device_harmonic": _var(
                "device_harmonic", list(op.schedule.harmonics), "1/rev", "device stiffness harmonic"
            ),
            "trim_iteration": _var(
                "trim_iteration", np.arange(len(trim_history)), "1", "trim Newton iteration"
            ),
        },
        attrs={
            "title": f"rotorvib trimmed solution, mu = {flight.mu}, {inflow_name} inflow",
            "rotor": rotor.name,
            "n_blades": n_b,
            "rotor_file": json.dumps(rotor.to_dict()),
            "mu": flight.mu,
            "weight_lb": rotor.fuselage.weight_lb if flight.weight_lb is None else flight.weight_lb,
            "inflow_model": inflow_name,
            "device_schedule": json.dumps(
                {
                    "harmonics": list(op.schedule.harmonics),
                    "coefficients_cos_sin": op.schedule.coefficients.tolist(),
                }
            ),
            "response_newton_iterations": state.response.iterations,
            "rotorvib_version": __version__,
            **settings.as_attrs(),
        },
    )
    if solution.wake is None:
        return ds
    wake_variables = free_wake_variables(solution.wake, solution.outer_history)
    return ds.merge(wake_variables).assign_attrs(**wake_variables.attrs, **solution.attrs)


def free_wake_variables(wake, outer_history):
    """The converged wake and the outer-iteration history as variables of a solution Dataset.

    Parameters
    ----------
    wake : xarray.Dataset
        The last :func:`wake.solve.solve_wake` result.
    outer_history : dict
        Lists per outer iteration (``inflow_change``, ``inflow_change_max``,
        ``controls_change_deg``, ``wake_iterations``, ``wake_seconds``, ``trim_seconds``) and
        ``start_seconds``, as :func:`aeroelastic.aero.free_wake_coupling.solve_with_free_wake`
        returns them.

    Returns
    -------
    xarray.Dataset
        ``wake_geometry`` (blade, wake_psi, wake_zeta, xyz), ``wake_far_geometry`` (blade,
        wake_psi, wake_zeta_far, xyz), ``gamma_tip`` (wake_psi), ``wake_gamma`` (wake_psi,
        wake_zeta), ``core_radius`` (wake_zeta), ``lambda_induced`` (psi_blade, r),
        ``wake_residual`` and ``wake_inflow_residual`` (wake_iteration) and the ``coupling_*``
        histories (coupling_iteration), with the wake's settings as attributes.
    """
    renamed = wake.rename(
        psi="wake_psi",
        zeta="wake_zeta",
        zeta_far="wake_zeta_far",
        iteration="wake_iteration",
        psi_blade="wake_psi_blade",
        r="wake_r",
    )
    per_iteration = {
        "coupling_inflow_change": (
            "inflow_change",
            "1",
            "RMS change of the induced inflow map over the disk, over its mean",
        ),
        "coupling_inflow_change_max": (
            "inflow_change_max",
            "1",
            "largest change of the inflow ratio at one station",
        ),
        "coupling_controls_change": (
            "controls_change_deg",
            "deg",
            "largest change of a trim control in the outer iteration",
        ),
        "coupling_wake_iterations": (
            "wake_iterations",
            "1",
            "wake relaxation iterations in the outer iteration",
        ),
        "coupling_wake_dpsi_deg": (
            "wake_dpsi_deg",
            "deg",
            "azimuth step of the wake in the outer iteration (grid sequencing)",
        ),
        "coupling_inflow_error": (
            "inflow_error",
            "1",
            "estimated error of the inflow map, change x sqrt(omega0/omega), over its mean",
        ),
        "coupling_relaxation": (
            "relaxation",
            "1",
            "under-relaxation of the inflow map in the outer iteration (adaptive)",
        ),
        "coupling_wake_seconds": ("wake_seconds", "s", "wall time of the wake relaxation"),
        "coupling_trim_seconds": (
            "trim_seconds",
            "s",
            "wall time of the re-trim (periodic responses included)",
        ),
    }
    out = xr.Dataset(
        {
            "wake_geometry": renamed["geometry"],
            "wake_far_geometry": renamed["far_geometry"],
            "gamma_tip": renamed["gamma_tip"],
            "wake_gamma": renamed["gamma"],
            "core_radius": renamed["core_radius"],
            "lambda_induced": renamed["lambda_induced"],
            "wake_residual": renamed["residual"],
            "wake_inflow_residual": renamed["inflow_residual"],
            **{
                name: _var("coupling_iteration", np.asarray(outer_history[key]), units, long)
                for name, (key, units, long) in per_iteration.items()
            },
        },
        attrs={
            **{k: v for k, v in wake.attrs.items() if k.startswith("wake_")},
            **{
                f"wake_{k}": wake.attrs[k]
                for k in ("ct", "mu", "alpha_disk_rad", "momentum_inflow")
            },
            "coupling_start_seconds": float(outer_history["start_seconds"]),
            # netCDF attributes hold no booleans: 1 or 0
            "coupling_coarse_converged": int(outer_history["coarse_converged"]),
        },
    )
    out["wake_psi"].attrs.update(units="rad", long_name="azimuth of blade 0 (wake time)")
    return out.assign_coords(
        coupling_iteration=_var(
            "coupling_iteration",
            np.arange(1, len(outer_history["inflow_change"]) + 1),
            "1",
            "free-wake outer iteration",
        )
    )
