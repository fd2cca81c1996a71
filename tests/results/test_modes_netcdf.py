"""Atomic netCDF output of the modes datasets."""

import json

import numpy as np
import pytest
import xarray as xr

from aeroelastic import natural_modes
from aeroelastic.results.netcdf_io import netcdf_safe, read_dataset, write_dataset
from aeroelastic.structure.fe_convergence import fe_convergence


def test_modes_round_trip(tmp_path, bo105):
    ds = natural_modes(bo105)
    path = write_dataset(ds, tmp_path / "modes.nc")
    back = read_dataset(path)
    xr.testing.assert_identical(back.drop_vars(["kind", "label"]), ds.drop_vars(["kind", "label"]))
    assert list(back.kind.values) == list(ds.kind.values)
    assert list(back.label.values) == list(ds.label.values)
    # the rotor file travels with the result and rebuilds the same rotor
    assert json.loads(back.attrs["rotor_file"]) == bo105.to_dict()


def test_convergence_dataset_writes(tmp_path, bo105):
    ds = fe_convergence(bo105, element_counts=(5, 9))
    back = read_dataset(write_dataset(ds, tmp_path / "conv.nc"))
    np.testing.assert_array_equal(back.frequency.values, ds.frequency.values)
    assert list(back.n_elements.values) == [5, 9]


def test_attributes_made_netcdf_safe():
    ds = xr.Dataset(
        {"x": ("i", [1.0, 2.0], {"units": "1", "flag": True, "none": None})},
        attrs={"settings": {"a": 1, "b": [1, 2]}, "counts": [4, 4, 2], "mixed": [1, "a"]},
    )
    safe = netcdf_safe(ds)
    assert safe.x.attrs["flag"] == 1 and safe.x.attrs["none"] == ""
    assert json.loads(safe.attrs["settings"]) == {"a": 1, "b": [1, 2]}
    np.testing.assert_array_equal(safe.attrs["counts"], [4, 4, 2])
    assert json.loads(safe.attrs["mixed"]) == [1, "a"]
    assert ds.x.attrs["flag"] is True  # the input is not modified


def test_failed_write_keeps_previous_file(tmp_path, bo105):
    path = tmp_path / "modes.nc"
    write_dataset(natural_modes(bo105), path)
    before = path.read_bytes()
    bad = xr.Dataset({"x": ("i", np.array([object(), object()]))})  # not storable
    with pytest.raises(Exception):  # noqa: B017 - whatever the backend raises
        write_dataset(bad, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["modes.nc"]  # no temporary file left


def test_a_damaged_file_is_one_kind_of_error_naming_it(tmp_path, bo105):
    # 64 random bytes at 24 places of the first 4 kB: h5py's KeyError and RuntimeError reached
    # the caller before, and h5netcdf's half-opened file objects printed "Exception ignored"
    good = tmp_path / "modes.nc"
    write_dataset(natural_modes(bo105), good)
    raw = good.read_bytes()
    rng = np.random.default_rng(1)
    for k in range(24):
        damaged = bytearray(raw)
        offset = int(rng.integers(0, 4096))
        damaged[offset : offset + 64] = rng.integers(0, 256, 64, dtype=np.uint8).tobytes()
        path = tmp_path / f"damaged{k}.nc"
        path.write_bytes(bytes(damaged))
        try:
            read_dataset(path)
        except ValueError as exc:
            assert str(exc).startswith(f"{path}: not a ")
            assert "'" not in str(exc).split("(", 1)[-1][:1]  # h5py's reason, not a repr
