"""Optimal multicyclic control (the paper's Sec. III): identify, optimise, iterate.

The same machinery drives either kind of input (``control``): the semi-active device
stiffness schedule (the paper's, u in fractions of K̄) or active higher-harmonic pitch at the
bearing, HHC or IBC (u in degrees, :mod:`aeroelastic.control.pitch_inputs`).

1. Solve the baseline (every device at K̄): z0, and W_z so that J_z = 100 there.
2. Identify T (Eq. 8) about the current point by finite-difference perturbation of each input;
   every perturbed point is an independent trimmed solution, run in parallel (:mod:`executor`).
3. The optimal input of Eq. 11 (or the bounded quadratic program) for the linear model about the
   current point; re-solve there.
4. Repeat 3 (re-identifying T first if asked) until z changes by less than the tolerance or the
   iteration budget is spent. J_z and J_u are recorded per iteration.

Outputs z are the cos/sin parts of the N_b/rev hub loads (F_x, F_y, F_z, M_x, M_y, M_z) in % of
the baseline's steady F_z⁰ (forces) and M_z⁰ (moments); the index normalises each component by
its baseline, so the units cancel in J_z.
"""

from __future__ import annotations

import contextlib
import functools
import math

import numpy as np
from tqdm.auto import tqdm

from aeroelastic.aero.inflow import inflow_model
from aeroelastic.control.dataset import BOUND_SAMPLES, control_dataset
from aeroelastic.control.inputs import ControlInputs
from aeroelastic.control.law import (
    DIFFERENCES,
    INDEX_SCALE,
    bounded_optimal_input,
    input_weights,
    optimal_input,
    perturbed_inputs,
    quadratic_index,
    transfer_matrix,
    vibration_weights,
)
from aeroelastic.control.pitch_inputs import PITCH_KINDS, PitchInputs
from aeroelastic.errors import ConvergenceError, InputError
from aeroelastic.executor import SerialExecutor, available_workers, local_pool, run_cases
from aeroelastic.flight import SolverSettings
from aeroelastic.loads.hub_loads import HUB_COMPONENTS
from aeroelastic.response.options import ModelOptions
from aeroelastic.results.solution import stacked_loads
from aeroelastic.structure.rotor import Rotor, load_rotor
from aeroelastic.trim.solve import solve

#: The paper's flap + lag inputs (Table 6).
DEFAULT_INPUTS = {"flap": [2, 3], "lag": [2, 3]}

#: Control kinds: the semi-active device stiffness, or active pitch (HHC, IBC).
CONTROL_KINDS = ("stiffness", *PITCH_KINDS)


def hub_outputs(solution, reference):
    """z: cos/sin parts of the N_b/rev hub loads in % of the reference F_z⁰ / M_z⁰, shape (12,).

    Parameters
    ----------
    solution : xarray.Dataset
        A trimmed solution (:func:`aeroelastic.trim.solve.solve`).
    reference : ndarray, shape (6,)
        Per component: the baseline F_z⁰ (forces, lb) or M_z⁰ (moments, ft·lb).
    """
    loads = stacked_loads(solution).sel(harmonic=solution.attrs["n_blades"]).values  # (6, 2)
    return (100.0 * loads / reference[:, None]).ravel()


def _validate(iterations, perturbation, difference, tolerance, bounds, unit="fraction of K̄"):
    if not isinstance(iterations, int) or isinstance(iterations, bool) or iterations < 1:
        raise InputError(f"iterations = {iterations!r}: must be an integer >= 1")
    if not (isinstance(perturbation, (int, float)) and 0.0 < perturbation <= 0.5):
        raise InputError(f"perturbation = {perturbation!r}: must be in (0, 0.5] ({unit})")
    if difference not in DIFFERENCES:
        raise InputError(f"difference = {difference!r}: allowed {DIFFERENCES}")
    if not (isinstance(tolerance, (int, float)) and tolerance > 0.0 and math.isfinite(tolerance)):
        raise InputError(f"tolerance = {tolerance!r}: must be a number > 0")
    if bounds is None:
        return None
    try:
        lo, hi = (float(b) for b in bounds)
    except (TypeError, ValueError):
        raise InputError(f"bounds = {bounds!r}: expected (lo, hi), fractions of K̄") from None
    if not (0.0 <= lo < 1.0 < hi and math.isfinite(hi)):
        raise InputError(
            f"bounds = {lo:g}, {hi:g}: need 0 <= lo < 1 < hi (fractions of K̄; the baseline K̄ must "
            "be inside, and a stiffness cannot be negative)"
        )
    return lo, hi


def input_settings(settings, rotor, layout):
    """The solver settings of a control (default :class:`SolverSettings`), checked before any
    solve to resolve every input harmonic of ``layout`` on ``rotor``'s azimuth grid.

    Raises
    ------
    InputError
        For a harmonic the grid cannot carry (the message names it).
    """
    settings = SolverSettings() if settings is None else settings
    try:
        settings.for_rotor(rotor.main_rotor.n_blades).require_resolved(
            layout.all_harmonics, "inputs"
        )
    except ValueError as exc:
        raise InputError(str(exc)) from None
    return settings


def _solve_case(rotor, flight, inflow, settings, options, arguments):
    """One trimmed solution with the control's ``solve`` arguments (picklable for a pool)."""
    return solve(rotor, flight, inflow, settings=settings, options=options, **arguments)


def optimize_stiffness(rotor, flight, inputs=None, *args, **kwargs):
    """Optimal device stiffness: :func:`optimize_control` with ``control="stiffness"``."""
    return optimize_control(rotor, flight, "stiffness", inputs, *args, **kwargs)


#: Default input weight W_k per kind. Stiffness: the paper's W_k = I. Pitch (u in degrees):
#: J_u = 100 · 0.01 · Σu² = 1 per deg², so a 1° input costs 1 % of the baseline J_z of 100: sub-
#: degree inputs (the size published HHC optima have) are almost free, large ones are held back.
DEFAULT_INPUT_WEIGHT = {"stiffness": 1.0, "hhc": 0.01, "ibc": 0.01}

#: Default finite-difference step of T per kind: 1 % of K̄, or 0.01° of pitch (measured: the
#: forward-difference T is within 6e-5 (HHC) and 1.3e-3 (IBC 2, 6/rev) of the central one,
#: tests/control/test_active_control.py).
DEFAULT_PERTURBATION = {"stiffness": 0.01, "hhc": 0.01, "ibc": 0.01}


def optimize_control(
    rotor,
    flight,
    control="stiffness",
    inputs=None,
    inflow="drees",
    input_weight=None,
    bounds=None,
    iterations=3,
    perturbation=None,
    settings=None,
    executor=None,
    progress=False,
    *,
    difference="forward",
    reidentify=False,
    tolerance=1e-3,
    output_components=None,
    transfer=None,
    freeze_wake=True,
    options=None,
):
    """Optimal multicyclic control inputs for minimum N_b/rev hub vibration.

    Parameters
    ----------
    rotor : Rotor or str
        A rotor, or a name/path for :func:`aeroelastic.load_rotor`.
    flight : FlightCondition
    control : {"stiffness", "hhc", "ibc"}
        The kind of input (:data:`CONTROL_KINDS`): the device stiffness schedule, or
        higher-harmonic pitch at the bearing by the swashplate (HHC) or per blade (IBC).
    inputs : dict or list of int, optional
        Stiffness: controlled harmonics per device, ``{device: [n, ...]}``; default
        :data:`DEFAULT_INPUTS` (2, 3/rev flap and lag, the paper's Table 6). Pitch: the
        rotating-frame harmonics (HHC: a subset of N_b − 1, N_b, N_b + 1; IBC: of 2 … N_b + 2);
        default all that the kind allows.
    inflow : str or aeroelastic.aero.inflow.InflowModel
        Inflow model, or its name (:data:`aeroelastic.aero.inflow.INFLOW_MODELS`).
    input_weight : float or ndarray, optional
        The paper's W_k: a number (W_k = w I) or a (n_u, n_u) matrix; J_u = 100 uᵀW_k u with u
        in fractions of K̄ or in degrees of pitch (see :mod:`aeroelastic.control.law` for why
        the factor 100); default :data:`DEFAULT_INPUT_WEIGHT` of the kind.
    bounds : (float, float), optional
        Stiffness only: (lo, hi) in fractions of K̄: keep every controlled device's K(ψ)/K̄
        within them at every azimuth (imposed at :data:`BOUND_SAMPLES` azimuths).
    iterations : int
        Most control updates (each: optimum of the linear model, then a re-solve).
    perturbation : float, optional
        Finite-difference step of T, fraction of K̄ or degrees of pitch; default
        :data:`DEFAULT_PERTURBATION` of the kind.
    settings : SolverSettings, optional
    executor : Executor or dask.distributed.Client, optional
        Where the solutions run; default a local spawn pool of :func:`available_workers`
        processes for the whole call (in-process when only one core is available).
    progress : bool
        Show a progress bar of the control iterations.
    difference : {"forward", "central"}
        Finite-difference scheme of T (central: 2 n_u solutions, error O(h²)).
    reidentify : bool
        Re-identify T about each new point (Newton-like) instead of keeping the baseline T.
    tolerance : float
        Stop when the RMS change of z between iterations, each component relative to its
        baseline magnitude, is below this.
    output_components : list of str, optional
        The hub load components J_z weighs (default all six of :data:`HUB_COMPONENTS`, each
        normalised to its baseline); fewer make, e.g., a square problem of HHC (three
        components, six outputs, six inputs).
    transfer : ndarray, shape (12, n_u), optional
        T of Eq. 8 about the baseline (u = 0), in % of F_z⁰ / M_z⁰ per unit input: given, its
        identification (n_u or 2 n_u solutions) is skipped. For a sweep of ``input_weight`` at
        one rotor, flight, inflow and settings: T does not depend on the weight, so the ``T``
        (``T_pitch``) of one optimisation serves all (identified with its ``perturbation`` and
        ``difference``). It is not checked against the baseline: a T of another case gives
        another case's optimum. With ``reidentify`` the later updates identify T as usual.
    freeze_wake : bool
        Identify T with the inflow model linearised about the current solution
        (:meth:`~aeroelastic.aero.inflow.InflowModel.for_perturbations`: the free wake with
        its geometry frozen, the strengths following Γ; the momentum models are unchanged),
        the forward differences then taken from that model's own solution at the current
        point; False solves every perturbation with the full model (the free wake relaxed).
        Measured at μ = 0.3 (5° wake, flap + lag, against relaxed perturbations): the whole
        optimum 3.2 times faster, T 8 % apart, the inputs 2.2 % of K̄, J_z 52.62 against
        52.73 (docs/validation.md). The control iterates are always solved with the full
        model, from its own start. Where the current solution's wake was marched in time
        (below the wake's ``marching_below_mu``, or where its relaxation found no periodic
        wake) there is no geometry to freeze, and where the frozen-geometry solves do not
        converge (a ConvergenceError: found with every model option on), the perturbations
        are full solutions; the dataset's ``freeze_wake_failures`` records those errors.
    options : ModelOptions, optional
        Terms beyond the paper's model (:mod:`aeroelastic.response.options`) of every solution
        (baseline, T columns, iterates); default none, the paper's model. Recorded in the
        dataset's ``model_*`` attributes.

    Returns
    -------
    xarray.Dataset
        ``T``, ``u_optimal``, ``amplitude``/``phase`` per device harmonic (Tables 3–6), ``J_z``,
        ``J_u``, ``J`` and ``J_z_predicted`` per iteration, hub vibration before/after, K(ψ)/K̄
        over a revolution and its range (Fig. 10), ``root_load_change`` (Table 7); inputs and
        settings as attributes (see :func:`aeroelastic.control.dataset.control_dataset`).

    Raises
    ------
    InputError
        For an invalid argument (the message names it, its value and the allowed range).
    ControlError
        If the bounded quadratic program fails.
    TrimError, ResponseConvergenceError
        If a trimmed solution does not converge.
    """
    if control not in CONTROL_KINDS:
        raise InputError(f"control = {control!r}: allowed {CONTROL_KINDS}")
    if not isinstance(options, (ModelOptions, type(None))):
        raise InputError(f"options = {options!r:.60}: expected a ModelOptions or None")
    rotor = rotor if isinstance(rotor, Rotor) else load_rotor(rotor)
    if control == "stiffness":
        layout = ControlInputs.from_mapping(DEFAULT_INPUTS if inputs is None else inputs)
    else:
        if bounds is not None:
            raise InputError(f"bounds = {bounds!r}: only for control = 'stiffness' (K(ψ) bounds)")
        layout = PitchInputs.from_harmonics(control, inputs, rotor.main_rotor.n_blades)
    input_weight = DEFAULT_INPUT_WEIGHT[control] if input_weight is None else input_weight
    perturbation = DEFAULT_PERTURBATION[control] if perturbation is None else perturbation
    unit = "fraction of K̄" if control == "stiffness" else "deg of pitch"
    bounds = _validate(iterations, perturbation, difference, tolerance, bounds, unit)
    if freeze_wake not in (True, False):
        raise InputError(f"freeze_wake = {freeze_wake!r}: must be True or False")
    w_u = input_weights(input_weight, layout.size)
    transfer = _given_transfer(transfer, layout)
    selected = _output_selection(output_components)
    settings = input_settings(settings, rotor, layout)
    if bounds is not None:
        psi_bound = 2.0 * np.pi * np.arange(BOUND_SAMPLES) / BOUND_SAMPLES
        delta = layout.delta_matrix(psi_bound).reshape(-1, layout.size)

    model = inflow_model(inflow, rotor)  # an unknown name fails here, before any solve

    def solutions(points, pool, what, inflow=model):
        # the trimmed solution of each input: solve(rotor, flight, inflow, <its schedule>, ...),
        # with a bar over them that advances as each finishes (in this process or a worker)
        case = functools.partial(_solve_case, rotor, flight, inflow, settings, options)
        arguments = [layout.solve_arguments(u) for u in points]
        return run_cases(case, arguments, executor=pool, progress=what if progress else None)

    with _pool(executor, 2 * layout.size if difference == "central" else layout.size) as pool:
        baseline = solutions([np.zeros(layout.size)], pool, "baseline solution")[0]
        reference = np.repeat([float(baseline.Fz0), float(baseline.Mz0)], 3)
        z_base = hub_outputs(baseline, reference)
        w_z = vibration_weights(z_base, selected)

        fallbacks = []

        def identify(u, z, solution):
            points = perturbed_inputs(u, perturbation, difference)
            linear = model.for_perturbations(solution) if freeze_wake else model
            own = linear is not model and difference == "forward"
            what = f"transfer matrix: {len(points) + own} solutions"
            try:
                # forward differences from the linearised model's own solution at u
                columns = solutions(np.vstack([u, points]) if own else points, pool, what, linear)
            except ConvergenceError as exc:
                if linear is model:
                    raise
                # the linearised (frozen-geometry) solves did not converge: full solutions
                fallbacks.append(f"{type(exc).__name__}: {exc}")
                own = False
                columns = solutions(points, pool, f"transfer matrix: {len(points)} solutions")
            z_points = [hub_outputs(s, reference) for s in columns]
            if own:
                z, z_points = z_points[0], z_points[1:]
            return transfer_matrix(z_points, z, perturbation, difference)

        u_hist, z_hist, predicted, change = [np.zeros(layout.size)], [z_base], [INDEX_SCALE], [0]
        supplied = transfer is not None
        transfer = transfer if supplied else identify(u_hist[0], z_base, baseline)
        transfers, current, converged = [transfer], baseline, False
        bar = tqdm(total=iterations, desc="optimal control", disable=not progress)
        for k in range(1, iterations + 1):
            if reidentify and k > 1:
                transfer = identify(u_hist[-1], z_hist[-1], current)
                transfers.append(transfer)
            offset = z_hist[-1] - transfer @ u_hist[-1]
            if bounds is None:
                u = optimal_input(transfer, offset, w_z, w_u)
            else:
                u = bounded_optimal_input(transfer, offset, w_z, w_u, delta, bounds, u_hist[-1])
            current = solutions([u], pool, f"solution at input {k}")[0]
            z = hub_outputs(current, reference)
            predicted.append(quadratic_index(offset + transfer @ u, w_z))
            step = np.sqrt(quadratic_index(z - z_hist[-1], w_z) / INDEX_SCALE)
            u_hist.append(u)
            z_hist.append(z)
            change.append(step)
            bar.update()
            bar.set_postfix(J_z=f"{quadratic_index(z, w_z):.2f}")
            if step < tolerance:
                converged = True
                break
        bar.close()

    return control_dataset(
        layout,
        baseline=baseline,
        controlled=current,
        transfers=transfers,
        u_history=np.array(u_hist),
        z_history=np.array(z_hist),
        output_weight=w_z,
        input_weight=w_u,
        J_z_predicted=np.array(predicted),
        z_change=np.array(change),
        converged=converged,
        options={
            "control": control,
            "output_components": ",".join(np.asarray(HUB_COMPONENTS)[selected]),
            "inflow_model": model.name,
            "input_weight_Wk": np.asarray(input_weight, dtype=float).tolist(),
            "bounds": "none" if bounds is None else list(bounds),
            "iterations_requested": iterations,
            "perturbation": float(perturbation),
            "difference": difference,
            "reidentify": bool(reidentify),
            "tolerance": float(tolerance),
            "transfer_supplied": int(supplied),
            "freeze_wake": int(freeze_wake),
            "freeze_wake_failures": "; ".join(fallbacks),
        },
    )


def _given_transfer(transfer, layout):
    """A caller's T as a (12, n_u) float array, or None; InputError for a wrong one."""
    if transfer is None:
        return None
    shape = (2 * len(HUB_COMPONENTS), layout.size)
    try:
        matrix = np.array(transfer, dtype=float)
    except (TypeError, ValueError):
        matrix = None
    if matrix is None or matrix.shape != shape or not np.all(np.isfinite(matrix)):
        got = "not numeric" if matrix is None else f"shape {matrix.shape}"
        raise InputError(
            f"transfer: {got}; expected a finite {shape} T (outputs x inputs {layout.labels})"
        )
    return matrix


def _output_selection(components):
    """Boolean mask over :data:`HUB_COMPONENTS` of the components J_z weighs."""
    if components is None:
        return np.ones(len(HUB_COMPONENTS), dtype=bool)
    given = list(components) if not isinstance(components, str) else [components]
    if not given or len(set(given)) != len(given) or not set(given) <= set(HUB_COMPONENTS):
        raise InputError(
            f"output_components = {components!r}: distinct names from {list(HUB_COMPONENTS)}"
        )
    return np.array([c in given for c in HUB_COMPONENTS])


def _pool(executor, n_parallel):
    """The executor for one optimisation: the caller's (left open) or a local spawn pool."""
    if executor is not None:
        return contextlib.nullcontext(executor)
    workers = min(available_workers(), n_parallel)
    return SerialExecutor() if workers <= 1 else local_pool(workers)
