"""Reading the project's TOML input files (rotor files, schedule files) with one-line errors.

Whatever a user passes as such a file (a directory, a binary or UTF-16 file, a netCDF result,
a deeply nested or huge-integer TOML) ends as the caller's input error naming the file and
what is wrong with it, never as a traceback.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from aeroelastic.results.netcdf_io import HDF5_SIGNATURE, NETCDF3_SIGNATURES

#: Largest input file read (bytes): a rotor or schedule file is a few kB; 10 MB is a mistake.
MAX_BYTES = 10_000_000


def read_toml(path, error, what):
    """The top-level table of a TOML file.

    Parameters
    ----------
    path : str or os.PathLike
    error : type
        The exception raised for any problem (e.g. :class:`RotorConfigError`).
    what : str
        What the file should be, for the message ("rotor file", "schedule file").

    Raises
    ------
    error
        A directory, a missing, oversized, binary, non-UTF-8 or netCDF file, invalid TOML, or
        TOML that Python's reader cannot take (nesting too deep, an integer of over 4300
        digits).
    """
    path = Path(path)
    if path.is_dir():
        raise error(f"{path}: a directory, not a {what}")
    if not path.is_file():
        raise error(f"{path}: no such {what}")
    if path.stat().st_size > MAX_BYTES:
        raise error(f"{path}: {path.stat().st_size} bytes, too large for a {what}")
    raw = path.read_bytes()
    if raw.startswith(HDF5_SIGNATURE):
        raise error(f"{path}: a netCDF (HDF5) file, not a {what} (TOML text)")
    if raw.startswith(NETCDF3_SIGNATURES):
        raise error(f"{path}: a netCDF-3 file (not supported), not a {what} (TOML text)")
    try:  # a byte-order mark (Windows editors write one) is not part of the TOML text
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise error(f"{path}: not UTF-8 text (a binary or UTF-16 file?), not a {what}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: invalid TOML: {exc}") from None
    except (RecursionError, ValueError) as exc:  # deep nesting; int digits limit
        message = str(exc)[:120]
        raise error(
            f"{path}: cannot be read as a {what} ({type(exc).__name__}: {message})"
        ) from None
