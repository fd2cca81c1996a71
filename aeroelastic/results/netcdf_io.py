"""Atomic output of results: netCDF datasets (h5netcdf engine), text files and figures.

Every file is written to a temporary file in the target's directory and moved over the target
with ``os.replace`` (:func:`atomic_path`), so a reader never sees a half-written file and an
interrupted write leaves the previous file intact. Dataset attributes are made netCDF-safe
first (netCDF attributes hold strings, numbers and 1-D numeric arrays only).
"""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import h5py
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


@contextmanager
def atomic_path(path):
    """A temporary path beside ``path`` to write to; moved over ``path`` when the block succeeds.

    Parameters
    ----------
    path : str or os.PathLike
        Target file; its directory must exist.

    Yields
    ------
    pathlib.Path
        The temporary file (removed if the block raises).
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; results are meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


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
    with atomic_path(path) as tmp:
        netcdf_safe(ds).to_netcdf(tmp, engine="h5netcdf")
    return Path(path)


def write_text(text, path):
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def save_figure(figure, path, **savefig):
    """Save a Matplotlib figure to ``path`` atomically (format from its suffix); returns it."""
    path = Path(path)
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format=path.suffix.lstrip(".") or "png", **savefig)
    return path


#: The first bytes of every HDF5 (hence netCDF-4) file.
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
#: The first bytes of the netCDF-3 formats (classic CDF-1, 64-bit offset CDF-2, 64-bit data
#: CDF-5), which this project does not read.
NETCDF3_SIGNATURES = (b"CDF\x01", b"CDF\x02", b"CDF\x05")


def is_netcdf4(path):
    """Whether ``path`` is a file that starts as an HDF5 / netCDF-4 file does."""
    with open(path, "rb") as f:
        return f.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE


def read_dataset(path):
    """Read a dataset written by :func:`write_dataset` fully into memory (file closed).

    Raises
    ------
    ValueError
        If ``path`` is not a readable netCDF-4 file: its headers checked with h5py before
        h5netcdf opens it (h5netcdf leaves a half-built file object behind when the open
        fails), and a failure in reading the data too, with h5py's reason.
    """
    if not is_netcdf4(path):
        raise ValueError(f"{path}: not a netCDF-4 (HDF5) file")
    try:
        with h5py.File(path, "r") as f:  # every object's header and attributes read here
            dict(f.attrs)
            f.visititems(_read_header)
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, KeyError, RuntimeError, ValueError) as exc:
        # h5py reports a bad superblock, object header, heap or checksum as any of these
        reason = exc.args[0] if exc.args and isinstance(exc.args[0], str) else str(exc)
        raise ValueError(f"{path}: not a readable netCDF-4 file ({reason})") from None


def _read_header(name, obj):
    """Read an HDF5 object's attributes (and a dataset's shape and type): a damaged header
    fails inside h5py's own context, before h5netcdf opens the file."""
    dict(obj.attrs)
    if isinstance(obj, h5py.Dataset):
        obj.shape, obj.dtype  # noqa: B018 (read for their checks)
