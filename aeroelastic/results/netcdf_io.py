"""Atomic netCDF output of result datasets (h5netcdf engine).

A dataset is written to a temporary file in the target's directory and moved over the target
with ``os.replace``, so a reader never sees a half-written file and an interrupted write leaves
the previous file intact. Attributes are made netCDF-safe first (netCDF attributes hold strings,
numbers and 1-D numeric arrays only).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr


def _safe_value(value):
    """A netCDF-storable version of one attribute value."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    if value is None:
        return ""
    if isinstance(value, np.ndarray) and value.dtype.kind in "biuf" and value.ndim <= 1:
        return value.astype(int) if value.dtype.kind == "b" else value
    if isinstance(value, (list, tuple)) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    ):
        return np.asarray(value)
    return json.dumps(value, default=str)


def netcdf_safe(ds):
    """A shallow copy of ``ds`` whose dataset, variable and coordinate attributes are netCDF-safe.

    Booleans become 0/1, None an empty string, numeric lists arrays, anything else (dicts,
    nested or mixed lists) a JSON string.
    """
    out = ds.copy()
    out.attrs = {k: _safe_value(v) for k, v in ds.attrs.items()}
    for name in out.variables:
        out[name].attrs = {k: _safe_value(v) for k, v in ds[name].attrs.items()}
    return out


def write_dataset(ds, path):
    """Write ``ds`` to ``path`` as netCDF-4 (h5netcdf), atomically.

    Parameters
    ----------
    ds : xarray.Dataset
    path : str or os.PathLike
        Target file; its directory must exist.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        netcdf_safe(ds).to_netcdf(tmp, engine="h5netcdf")
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; results are meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_dataset(path):
    """Read a dataset written by :func:`write_dataset` fully into memory (file closed)."""
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
