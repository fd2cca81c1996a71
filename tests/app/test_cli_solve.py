"""The ``rotorvib solve`` command and device schedule files."""

from argparse import ArgumentParser
from importlib.resources import files

import numpy as np
import pytest
import xarray as xr

from aeroelastic.aero.unsteady import LeishmanBeddoes
from aeroelastic.app.cli import (
    EXIT_BAD_INPUT,
    EXIT_NOT_CONVERGED,
    _add_model_arguments,
    _model_options,
    _options_line,
    main,
)
from aeroelastic.errors import ScheduleFileError
from aeroelastic.results.netcdf_io import read_dataset
from aeroelastic.structure.devices import StiffnessSchedule
from aeroelastic.structure.schedule_file import read_schedule, schedule_from_dict, schedule_to_toml


def test_solve_prints_controls_and_table_a2_and_writes_netcdf(tmp_path, capsys):
    out = tmp_path / "drees.nc"
    assert main(["solve", "--mu", "0.35", "--inflow", "drees", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "theta0" in text and "Table A2" in text and "paper %" in text
    ds = read_dataset(out)
    assert ds.hub_vibration.attrs["units"] == "%"
    assert set(ds.component.values) == {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}
    for name in ds.variables:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name


def test_solve_with_a_schedule_file_changes_the_hub_loads(tmp_path, capsys):
    schedule = tmp_path / "flap.toml"
    schedule.write_text("[flap]\n2 = { amplitude_pct = 18.4, phase_deg = 44.4 }\n")
    base, varied = tmp_path / "base.nc", tmp_path / "varied.nc"
    assert main(["solve", "--mu", "0.3", "--out", str(base)]) == 0
    assert "stiffness schedule" not in capsys.readouterr().out  # the baseline: none applied
    assert main(["solve", "--mu", "0.3", "--stiffness", str(schedule), "--out", str(varied)]) == 0
    # the header names the schedule applied, as the solution's dataset records it
    header = capsys.readouterr().out.splitlines()[:3]
    assert f"stiffness schedule: {schedule} (flap 2/rev 18.4 % at 44.4 deg)" in header
    a, b = read_dataset(base), read_dataset(varied)
    assert float(b.device_amplitude.sel(device="flap", device_harmonic=2)) == pytest.approx(18.4)
    assert np.abs(a.hub_vibration.values - b.hub_vibration.values).max() > 1e-3


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("[flapp]\n2 = { amplitude_pct = 1, phase_deg = 0 }\n", "flapp"),
        ("[flap]\nx = { amplitude_pct = 1, phase_deg = 0 }\n", "harmonic"),
        ("[flap]\n2 = { amplitude_pct = 1 }\n", "phase_deg"),
        ("[flap]\n2 = { amplitude_pct = 'big', phase_deg = 0 }\n", "amplitude_pct"),
        ("[flap\n", "TOML"),
    ],
)
def test_bad_schedule_file_is_a_clear_error(tmp_path, capsys, content, message):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    with pytest.raises(ScheduleFileError, match=message):
        read_schedule(path)
    assert main(["solve", "--mu", "0.3", "--stiffness", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_bad_flight_input_names_the_field(capsys):
    with pytest.raises(SystemExit):
        main(["solve", "--mu", "0.9"])
    assert "mu = 0.9" in capsys.readouterr().err


def test_schedule_file_round_trip():
    schedule = StiffnessSchedule.from_amplitude_phase(
        {"flap": {2: (0.184, 44.4), 3: (0.471, 140.8)}, "lag": {2: (0.368, 33.4)}}
    )
    import tomllib

    again = schedule_from_dict(tomllib.loads(schedule_to_toml(schedule)))
    np.testing.assert_allclose(again.coefficients, schedule.coefficients, atol=1e-6)


def test_a_solver_that_does_not_converge_is_one_line_and_exit_status_3(tmp_path, capsys):
    # a real failure, not a stand-in: a wake relaxation allowed 2 iterations cannot meet its
    # tolerance; the CLI must print its diagnostics on one line and write no result
    text = (files("aeroelastic") / "data" / "bo105.toml").read_text()
    starved = text.replace(
        "[wake]", '[wake]\nmax_iterations = 2\nscheme = "relaxation"\nprogress = false', 1
    )
    starved = starved.replace("dpsi_deg = 5.0", "dpsi_deg = 15.0", 1)
    rotor = tmp_path / "starved.toml"
    rotor.write_text(starved)
    out = tmp_path / "none.nc"
    argv = ["solve", "--rotor", str(rotor), "--mu", "0.3", "--inflow", "free-wake"]
    assert main([*argv, "--out", str(out)]) == EXIT_NOT_CONVERGED
    err = capsys.readouterr().err.replace("\r", "\n").strip().splitlines()
    messages = [line for line in err if "rotorvib solve:" in line]  # besides the progress bar
    assert messages == [err[-1]] and "Traceback" not in "".join(err), err
    assert "not converged: WakeRelaxationError" in err[-1] and "after 2 iterations" in err[-1]
    assert "mu cos(alpha_s) = 0.299" in err[-1] and "last residuals" in err[-1]
    assert not out.exists()


def test_solve_model_options_reach_the_dataset(tmp_path, capsys):
    out = tmp_path / "options.nc"
    argv = ["solve", "--mu", "0.3", "--tip-loss", "--damping", "modal:0.02", "--radial-inertia"]
    assert main([*argv, "--out", str(out)]) == 0
    report = capsys.readouterr().out
    assert "model options beyond the paper's: tip loss, radial inertia, modal" in report
    ds = read_dataset(out)
    assert ds.attrs["model_tip_loss"] == 1 and ds.attrs["model_damping_ratio"] == 0.02
    assert ds.attrs["model_aerodynamics"] == "quasi-steady" and ds.attrs["model_pitch_rate"] == 0


def test_solve_with_dynamic_stall_records_it(tmp_path, capsys):
    out = tmp_path / "stall.nc"
    coarse = ["--modes", "flap=2,lag=1,torsion=1", "--elements", "3"]  # a few seconds
    argv = ["solve", "--mu", "0.3", "--aerodynamics", "leishman-beddoes-stall", *coarse]
    assert main([*argv, "--out", str(out)]) == 0
    assert "leishman-beddoes-stall aerodynamics" in capsys.readouterr().out
    ds = read_dataset(out)
    assert ds.attrs["model_aerodynamics"] == "leishman-beddoes-stall"
    constants = ds.attrs["model_aerodynamics_dynamic_stall_constants"]
    assert list(constants[1:5]) == [15.25, 3.0, 2.3, 1.45]  # α₁, S₁, S₂ (deg), C_N1


@pytest.mark.parametrize("command", ["solve", "optimize"])
def test_the_stall_model_is_a_choice_of_solve_and_optimize(capsys, command):
    with pytest.raises(SystemExit):
        main([command, "--mu", "0.3", "--aerodynamics", "stall"])
    err = capsys.readouterr().err
    assert "argument --aerodynamics" in err and "'leishman-beddoes-stall'" in err


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--damping", "viscous", "expected none, modal:ZETA or rayleigh:ALPHA,BETA"),
        ("--damping", "modal:x", "expected none, modal:ZETA or rayleigh:ALPHA,BETA"),
        ("--damping", "modal:0.9", "damping ratio = 0.9: must be a number in [0.0, 0.5]"),
        ("--damping", "rayleigh:1", "expected none, modal:ZETA or rayleigh:ALPHA,BETA"),
        ("--aerodynamics", "theodorsen", "choose from 'quasi-steady', 'leishman-beddoes'"),
        ("--inflow-response", "sears", "choose from 'wagner', 'kussner'"),
    ],
)
def test_bad_model_options_are_one_line_naming_the_flag(capsys, flag, value, message):
    with pytest.raises(SystemExit):
        main(["solve", "--mu", "0.3", flag, value])
    err = capsys.readouterr().err
    assert f"argument {flag}" in err and message in err and "Traceback" not in err


def test_kussner_inflow_response_needs_leishman_beddoes(capsys):
    # refused before any computing, one line naming both flags
    assert main(["solve", "--mu", "0.3", "--inflow-response", "kussner"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "--inflow-response kussner: needs --aerodynamics leishman-beddoes" in err
    assert "Traceback" not in err


def test_kussner_inflow_response_flag_makes_the_model():
    parser = ArgumentParser()
    _add_model_arguments(parser)
    args = parser.parse_args(["--aerodynamics", "leishman-beddoes", "--inflow-response", "kussner"])
    assert _model_options(args).aerodynamics == LeishmanBeddoes(inflow_response="kussner")
    default = parser.parse_args(["--aerodynamics", "leishman-beddoes"])
    assert _model_options(default).aerodynamics == LeishmanBeddoes()
    # and the report's options line names it
    attrs = {
        f"model_{k}": v for k, v in LeishmanBeddoes(inflow_response="kussner").as_attrs().items()
    }
    line = _options_line(xr.Dataset(attrs=attrs))
    assert "leishman-beddoes aerodynamics (kussner inflow response)" in "".join(line)
