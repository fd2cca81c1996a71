"""run_cases: order, local spawn pool, the dask Client interface, errors (a real cluster:
test_dask_cluster.py)."""

import math
import os
from concurrent.futures import Future

import pytest

from aeroelastic.executor import SerialExecutor, local_pool, run_cases


def _pid_and_square(x):
    return os.getpid(), x * x


def test_serial_and_default_run_in_order():
    cases = list(range(7))
    assert run_cases(math.factorial, cases, executor=SerialExecutor()) == [
        math.factorial(c) for c in cases
    ]
    assert run_cases(math.factorial, cases, max_workers=1) == [math.factorial(c) for c in cases]


def test_local_spawn_pool_runs_in_other_processes_in_order():
    with local_pool(2) as pool:
        results = run_cases(_pid_and_square, range(6), executor=pool)
    assert [r[1] for r in results] == [x * x for x in range(6)]
    assert os.getpid() not in {r[0] for r in results}
    assert pool._mp_context.get_start_method() == "spawn"  # fork is unsafe after Taichi starts


class _ClientLike:
    """The part of dask.distributed.Client that run_cases uses: submit, its futures'
    add_done_callback, and gather."""

    def __init__(self):
        self.gathered = 0

    def submit(self, function, case):
        future = Future()
        future.set_result(function(case))
        return future

    def gather(self, futures):
        self.gathered += 1
        return [future.result() for future in futures]


def test_a_client_with_gather_is_used_through_gather():
    client = _ClientLike()
    assert run_cases(math.factorial, [3, 4], executor=client) == [6, 24]
    assert client.gathered == 1


def test_a_failing_case_raises_and_bad_worker_count():
    with pytest.raises(ValueError, match="factorial"):
        run_cases(math.factorial, [2, -1], executor=SerialExecutor())
    with pytest.raises(ValueError, match="max_workers = 0"):
        local_pool(0)


_BARS = []


class _RecordingBar:
    """Stands in for tqdm: records its label, whether it is shown and each update."""

    def __init__(self, total, desc, disable, leave):
        self.total, self.desc, self.disable, self.n = total, desc, disable, 0
        _BARS.append(self)

    def update(self, n=1):
        self.n += n

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


@pytest.mark.parametrize("executor", [None, "serial", "pool", "client"])
def test_progress_bar_counts_every_finished_case(executor, monkeypatch):
    monkeypatch.setattr("aeroelastic.executor.tqdm", _RecordingBar)
    _BARS.clear()
    chosen = {"serial": SerialExecutor(), "client": _ClientLike(), "pool": local_pool(2)}
    run_cases(math.factorial, range(5), chosen.get(executor), 1, progress="cases")
    if executor == "pool":
        chosen["pool"].shutdown()  # its callbacks have run: result() returned after them
    (bar,) = _BARS
    assert (bar.desc, bar.disable, bar.total, bar.n) == ("cases", False, 5, 5)
    run_cases(math.factorial, range(2), SerialExecutor())  # no label: a disabled bar
    assert _BARS[-1].disable
