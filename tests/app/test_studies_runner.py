"""The study runner: cases keyed by their inputs, written as they finish, resumed on restart.

Checks: an interrupted study recomputes no finished case (call log, file inode and mtime); a
changed input is recomputed instead of served from the old file; a file whose stored key does
not match is not served; keys are stable across processes and change with every input; the
parallel path (2 spawn workers) gives the serial results.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.app.studies.runner import Case, canonical, case_path, run_study
from aeroelastic.executor import SerialExecutor, local_pool
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.trim.solve import solve

SERIAL = SerialExecutor()


def logged_square(x, log, fail_flag):
    """Case function of the tests: appends x to a log file, raises while ``fail_flag`` exists
    and names x, and returns x² as a dataset (cheap, and its calls can be counted across
    processes)."""
    with open(log, "a") as f:
        f.write(f"{x}\n")
    if os.path.exists(fail_flag) and open(fail_flag).read() == str(x):
        raise RuntimeError(f"case {x} interrupted")
    return xr.Dataset({"y": ((), float(x) ** 2, {"units": "1", "long_name": "x squared"})})


def solve_in_worker(**kwargs):
    """``solve`` that records the process that ran it (to see the pool at work)."""
    ds = solve(**kwargs)
    ds.attrs["pid"] = os.getpid()
    return ds


def _cases(xs, log, flag):
    return [
        Case(f"x{x}", logged_square, {"x": x, "log": str(log), "fail_flag": str(flag)}) for x in xs
    ]


def _calls(log):
    return [int(line) for line in log.read_text().split()] if log.exists() else []


def test_interrupted_study_resumes_without_recomputing_finished_cases(tmp_path):
    log, flag, results = tmp_path / "calls.log", tmp_path / "fail", tmp_path / "results"
    cases = _cases([1, 2, 3, 4, 5], log, flag)
    flag.write_text("3")  # the study is interrupted by case 3
    with pytest.raises(RuntimeError, match="case 3 interrupted"):
        run_study("squares", cases, results, max_workers=1)
    finished = {
        p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (results / "squares").glob("*.nc")
    }
    # serial order: 1 and 2 finished and were written before the interruption, 4 and 5 not run
    assert sorted(finished) == sorted(case_path(results, "squares", c).name for c in cases[:2])
    assert _calls(log) == [1, 2, 3]

    flag.unlink()
    out = run_study("squares", cases, results, max_workers=1)
    assert _calls(log) == [1, 2, 3, 3, 4, 5]  # only the unfinished cases ran again
    for name, stamp in finished.items():  # and the finished files were not rewritten
        p = results / "squares" / name
        assert (p.stat().st_ino, p.stat().st_mtime_ns) == stamp
    assert [float(ds.y) for ds in out] == [1.0, 4.0, 9.0, 16.0, 25.0]

    again = run_study("squares", cases, results, max_workers=1)  # everything is loaded
    assert _calls(log) == [1, 2, 3, 3, 4, 5]
    assert all(a.identical(b) for a, b in zip(out, again, strict=True))


def test_parallel_interruption_keeps_the_cases_other_workers_finished(tmp_path):
    log, flag, results = tmp_path / "calls.log", tmp_path / "fail", tmp_path / "results"
    cases = _cases([1, 2, 3, 4], log, flag)
    flag.write_text("2")
    with local_pool(2) as pool, pytest.raises(RuntimeError, match="case 2 interrupted"):
        run_study("squares", cases, results, executor=pool)
    # each worker writes its case when it finishes, so everything but case 2 is on disk
    assert len(list((results / "squares").glob("*.nc"))) == 3
    flag.unlink()
    run_study("squares", cases, results, executor=SERIAL)
    assert sorted(_calls(log)) == [1, 2, 2, 3, 4]


def test_changed_input_is_recomputed_not_served_stale(tmp_path):
    log, flag, results = tmp_path / "calls.log", tmp_path / "fail", tmp_path / "results"
    (first,) = run_study("squares", _cases([3], log, flag), results)
    changed = [Case("x3", logged_square, {"x": 4, "log": str(log), "fail_flag": str(flag)})]
    (second,) = run_study("squares", changed, results)  # same name, new input
    assert _calls(log) == [3, 4]
    assert (float(first.y), float(second.y)) == (9.0, 16.0)
    (again,) = run_study("squares", _cases([3], log, flag), results)  # the old input: its file
    assert _calls(log) == [3, 4] and float(again.y) == 9.0

    # a file at a case's path that holds another case's result (wrong stored key) is not served
    target = case_path(results, "squares", _cases([5], log, flag)[0])
    target.write_bytes(case_path(results, "squares", changed[0]).read_bytes())
    (fifth,) = run_study("squares", _cases([5], log, flag), results)
    assert _calls(log) == [3, 4, 5] and float(fifth.y) == 25.0


def test_case_keys_are_stable_across_processes_and_change_with_every_input(bo105):
    rotor = bo105
    schedule = StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.184, 44.4)}})
    base = {
        "rotor": rotor,
        "flight": FlightCondition(0.3),
        "inflow": "drees",
        "settings": QUICK_SETTINGS,
        "stiffness": schedule,
    }
    key = Case("c", solve, base).key
    code = (
        "from aeroelastic.structure.devices import StiffnessSchedule;"
        "from aeroelastic.structure.rotor import load_rotor;"
        "from aeroelastic.app.studies.cases import QUICK_SETTINGS;"
        "from aeroelastic.app.studies.runner import Case;"
        "from aeroelastic.flight import FlightCondition;"
        "from aeroelastic.trim.solve import solve;"
        "s = StiffnessSchedule.from_amplitude_phase({'flap': {2: (0.184, 44.4)}});"
        "print(Case('c', solve, {'rotor': load_rotor('bo105'), 'flight': FlightCondition(0.3),"
        " 'inflow': 'drees', 'settings': QUICK_SETTINGS, 'stiffness': s}).key)"
    )
    other = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONHASHSEED": "12345"},
    )
    assert other.stdout.strip() == key  # independent of the process (and of hash seeds)
    variants = [
        {"rotor": rotor.scaled_flexure(flap=1.25)},
        {"rotor": rotor.scaled_devices(torsion=2.0)},
        {"flight": FlightCondition(0.3 + 1e-12)},
        {"flight": FlightCondition(0.3, weight_lb=5000.0)},
        {"inflow": "uniform"},
        {"settings": SolverSettings(time_elements=6, time_order=5)},
        {"stiffness": StiffnessSchedule.from_amplitude_phase({"flap": {2: (0.184, 44.5)}})},
        {"stiffness": None},
    ]
    keys = {Case("c", solve, {**base, **change}).key for change in variants}
    assert key not in keys and len(keys) == len(variants)
    assert Case("other-name", solve, base).key == key  # the name labels, the inputs key


def test_case_keys_change_with_the_model_version(monkeypatch):
    # A default that moves results raises the version (aeroelastic/version.py): a resumed
    # study must then recompute its cases, not load those of the model before.
    case = Case("c", logged_square, {"x": 2.0})
    key = case.key
    monkeypatch.setattr("aeroelastic.app.studies.runner.__version__", "0.1.0-other")
    assert case.key != key


def test_bad_cases_are_refused():
    with pytest.raises(ValueError, match="case name = 'a/b'"):
        Case("a/b", solve, {})
    with pytest.raises(TypeError, match="cannot key a case input of type object"):
        _ = Case("a", solve, {"x": object()}).key
    with pytest.raises(ValueError, match="case names must be distinct"):
        run_study("s", [Case("a", logged_square, {}), Case("a", logged_square, {})])
    assert canonical(np.float64(0.1)) == 0.1 and canonical((1, np.arange(2))) == [1, [0, 1]]


def test_parallel_solves_in_two_spawn_workers_equal_serial(tmp_path, bo105, spawn_pool):
    rotor = bo105
    cases = [
        Case(
            f"mu{mu}",
            solve_in_worker,
            {
                "rotor": rotor,
                "flight": FlightCondition(mu),
                "inflow": "drees",
                "settings": QUICK_SETTINGS,
            },
        )
        for mu in (0.3, 0.35)
    ]
    parallel = run_study("solves", cases, tmp_path, executor=spawn_pool)
    serial = run_study("solves", cases, None, executor=SERIAL)
    # run in the pool's processes (which worker takes which case is the pool's choice: one
    # worker may take both if the other starts late, so only "not here" is asserted)
    assert all(ds.attrs["pid"] != os.getpid() for ds in parallel)
    assert len(list((tmp_path / "solves").glob("*.nc"))) == 2
    for p, s in zip(parallel, serial, strict=True):
        # the same arithmetic in another process: equal up to round-off of the netCDF trip (none)
        np.testing.assert_allclose(p.hub_vibration, s.hub_vibration, rtol=1e-12)
        np.testing.assert_allclose(p.controls, s.controls, rtol=1e-12)
