"""Nested coupling against the default fixed point: how far the outer iteration is from its floor.

Usage: ``python benchmarks/nested_coupling.py [--mus 0.25 0.3 0.35 0.4] [--inner-tolerance
2e-3]``: the BO-105 trimmed with the free wake at the rotor file's resolution (5°, 4 turns,
the 10° stage first), in one process, by two schemes for the fine stage:

- ``default``: the fixed point of :mod:`aeroelastic.aero.free_wake_coupling` (one PIPC
  iteration per outer iteration, the inflow map under-relaxed);
- ``nested``: each outer iteration makes one PIPC iteration of the geometry, then solves Γ
  exactly for that geometry, frozen: Anderson mixing on the circulation residual with only the
  wake's strengths following Γ (the frozen-geometry solve of the control's transfer matrix),
  to ``--inner-tolerance``. Converged when that PIPC iteration met the wake's own tolerances
  and the frozen inflow map changed by less than ``inflow_tolerance`` since the last outer
  iteration.

With Γ exact for every geometry, ``nested`` needs only as many outer iterations as the
geometry does: its PIPC count is the floor of any coupled scheme that relaxes the geometry by
PIPC (Anderson mixing or Newton–Krylov on the coupled residual included: each of their
residual evaluations needs a geometry step too). The default's PIPC count against that floor
is what a better outer solver could still save; the inner solves' cost is what it costs here.
Printed per μ: time, outer iterations, PIPC iterations of the fine stage, Anderson evaluations
of the inner solves, and the differences of the two answers (4/rev hub loads in points of
% Fz0 / Mz0, controls in degrees). Below ``WakeSettings.marching_below_mu`` the wake is marched
in time and has no periodic geometry to freeze, so only hover and μ at or above it are
accepted.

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
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import solve

FIXED_POINT = coupling_module._iterate


def nested_iteration(inner_tolerance, counts):
    """A stage iteration (the signature of the coupling's ``_iterate``) that runs the fixed
    point on the coarse stage and the nested scheme on the fine one; ``counts`` collects the
    inner Anderson evaluations per outer iteration."""

    def iterate(problem, relaxation, state, settings, coupling, history, bar):
        if settings != relaxation.settings:  # the coarse stage only supplies the start
            return FIXED_POINT(problem, relaxation, state, settings, coupling, history, bar)
        inner_coupling = replace(coupling, method="anderson", circulation_tolerance=inner_tolerance)
        last_map = None
        for _ in range(coupling.max_iterations):
            circulation = (
                *coupling_module._circulation(problem, state),
                state.unknowns[6],
                state.unknowns[4],
            )
            problem, state, trim_history, _, _ = coupling_module._outer_step(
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
            frozen = WakeRelaxation(settings, relaxation.n_blades, frozen=relaxation.wake)
            inner = {key: [] for key in coupling_module._HISTORY}
            _, problem, state, trim_history = coupling_module._anderson(
                problem, frozen, state, settings, inner_coupling, inner, bar
            )
            counts.append(len(inner["residual"]))
            induced = frozen.inflow.per_thrust
            change = np.inf
            if last_map is not None:
                change = float(np.linalg.norm(induced - last_map) / np.linalg.norm(induced))
            last_map = induced
            relaxation.inflow = frozen.inflow
            for key, value in (("residual", change), ("inflow_error", change), ("relaxation", 1)):
                history[key].append(value)
            if history["wake_converged"][-1] and change < coupling.inflow_tolerance:
                return True, problem, state, trim_history
        return False, problem, state, trim_history

    return iterate


def run(rotor, settings, mu, scheme, inner_tolerance):
    """(seconds, dataset, inner evaluations per outer iteration) of one trimmed solution."""
    counts = []
    coupling_module._iterate = (
        nested_iteration(inner_tolerance, counts) if scheme == "nested" else FIXED_POINT
    )
    try:
        start = time.perf_counter()
        ds = solve(rotor, FlightCondition(mu=mu), inflow=FreeWake(settings, CouplingSettings()))
        return time.perf_counter() - start, ds, counts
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
            seconds, ds, counts = run(rotor, settings, mu, scheme, options.inner_tolerance)
            fine = ds.coupling_wake_dpsi_deg.values == settings.dpsi_deg
            results[scheme] = ds
            print(
                f"mu = {mu:g} {scheme:>7}: {seconds:6.1f} s, fine stage {int(fine.sum())} outer "
                f"iterations, {int(ds.coupling_wake_iterations.values[fine].sum())} PIPC "
                f"iterations; inner Anderson evaluations {counts or '-'}",
                flush=True,
            )
        a, b = results["default"], results["nested"]
        hub = np.max(np.abs(a.hub_vibration.values - b.hub_vibration.values))
        controls = np.max(np.abs(a.controls.values - b.controls.values))
        print(f"  answers {hub:.3f} points and {controls:.4f} deg apart", flush=True)


if __name__ == "__main__":
    main()
