"""Property-based fuzz of the public surface (Hypothesis): every rotor-file value and every
command-line option gives a clear error or a valid result, never a traceback or a hang; the
inputs known to be invalid are all refused (issue 12). The fixed corpus of the same checks
is counted by ``python -m tests.app.fuzz_inputs``."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aeroelastic.control.optimize import optimize_stiffness
from aeroelastic.errors import InputError
from aeroelastic.flight import FlightCondition
from tests.app import fuzz_inputs as fuzz

#: Scalars of every kind a TOML file can hold, huge and tiny ones included.
SCALARS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**40), max_value=10**40),
    st.booleans(),
    st.text(max_size=8),
)
VALUES = st.one_of(SCALARS, st.lists(SCALARS, max_size=4), st.sampled_from(fuzz.STRANGE_VALUES))
FAST = settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)


@FAST
@given(key=st.sampled_from(fuzz.ROTOR_KEYS), value=VALUES)
def test_a_rotor_file_value_is_a_clear_error_or_a_valid_rotor(key, value):
    assert not fuzz.rotor_outcome(*key, value).startswith("crash")


@FAST
@given(
    command=st.sampled_from(sorted(fuzz.CLI_OPTIONS)),
    data=st.data(),
)
def test_a_command_line_is_a_clear_error_or_starts_computing(command, data):
    options = fuzz.CLI_OPTIONS[command]
    chosen = data.draw(st.lists(st.sampled_from(options), min_size=1, unique=True))
    values = st.one_of(st.sampled_from(fuzz.CLI_VALUES), st.text(max_size=6))
    argv = [command] + [item for o in chosen for item in (o, data.draw(values))]
    with fuzz.stand_ins():
        assert not fuzz.cli_outcome(argv).startswith("crash"), argv


@pytest.mark.parametrize("case", fuzz.KNOWN_INVALID_ROTOR)
def test_known_invalid_rotor_values_are_refused(case):
    assert fuzz.rotor_outcome(*case) == "refused"


@pytest.mark.parametrize("argv", fuzz.KNOWN_INVALID_CLI)
def test_known_invalid_command_lines_are_refused(argv):
    with fuzz.stand_ins():
        assert fuzz.cli_outcome(argv) == "refused"


@pytest.mark.parametrize("harmonic", [36, 72, 1000])
def test_harmonics_the_azimuth_grid_cannot_resolve_are_refused(bo105, harmonic):
    # before any solve: n >= n_psi / 2 = 36 aliases on the 72-sample grid
    with pytest.raises(InputError, match=r"above 35/rev"):
        optimize_stiffness(bo105, FlightCondition(0.3), {"flap": [2, harmonic]})
