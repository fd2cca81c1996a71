"""The outer iteration that joins the trimmed blade response and the free wake.

The coupled solution is the bound circulation Γ(ψ, r) that reproduces itself: relax the wake
for Γ, re-trim with the wake's inflow frozen, and the trimmed solution's circulation is Γ
again. Two methods find it (:attr:`CouplingSettings.method`):

``"fixed-point"`` (default): the under-relaxed iteration of the inflow map (ω = 0.5, halved on
stalls): each outer iteration relaxes the wake for the current Γ (warm-started from the
previous wake), freezes its inflow under-relaxed and re-trims (warm-started from the previous
controls and response), until the inflow map and the controls stop changing. Its inflow test
is the RMS change of the induced inflow map over the disk relative to the map's mean: the
largest change at one station is not a usable norm, because a tip vortex passing within a
core radius of a station moves the inflow there by up to Γ/(4π r_c) ≈ 0.02 for a geometry
change of one core radius, while the hub loads depend on the inflow integrated along the span.

``"anderson"``: Anderson mixing (:func:`scipy.optimize.anderson`) on the residual
F(v) = G(v) − v, v the circulation with the C_T and shaft tilt that the wake is relaxed with,
G(v) the same of the trim with the inflow of the wake for v. It is the method of the
frozen-geometry solves of the control's transfer matrix (:class:`aeroelastic.aero.free_wake.
FrozenGeometryWake`), where only the wake's strengths follow Γ and G is smooth; with the wake
relaxed at every evaluation, vortices moving past blade stations make G noisy, which mixing
cannot average (docs/validation.md). Optionally (``near_wake_feedback``) the trim sees the
blade's own near wake respond to its circulation, λ = λ_wake + A (Γ_trim − Γ), A the near-wake
influence of :func:`wake.solve.solve_wake` (``near_wake_influence``): the lifting-line loop of
gain about −0.9 at short spanwise wavelengths that forces the under-relaxation. At the fixed
point Γ_trim = Γ and the term vanishes: the answer is the wake's own inflow.

Both run a coarse wake stage first (grid sequencing, ``coarse_dpsi_deg``).

The fixed point solves the wake inexactly inside the outer iteration (issue 11): the coarse
stage stops at a looser tolerance, the fine stage's wake starts from the coarse geometry, each
warm-started relaxation makes one PIPC iteration (``inner_iterations``) and each re-trim starts
from the last trim's Jacobian (``trim_jacobian``). The fine stage ends only when the last wake
also met its own tolerances, so the answer is the fixed point of full relaxations.
:data:`PREVIOUS_SCHEME` holds the settings of the scheme before (each relaxation to its
tolerances), for comparisons.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np
from tqdm.auto import tqdm

from aeroelastic.aero.inflow import CoupledSolution
from aeroelastic.errors import WakeCouplingError, WakeRelaxationError
from aeroelastic.flight import _require

METHODS = ("anderson", "fixed-point")
TRIM_JACOBIANS = ("reuse", "rebuild")


@dataclass(frozen=True)
class CouplingSettings:
    """Method and tolerances of the response/trim ↔ wake outer iteration.

    Attributes
    ----------
    method : {"fixed-point", "anderson"}
        The under-relaxed fixed point of the inflow map (default), or Anderson mixing on the
        circulation residual (module docstring). Anderson mixing is what the frozen-geometry
        solves of the control's transfer matrix use, where G is smooth; with the wake relaxed
        at every evaluation it takes as many outer iterations as the fixed point at μ = 0.3
        and stalls on a noise floor at μ = 0.25 (docs/validation.md), which the fixed point's
        ω-halving averages out. With Γ solved (to 2e-3) for every geometry, one PIPC step per
        outer iteration took 5–9 PIPC iterations against the fixed point's 8–12 at μ = 0.30–0.40
        and did not converge at 0.25 (``benchmarks/nested_coupling.py``): most outer iterations
        are the geometry's own, which a solver on Γ alone cannot save.
    max_iterations : int
        Outer iterations (wake relaxations with re-trims) of a stage before
        :class:`WakeCouplingError` (fine stage) or the hand-over (coarse stage). Allowed
        [1, 200]. Default 60: the fixed point takes 7–21 per stage, and after ω has been halved
        (``stall_ratio``) the contraction is slower (measured at μ = 0.25 on a control iterate:
        the error still falling, 2.4e-2 → 1.4e-2 over the last five, when a budget of 30 ran
        out); Anderson mixing takes as many at μ = 0.3, and 7 for a frozen-geometry solve
        started from the solution it linearises (docs/validation.md).
    circulation_tolerance : float
        Anderson: converged when the RMS over the disk of the circulation part of the
        residual G(v) − v (Γ over the mean |Γ| of the starting solution) is below this…
        Allowed (0, 0.1]. Default 2e-3: a relative Γ error ε is a relative error of the
        section's angle of attack α, i.e. an inflow error δλ = ε α U_T ≈ 2e-3 · 0.08 · 0.7 ≈
        1.1e-4, about 1 % of the mean induced inflow at μ = 0.3 (λ_i ≈ 0.012), the same as the
        fixed point's tolerance on its inflow change (measured: the two answers 0.055 points of
        the 4/rev hub loads and 0.002° apart at μ = 0.3, docs/validation.md).
    inflow_tolerance : float
        Fixed point: converged when the RMS change over the disk of the induced inflow map
        λ_i(ψ, r) between two outer iterations, over the map's mean, is below this… Allowed
        (0, 0.1]. Default 0.01: the outer iteration contracts by about 0.65 per iteration
        (measured at μ = 0.3), so the remaining error is about twice the last change, 2 % of
        the mean inflow, and the 4/rev hub loads then change by under 1 % of Fz0 / Mz0.
    controls_tolerance_deg : float
        … and the largest change of a trim control between two outer iterations is below
        this (deg); both methods. Allowed (0, 5]. Default 0.02.
    anderson_memory : int
        Anderson: previous residuals kept (M of :func:`scipy.optimize.anderson`). Allowed
        [1, 20]. Default 5: the slow modes are few (the iterations end within 3–6).
    mixing : float
        Anderson: the initial inverse-Jacobian estimate −α (α of
        :func:`scipy.optimize.anderson`), i.e. the first step v ← v + α F(v). Allowed (0, 1].
        Default 0.5, the fixed point's ω, which damps the near-wake loop's modes (gain ≈ −0.9)
        and the slow ones alike (measured at μ = 0.3, 10° wake: 13 evaluations, against 18
        with α = 1 and the near-wake feedback).
    near_wake_feedback : bool
        Anderson: give the trim the near-wake influence of the wake (module docstring).
        Default False: measured at μ = 0.3 (10° wake) it takes as many evaluations (15 with
        α = 1, against 13 without at α = 0.5; frozen geometry 7 and 7) and makes each trim
        about twice as long (three section evaluations instead of one per force).
    relaxation : float
        Fixed point: under-relaxation ω of the inflow map, map ← map + ω (new − map).
        Allowed (0, 1]. Default 0.5: the lifting-line loop through the blade's own near wake
        (a Γ change at one station changes the trailed vorticity beside it and so the inflow
        there) has a gain of about −0.9 for short spanwise wavelengths (estimated from the
        inflow change of a 2 % random Γ perturbation), for which ω = 1 oscillates (measured:
        the wake relaxation fails by the third outer iteration) and ω = 0.5 damps every mode.
    stall_ratio : float
        Fixed point: adaptive under-relaxation: when the estimated error of the inflow map
        (below) is still above this fraction of the one four outer iterations before (a cycle,
        or a noise floor: a converging iteration contracts to about 0.65⁴ ≈ 0.18 over four;
        measured at most 0.39 in converging runs, where single vortex-passage bumps occur),
        ω is halved, down to ``min_relaxation``, and the test waits four iterations before
        it can halve again. Halving ω turns a mode of gain g ≈ 1 − 2/ω, the one that cycles
        at ω, into a contracting one, and averages a map G whose output is noisy (vortices
        passing near blade stations) over more iterations: for x ← x + ω (G(x) − x) with
        noise σ on G, the iterate's error is σ √(ω/(2 − ω)) while the change per iteration is
        ω σ √(2/(2 − ω)), so the error is the change over √(2ω). The convergence and stall
        tests therefore use the change times √(relaxation/ω) — the change itself at the
        nominal ω = 0.5, where √(2ω) = 1, which the tolerance was set for. Allowed (0, 1]; 1
        turns it off. Default 0.9.
    min_relaxation : float
        Fixed point: the smallest ω the halving goes to. Allowed (0, relaxation]. Default
        0.125.
    coarse_dpsi_deg : float
        Grid sequencing: when this is larger than the wake's Δψ, the outer iteration first
        converges (to ``coarse_inflow_tolerance`` and the controls tolerance) with the wake
        at this step, then goes on at the wake's own step from that state. Only the start
        changes: the answer is the fixed point of the fine wake, so a coarse stage that does
        not converge in ``max_iterations`` hands its last state to the fine stage (recorded
        as ``coarse_converged`` False) instead of failing. The coarse wake needs every blade
        on its grid (360/Δψ a multiple of the blade count), which the default 10° gives 2, 3,
        4, 6, 9 and 12 blades but not 5, 7, 8, 10 or 11 (36 steps): the stage runs at the
        largest step at most this one that does (9° for 5, 8 or 10 blades, 8.57° for 7,
        8.18° for 11; :func:`wake_stages`), a start whatever its step. 0 turns it off.
        Allowed [0, 30]. Default 10 (fixed point at μ = 0.25, 5° wake: 21 outer iterations
        at 5° without it).
    coarse_inflow_tolerance : float
        Grid sequencing: the coarse stage's tolerance on its inflow error (as
        ``inflow_tolerance``). Allowed (0, 1]. Default 0.05: the coarse stage only supplies
        the fine stage's start, which is then about 18 % RMS of the mean inflow from the fine
        wake's fixed point (the first fine change; the 10° and 5° wakes differ by that), so
        converging the coarse stage to a small fraction of that difference is wasted:
        measured at μ = 0.3, the fine stage took 10 outer iterations from coarse stages
        stopped at 0.01, 0.03 and 0.06 alike (13, 10 and 8 coarse iterations); 0.1 saves 3
        more coarse iterations at μ = 0.3 but costs 2 more fine ones at μ = 0.25. 0.01 (the
        fine tolerance) is the scheme before issue 11's inexact solves.
    coarse_geometry : bool
        Grid sequencing: the fine stage's first wake starts from the coarse stage's last
        geometry interpolated onto the fine lattice (linear in ψ, periodic, and in ζ: within
        O(Δψ²) of the coarse wake's smooth geometry) instead of from the prescribed rigid wake,
        so that it is a warm start (and relaxed inexactly, ``inner_iterations``); a marched
        coarse wake (``WakeSettings.scheme``) is not periodic and is not used: the fine march
        warms up from the prescribed wake as before. Default True;
        False is the scheme before (measured at μ = 0.3: the fine stage's first relaxation 9
        iterations from the rigid wake, 3.4 s of a 19.0 s solution).
    inner_iterations : int
        Fixed point: inexact inner solves. Each outer iteration with a warm-started wake
        relaxes it by at most this many PIPC iterations instead of to the wake's tolerances,
        so that the wake and the response converge together; 0 relaxes to the tolerances every
        time (the scheme before). Relaxed to the tolerances still: a stage's first wake from
        the prescribed (rigid) one, which is far from any wake, and the wake once the outer
        tests are met (Γ then changes by less than they allow: what is left is the wake's own
        error, relaxed at once rather than one iteration per re-trim). The fine stage
        converges only when the outer tests are met and the last relaxation also met the
        wake's own tolerances (``WakeSettings.tolerance`` and ``inflow_tolerance``, history
        ``wake_converged``): the answer is the fixed point of full relaxations. Allowed
        [0, 1000]. Default 1: with full relaxations an outer iteration took 1–9 PIPC
        iterations (92 in 21 outer ones, μ = 0.3) to resolve the wake of a Γ that the next
        one changes by as much again; with 1 or 2 the outer iteration contracts as fast
        (about 0.6 per iteration; measured at μ = 0.3 with the other settings of the scheme
        before: 23 outer iterations with 1, 21 with 2, 21 with full relaxations) and the
        answer moves by 0.04 points of the 4/rev hub loads and 0.001° (docs/validation.md).
        (Measured and not kept: inner tolerances tied to the last inflow error, Eisenstat–
        Walker style, η = 0.2 and 0.5: 55 and 48 PIPC iterations against 39 with 1.) The
        time march (``WakeSettings.scheme``) has no budget: it averages revolutions.
    trim_jacobian : {"reuse", "rebuild"}
        Fixed point: each outer iteration's re-trim starts its Newton–Broyden iteration from
        the last trim's Jacobian (``"reuse"``) or from a new finite-difference one at its start
        (``"rebuild"``, 7 response solves, the scheme before). Between outer iterations only
        the frozen inflow changes, by a few % of its mean, and a Jacobian along which a step
        fails to reduce the residual is rebuilt (as a Broyden-updated one is); the trim
        tolerance is the same, so the trimmed state is. Default ``"reuse"``: at μ = 0.3, 140
        of the coupled solution's 217 response solves were finite-difference columns.
    """

    method: str = "fixed-point"
    max_iterations: int = 60
    circulation_tolerance: float = 2e-3
    inflow_tolerance: float = 0.01
    controls_tolerance_deg: float = 0.02
    anderson_memory: int = 5
    mixing: float = 0.5
    near_wake_feedback: bool = False
    relaxation: float = 0.5
    stall_ratio: float = 0.9
    min_relaxation: float = 0.125
    coarse_dpsi_deg: float = 10.0
    coarse_inflow_tolerance: float = 0.05
    coarse_geometry: bool = True
    inner_iterations: int = 1
    trim_jacobian: str = "reuse"

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method = {self.method!r}: allowed {METHODS}")
        _require("max_iterations", self.max_iterations, 1, 200, integer=True)
        _require("circulation_tolerance", self.circulation_tolerance, 0.0, 0.1, lo_open=True)
        _require("inflow_tolerance", self.inflow_tolerance, 0.0, 0.1, lo_open=True)
        _require("controls_tolerance_deg", self.controls_tolerance_deg, 0.0, 5.0, lo_open=True)
        _require("anderson_memory", self.anderson_memory, 1, 20, integer=True)
        _require("mixing", self.mixing, 0.0, 1.0, lo_open=True)
        if self.near_wake_feedback not in (True, False):
            raise ValueError(f"near_wake_feedback = {self.near_wake_feedback!r}: True or False")
        _require("relaxation", self.relaxation, 0.0, 1.0, lo_open=True)
        _require("stall_ratio", self.stall_ratio, 0.0, 1.0, lo_open=True)
        _require("min_relaxation", self.min_relaxation, 0.0, self.relaxation, lo_open=True)
        _require("coarse_dpsi_deg", self.coarse_dpsi_deg, 0.0, 30.0)
        _require("inner_iterations", self.inner_iterations, 0, 1000, integer=True)
        _require("coarse_inflow_tolerance", self.coarse_inflow_tolerance, 0.0, 1.0, lo_open=True)
        if self.trim_jacobian not in TRIM_JACOBIANS:
            raise ValueError(f"trim_jacobian = {self.trim_jacobian!r}: allowed {TRIM_JACOBIANS}")
        if self.coarse_geometry not in (True, False):
            raise ValueError(f"coarse_geometry = {self.coarse_geometry!r}: True or False")

    def as_attrs(self):
        """The settings as netCDF attributes (prefix ``coupling_``)."""
        return {  # netCDF attributes hold no booleans: 1 or 0
            f"coupling_{k}": int(v) if isinstance(v, bool) else v for k, v in asdict(self).items()
        }


#: The fixed point as it was before issue 11's inexact inner solves (replace() these into a
#: :class:`CouplingSettings` to compare): every relaxation to the wake's tolerances, the fine
#: wake from the prescribed start, the coarse stage to the fine tolerance, a new trim Jacobian
#: at each re-trim.
PREVIOUS_SCHEME = {
    "inner_iterations": 0,
    "coarse_geometry": False,
    "coarse_inflow_tolerance": 0.01,
    "trim_jacobian": "rebuild",
}


def solve_with_free_wake(problem, relaxation, coupling=None, progress=False):
    """Trim with the free wake: outer iteration of trimmed response ↔ wake relaxation.

    Parameters
    ----------
    problem : CoupledTrim
        The coupled problem; its inflow model gives the prescribed start (Drees's inflow).
    relaxation : aeroelastic.aero.free_wake.WakeRelaxation
        Relaxes the wake for a circulation and freezes its inflow.
    coupling : CouplingSettings, optional
    progress : bool
        Show a progress bar of the outer iterations.

    Returns
    -------
    aeroelastic.aero.inflow.CoupledSolution
        The converged state, the residual history of its trim, the relaxed wake, the
        coupling settings as attributes and the outer history, a dict of lists, per outer
        iteration: ``residual`` (what the method converges on: Anderson, the RMS of
        G(Γ) − Γ over the mean |Γ|; fixed point, ``inflow_error``), ``inflow_change`` (RMS
        change of the inflow map over its mean, see the module), ``inflow_error`` (fixed
        point: the change scaled to the error, see ``stall_ratio``; NaN with Anderson),
        ``inflow_change_max`` (largest change at one station, ΩR), ``controls_change_deg``,
        ``wake_iterations``, ``wake_dpsi_deg`` (the stage), ``relaxation`` (the ω used; NaN
        with Anderson), ``wake_seconds`` and ``trim_seconds`` (wall time of the wake
        relaxation and of the re-trim with its periodic responses); ``start_seconds`` (a
        float) is the time of the first trim with Drees's inflow; ``coarse_converged`` (a
        bool) whether the coarse stage met the tolerances (True without one);
        ``coarse_failure`` (a str, only when it happened) the wake relaxation error that ended
        the coarse stage.

    Raises
    ------
    WakeCouplingError
        When the fine stage of the outer iteration does not converge in ``max_iterations``;
        ``residual_history`` is the ``residual`` and ``history`` the whole dict above.
    WakeRelaxationError, TrimError
        When a wake relaxation or a trim inside it fails (their own histories).
    """
    coupling = CouplingSettings() if coupling is None else coupling
    clock = time.perf_counter()
    state, _ = problem.solve()  # the start: the model's own field (Drees inflow)
    history = {key: [] for key in _HISTORY}
    history["start_seconds"] = time.perf_counter() - clock
    fine = relaxation.settings
    stages = wake_stages(fine, coupling, problem.n_blades)
    history["coarse_converged"] = True
    bar = tqdm(
        desc="free-wake outer iterations",
        total=coupling.max_iterations * len(stages),  # at most; it stops when converged
        disable=not progress,
        leave=False,
    )
    iterate = _anderson if coupling.method == "anderson" else _iterate
    try:
        for settings in stages:
            try:
                converged, problem, state, trim_history = iterate(
                    problem, relaxation, state, settings, coupling, history, bar
                )
            except WakeRelaxationError as exc:
                if settings is fine:
                    raise
                # a coarse stage is only a start: a wake relaxation that fails there (measured:
                # a 2.7 deg IBC input at mu = 0.3, 10 deg) leaves the fine stage the state the
                # stage began from, and the failure is recorded
                history["coarse_failure"] = f"{type(exc).__name__}: {exc}"
                converged = False
            if not converged and settings is fine:
                error = WakeCouplingError(
                    f"free-wake coupling ({coupling.method}) did not converge with the wake "
                    f"at dpsi = {settings.dpsi_deg:g} deg (residual: see "
                    "CouplingSettings.circulation_tolerance / stall_ratio)",
                    coupling.max_iterations,
                    history["residual"],
                )
                error.history = history  # plain lists: the error pickles across processes
                raise error
            # a coarse stage is only a start: when it does not converge, go on from its state
            history["coarse_converged"] &= converged
        return CoupledSolution(state, trim_history, history, relaxation.wake, coupling.as_attrs())
    finally:
        bar.close()


def wake_stages(fine, coupling, n_blades):
    """The wake settings of the grid sequencing's stages, coarse first: ``[fine]``, or a
    coarse stage at the largest step at most ``coupling.coarse_dpsi_deg`` that puts every
    blade on its grid (``WakeSettings.at_blade_step``) before it, when that step is coarser
    than the fine one."""
    if coupling.coarse_dpsi_deg <= fine.dpsi_deg:  # off (0), or no coarser than the fine wake
        return [fine]
    coarse = fine.at_blade_step(coupling.coarse_dpsi_deg, n_blades)
    return [coarse, fine] if coarse.dpsi_deg > fine.dpsi_deg else [fine]


_HISTORY = (
    "residual",
    "inflow_change",
    "inflow_error",
    "inflow_change_max",
    "controls_change_deg",
    "wake_iterations",
    "wake_dpsi_deg",
    "wake_converged",
    "wake_residual",
    "wake_inflow_residual",
    "relaxation",
    "wake_seconds",
    "trim_seconds",
)


def _circulation(problem, state):
    """(r, Γ) of ``state`` on the problem's azimuths: stations (Na,), Γ (Nψ, Na)."""
    q, qd, _ = state.response.evaluate(problem.psi)
    return problem.blade.bound_circulation(problem.psi, q, qd, state.operating_point)


def _outer_step(
    problem, wake_relaxation, state, circulation, settings, history, jacobian=None, **relax
):
    """One outer iteration: relax the wake for ``circulation`` = (r, Γ, C_T, α_s), re-trim
    from ``state`` with its inflow frozen (the trim's Newton started from ``jacobian`` if
    given); appends the common history entries. ``relax`` are ``relaxation``, ``feedback``,
    ``budget`` and ``coarse_start`` of ``wake_relaxation.relax``. Returns (problem with the
    new inflow, new state, trim history, inflow change, controls change in deg)."""
    x = state.unknowns
    psi = problem.psi
    r, gamma, ct, alpha_s = circulation
    at_x = problem.inflow_state(x)
    before = problem.inflow.field(at_x)(psi, r)
    clock = time.perf_counter()
    frozen = wake_relaxation.relax(
        r,
        psi,
        gamma,
        ct=float(ct),
        mu=problem.mu * np.cos(alpha_s),
        alpha_s=float(alpha_s),
        n_psi=problem.settings.n_psi,
        settings=settings,
        **relax,
    )
    wake = wake_relaxation.wake
    history["wake_seconds"].append(time.perf_counter() - clock)
    problem = problem.with_inflow(frozen)
    delta = frozen.field(at_x)(psi, r) - before
    scale = abs(float(wake["lambda_induced"].mean()))
    change = float(np.sqrt(np.mean(delta**2))) / max(scale, 1e-12)
    clock = time.perf_counter()
    new, trim_history = problem.solve(x0=x, jacobian=jacobian)
    history["trim_seconds"].append(time.perf_counter() - clock)
    control_change = float(np.rad2deg(np.max(np.abs(new.unknowns[:6] - x[:6]))))
    history["inflow_change"].append(change)
    history["inflow_change_max"].append(float(np.max(np.abs(delta))))
    history["controls_change_deg"].append(control_change)
    history["wake_iterations"].append(int(wake.attrs["iterations"]))
    history["wake_dpsi_deg"].append(float(settings.dpsi_deg))
    history["wake_converged"].append(int(wake.attrs["converged"]))
    for key in ("residual", "inflow_residual"):  # the last changes (frozen geometry: NaN)
        last = wake[key].values[-1] if wake.sizes["iteration"] else np.nan
        history[f"wake_{key}"].append(float(last))
    return problem, new, trim_history, change, control_change


def _anderson(problem, relaxation, state, settings, coupling, history, bar):
    """Anderson mixing on F(v) = G(v) − v with the wake at ``settings``; appends to
    ``history``. Returns as :func:`_iterate`.

    The unknowns v are everything the wake relaxation takes from the trimmed solution: Γ(ψ, r)
    over the mean |Γ| of the start, C_T over the start's and the shaft tilt α_s (rad); G(v) is
    the same of the trim with the inflow of the wake relaxed for v (warm-started from the last
    wake; with ``relaxation.fixed_geometry`` only its strengths follow v). With C_T and α_s
    among the unknowns G is a function of v alone (the wake's inflow per unit thrust depends on
    the C_T it was relaxed with); the trim starts from the last trimmed state, which changes
    its Newton path only.
    """
    from scipy.optimize import NoConvergence, anderson

    r, start = _circulation(problem, state)
    scale = max(float(np.mean(np.abs(start))), 1e-12)
    ct_scale = float(state.unknowns[6])
    n_gamma = start.size
    last = {"problem": problem, "state": state, "trim_history": [], "controls": np.inf}

    def unknowns(gamma, x):
        return np.concatenate([gamma.ravel() / scale, [x[6] / ct_scale, x[4]]])

    def residual(v):
        gamma = v[:n_gamma].reshape(start.shape) * scale
        wake_state = (r, gamma, v[n_gamma] * ct_scale, v[n_gamma + 1])
        problem, new, trim_history, _, control_change = _outer_step(
            last["problem"],
            relaxation,
            last["state"],
            wake_state,
            settings,
            history,
            feedback=coupling.near_wake_feedback,
        )
        f = unknowns(_circulation(problem, new)[1], new.unknowns) - v
        norm = float(np.sqrt(np.mean(f[:n_gamma] ** 2)))
        history["residual"].append(norm)
        history["inflow_error"].append(np.nan)
        history["relaxation"].append(np.nan)
        last.update(problem=problem, state=new, trim_history=trim_history)
        last["controls"] = control_change
        bar.set_postfix(
            dpsi=f"{settings.dpsi_deg:g}",
            residual=f"{norm:.1e}<{coupling.circulation_tolerance:g}?",
            controls=f"{control_change:.1e}<{coupling.controls_tolerance_deg:g}deg?",
        )
        bar.update()
        return f

    def tests(f):
        # converged when both tests are below their tolerances: the larger ratio below 1
        gamma_test = float(np.sqrt(np.mean(f[:n_gamma] ** 2))) / coupling.circulation_tolerance
        return max(gamma_test, last["controls"] / coupling.controls_tolerance_deg)

    try:
        anderson(
            residual,
            unknowns(start, state.unknowns),
            alpha=coupling.mixing,
            M=coupling.anderson_memory,
            f_tol=1.0,
            tol_norm=tests,
            maxiter=coupling.max_iterations - 1,  # F is evaluated once more than it steps
            line_search=None,
        )
        converged = True
    except NoConvergence:
        converged = False
    return converged, last["problem"], last["state"], last["trim_history"]


def _iterate(problem, relaxation, state, settings, coupling, history, bar):
    """Fixed-point outer iterations with the wake at ``settings`` until converged; appends to
    ``history``.

    Returns (converged, the problem with the last frozen wake inflow, its last state, that
    state's trim residual history).
    """
    omega, errors, last_cut, outer_converged = coupling.relaxation, [], 0, False
    for _ in range(coupling.max_iterations):
        omega, last_cut = adapted_relaxation(omega, errors, last_cut, coupling)
        # a cold (prescribed) start is relaxed to the full tolerances: it is far from any wake;
        # so is the wake once the outer tests are met: Γ then changes by less than they allow,
        # and what is left is the wake's own error, relaxed at once instead of one iteration
        # per re-trim
        warm = bool(errors) or (coupling.coarse_geometry and relaxation.wake is not None)
        budget = coupling.inner_iterations if warm and not outer_converged else 0
        inexact = {"budget": budget} if 0 < budget < settings.max_iterations else {}
        problem, state, trim_history, change, control_change = _outer_step(
            problem,
            relaxation,
            state,
            (*_circulation(problem, state), state.unknowns[6], state.unknowns[4]),
            settings,
            history,
            jacobian=problem.jacobian if coupling.trim_jacobian == "reuse" else None,
            relaxation=omega,
            coarse_start=coupling.coarse_geometry,
            **inexact,
        )
        error = change * np.sqrt(coupling.relaxation / omega)  # see stall_ratio
        errors.append(error)
        history["residual"].append(error)
        history["inflow_error"].append(error)
        history["relaxation"].append(omega)
        # the coarse stage only supplies a start (its own tolerance, its wake inexact); the
        # fine stage's last wake must meet its own tolerances: the fixed point of full ones
        coarse = settings != relaxation.settings
        tolerance = coupling.coarse_inflow_tolerance if coarse else coupling.inflow_tolerance
        bar.set_postfix(  # each test against its tolerance: converged when all are met
            dpsi=f"{settings.dpsi_deg:g}",
            omega=f"{omega:g}",
            inflow=f"{error:.1e}<{tolerance:g}?",
            controls=f"{control_change:.1e}<{coupling.controls_tolerance_deg:g}deg?",
            wake="relaxed" if history["wake_converged"][-1] else "inexact",
        )
        bar.update()
        outer_converged = error < tolerance and control_change < coupling.controls_tolerance_deg
        if outer_converged and (coarse or history["wake_converged"][-1]):
            return True, problem, state, trim_history
    return False, problem, state, trim_history


#: Outer iterations over which a stall is judged (and waited after a halving of ω).
STALL_WINDOW = 4


def adapted_relaxation(omega, errors, last_cut, coupling):
    """The under-relaxation ω for the next outer iteration of a stage.

    Parameters
    ----------
    omega : float
        ω of the last iteration.
    errors : list of float
        The stage's estimated inflow errors so far (the change scaled as explained under
        :attr:`CouplingSettings.stall_ratio`), oldest first.
    last_cut : int
        ``len(errors)`` when ω was last halved (0 at the start of the stage).
    coupling : CouplingSettings
        ``stall_ratio`` and ``min_relaxation``.

    Returns
    -------
    omega, last_cut : float, int
        ω halved (not below ``min_relaxation``) when the last change is above ``stall_ratio``
        times the one :data:`STALL_WINDOW` iterations before and as many have passed since
        the last halving; otherwise unchanged.
    """
    n, w = len(errors), STALL_WINDOW
    stalled = n - last_cut >= w and n > w and errors[-1] > coupling.stall_ratio * errors[-1 - w]
    if stalled and omega > coupling.min_relaxation:
        return max(0.5 * omega, coupling.min_relaxation), n
    return omega, last_cut
