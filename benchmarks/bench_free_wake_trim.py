"""Time of a trimmed free-wake solution of the BO-105, split wake / response / trim, by method.

Usage: ``python benchmarks/bench_free_wake_trim.py [--mu 0.3] [--methods anderson,fixed-point]
[--schemes default,previous] [--repeat 1] [--numpy] [--dpsi 10]``: each coupling method
(:attr:`CouplingSettings.method`) and scheme (``default``: the default settings, since issue
11 the inexact inner solves; ``previous``: with :data:`PREVIOUS_SCHEME`, every wake relaxed to
its tolerances) in the same process, one after the other (``--repeat`` rounds, alternately),
with the differences of their answers from the first run's (4/rev hub loads in points of
% Fz0 / Mz0, controls in degrees) and the time ratios, which survive a shared machine's load.

Target (issue 5): ≤ 60 s on the 2-core machine at the paper's resolution (the rotor file's
[wake]: Δψ = 5°, 4 free turns). The split: wake relaxation (measured by the outer iteration),
periodic-response solves (temporal FE Newton, counted by wrapping ``solve_periodic``) and the
rest of the re-trims (trim Newton, loads, inflow). The same solution with the NumPy
Biot–Savart backend would take many minutes, so the NumPy figure is the time per iteration of
two relaxation iterations of a linear Γ(r) on each of the run's two lattices (the 10° start of
the grid sequencing and the 5° wake) with both backends, scaled by the number of relaxation
iterations the coupled run made on that lattice.
"""

import argparse
import time
from dataclasses import replace

import numpy as np

import aeroelastic.trim.coupled as coupled_trim
from aeroelastic.aero.free_wake import FreeWake, wake_settings_from_rotor
from aeroelastic.aero.free_wake_coupling import PREVIOUS_SCHEME, CouplingSettings
from aeroelastic.errors import WakeCouplingError, WakeRelaxationError
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import solve

RESPONSE = [0.0]


def _timed_response(function):
    def wrapped(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            RESPONSE[0] += time.perf_counter() - start

    return wrapped


def _one_relaxation_per_iteration(settings, ds):
    """Seconds per relaxation iteration (cold start, two iterations) with both backends."""
    import xarray as xr

    from wake.errors import WakeConvergenceError
    from wake.solve import solve_wake

    gamma = xr.DataArray(
        np.outer(np.ones(ds.sizes["wake_psi"]), np.linspace(0.01, 0.03, 12)),
        dims=("psi", "r"),
        coords={"psi": ds.wake_psi.values, "r": np.linspace(0.25, 0.95, 12)},
    )
    args = dict(
        n_blades=4,
        mu=ds.attrs["wake_mu"],
        alpha_disk=ds.attrs["wake_alpha_disk_rad"],
        ct=ds.attrs["wake_ct"],
        momentum_inflow=ds.attrs["wake_momentum_inflow"],
        gamma_bound=gamma,
    )
    out = {}
    for backend in ("taichi", "numpy"):
        fixed = replace(settings, backend=backend, max_iterations=2, progress=False)
        start = time.perf_counter()
        try:
            solve_wake(fixed, **args)
        except WakeConvergenceError:  # two iterations do not converge: only the time counts
            pass
        out[backend] = (time.perf_counter() - start) / 2
    return out


SCHEMES = {"default": {}, "previous": PREVIOUS_SCHEME}


def timed_solution(rotor, mu, settings, coupling):
    """(seconds, response seconds, dataset) of one trimmed free-wake solution."""
    RESPONSE[0] = 0.0
    start = time.perf_counter()
    model = FreeWake(settings, coupling)
    ds = solve(rotor, FlightCondition(mu=mu), inflow=model)
    return time.perf_counter() - start, RESPONSE[0], ds


def report(method, total, response, ds, settings):
    wake = float(ds.coupling_wake_seconds.sum())
    trim = float(ds.coupling_trim_seconds.sum()) + ds.attrs["coupling_start_seconds"]
    n_outer = ds.sizes["coupling_iteration"]
    n_wake = int(ds.coupling_wake_iterations.sum())
    dpsi, iterations = ds.coupling_wake_dpsi_deg.values, ds.coupling_wake_iterations.values
    stages = ", ".join(
        f"{int((dpsi == d).sum())} at {d:g} deg with {int(iterations[dpsi == d].sum())}"
        for d in np.unique(dpsi)[::-1]
    )
    print(
        f"{method}: BO-105 mu = {ds.attrs['mu']:g}, free wake dpsi = {settings.dpsi_deg:g} deg, "
        f"{settings.n_free_turns} free turns: {n_outer} outer iterations ({stages}), "
        f"{n_wake} wake relaxation iterations"
    )
    print(f"  total            {total:6.1f} s")
    print(f"  wake relaxation  {wake:6.1f} s")
    print(f"  periodic response{response:6.1f} s")
    print(f"  trim (rest)      {trim - response:6.1f} s")
    print(f"  residual         {np.round(ds.coupling_residual.values, 4)}")
    print(f"  4/rev hub loads  {np.round(ds.hub_vibration.values, 3)} % (Fx..Mz)")
    print(f"  controls         {np.round(ds.controls.values, 4)} deg")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mu", type=float, default=0.3)
    parser.add_argument("--methods", default="anderson,fixed-point")
    parser.add_argument("--schemes", default="default", help="of default, previous")
    parser.add_argument("--repeat", type=int, default=1, help="rounds of all runs")
    parser.add_argument("--numpy", action="store_true", help="also time the NumPy backend")
    parser.add_argument("--dpsi", type=float, help="wake step, deg (default: the rotor file's)")
    args = parser.parse_args()
    runs = {}  # an unknown method or scheme fails before any solve
    for method in args.methods.split(","):
        for scheme in args.schemes.split(","):
            if scheme not in SCHEMES:
                parser.error(f"--schemes: {scheme!r} is not one of {sorted(SCHEMES)}")
            runs[f"{method}/{scheme}"] = CouplingSettings(method=method, **SCHEMES[scheme])
    coupled_trim.solve_periodic = _timed_response(coupled_trim.solve_periodic)
    rotor = load_rotor("bo105")
    resolution = {} if args.dpsi is None else {"dpsi_deg": args.dpsi}
    settings = wake_settings_from_rotor(rotor, progress=False, **resolution)
    times, solutions = {label: [] for label in runs}, {}
    for _ in range(max(args.repeat, 1)):
        for label, coupling in runs.items():
            try:
                total, response, ds = timed_solution(rotor, args.mu, settings, coupling)
            except (WakeCouplingError, WakeRelaxationError) as exc:  # reported, not a crash
                print(f"{label}: {type(exc).__name__}: {exc}")  # iterations, last residuals
                times[label].append(np.nan)  # keeps the rounds aligned for the ratios
                continue
            times[label].append(total)
            solutions[label] = ds
            report(label, total, response, ds, settings)
    if not solutions:
        return
    first = next(iter(solutions))
    ds0 = solutions[first]
    for label in list(solutions)[1:]:
        ds = solutions[label]
        hub = np.max(np.abs(ds.hub_vibration.values - ds0.hub_vibration.values))
        controls = np.max(np.abs(ds.controls.values - ds0.controls.values))
        ratios = [t / t0 for t, t0 in zip(times[label], times[first], strict=True)]
        print(
            f"{label} against {first}: time x{np.nanmedian(ratios):.2f} (rounds: "
            f"{', '.join(f'{r:.2f}' for r in ratios)}); 4/rev hub loads differ by {hub:.3f} "
            f"points at most, controls by {controls:.4f} deg"
        )
    if args.numpy:
        numpy_scaling(settings, ds0, float(ds0.coupling_wake_seconds.sum()))


def numpy_scaling(settings, ds, wake):
    """The NumPy backend's time for the run's relaxation iterations, scaled."""
    scaled = {"taichi": 0.0, "numpy": 0.0}
    for dpsi in np.unique(ds.coupling_wake_dpsi_deg.values):
        stage = ds.coupling_wake_dpsi_deg.values == dpsi
        count = int(ds.coupling_wake_iterations.values[stage].sum())
        per = _one_relaxation_per_iteration(replace(settings, dpsi_deg=float(dpsi)), ds)
        print(
            f"  dpsi = {dpsi:g} deg: {count} relaxation iterations; one takes taichi "
            f"{per['taichi']:.2f} s, numpy {per['numpy']:.2f} s "
            f"({per['numpy'] / per['taichi']:.0f}x)"
        )
        for backend in scaled:
            scaled[backend] += count * per[backend]
    print(
        f"  the run's relaxations scaled: taichi {scaled['taichi']:.0f} s (measured {wake:.0f} s "
        f"with warm starts), numpy {scaled['numpy']:.0f} s"
    )


if __name__ == "__main__":
    main()
