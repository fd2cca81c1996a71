"""The coupled free-wake trim with a physical tip-vortex core (issue 11, item 1).

Not a benchmark (``run_all.py`` runs ``bench_*.py`` only) and not a test: the measurement
behind ``WakeSettings.station_core_radius``. The BO-105 rotor with its ``[wake]`` table's
``dpsi_deg`` replaced and the given ``key=value`` settings added, solved by
``aeroelastic.solve(..., "free-wake")`` at each μ: outer iterations, wake iterations (relaxation
iterations or march revolutions), time, the N_b/rev hub loads (% of F_z⁰ / M_z⁰). A point that
does not converge is printed with its error.

    PYTHONPATH=. python benchmarks/physical_core.py --dpsi 10 \\
        core_radius0=0.008 station_core_radius=0.04 --mus 0.15 0.3
"""

import argparse
import time
import tomllib

import numpy as np

import aeroelastic
from aeroelastic.errors import ConvergenceError
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.rotor import load_rotor
from wake.errors import WakeConvergenceError


def wake_variant(dpsi, settings):
    """The BO-105 rotor with its ``[wake]`` Δψ and ``settings`` (TOML values as strings, by
    key) replaced; a malformed value fails here, naming its line."""
    values = tomllib.loads("".join(f"{key} = {value}\n" for key, value in settings.items()))
    return load_rotor("bo105").with_changes(wake={"dpsi_deg": dpsi, **values})


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dpsi", type=float, default=10.0, help="wake step, deg (default 10)")
    parser.add_argument("--mus", type=float, nargs="+", default=[0.15, 0.3])
    parser.add_argument("settings", nargs="*", help="[wake] key=value (TOML values)")
    args = parser.parse_args()
    settings = dict(item.split("=", 1) for item in args.settings)
    rotor = wake_variant(args.dpsi, settings)
    for mu in args.mus:
        start = time.perf_counter()
        try:
            ds = aeroelastic.solve(rotor, FlightCondition(mu=mu), "free-wake")
        except (WakeConvergenceError, ConvergenceError) as error:
            print(f"mu {mu}: no solution after {time.perf_counter() - start:.0f} s: {error}")
            continue
        wake_iterations = np.asarray(ds.coupling_wake_iterations)
        loads = ds.hub_vibration.to_series().round(2).to_dict()
        print(
            f"mu {mu}: {wake_iterations.size} outer iterations, "
            f"{int(wake_iterations.sum())} wake iterations, "
            f"{time.perf_counter() - start:.0f} s\n  N_b/rev hub loads [%] {loads}",
            flush=True,
        )


if __name__ == "__main__":
    main()
