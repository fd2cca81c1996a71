"""run_cases: order, local spawn pool, the dask Client interface, errors (a real cluster:
test_dask_cluster.py)."""

import math
import os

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
    """The part of dask.distributed.Client that run_cases uses: submit and gather."""

    def __init__(self):
        self.gathered = 0

    def submit(self, function, case):
        return ("future", function(case))

    def gather(self, futures):
        self.gathered += 1
        return [value for _, value in futures]


def test_a_client_with_gather_is_used_through_gather():
    client = _ClientLike()
    assert run_cases(math.factorial, [3, 4], executor=client) == [6, 24]
    assert client.gathered == 1


def test_a_failing_case_raises_and_bad_worker_count():
    with pytest.raises(ValueError, match="factorial"):
        run_cases(math.factorial, [2, -1], executor=SerialExecutor())
    with pytest.raises(ValueError, match="max_workers = 0"):
        local_pool(0)
