"""Fourier harmonics of periodic signals sampled uniformly over one revolution.

Convention (docs/conventions.md): f(ψ) = f₀ + Σₙ [f_nc cos nψ + f_ns sin nψ], stored as a real
array with a ``part`` axis (cos, sin); the sin part of harmonic 0 is zero.
"""

import numpy as np


def uniform_azimuths(n_psi):
    """Azimuths ψ_j = 2πj/n_psi, j = 0 … n_psi − 1 (rad), shape (n_psi,)."""
    return 2.0 * np.pi * np.arange(n_psi) / n_psi


def harmonics(samples, n_max, axis=0):
    """Cosine and sine coefficients of a periodic signal.

    Parameters
    ----------
    samples : ndarray
        Values at ψ_j = 2πj/N along ``axis`` (N samples over one revolution, endpoint excluded).
    n_max : int
        Highest harmonic returned; must be below N/2 so that it is resolved without aliasing.
    axis : int
        Azimuth axis of ``samples``.

    Returns
    -------
    ndarray
        Shape (n_max + 1, 2, *rest): [n, 0] the cos part f_nc, [n, 1] the sin part f_ns, where rest
        is the shape of ``samples`` without ``axis``. Row 0 holds (f₀, 0).
    """
    samples = np.moveaxis(np.asarray(samples, dtype=float), axis, 0)
    n_psi = samples.shape[0]
    if not 0 <= n_max < n_psi / 2:
        raise ValueError(f"n_max = {n_max} must be in [0, {n_psi / 2}) for {n_psi} samples")
    spectrum = np.fft.rfft(samples, axis=0)[: n_max + 1] * (2.0 / n_psi)
    out = np.empty((n_max + 1, 2, *samples.shape[1:]))
    out[:, 0] = spectrum.real
    out[:, 1] = -spectrum.imag
    out[0, 0] *= 0.5
    out[0, 1] = 0.0
    return out


def amplitude(coefficients):
    """Amplitude √(f_nc² + f_ns²) from an array whose axis 1 is the (cos, sin) part."""
    return np.hypot(coefficients[:, 0], coefficients[:, 1])


def synthesize(coefficients, psi):
    """Evaluate Σₙ f_nc cos nψ + f_ns sin nψ (n from 0) at azimuths ``psi``.

    Parameters
    ----------
    coefficients : ndarray
        Shape (n_max + 1, 2, *rest), as returned by :func:`harmonics`.
    psi : ndarray
        Azimuths (rad), shape (Nψ,).

    Returns
    -------
    ndarray
        Shape (Nψ, *rest).
    """
    n = np.arange(coefficients.shape[0])
    phase = np.outer(psi, n)
    return np.tensordot(np.cos(phase), coefficients[:, 0], axes=1) + np.tensordot(
        np.sin(phase), coefficients[:, 1], axes=1
    )
