"""Running independent cases in parallel: a local process pool, or a dask.distributed Client.

One interface for everything that runs many independent solutions (transfer-matrix columns,
sweeps, convergence studies): :func:`run_cases` submits ``function(case)`` for each case to an
executor and returns the results in the order of the cases. An executor is anything with
``submit(function, case) -> future``: a :class:`concurrent.futures.Executor` (its futures have
``result()``), or a ``dask.distributed.Client`` (recognised by its ``gather`` method, which
collects its futures). dask is not a dependency: a Client is only ever received, never imported.

Local pools use the ``spawn`` start method: a forked child of a process that has initialised
Taichi is not safe, and spawned workers initialise Taichi lazily on their first kernel call.
``function`` and the cases must therefore be picklable (module-level functions, plain data).
A local worker watches its parent and exits when the parent is gone (killed by SIGKILL or
the out-of-memory killer, which leaves a pool no chance to shut down), so that no orphan goes
on computing and writing cases (:func:`_watch_parent`).
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from tqdm.auto import tqdm


def available_workers():
    """Worker processes a local pool uses by default: the CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # platforms without sched_getaffinity
        return os.cpu_count() or 1


def local_pool(max_workers=None):
    """A local process pool with the ``spawn`` start method.

    Parameters
    ----------
    max_workers : int, optional
        Worker processes; default :func:`available_workers`.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        Use it as a context manager so that its workers are shut down.
    """
    workers = available_workers() if max_workers is None else max_workers
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise ValueError(f"max_workers = {max_workers!r}: must be an integer >= 1")
    # Each worker's Taichi keeps a thread per core: sharing the cores out (one thread each
    # for two workers) made two concurrent free-wake solves 4-8 % faster but a 2-worker
    # optimal control 43 % slower (282 s against 197 s), whose single solves between the
    # transfer-matrix columns then ran on one thread.
    return ProcessPoolExecutor(
        workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_watch_parent,
        initargs=(os.getpid(),),
    )


#: Seconds between a worker's checks that its parent is alive.
PARENT_POLL_SECONDS = 0.5


def _watch_parent(parent_pid):
    """Worker initialiser: a daemon thread that ends the worker once its parent has died.

    A process whose parent dies is re-parented (to init or a subreaper), so its parent id
    changes; polling ``os.getppid`` needs no platform-specific call. ``os._exit`` skips the
    clean-up of a pool whose parent can no longer receive anything.
    """

    def watch():
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_SECONDS)
        os._exit(1)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


class SerialExecutor(Executor):
    """Runs each submitted call at once in the calling process (no pool, no pickling).

    For cases too cheap to be worth a process start-up, and for debugging.
    """

    def submit(self, fn, /, *args, **kwargs):
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # delivered by future.result(), as a pool would
            future.set_exception(exc)
        return future


def run_cases(function, cases, executor=None, max_workers=None, progress=None):
    """Evaluate ``function(case)`` for every case, in parallel, results in the order of cases.

    Parameters
    ----------
    function : callable
        A picklable (module-level) function of one case.
    cases : iterable
        Picklable cases.
    executor : Executor or dask.distributed.Client, optional
        Where to run. Default: a local spawn pool of ``min(max_workers, len(cases))`` workers
        created for this call and shut down after it; with one worker (or one case) the cases
        run in this process instead.
    max_workers : int, optional
        Workers of the default local pool (default :func:`available_workers`); ignored when an
        executor is given.
    progress : str, optional
        Label of a progress bar over the cases, advanced as each one finishes (default: none).

    Returns
    -------
    list
        ``[function(case) for case in cases]``. The first exception raised by a case propagates.
    """
    cases = list(cases)
    with tqdm(total=len(cases), desc=progress, disable=progress is None, leave=False) as bar:
        if executor is not None:
            return _run_on(executor, function, cases, bar)
        workers = min(available_workers() if max_workers is None else max_workers, len(cases))
        if workers <= 1:  # here, stopping at the first case that raises
            return [_advance(bar, function(case)) for case in cases]
        with local_pool(workers) as pool:
            return _run_on(pool, function, cases, bar)


def _advance(bar, result):
    bar.update()
    return result


def _run_on(executor, function, cases, bar):
    """Submit every case, then collect the results in order (dask Client or concurrent futures);
    ``bar`` advances as each case finishes (in any order)."""
    futures = []
    for case in cases:  # a SerialExecutor's future is done at submit: the bar moves case by case
        future = executor.submit(function, case)
        future.add_done_callback(lambda _: bar.update())  # dask calls it on its own thread
        futures.append(future)
    if hasattr(executor, "gather"):  # dask.distributed.Client
        return list(executor.gather(futures))
    return [future.result() for future in futures]
