"""The case cache heals: a damaged, unreadable or tampered case file is computed again (and
logged with its path); an intact one is served (issue 12)."""

import logging

import numpy as np
import pytest
import xarray as xr

from aeroelastic.app.studies.runner import Case, case_path, content_checksum, run_study
from aeroelastic.results.netcdf_io import read_dataset, write_dataset

CALLS = []

#: h5netcdf leaves a half-built File behind when it fails to open a damaged file, and its
#: __del__ then raises (ignored by Python): not ours, and the case is recomputed all the same.
pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")


def profile(n):
    """A cheap case: a labelled array whose values can be tampered with."""
    CALLS.append(n)
    values = np.linspace(0.0, 1.0, 400) * n
    return xr.Dataset(
        {"y": ("x", values, {"units": "1", "long_name": "y"})},
        coords={"x": ("x", np.arange(400), {"units": "1", "long_name": "x"})},
    )


@pytest.fixture
def study(tmp_path):
    CALLS.clear()
    case = Case("c", profile, {"n": 3})
    (first,) = run_study("s", [case], tmp_path, max_workers=1)
    assert CALLS == [3] and first.attrs["case_checksum"] == content_checksum(first)
    return tmp_path, case, case_path(tmp_path, "s", case)


def _rerun(study, caplog):
    results, case, path = study
    CALLS.clear()
    with caplog.at_level(logging.WARNING, logger="aeroelastic.app.studies.runner"):
        (ds,) = run_study("s", [case], results, max_workers=1)
    return ds, path


def test_an_intact_case_is_served(study, caplog):
    ds, _ = _rerun(study, caplog)
    assert CALLS == [] and not caplog.records
    np.testing.assert_array_equal(ds.y, profile(3).y)


def test_a_tampered_value_is_computed_again(study, caplog):
    _, _, path = study
    ds = read_dataset(path)
    ds["y"][5] = 123.0  # an edit that keeps the file readable and its attributes
    write_dataset(ds, path)
    ds, path = _rerun(study, caplog)
    assert CALLS == [3] and float(ds.y[5]) == float(profile(3).y[5])
    assert "do not match their checksum" in caplog.text and str(path) in caplog.text


@pytest.mark.parametrize("where", [0.5, 0.02])  # the data, and the HDF5 superblock/metadata
def test_flipped_bytes_are_computed_again(study, caplog, where):
    _, _, path = study
    raw = bytearray(path.read_bytes())
    start = int(where * len(raw))
    raw[start : start + 64] = bytes(b ^ 0xFF for b in raw[start : start + 64])
    path.write_bytes(bytes(raw))
    ds, path = _rerun(study, caplog)
    assert CALLS == [3] and str(path) in caplog.text
    np.testing.assert_array_equal(ds.y, profile(3).y)


def test_a_truncated_or_foreign_file_is_computed_again(study, caplog):
    _, _, path = study
    path.write_text("not a netCDF file")
    _, path = _rerun(study, caplog)
    assert CALLS == [3] and "cannot read it" in caplog.text
