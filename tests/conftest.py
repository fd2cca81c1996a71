"""Session fixtures shared by the test packages.

``bo105``: the packaged rotor (frozen dataclasses: safe to share). ``quick_drees``: the quick
trimmed Drees baseline by advance ratio, for tests that inspect a baseline solution without
depending on its settings. ``trimmed_035``: the default-settings Drees trim at μ = 0.35 with its
problem and blade model (the paper's Appendix case). ``spawn_pool``: two spawn workers for the
tests that need cases run in other processes. ``quick_reproduce``: one
``rotorvib reproduce --quick --inflow drees`` run for the whole session, shared by the pytest-xdist
workers through a file lock (about 50 s; its tests and the notebooks' use it).

Session and module fixtures are computed once per pytest-xdist worker process (only
``quick_reproduce`` is shared across them). Under ``make test`` (``--dist loadgroup``) the
tests that share expensive module state carry one ``xdist_group`` so that one worker computes
it once: ``reproduce`` (the quick run's tests and the notebooks), ``free_wake``, ``studies``,
``control_optimize`` and ``dask``. The scheduler hands out the largest groups first.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

# One BLAS thread per process, set before NumPy loads (here, in the pytest-xdist workers, and
# inherited by every process the tests start: spawn pools, rotorvib, notebook kernels, dask
# workers). The suite keeps three to six processes busy on two cores, and an OpenBLAS thread
# spins while it waits for a core that another process needs: with the default (a thread per
# core) the suite used a third more CPU time (user 334 s against 254 s) and ran 179 s instead
# of 137 s. Its matrices are small (tens to a few hundred rows). Set a variable to override.
for _variable in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import pytest  # noqa: E402
from filelock import FileLock  # noqa: E402

from aeroelastic.app.studies.cases import QUICK_SETTINGS  # noqa: E402
from aeroelastic.executor import local_pool  # noqa: E402
from aeroelastic.flight import FlightCondition  # noqa: E402
from aeroelastic.structure.rotor import load_rotor  # noqa: E402
from aeroelastic.trim.solve import build_problem, solve  # noqa: E402


@pytest.fixture(scope="session")
def bo105():
    """The packaged BO-105 rotor, ``load_rotor("bo105")``."""
    return load_rotor("bo105")


@pytest.fixture(scope="session")
def quick_drees(bo105):
    """``quick_drees(mu)``: the BO-105 baseline trimmed with Drees inflow at the studies' quick
    settings (``QUICK_SETTINGS``), solved once per advance ratio; each call returns a deep copy,
    so a test may change its dataset."""
    solutions = {}

    def solution(mu):
        if mu not in solutions:
            solutions[mu] = solve(bo105, FlightCondition(mu=mu), "drees", settings=QUICK_SETTINGS)
        return solutions[mu].copy(deep=True)

    return solution


@pytest.fixture(scope="session")
def trimmed_035(bo105):
    """The baseline Drees-inflow trim at μ = 0.35 (default settings): (problem, blade, state,
    residual history) of ``build_problem(...)`` and its ``solve()``."""
    problem, blade, _ = build_problem(bo105, FlightCondition(mu=0.35))
    state, history = problem.solve()
    return problem, blade, state, history


@pytest.fixture(scope="session")
def spawn_pool():
    """Two local spawn workers (``local_pool(2)``) for the tests that run cases in other
    processes without testing the pool itself: one start-up per test process, not one per
    module or test. A test that breaks its pool (or checks its shutdown) makes its own."""
    with local_pool(2) as pool:
        yield pool


def _reproduce_quick(out):
    """``rotorvib reproduce --quick --inflow drees --out out`` in a separate process."""
    exe = shutil.which("rotorvib", path=str(Path(sys.executable).parent))
    command = [exe] if exe else [sys.executable, "-m", "aeroelastic.app.cli"]
    args = ["reproduce", "--quick", "--inflow", "drees", "--out", str(out)]
    return subprocess.run([*command, *args], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="session")
def quick_reproduce(tmp_path_factory, worker_id):
    """One ``rotorvib reproduce --quick --inflow drees`` run: (output directory, completed
    process). Treat the directory as read-only (copy it to change it).

    Under pytest-xdist the first worker to ask runs it, holding a file lock in the directory
    shared by the session's workers, and leaves the output directory and the process's exit
    status and output there; the others wait for the lock and read them (the pattern of the
    pytest-xdist documentation, "Making session-scoped fixtures execute only once").
    """
    if worker_id == "master":  # not distributed: the fixture's own caching suffices
        out = tmp_path_factory.mktemp("reproduce")
        return out, _reproduce_quick(out)
    shared = tmp_path_factory.getbasetemp().parent
    out, record = shared / "reproduce_quick", shared / "reproduce_quick.json"
    with FileLock(str(record) + ".lock"):
        if record.is_file():
            result = subprocess.CompletedProcess(**json.loads(record.read_text()))
        else:
            result = _reproduce_quick(out)
            fields = ("args", "returncode", "stdout", "stderr")
            record.write_text(json.dumps({f: getattr(result, f) for f in fields}))
    return out, result
