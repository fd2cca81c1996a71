"""The ``rotorvib modes`` command: Table 1 beside the model, netCDF output, clean errors."""

import subprocess
import sys

import numpy as np
import pytest

from aeroelastic.app.cli import COMMANDS, EXIT_BAD_INPUT, main
from aeroelastic.app.paper import table1_frequencies
from aeroelastic.results.netcdf_io import read_dataset

TABLE1 = table1_frequencies()


def test_modes_prints_table1_and_writes_netcdf(tmp_path, capsys):
    out = tmp_path / "modes.nc"
    assert main(["modes", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    rows = {
        line.split()[0] + " " + line.split()[1]: line.split() for line in text.splitlines()[2:12]
    }
    assert set(rows) == set(TABLE1)
    for label, fields in rows.items():
        model, ref, diff = float(fields[2]), float(fields[4]), float(fields[5])
        assert ref == TABLE1[label]
        # the printed % difference is the model's against Table 1 (to its 3 printed decimals)
        assert abs(diff - 100 * (model / ref - 1)) < 2e-3 + 100 * 5e-5 / ref
        assert abs(diff) < (1.5 if label.startswith("torsion") else 0.5)  # the bounds
    ds = read_dataset(out)
    assert ds.frequency.attrs["units"] == "1/rev"
    np.testing.assert_allclose(
        sorted(ds.frequency.values), sorted(TABLE1.values()), rtol=1.5e-2
    )  # same tolerance as the torsion bound
    assert ds.attrs["n_elements"] == 5
    assert not list(tmp_path.glob(".*.tmp"))  # the temporary file was moved, not left behind


def test_modes_elements_option(tmp_path, capsys):
    assert main(["modes", "--elements", "19"]) == 0
    assert "19 elements" in capsys.readouterr().out


def test_bad_rotor_file_exits_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[main_rotor]\nn_blades = 1\n')
    result = subprocess.run(
        [sys.executable, "-m", "aeroelastic.app.cli", "modes", "--rotor", str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == EXIT_BAD_INPUT
    assert "Traceback" not in result.stderr
    assert "n_blades = 1" in result.stderr and "[2, 12]" in result.stderr


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["modes", "--rotor", "nonexistent"], "no such file"),
        (["modes", "--elements", "0"], "expected an integer from the rotor's least"),
        (["modes", "--elements", "1"], "need at least 2 elements"),
        (["modes", "--out", "/nonexistent-dir/m.nc"], "the directory does not exist"),
    ],
)
def test_bad_arguments(argv, message, capsys):
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse errors exit 2 themselves
        status = exc.code
    assert status == 2
    assert message in capsys.readouterr().err


def test_subcommands_are_registered_functions():
    # later subcommands (solve, optimize, reproduce) register the same way
    assert "modes" in COMMANDS and callable(COMMANDS["modes"][1])
