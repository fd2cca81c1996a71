"""Session fixtures shared by the test packages.

``bo105``: the packaged rotor (frozen dataclasses: safe to share). ``quick_drees``: the quick
trimmed Drees baseline by advance ratio, for tests that inspect a baseline solution without
depending on its settings. ``trimmed_035``: the default-settings Drees trim at μ = 0.35 with its
problem and blade model (the paper's Appendix case). ``spawn_pool``: two spawn workers for the
tests that need cases run in other processes. ``quick_reproduce``: one
``rotorvib reproduce --quick --inflow drees`` run for the whole session, shared by the pytest-xdist
workers through a file lock (about 80 s; its tests and the notebooks' use it).

Session fixtures are computed once per worker process; the xdist groups of the end-to-end
modules (``reproduce``, ``free_wake``, ``studies``) keep the tests that share module state on
one worker, so that each is computed once per run under ``make test`` (``--dist loadgroup``).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from filelock import FileLock

from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.executor import local_pool
from aeroelastic.flight import FlightCondition
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import build_problem, solve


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
