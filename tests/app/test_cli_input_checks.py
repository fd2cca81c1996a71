"""The command line's checks of its options, each before any computing: output paths that take
no file, figure formats, two outputs on one path, unreadable --stiffness files, --elements,
argparse's messages; and a write that fails after the computing (one line, exit status 4)."""

import argparse
import re
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from aeroelastic.app import cli
from aeroelastic.app.cli import EXIT_BAD_INPUT, EXIT_WRITE_FAILED, build_parser, main
from aeroelastic.errors import ScheduleFileError
from aeroelastic.results.netcdf_io import write_dataset
from aeroelastic.structure.schedule_file import read_schedule

#: The function each subcommand computes with (replaced in these tests: a check that lets the
#: command reach it has failed to stop it before any computing).
COMPUTE = {
    "modes": ("aeroelastic.structure.modes", "natural_modes"),
    "solve": ("aeroelastic.trim.solve", "solve"),
    "optimize": ("aeroelastic.control.optimize", "optimize_control"),
    "control-loop": ("aeroelastic.app.studies.closed_loop", "closed_loop_run"),
    "reproduce": ("aeroelastic.app.reproduce", "reproduce"),
}


class Computed(Exception):
    """Raised by the replaced compute functions."""


@pytest.fixture
def no_computing(monkeypatch):
    """Every subcommand's compute function raises Computed; returns the calls' arguments."""
    calls = []

    def compute(*args, **kwargs):
        calls.append((args, kwargs))
        raise Computed

    for module, name in COMPUTE.values():
        monkeypatch.setattr(f"{module}.{name}", compute)
    return calls


def _refused(argv, capsys):
    """The one-line stderr of a command line refused with exit status 2."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == EXIT_BAD_INPUT, argv
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("rotorvib "), err
    return err


#: Every output option, with what else its command needs (PATH: where it writes).
OUTPUTS = [
    ["modes", "--out", "PATH.nc"],
    ["solve", "--mu", "0.3", "--out", "PATH.nc"],
    ["optimize", "--mu", "0.3", "--out", "PATH.nc"],
    ["optimize", "--mu", "0.3", "--schedule-out", "PATH.toml"],
    ["control-loop", "--mu", "0.3", "--out", "PATH.nc"],
    ["control-loop", "--mu", "0.3", "--figure", "PATH.png"],
    ["reproduce", "--quick", "--out", "PATH"],
]


@pytest.mark.skipif(
    not sys.platform.startswith("linux") or not Path("/proc/self").is_dir(),
    reason="/proc: a directory that takes no new file, even for root (Linux)",
)
@pytest.mark.parametrize("argv", OUTPUTS, ids=lambda a: f"{a[0]} {a[-2]}")
def test_an_output_directory_that_takes_no_file_is_refused_before_computing(
    argv, capsys, no_computing
):
    # os.access(/proc, W_OK) is True for root: the old check let the solve run, then the
    # atomic write's temporary file failed with a traceback
    argv = [a.replace("PATH", "/proc/rotorvib-test") for a in argv]
    err = _refused(argv, capsys)
    assert f"{argv[-2]} {argv[-1]}: cannot write in /proc" in err
    assert not no_computing


def test_a_read_only_directory_is_refused_where_it_binds(tmp_path, capsys, no_computing):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        try:
            cli._probe_directory(locked)
        except PermissionError:
            pass
        else:  # root writes into a 0o555 directory: nothing to refuse there (see /proc above)
            pytest.skip("this user writes into read-only directories (root)")
        for argv in OUTPUTS:
            argv = [a.replace("PATH", str(locked / "x")) for a in argv]
            assert "cannot write in" in _refused(argv, capsys)
    finally:
        locked.chmod(0o755)
    assert not no_computing


def test_the_probe_leaves_nothing_behind(tmp_path):
    cli._probe_directory(tmp_path)
    assert not list(tmp_path.iterdir())


def test_reproduce_creates_and_probes_its_directory_after_the_other_checks(
    tmp_path, capsys, no_computing
):
    out = tmp_path / "new" / "run"
    assert "unknown" in _refused(["reproduce", "--out", str(out), "--studies", "nope"], capsys)
    assert not (tmp_path / "new").exists()  # a refused command line leaves no directory
    with pytest.raises(Computed):
        main(["reproduce", "--quick", "--out", str(out)])
    assert out.is_dir() and not list(out.iterdir())


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs /proc (Linux)")
def test_a_write_failing_after_the_computing_is_one_line_and_exit_status_4(monkeypatch, capsys):
    # the probe passes (replaced), then the real write fails: the path and the OS's reason
    monkeypatch.setattr(cli, "_probe_directory", lambda directory: None)
    assert main(["modes", "--out", "/proc/rotorvib-test.nc"]) == EXIT_WRITE_FAILED
    captured = capsys.readouterr()
    assert "bo105: 5 elements" in captured.out  # it computed
    err = captured.err.strip()
    assert err.startswith("rotorvib modes: error: --out /proc/rotorvib-test.nc: not written (")
    assert "\n" not in err and "Traceback" not in err


def test_a_report_write_failing_in_reproduce_is_one_line_and_exit_status_4(
    tmp_path, monkeypatch, capsys
):
    # the studies' own files fail as that study's error; the report is written by reproduce()
    def failing_reproduce(out, **kwargs):
        raise OSError(28, "No space left on device", str(Path(out) / "report.md"))

    monkeypatch.setattr("aeroelastic.app.reproduce.reproduce", failing_reproduce)
    out = tmp_path / "run"
    assert main(["reproduce", "--quick", "--out", str(out)]) == EXIT_WRITE_FAILED
    err = capsys.readouterr().err.strip()
    assert "report.md not written (No space left on device)" in err
    assert "\n" not in err and "Traceback" not in err


def test_an_empty_output_path_is_refused(capsys, no_computing):
    # it had written nothing and exited 0
    assert "an empty path" in _refused(["modes", "--out", ""], capsys)
    assert not no_computing


def test_pgf_is_a_figure_format_only_with_its_tex_system(tmp_path, capsys, no_computing):
    import shutil

    from matplotlib import rcParams

    if shutil.which(rcParams["pgf.texsystem"]):
        pytest.skip("the pgf TeX system is installed here")
    # Matplotlib lists pgf, then fails on saving after the computing
    err = _refused(["control-loop", "--mu", "0.3", "--figure", str(tmp_path / "a.pgf")], capsys)
    assert "the extension .pgf is not a figure format" in err
    assert not no_computing


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("loop.xyz", "the extension .xyz is not a figure format; allowed "),
        ("loop", "the extension (none) is not a figure format"),
    ],
)
def test_a_figure_format_matplotlib_cannot_write_is_refused(
    tmp_path, capsys, no_computing, name, message
):
    err = _refused(["control-loop", "--mu", "0.3", "--figure", str(tmp_path / name)], capsys)
    assert message in err and "png" in err and "pdf" in err
    assert not no_computing


def test_every_figure_option_is_checked_as_a_figure():
    # the figure options are those the checks treat as figures: control-loop's --figure
    figures = {
        (name, option)
        for name, sub in _subparsers().items()
        for action in sub._actions
        for option in action.option_strings
        if "figure" in option
    }
    assert figures == {("control-loop", "--figure")}


def test_upper_case_figure_extensions_are_formats(tmp_path, capsys, no_computing):
    with pytest.raises(Computed):
        main(["control-loop", "--mu", "0.3", "--figure", str(tmp_path / "loop.PNG")])


@pytest.mark.parametrize(
    "argv",
    [
        ["optimize", "--mu", "0.3", "--out", "A/o.nc", "--schedule-out", "A/./o.nc"],
        ["control-loop", "--mu", "0.3", "--out", "A/c.png", "--figure", "L/c.png"],
    ],
)
def test_two_outputs_on_one_path_are_refused(tmp_path, capsys, no_computing, argv):
    (tmp_path / "L").symlink_to(tmp_path)  # the same file under another name
    argv = [a.replace("A/", f"{tmp_path}/").replace("L/", f"{tmp_path}/L/") for a in argv]
    options = [a for a in argv if a.startswith("--") and a != "--mu"]
    err = _refused(argv, capsys)
    assert f"{options[0]} and {options[1]} are the same file" in err
    assert not no_computing


def _netcdf4(path):
    write_dataset(xr.Dataset({"x": (("n",), [1.0] * 1000, {"units": "1", "long_name": "x"})}), path)
    return path


def test_a_truncated_netcdf_stiffness_is_one_line(tmp_path, capsys, no_computing):
    whole = _netcdf4(tmp_path / "whole.nc").read_bytes()
    cut = tmp_path / "cut.nc"
    cut.write_bytes(whole[: len(whole) // 2])  # an interrupted copy: the HDF5 signature, no end
    assert main(["solve", "--mu", "0.3", "--stiffness", str(cut)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"rotorvib solve: error: --stiffness {cut}: not a readable netCDF-4")
    assert "truncated" in err and "\n" not in err
    assert not no_computing


def test_a_damaged_netcdf_stiffness_is_one_line(tmp_path, capsys, no_computing):
    # 64 random bytes at 24 places of the first 4 kB, where HDF5 keeps its metadata: h5py
    # reports a bad superblock, object header or checksum as ValueError, KeyError or
    # RuntimeError (1, 9 and 1 of the 24 here; the last two were tracebacks); bytes elsewhere
    # read as a dataset that is no optimum; either way exit status 2 and a line naming the file
    whole = _netcdf4(tmp_path / "whole.nc").read_bytes()
    rng = np.random.default_rng(0)
    damaged = tmp_path / "damaged.nc"
    for start in np.linspace(8, 4096, 24).astype(int):
        data = bytearray(whole)
        data[start : start + 64] = rng.integers(0, 256, 64, dtype=np.uint8).tobytes()
        damaged.write_bytes(bytes(data))
        assert main(["solve", "--mu", "0.3", "--stiffness", str(damaged)]) == EXIT_BAD_INPUT
        err = capsys.readouterr().err.strip().splitlines()
        assert err[-1].startswith(f"rotorvib solve: error: --stiffness {damaged}: "), start
    assert not no_computing


@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("empty", "no table (an empty file, or comments only)"),
        ("comments", "no table (an empty file, or comments only)"),
        ("netcdf3", "a netCDF-3 file"),
    ],
)
def test_an_empty_or_netcdf3_stiffness_file_is_refused(
    tmp_path, capsys, no_computing, kind, message
):
    path = tmp_path / f"{kind}.file"
    if kind == "empty":
        path.write_bytes(b"")  # read as TOML it is no variation: the baseline, silently
    elif kind == "comments":
        path.write_bytes(b"\xef\xbb\xbf# flap 2/rev to come\n\n")  # a BOM, a comment, a blank
    else:  # a real netCDF-3 classic file (SciPy's writer): was "invalid TOML"
        xr.Dataset({"x": ((), 1.0)}).to_netcdf(path, engine="scipy")
        assert path.read_bytes()[:4] in (b"CDF\x01", b"CDF\x02")
    with pytest.raises(ScheduleFileError, match=re.escape(message)):
        read_schedule(path)
    assert main(["solve", "--mu", "0.3", "--stiffness", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "invalid TOML" not in err
    assert not no_computing


@pytest.mark.parametrize("command", ["modes", "solve"])
def test_too_few_elements_is_the_same_line_in_modes_and_solve(capsys, no_computing, command):
    argv = [command, "--elements", "1"] + (["--mu", "0.3"] if command == "solve" else [])
    err = _refused(argv, capsys)
    assert f"rotorvib {command}: error: --elements 1: n_elements = 1: need at least 2" in err
    assert "at most 60" in err
    assert not no_computing


@pytest.mark.parametrize("command", ["modes", "solve"])
def test_the_elements_help_states_the_range(capsys, command):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--elements ELEMENTS blade finite elements: an integer from the rotor's least" in text
    assert "(2 for bo105) to 60" in text


def _subparsers():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def _custom_types():
    """(command, option) of every option whose type is one of cli.py's own functions."""
    return [
        (name, action.option_strings[0])
        for name, sub in _subparsers().items()
        for action in sub._actions
        if callable(action.type) and getattr(action.type, "__module__", "") == cli.__name__
    ]


def test_the_custom_types_are_found():
    found = {option for _, option in _custom_types()}
    assert {"--elements", "--steps", "--alpha", "--noise", "--seed", "--bounds"} <= found


@pytest.mark.parametrize(("command", "option"), _custom_types())
@pytest.mark.parametrize("text", ["2.5x", "1e9!", "nan"])
def test_every_custom_type_names_the_expected_kind(capsys, command, option, text):
    # argparse writes a type function's __name__ ("invalid _positive_int value") when it
    # raises ValueError: each must raise its own message naming what is expected
    sub = _subparsers()[command]
    required = [a.option_strings[0] for a in sub._actions if a.required]
    argv = [x for r in required for x in (r, "0.3")] + [option, text]
    with pytest.raises(SystemExit) as info:
        sub.parse_args(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert f"argument {option}: {text!r}: expected" in err, err
    assert "invalid" not in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["optimize", "--mu", "0.3", "--bounds", "0.5,1e400"], "LO and HI must be finite"),
        (["optimize", "--mu", "0.3", "--bounds", "nan,2"], "LO and HI must be finite"),
        (["control-loop", "--mu", "0.3", "--steps", "1e9"], "'1e9': expected an integer >= 1"),
        (["modes", "--elements", "2.5"], "'2.5': expected an integer from the rotor's least"),
        (["modes", "--elements", "61"], "to 60 (19 already converge Table 1"),
    ],
)
def test_argparse_errors_name_the_kind_and_range(capsys, argv, message):
    assert message in _refused(argv, capsys)


@pytest.mark.parametrize(
    ("studies", "message"),
    [
        ("", "--studies '': an empty list; give comma-separated names"),
        ("table3,,table4", "--studies 'table3,,table4': an empty name"),
        ("table3,", "an empty name"),
        ("table3,table3", "each name once (repeated: ['table3'])"),
    ],
)
def test_an_empty_list_or_name_of_studies_says_so(tmp_path, capsys, no_computing, studies, message):
    assert main(["reproduce", "--out", str(tmp_path), "--studies", studies]) == EXIT_BAD_INPUT
    assert message in capsys.readouterr().err
    assert not no_computing


def test_a_bound_with_a_leading_minus_is_written_with_an_equals_sign(capsys, no_computing):
    with pytest.raises(SystemExit):
        main(["optimize", "--help"])
    assert "--bounds=LO,HI" in " ".join(capsys.readouterr().out.split())
    with pytest.raises(Computed):
        main(["optimize", "--mu", "0.3", "--bounds=-1,2"])
    assert no_computing[0][1]["bounds"] == (-1.0, 2.0)  # parsed: the range is optimize's check
