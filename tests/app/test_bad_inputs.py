"""Every kind of bad input is refused with one line naming it, before any computing (issue 12):
unreadable files, output paths, schedules, wrong types in the API, wake settings."""

import os
import stat

import numpy as np
import pytest
import xarray as xr

from aeroelastic.app.cli import main
from aeroelastic.flight import FlightCondition
from aeroelastic.results.netcdf_io import write_dataset
from aeroelastic.trim.solve import solve
from wake.errors import WakeInputError
from wake.settings import WakeSettings


def _files(tmp_path):
    """Files that are not TOML text: each must be a one-line error as a rotor or a schedule."""
    files = {
        "binary": bytes(range(256)),
        "utf16": "[flap]\n2 = { cos_pct = 1, sin_pct = 0 }\n".encode("utf-16"),
        "nested": ("a = " + "[" * 3000 + "]" * 3000 + "\n").encode(),
        "digits": ("[main_rotor]\nradius_ft = " + "9" * 5000 + "\n").encode(),
    }
    paths = {}
    for name, data in files.items():
        paths[name] = tmp_path / f"{name}.toml"
        paths[name].write_bytes(data)
    paths["netcdf"] = tmp_path / "result.nc"
    write_dataset(xr.Dataset({"x": ((), 1.0, {"units": "1", "long_name": "x"})}), paths["netcdf"])
    paths["directory"] = tmp_path / "a_directory"
    paths["directory"].mkdir()
    return paths


MESSAGES = {
    "binary": "not UTF-8 text",
    "utf16": "not UTF-8 text",
    "nested": "RecursionError",
    "digits": "4300 digits",
    "netcdf": "netCDF",
    "directory": "a directory",
}


@pytest.mark.parametrize("kind", sorted(MESSAGES))
def test_an_unreadable_rotor_or_schedule_file_is_one_line(tmp_path, capsys, kind):
    path = _files(tmp_path)[kind]
    assert main(["modes", "--rotor", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("rotorvib modes: error:") and MESSAGES[kind] in err
    assert "\n" not in err and "Traceback" not in err
    if kind == "netcdf":  # a netCDF as --stiffness is read as an optimum's dataset
        expected = "not an optimal-control dataset"
    else:
        expected = MESSAGES[kind]
    assert main(["solve", "--mu", "0.3", "--stiffness", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert expected in err and "\n" not in err


def test_output_paths_are_checked_before_any_computing(tmp_path, capsys):
    existing = tmp_path / "done.nc"
    existing.write_text("a result")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(stat.S_IRUSR | stat.S_IXUSR)
    cases = [
        (["modes", "--out", str(tmp_path)], "a directory; give a file name"),
        (["modes", "--out", str(tmp_path / "no" / "m.nc")], "the directory does not exist"),
        (["modes", "--out", str(existing)], "the file exists; give --overwrite"),
        (["solve", "--mu", "0.3", "--out", str(existing)], "the file exists"),
        (["reproduce", "--quick", "--out", str(existing)], "a file; give a directory"),
        (["reproduce", "--out", str(existing / "sub")], "is a file, not a directory"),
    ]
    if os.geteuid() != 0:  # root writes anywhere: read-only directories only bind others
        cases += [(["modes", "--out", str(locked / "m.nc")], "cannot write in")]
    for argv, message in cases:
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2, argv
        assert message in capsys.readouterr().err, argv
    assert existing.read_text() == "a result"  # nothing was overwritten
    assert main(["modes", "--out", str(existing), "--overwrite"]) == 0
    assert existing.stat().st_size > 1000  # the modes dataset, replacing it on request


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("{ amplitude_pct = 150, phase_deg = 0 }", "cannot be negative"),
        ("{ amplitude_pct = 1e308, phase_deg = 0 }", "within +-1000"),
        ("{ cos_pct = nan, sin_pct = 0 }", "finite number"),
        ("{ amplitude_pct = true, phase_deg = 0 }", "finite number"),
    ],
)
def test_a_schedule_a_device_cannot_follow_is_refused(tmp_path, capsys, entry, message):
    path = tmp_path / "schedule.toml"
    path.write_text(f"[flap]\n2 = {entry}\n")
    assert main(["solve", "--mu", "0.3", "--stiffness", str(path)]) == 2
    assert message in capsys.readouterr().err


def test_the_api_names_an_argument_of_the_wrong_type():
    flight = FlightCondition(0.3)
    with pytest.raises(TypeError, match=r"stiffness = .*expected a StiffnessSchedule"):
        solve("bo105", flight, stiffness={"flap": {2: (0.1, 0.0)}})
    with pytest.raises(TypeError, match=r"settings = \{\}: expected a SolverSettings"):
        solve("bo105", flight, settings={})
    with pytest.raises(TypeError, match=r"flight = 0\.3: expected a FlightCondition"):
        solve("bo105", 0.3)
    # NumPy scalars are numbers; a bool is not
    assert FlightCondition(np.float32(0.3)).mu == pytest.approx(0.3)
    with pytest.raises(ValueError, match="mu = True"):
        FlightCondition(True)


@pytest.mark.parametrize(
    "field", ["dpsi_deg", "core_radius0", "relaxation", "tolerance", "near_wake_deg"]
)
@pytest.mark.parametrize("value", ["abc", True, None])
def test_wake_settings_name_a_field_that_is_not_a_number(field, value):
    with pytest.raises(WakeInputError, match=f"{field} = "):
        WakeSettings(**{field: value})


def test_wake_settings_take_numpy_scalars_and_refuse_a_vanishing_step():
    assert WakeSettings(n_free_turns=np.int64(3), dpsi_deg=np.float32(10.0)).n_psi == 36
    with pytest.raises(WakeInputError, match=r"dpsi_deg = 5e-324 is outside the allowed"):
        WakeSettings(dpsi_deg=5e-324)
