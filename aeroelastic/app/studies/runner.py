"""Resumable, parallel execution of a study's independent cases.

A study is a list of :class:`Case` objects: a module-level function and its keyword arguments.
Each case is keyed by a hash of everything that determines its result (the function's qualified
name, its arguments in a canonical JSON form, and the package version), so that

- a finished case is written to ``results_dir/<study>/<name>-<key>.nc`` as soon as it completes
  (atomically, by the worker that computed it), and a restarted study loads it instead of
  recomputing it;
- a case whose inputs changed has a new key, hence a new file: a stale file is never served;
- a case file also stores a checksum of its values (:func:`content_checksum`): a file that
  cannot be read, holds another key, or whose values no longer match their checksum (flipped
  bytes, an edited value) is logged with its path and computed again, so a damaged cache
  heals instead of failing its study on every rerun.

The cases run through :func:`aeroelastic.executor.run_cases` (a local spawn process pool by
default, or a ``dask.distributed.Client``). With a results directory the workers must see it
(a shared file system on a cluster). A case function that has parallel work of its own (the
T-matrix columns of an optimisation) declares ``takes_executor``: when a study has a single
case left to compute, it runs in this process and its inner work gets the study's executor;
when several cases run in parallel, each runs its inner work serially (no nested pools).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
from collections.abc import Callable
from pathlib import Path

import numpy as np

from aeroelastic.executor import SerialExecutor, run_cases
from aeroelastic.results.netcdf_io import read_dataset, write_dataset
from aeroelastic.version import __version__

log = logging.getLogger(__name__)

#: Characters allowed in a case name (it becomes part of a file name).
_NAME_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.+-=")


def canonical(value):
    """A JSON-serialisable form of ``value`` that is equal for equal inputs, in any process.

    Handles None, bool, int, float (exact repr), str, NumPy scalars and arrays, dicts (keys as
    strings), lists and tuples, objects with ``to_dict()``
    (a :class:`~aeroelastic.structure.rotor.Rotor`),
    dataclasses (by field) and functions (by module and qualified name).

    Raises
    ------
    TypeError
        For any other type, rather than falling back on a ``repr`` that may not be stable.
    """
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if hasattr(value, "to_dict"):
        return {"__type__": type(value).__qualname__, **canonical(value.to_dict())}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"__type__": type(value).__qualname__, **fields}
    if callable(value) and hasattr(value, "__qualname__"):
        return f"{value.__module__}.{value.__qualname__}"
    raise TypeError(f"cannot key a case input of type {type(value).__name__}: {value!r}")


@dataclasses.dataclass(frozen=True)
class Case:
    """One independent computation of a study.

    Attributes
    ----------
    name : str
        Label of the case along the study's dimension; part of its file name (letters, digits
        and ``_.+-=`` only).
    function : callable
        A module-level function (picklable by reference for the worker processes) returning an
        :class:`xarray.Dataset`.
    kwargs : dict
        Its keyword arguments (picklable, and accepted by :func:`canonical`).
    takes_executor : bool
        ``function`` also takes ``executor=`` for parallel work of its own (not part of the key:
        where a case runs does not change its result).
    """

    name: str
    function: Callable
    kwargs: dict
    takes_executor: bool = False

    def __post_init__(self):
        if not self.name or not set(self.name) <= _NAME_CHARS:
            raise ValueError(
                f"case name = {self.name!r}: must be non-empty, of letters, digits and '_.+-='"
            )

    @property
    def key(self):
        """Stable 16-hex-digit hash of the function, its arguments and the package version."""
        blob = json.dumps(
            {
                "function": canonical(self.function),
                "kwargs": canonical(self.kwargs),
                "version": __version__,
            },
            sort_keys=True,
        )
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


@dataclasses.dataclass(frozen=True)
class _Task:
    """What a worker needs to compute one case and store it (picklable).

    ``inner_executor`` is handed to a case that ``takes_executor``.
    """

    case: Case
    path: Path | None
    inner_executor: object = None


def _compute_and_store(task):
    """Worker side: compute a case and stamp it with its key; write it atomically if it has a
    path (then return None: the caller reads the file, nothing large travels back)."""
    case = task.case
    extra = {"executor": task.inner_executor} if case.takes_executor else {}
    ds = case.function(**case.kwargs, **extra)
    ds.attrs.update(case_name=case.name, case_key=case.key, case_checksum=content_checksum(ds))
    if task.path is None:
        return ds
    write_dataset(ds, task.path)
    return None


def content_checksum(ds):
    """SHA-256 (hex) of a dataset's values: every variable and coordinate, by name and dims.

    Numbers are hashed as little-endian float64 (exact for the integers a dataset holds) and
    labels as text, so that the checksum survives the netCDF round trip's change of integer
    and string types; attributes are not part of it.
    """
    digest = hashlib.sha256()
    for name in sorted(map(str, ds.variables)):
        values = np.asarray(ds[name].values)
        digest.update(f"{name}{ds[name].dims}{values.shape}".encode())
        if values.dtype.kind in "biuf":
            digest.update(np.ascontiguousarray(values, dtype="<f8").tobytes())
        else:
            digest.update("\x1f".join(map(str, values.ravel())).encode())
    return digest.hexdigest()


def case_path(results_dir, study, case):
    """The file of ``case`` of ``study`` under ``results_dir``."""
    return Path(results_dir) / study / f"{case.name}-{case.key}.nc"


def _load_finished(path, key):
    """The stored dataset of a case if ``path`` holds it with the expected key, else None."""
    if not path.is_file():
        return None
    try:
        ds = read_dataset(path)
        stored, actual = ds.attrs.get("case_checksum"), content_checksum(ds)
    except Exception as exc:  # any damage (HDF5, metadata, decoding): recompute, never fail
        log.warning("recomputing %s: cannot read it (%s: %s)", path, type(exc).__name__, exc)
        return None
    if ds.attrs.get("case_key") != key:
        log.warning(
            "recomputing %s: its case key %r is not %r", path, ds.attrs.get("case_key"), key
        )
        return None
    if stored != actual:
        log.warning("recomputing %s: its values do not match their checksum", path)
        return None
    return ds


def run_study(study, cases, results_dir=None, executor=None, max_workers=None):
    """Run a study's cases in parallel, resuming from the finished ones.

    Parameters
    ----------
    study : str
        Study name: the subdirectory of ``results_dir`` holding its cases.
    cases : sequence of Case
        Distinct names.
    results_dir : str or os.PathLike, optional
        Where finished cases are written and looked up; None computes everything in memory.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where the cases run (:func:`aeroelastic.executor.run_cases`; default a local spawn
        pool). A single case left to compute runs here, and ``executor`` serves its own
        parallel work instead.
    max_workers : int, optional
        Local pool size (default: one per core, at most one per case); 1 runs everything
        serially in this process.

    Returns
    -------
    list of xarray.Dataset
        One per case, in the order of ``cases``; with a results directory each is read back
        from its file, so that a fresh and a resumed study return identical data.
    """
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise ValueError(f"study {study!r}: case names must be distinct, got {names}")
    paths = [None] * len(cases)
    if results_dir is not None:
        directory = Path(results_dir) / study
        directory.mkdir(parents=True, exist_ok=True)
        paths = [case_path(results_dir, study, c) for c in cases]
    results = [
        None if path is None else _load_finished(path, case.key)
        for case, path in zip(cases, paths, strict=True)
    ]
    todo = [i for i, ds in enumerate(results) if ds is None]
    log.info("study %s: %d of %d cases to compute", study, len(todo), len(cases))
    if len(todo) == 1:  # here, with the executor for the case's own parallel work
        inner = SerialExecutor() if executor is None and max_workers == 1 else executor
        computed = [_compute_and_store(_Task(cases[todo[0]], paths[todo[0]], inner))]
    else:
        tasks = [_Task(cases[i], paths[i], SerialExecutor()) for i in todo]
        computed = run_cases(
            _compute_and_store, tasks, executor, max_workers, progress=f"{study} cases"
        )
    for i, ds in zip(todo, computed, strict=True):
        results[i] = ds if paths[i] is None else read_dataset(paths[i])
    return results
