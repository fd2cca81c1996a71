"""Harmonic analysis against signals with known coefficients."""

import numpy as np
import pytest

from aeroelastic.loads.harmonics import amplitude, harmonics, synthesize, uniform_azimuths


def test_recovers_known_coefficients_exactly():
    # A trigonometric polynomial of degree < N/2 is resolved exactly by the DFT: only rounding.
    psi = uniform_azimuths(36)
    signal = 1.5 + 0.3 * np.cos(psi) - 2.0 * np.sin(psi) + 0.7 * np.sin(4 * psi + 0.4)
    c = harmonics(signal, n_max=5)
    assert c[0, 0] == pytest.approx(1.5, abs=1e-14)
    assert c[1, 0] == pytest.approx(0.3, abs=1e-14)
    assert c[1, 1] == pytest.approx(-2.0, abs=1e-14)
    # sin(4ψ + φ) = sin φ cos 4ψ + cos φ sin 4ψ (the Eq. 5 convention of docs/conventions.md)
    assert c[4, 0] == pytest.approx(0.7 * np.sin(0.4), abs=1e-14)
    assert c[4, 1] == pytest.approx(0.7 * np.cos(0.4), abs=1e-14)
    assert amplitude(c)[4] == pytest.approx(0.7, abs=1e-14)
    np.testing.assert_allclose(synthesize(c, psi), signal, atol=1e-13)


def test_trailing_axes_and_axis_argument():
    psi = uniform_azimuths(24)
    signal = np.stack([np.cos(2 * psi), 3 * np.sin(3 * psi)], axis=1)  # (Nψ, 2)
    c = harmonics(signal.T, n_max=4, axis=1)
    assert c.shape == (5, 2, 2)
    assert c[2, 0, 0] == pytest.approx(1.0, abs=1e-14)
    assert c[3, 1, 1] == pytest.approx(3.0, abs=1e-14)


def test_rejects_unresolved_harmonic():
    with pytest.raises(ValueError, match="n_max"):
        harmonics(np.zeros(8), n_max=4)
