"""The control input vector of Eq. 9: ordering, schedule, amplitude/phase round trip, bad input."""

import numpy as np
import pytest

from aeroelastic.control.inputs import ControlInputs
from aeroelastic.errors import InputError
from aeroelastic.structure.devices import StiffnessSchedule

RNG = np.random.default_rng(9)


def test_order_of_eq_9():
    layout = ControlInputs.from_mapping({"torsion": [4, 3], "lag": [2, 3], "flap": [3, 2]})
    assert layout.devices == ("flap", "lag", "torsion")
    assert layout.labels == [
        "flap 2c", "flap 2s", "flap 3c", "flap 3s",
        "lag 2c", "lag 2s", "lag 3c", "lag 3s",
        "torsion 3c", "torsion 3s", "torsion 4c", "torsion 4s",
    ]  # fmt: skip
    assert layout.all_harmonics == (2, 3, 4)


def test_amplitude_phase_round_trip_and_paper_form():
    layout = ControlInputs.from_mapping({"flap": [2, 3], "lag": [2, 4]})
    u = RNG.normal(size=layout.size) * 0.3
    amp, phase = layout.amplitude_phase(u)
    assert np.isnan(amp[0, 2]) and np.isnan(amp[1, 1])  # flap has no 4/rev, lag no 3/rev
    terms = {
        d: {n: (amp[i, j], phase[i, j]) for j, n in enumerate(layout.all_harmonics)
            if not np.isnan(amp[i, j])}
        for i, d in enumerate(layout.devices)
    }  # fmt: skip
    back = StiffnessSchedule.from_amplitude_phase(terms)
    parts = {
        d: {n: tuple(back.coefficients[k, back.harmonics.index(n)]) for n in ns}
        for k, (d, ns) in zip((0, 1), layout.harmonics, strict=True)
    }
    assert np.allclose(layout.from_parts(parts), u, atol=1e-15)  # rounding of sin/cos/atan2
    # K(ψ) from the paper's form 1 + Σ ΔKⁿ sin(nψ + φₙ) equals 1 + D u
    psi = np.linspace(0.0, 2 * np.pi, 97)
    paper = np.array(
        [
            1.0
            + sum(
                a * np.sin(n * psi + np.deg2rad(p))
                for a, p, n in zip(amp[i], phase[i], layout.all_harmonics, strict=True)
                if not np.isnan(a)
            )
            for i in range(2)
        ]
    )
    assert np.allclose(1.0 + layout.delta_matrix(psi) @ u, paper, atol=1e-14)


def test_schedule_and_delta_matrix_agree_with_stiffness_schedule():
    layout = ControlInputs.from_mapping({"lag": [2, 3], "torsion": [3]})
    u = RNG.normal(size=layout.size)
    psi = np.linspace(0.0, 2 * np.pi, 50)
    schedule = layout.schedule(u)
    assert np.allclose(layout.delta_matrix(psi) @ u, schedule.delta(psi)[1:], atol=1e-14)
    assert np.allclose(schedule.delta(psi)[0], 0.0)  # flap not controlled


@pytest.mark.parametrize(
    ("inputs", "message"),
    [
        ({}, "non-empty"),
        ({"flapp": [2]}, "flapp"),
        ({"flap": [0]}, r"inputs\['flap'\]"),
        ({"flap": [2, 2]}, "distinct"),
        ({"lag": []}, r"inputs\['lag'\]"),
        ({"lag": [2.5]}, r"inputs\['lag'\]"),
    ],
)
def test_bad_inputs_name_the_field(inputs, message):
    with pytest.raises(InputError, match=message):
        ControlInputs.from_mapping(inputs)


def test_input_vector_of_the_wrong_size():
    with pytest.raises(InputError, match="expected 4 finite values"):
        ControlInputs.from_mapping({"flap": [2, 3]}).schedule(np.zeros(3))
