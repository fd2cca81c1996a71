"""The one place where Taichi is initialised.

Taichi must be initialised once per process, before the first kernel call. Every module that
launches a kernel calls :func:`ensure_taichi` first; the call is cheap after the first time.
Worker processes initialise lazily on their first kernel call (use the ``spawn`` start method:
a forked child of an initialised Taichi process is not safe).
"""

import contextlib
import io
import os
import threading

from wake.errors import WakeInputError

_lock = threading.Lock()
_initialised = False


def ensure_taichi():
    """Initialise Taichi on the CPU in float64, once per process.

    Taichi runs its kernels on every core unless ``ROTORVIB_TAICHI_THREADS`` gives a number of
    threads (a positive integer; e.g. 1 for the benchmarks' one-core timings).

    Returns
    -------
    module
        The imported ``taichi`` module, ready for kernel launches.
    """
    global _initialised
    import taichi as ti

    if _initialised:
        return ti
    with _lock:
        if not _initialised:
            # ti.init prints "[Taichi] Starting on arch=x64" in every process (each pool worker
            # too): kept out of the user's terminal unless Taichi's log is asked for
            level = os.environ.get("ROTORVIB_TAICHI_LOG", "warn")
            quiet = level.lower() in ("warn", "error", "critical")
            threads = _thread_count(os.environ.get("ROTORVIB_TAICHI_THREADS"))
            with contextlib.redirect_stdout(io.StringIO()) if quiet else contextlib.nullcontext():
                ti.init(
                    arch=ti.cpu,
                    default_fp=ti.f64,
                    default_ip=ti.i32,
                    offline_cache=True,
                    # vectors stay LLVM vectors: the Biot–Savart kernels' eight lanes
                    real_matrix_scalarize=False,
                    # threads take tasks 32 at a time (not 512 or more): the kernels' few
                    # heavy tasks shared evenly
                    cpu_block_dim_adaptive=False,
                    log_level=level,
                    **({"cpu_max_num_threads": threads} if threads else {}),
                )
            _initialised = True
    return ti


def _thread_count(text):
    """``ROTORVIB_TAICHI_THREADS`` as a positive int, or None when unset or empty."""
    if not text:
        return None
    try:
        threads = int(text)
    except ValueError:
        threads = 0
    if threads < 1:
        raise WakeInputError(
            f"ROTORVIB_TAICHI_THREADS = {text!r}: expected a positive integer (threads)"
        )
    return threads
