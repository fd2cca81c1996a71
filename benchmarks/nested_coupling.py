"""Nested coupling against the default fixed point: does the Γ ↔ inflow loop set the count?

Usage: ``python benchmarks/nested_coupling.py [--mus 0.25 0.3 0.35 0.4] [--inner-tolerance
2e-3]``: the BO-105 trimmed with the free wake at the rotor file's resolution (5°, 4 turns,
the 10° stage first), in one process, by two schemes for the fine stage:

- ``default``: the fixed point of :mod:`aeroelastic.aero.free_wake_coupling` (one PIPC
  iteration per outer iteration, the inflow map under-relaxed);
- ``nested``: each outer iteration makes one PIPC iteration of the geometry for the current Γ
  (and re-trims with its inflow), then solves Γ for that geometry, frozen, to
  ``--inner-tolerance``: Anderson mixing on the circulation residual with only the wake's
  strengths following Γ (the frozen-geometry solve of the control's transfer matrix). It stops
  at a geometry step that met the wake's own tolerances and changed the inflow map by less
  than ``inflow_tolerance`` (RMS over the disk over the mean, the default's measure, here not
  under-relaxed) and the controls by less than ``controls_tolerance_deg``.

With Γ solved for every geometry, the nested scheme's PIPC count is what the geometry's own
convergence takes when the Γ ↔ inflow loop is taken out: a reference count (empirical; the two
schemes' stopping tests are alike, not identical) against which the default's count shows how
much of it that loop costs. It says nothing about solvers whose unknowns include the geometry.
Printed per μ: time, outer iterations and PIPC iterations of the fine stage, the inner solves'
Anderson evaluations and how many did not converge (an inner solve that runs out of
evaluations leaves its last Γ, and the reference count is then not one), and the differences
of the two answers (4/rev hub loads in points of % Fz0 / Mz0, controls in degrees). Below
``WakeSettings.marching_below_mu`` the wake is marched in time and has no periodic geometry to
freeze, so only hover and μ at or above it are accepted. The times are wall times of the
whole solution (the inner solves are not in the coupling history's timing columns).

The nested scheme is built here from the coupling's own steps (private functions of
:mod:`aeroelastic.aero.free_wake_coupling`); it is a measurement, not a product option.
"""

import argparse
import time
from dataclasses import replace

import numpy as np

import aeroelastic.aero.free_wake_coupling as coupling_module
from aeroelastic.aero.free_wake import FreeWake, WakeRelaxation, wake_settings_from_rotor
from aeroelastic.aero.free_wake_coupling import CouplingSettings
from aeroelastic.errors import WakeCouplingError, WakeRelaxationError
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import solve

FIXED_POINT = coupling_module._iterate


def nested_iteration(inner_tolerance, inner_log):
    """A stage iteration (the signature of the coupling's ``_iterate``) that runs the fixed
    point on the coarse stage and the nested scheme on the fine one; ``inner_log`` collects
    (Anderson evaluations, converged) of each inner solve."""

    def iterate(problem, relaxation, state, settings, coupling, history, bar):
        if settings != relaxation.settings:  # the coarse stage only supplies the start
            return FIXED_POINT(problem, relaxation, state, settings, coupling, history, bar)
        inner_coupling = replace(coupling, method="anderson", circulation_tolerance=inner_tolerance)
        for _ in range(coupling.max_iterations):
            circulation = (
                *coupling_module._circulation(problem, state),
                state.unknowns[6],
                state.unknowns[4],
            )
            # the geometry step for the last inner solution's Γ; its inflow and controls changes
            # are the default's measures (the change not under-relaxed here)
            problem, state, trim_history, change, control_change = coupling_module._outer_step(
                problem,
                relaxation,
                state,
                circulation,
                settings,
                history,
                jacobian=problem.jacobian,
                relaxation=1.0,
                coarse_start=True,
                budget=1,
            )
            for key, value in (("residual", change), ("inflow_error", change), ("relaxation", 1)):
                history[key].append(value)
            outer_met = (
                history["wake_converged"][-1]
                and change < coupling.inflow_tolerance
                and control_change < coupling.controls_tolerance_deg
            )
            if outer_met:
                return True, problem, state, trim_history
            frozen = WakeRelaxation(settings, relaxation.n_blades, frozen=relaxation.wake)
            inner = {key: [] for key in coupling_module._HISTORY}
            converged, problem, state, trim_history = coupling_module._anderson(
                problem, frozen, state, settings, inner_coupling, inner, bar
            )
            inner_log.append((len(inner["residual"]), converged))
            # the next geometry step starts from this geometry with the strengths of this Γ
            relaxation.wake, relaxation.inflow = frozen.wake, frozen.inflow
        return False, problem, state, trim_history

    return iterate


def run(rotor, settings, mu, scheme, inner_tolerance):
    """(seconds, dataset, inner solves' (evaluations, converged)) of one trimmed solution."""
    inner_log = []
    coupling_module._iterate = (
        nested_iteration(inner_tolerance, inner_log) if scheme == "nested" else FIXED_POINT
    )
    try:
        start = time.perf_counter()
        ds = solve(rotor, FlightCondition(mu=mu), inflow=FreeWake(settings, CouplingSettings()))
        return time.perf_counter() - start, ds, inner_log
    finally:
        coupling_module._iterate = FIXED_POINT


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mus", type=float, nargs="+", default=[0.25, 0.3, 0.35, 0.4])
    parser.add_argument("--inner-tolerance", type=float, default=2e-3)
    options = parser.parse_args(argv)
    rotor = load_rotor("bo105")
    settings = wake_settings_from_rotor(rotor, progress=False)
    marched = [mu for mu in options.mus if 0 < mu < settings.marching_below_mu]
    if marched and settings.scheme == "auto":
        parser.error(f"--mus {marched}: the wake is marched below {settings.marching_below_mu:g}")
    for mu in options.mus:
        results = {}
        for scheme in ("default", "nested"):
            try:
                seconds, ds, inner = run(rotor, settings, mu, scheme, options.inner_tolerance)
            except (WakeCouplingError, WakeRelaxationError) as exc:  # reported, not a crash
                print(f"mu = {mu:g} {scheme:>7}: {type(exc).__name__}: {exc}", flush=True)
                continue
            fine = ds.coupling_wake_dpsi_deg.values == settings.dpsi_deg
            results[scheme] = ds
            stalled = sum(not ok for _, ok in inner)
            solves = (
                f"inner Anderson evaluations {[n for n, _ in inner]}, {stalled} not converged"
                if scheme == "nested"
                else ""
            )
            print(
                f"mu = {mu:g} {scheme:>7}: {seconds:6.1f} s, fine stage {int(fine.sum())} outer "
                f"iterations, {int(ds.coupling_wake_iterations.values[fine].sum())} PIPC "
                f"iterations; {solves}",
                flush=True,
            )
        if len(results) == 2:
            a, b = results["default"], results["nested"]
            hub = np.max(np.abs(a.hub_vibration.values - b.hub_vibration.values))
            controls = np.max(np.abs(a.controls.values - b.controls.values))
            print(f"  answers {hub:.3f} points and {controls:.4f} deg apart", flush=True)


if __name__ == "__main__":
    main()
