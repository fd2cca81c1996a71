"""Time of a trimmed Drees-inflow solution of the BO-105 at μ = 0.35, split by stage.

Target (issue 4): ≤ 5 s on the 2-core machine. The split attributes the wall time of the trim
to the periodic-response solves (temporal FE Newton), the load evaluation (force summation,
hub transform) and the rest (trim Newton, inflow, set-up), measured in one run with counters
wrapped around the stage functions.
"""

import time
from contextlib import contextmanager

import numpy as np

import aeroelastic.trim.coupled as coupled_trim
from aeroelastic.flight import FlightCondition
from aeroelastic.results.solution import solution_dataset
from aeroelastic.trim.solve import build_problem

TIMES = {"response": 0.0, "loads": 0.0}


@contextmanager
def timed(stage):
    start = time.perf_counter()
    yield
    TIMES[stage] += time.perf_counter() - start


def _wrap(stage, function):
    def wrapped(*args, **kwargs):
        with timed(stage):
            return function(*args, **kwargs)

    return wrapped


def main():
    coupled_trim.solve_periodic = _wrap("response", coupled_trim.solve_periodic)
    coupled_trim.span_integral = _wrap("loads", coupled_trim.span_integral)
    start = time.perf_counter()
    flight = FlightCondition(mu=0.35)
    problem, blade, settings = build_problem("bo105", flight)
    setup = time.perf_counter() - start
    blade.distributed_loads = _wrap("loads", blade.distributed_loads)
    solution = problem.inflow.converge(problem)
    ds = solution_dataset(blade, flight, problem.inflow.name, settings, solution)
    total = time.perf_counter() - start
    trim = total - setup - TIMES["response"] - TIMES["loads"]
    print(f"trimmed BO-105, mu = 0.35, Drees inflow: {total:.2f} s total (target 5 s)")
    print(f"  set-up (FE, modes)     {setup:6.3f} s")
    print(
        f"  periodic response      {TIMES['response']:6.3f} s in {problem.response_solves} solves"
    )
    print(f"  loads (summation)      {TIMES['loads']:6.3f} s")
    print(f"  trim Newton and rest   {trim:6.3f} s, {len(solution.trim_history) - 1} iterations")
    print("  controls (deg):", np.round(ds.controls.values, 3))
    print("  4/rev hub vibration (%):", np.round(ds.hub_vibration.values, 3))


if __name__ == "__main__":
    main()
