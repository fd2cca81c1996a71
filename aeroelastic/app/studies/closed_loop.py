"""Closed-loop adaptive control of the device stiffness: the issue-15 demonstrations.

:func:`closed_loop_run` is one run of the controller of :mod:`aeroelastic.control.closed_loop`
on the quasi-static stiffness plant (:class:`~aeroelastic.control.plants.StiffnessPlant`: each
step the trimmed periodic solution under the step's inputs). :func:`closed_loop_study` runs the
three demonstrations as resumable cases (one file per run):

(a) ``initial-T``: started from the T identified under Drees inflow, on the ``inflow`` plant
    (the free wake by default: a T from a cheaper model, as a flight controller starts from a
    wind-tunnel or analytical T);
(b) ``mu-change``: μ 0.30 → 0.35 at mid-run, the loop re-converging on its own;
(c) ``noise``: 5 % measurement noise (of each baseline |z0ᵢ|) on z, seeded.

At the paper's resolution a free-wake trim takes 30–90 s on a shared two-core machine, and a
run of 20 steps with its reference T (8 more solves per condition) an hour or more; Drees runs
take about a second per step.
"""

from __future__ import annotations

import json

import numpy as np

from aeroelastic.aero.inflow import inflow_model
from aeroelastic.app.studies.cases import check_inflow, stack, study_rotor, study_settings
from aeroelastic.app.studies.runner import Case, run_study
from aeroelastic.control.closed_loop import (
    DEFAULT_ALPHA,
    Dither,
    check_alpha,
    check_seed,
    check_steps,
    finite_difference_transfer,
    run_closed_loop,
)
from aeroelastic.control.identification import KalmanSettings, TransferKalmanFilter
from aeroelastic.control.inputs import ControlInputs
from aeroelastic.control.law import input_weights, quadratic_index, vibration_weights
from aeroelastic.control.loop_dataset import closed_loop_dataset
from aeroelastic.control.optimize import DEFAULT_INPUTS, optimize_stiffness
from aeroelastic.control.plants import (
    FlightSchedule,
    MeasurementNoise,
    StiffnessPlant,
    output_scale,
)
from aeroelastic.errors import InputError
from aeroelastic.executor import SerialExecutor

#: Where T may come from: identified on the controlled plant itself, or under Drees inflow.
INITIAL_TRANSFERS = ("exact", "drees")

#: Default control steps of a run, and of a quick one.
STEPS, QUICK_STEPS = 20, 10

#: Noise of demonstration (c): 5 % of each baseline |z0ᵢ|, which adds 200 × 0.05² = 0.5 to
#: the measured J_z, a few % of a controlled J_z of 15-20: visible, not dominant.
NOISE_PERCENT = 5.0

#: μ change of demonstration (b): 0.30 → 0.35 at mid-run.
MU_CHANGE = 0.35

#: Finite-difference step of the reference and initial T (as the open-loop optimisation's).
PERTURBATION = 0.01

#: Largest dither, % of K̄: with the paper's two harmonics (cos and sin) per device a
#: random-sign dither moves K/K̄ by at most 2√2 a, so 25 % alone cannot take K(ψ) to zero;
#: a dither is meant to be small (2-4 % in docs/validation.md).
MAX_DITHER_PERCENT = 25.0


def parse_mu_changes(changes):
    """((step, μ), …) ascending, each step ≥ 1 and μ a valid advance ratio."""
    out = []
    for item in changes:
        try:
            step, mu = item
        except (TypeError, ValueError):
            raise InputError(f"mu change {item!r}: expected (step, mu)") from None
        if not isinstance(step, (int, np.integer)) or isinstance(step, bool) or step < 1:
            raise InputError(f"mu change at step {step!r}: the step must be an integer >= 1")
        out.append((int(step), mu))
    if [s for s, _ in out] != sorted({s for s, _ in out}):
        raise InputError(f"mu changes {changes!r}: steps must be distinct and ascending")
    return tuple(out)


def closed_loop_run(
    rotor="bo105",
    mu=0.30,
    inflow="drees",
    steps=STEPS,
    alpha=DEFAULT_ALPHA,
    inputs=None,
    input_weight=1.0,
    noise_percent=0.0,
    seed=0,
    mu_changes=(),
    initial_transfer="exact",
    identify=True,
    drift=None,
    settings=None,
    reference_transfer=True,
    open_loop=False,
    progress=False,
    plant_scatter_percent=0.0,
    dither_percent=0.0,
):
    """One run of the adaptive closed loop on the stiffness plant.

    Parameters
    ----------
    rotor : Rotor or str
    mu : float
        Advance ratio from step 0.
    inflow : str
        Inflow model of the plant.
    steps : int
        Control updates.
    alpha : float
        Relaxation α in (0, 1].
    inputs : dict, optional
        {device: [harmonics]}; default the paper's flap + lag 2, 3/rev.
    open_loop : bool
        Also compute each run's open-loop optimum at its last condition (12 more solves).
    input_weight : float
        The paper's W_k.
    noise_percent : float
        Measurement noise σ in % of each baseline |z0ᵢ| (0: exact measurements), 0 to 100.
    seed : int
        Seed of the noise generator and of the dither.
    mu_changes : sequence of (int, float)
        (step, μ) from which the flight condition changes.
    initial_transfer : {"exact", "drees"}
        T to start from: identified (finite differences about u = 0) on this plant, or on the
        Drees-inflow plant (the same as "exact" when ``inflow`` is Drees).
    identify : bool
        Identify T on line (Kalman filter); False keeps the initial T.
    drift : float, optional
        Random-walk drift q of the Kalman filter (default :data:`identification.DRIFT`).
    settings : SolverSettings, optional
    reference_transfer : bool
        Identify the true T at each condition (8 extra solves per condition) for ``T_error_k``.
    open_loop : bool
        Also compute the open-loop optimum (:func:`optimize_stiffness`, 3 iterations) at the
        last flight condition, its J_z on this run's scale; without μ changes its T
        (identified about u = 0 with the same step) is then the "exact" T.
    progress : bool
        Print one line per step.
    plant_scatter_percent : float
        How far the Kalman filter assumes the plant's outputs depart from its linear model
        Δz = T Δu, % of each |z0ᵢ| (0 to 100): scatter and the nonlinearity over a step,
        added in quadrature to ``noise_percent`` in its measurement variance and dead zone.
        Default 0. The free-wake plant at μ = 0.3 is smooth (two solves 1e-4 of K̄ apart
        differ from T Δu by 4e-6 of |z0ᵢ|) but not linear over the loop's first steps (the
        first 19 % step of demonstration (a) departs from T Δu by 4 %: docs/validation.md).
    dither_percent : float
        Amplitude of the random-sign dither added to every input for the identification
        (:class:`~aeroelastic.control.closed_loop.Dither`, seeded by ``seed``), % of K̄,
        0 to :data:`MAX_DITHER_PERCENT`. Default 0 (none). Its mean price is stored as
        ``dither_J_z_increase`` (predicted with the initial T) and ``dither_J_u_increase``.

    Returns
    -------
    xarray.Dataset
        :func:`~aeroelastic.control.loop_dataset.closed_loop_dataset`.
    """
    rotor = study_rotor(rotor)
    layout = ControlInputs.from_mapping(DEFAULT_INPUTS if inputs is None else inputs)
    steps, alpha = check_steps(steps), check_alpha(alpha)
    if initial_transfer not in INITIAL_TRANSFERS:
        raise InputError(f"initial_transfer = {initial_transfer!r}: allowed {INITIAL_TRANSFERS}")
    flights = FlightSchedule.from_mus(mu, parse_mu_changes(mu_changes))
    inflow = inflow_model(inflow).name
    percentages = (
        ("noise", noise_percent, 100.0, "% of |z0|"),
        ("plant_scatter", plant_scatter_percent, 100.0, "% of |z0|"),
        ("dither", dither_percent, MAX_DITHER_PERCENT, "% of Kbar"),
    )
    for name, value, top, unit in percentages:
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not (number and 0.0 <= value <= top):
            raise InputError(f"{name} = {value!r}: must be in [0, {top:g}] ({unit})")
    check_seed(seed)
    settings = study_settings(settings, False)
    w_u = input_weights(input_weight, layout.size)
    plant = StiffnessPlant.build(rotor, layout, flights, inflow, settings)
    z_reference = plant.baseline_outputs
    w_z = vibration_weights(z_reference)
    zero = np.zeros(layout.size)

    open_loop_j_z, exact = np.nan, None
    if open_loop:  # at the last condition: where the loop ends
        optimum = optimize_stiffness(
            rotor,
            flights.changes[-1][1],
            layout.as_mapping(),
            inflow,
            input_weight,
            iterations=3,
            perturbation=PERTURBATION,
            settings=settings,
            executor=SerialExecutor(),
        )
        # its z is in % of its own baseline's F_z0 / M_z0: rescale to this run's (the first
        # condition's), on which J_z is 100 at step 0
        own = np.repeat([optimum.attrs["Fz0_baseline_lb"], optimum.attrs["Mz0_baseline_ft_lb"]], 3)
        z = optimum.z_controlled.values * np.repeat(own / plant.reference, 2)
        open_loop_j_z = float(quadratic_index(z, w_z))
        if len(flights.changes) == 1:  # the same plant: its T is the exact one
            exact = optimum.T.values
    condition_starts = [s for s, _ in flights.changes]
    references = {}
    if reference_transfer:
        for start in condition_starts:
            if start == 0 and exact is not None:
                references[start] = exact
            else:
                references[start] = finite_difference_transfer(plant, zero, start, PERTURBATION)
    if exact is None:
        exact = references.get(0)
    if initial_transfer == "drees" and inflow != "drees":
        drees = StiffnessPlant.build(rotor, layout, FlightSchedule.from_mus(mu), "drees", settings)
        initial = finite_difference_transfer(drees, zero, 0, PERTURBATION)
    else:
        initial = exact if exact is not None else finite_difference_transfer(plant, zero, 0)

    noise = noise_percent / 100.0
    believed = float(np.hypot(noise, plant_scatter_percent / 100.0))
    estimator = None
    if identify:
        drifting = {} if drift is None else {"drift": drift}
        kalman = KalmanSettings(noise=believed, **drifting)
        estimator = TransferKalmanFilter(initial, output_scale(z_reference), kalman)
    measurement = MeasurementNoise.relative(noise, z_reference, seed) if noise > 0 else None
    dither = None
    if dither_percent > 0.0:
        dither = Dither(np.full(layout.size, dither_percent / 100.0), seed)

    def report(k, rows):
        if progress:
            j_z = quadratic_index(rows["z"][-1], w_z)
            print(f"step {k:3d}  mu = {flights.at(k).mu:.3f}  J_z = {j_z:8.3f}", flush=True)

    history = run_closed_loop(
        plant,
        initial,
        w_z,
        w_u,
        steps,
        alpha,
        estimator=estimator,
        measurement=measurement,
        dither=dither,
        callback=report,
    )
    mus = np.array([flights.at(k).mu for k in range(steps + 1)])
    per_step = None
    if references:
        per_step = np.array(
            [references[max(s for s in condition_starts if s <= k)] for k in range(steps + 1)]
        )
    settings_attrs = {k: v for k, v in plant.baseline.attrs.items() if k.startswith("settings_")}
    return closed_loop_dataset(
        layout.labels,
        history,
        output_weight=w_z,
        input_weight=w_u,
        mu=mus,
        reference_transfer=per_step,
        open_loop_J_z=open_loop_j_z,
        attrs={
            "title": f"rotorvib closed-loop adaptive control, mu = {mu}, {inflow} inflow",
            "rotor": rotor.name,
            "n_blades": rotor.main_rotor.n_blades,
            "mu": float(mu),
            "inflow_model": inflow,
            "inputs": json.dumps(layout.as_mapping()),
            "input_weight_Wk": float(input_weight),
            "alpha": alpha,
            "initial_transfer": initial_transfer,
            "identification": "kalman" if identify else "fixed",
            "kalman_initial_uncertainty": estimator.settings.initial_uncertainty if identify else 0,
            "kalman_drift": estimator.settings.drift if identify else 0.0,
            "kalman_noise": estimator.settings.noise if identify else 0.0,
            "noise_percent": float(noise_percent),
            "plant_scatter_percent": float(plant_scatter_percent),
            "dither_percent": float(dither_percent),
            "dither_J_z_increase": (
                dither.index_increase(initial, w_z) if dither is not None else 0.0
            ),
            "dither_J_z_increase_from": "the initial T",
            "dither_J_u_increase": (
                dither.index_increase(np.eye(layout.size), w_u) if dither is not None else 0.0
            ),
            "seed": int(seed),
            "mu_changes": json.dumps([list(c) for c in parse_mu_changes(mu_changes)]),
            "Fz0_baseline_lb": float(plant.baseline.Fz0),
            "Mz0_baseline_ft_lb": float(plant.baseline.Mz0),
            **settings_attrs,
        },
    )


def demonstrations(steps):
    """The three runs (a), (b), (c) as keyword changes of :func:`closed_loop_run`."""
    return {
        "initial-T": {"initial_transfer": "drees"},
        "mu-change": {"mu_changes": ((steps // 2, MU_CHANGE),)},
        "noise": {"noise_percent": NOISE_PERCENT, "seed": 15},
    }


def closed_loop_study(
    rotor="bo105",
    inflow="free-wake",
    steps=None,
    alpha=DEFAULT_ALPHA,
    settings=None,
    results_dir=None,
    executor=None,
    quick=False,
    max_workers=None,
    names=None,
    inputs=None,
    open_loop=False,
):
    """The closed-loop demonstrations (a) initial T from Drees, (b) μ change, (c) noise.

    Parameters
    ----------
    rotor : Rotor or str
    inflow : str
        The plant's inflow (default the free wake: expensive, see the module docstring).
    steps : int, optional
        Control updates per run (default :data:`STEPS`, quick :data:`QUICK_STEPS`).
    alpha : float
    settings, results_dir, executor, quick, max_workers
        As the other studies (:func:`aeroelastic.app.studies.forward_speed_study`).
    names : sequence of str, optional
        A subset of the demonstrations (default all three).
    inputs : dict, optional
        {device: [harmonics]}; default the paper's flap + lag 2, 3/rev.

    Returns
    -------
    xarray.Dataset
        The runs stacked along ``case`` (:func:`closed_loop_dataset` variables).
    """
    check_inflow(inflow)
    rotor = study_rotor(rotor)
    settings = study_settings(settings, quick)
    steps = check_steps(QUICK_STEPS if quick else STEPS if steps is None else steps)
    runs = demonstrations(steps)
    names = list(runs) if names is None else list(names)
    unknown = sorted(set(names) - set(runs))
    if unknown:
        raise InputError(f"closed-loop demonstrations {unknown}: unknown; allowed {list(runs)}")
    base = {"rotor": rotor, "mu": 0.30, "inflow": inflow, "steps": steps, "alpha": alpha}
    base["inputs"] = DEFAULT_INPUTS if inputs is None else inputs
    base["open_loop"] = bool(open_loop)
    cases = [
        Case(name, closed_loop_run, {**base, "settings": settings, **runs[name]}) for name in names
    ]
    datasets = run_study("closed_loop", cases, results_dir, executor, max_workers)
    out = stack(datasets, "case", names, {"units": "1", "long_name": "closed-loop demonstration"})
    return out.assign_attrs(
        title=f"closed-loop adaptive control, {inflow} inflow",
        rotor=rotor.name,
        mu=0.30,
        inflow_model=inflow,
        alpha=alpha,
        plant=datasets[0].attrs["plant"],
    )
