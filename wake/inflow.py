"""The free stream and the wake's inflow at the blade stations.

Inflow ratios are positive down through the disk. All geometry is in the hub (disk) frame,
x aft, y starboard, z up along the shaft. The disk angle α_d is positive nose-down (forward
tilt, as in trimmed forward flight): the relative wind, blowing aft, then crosses the disk from
above, V∞ = (μ, 0, −μ tan α_d) ΩR, with μ = V cos α_d/ΩR the advance ratio. The total inflow is
λ = λ_i + μ tan α_d (Leishman, *Principles of Helicopter Aerodynamics*, 2006, Eq. 2.123).
"""

import numpy as np


def free_stream(mu, alpha_disk):
    """Free-stream velocity in the hub frame, units of ΩR, shape (3,)."""
    return np.array([mu, 0.0, -mu * np.tan(alpha_disk)])


def station_points(psi, r):
    """Blade-0 aerodynamic stations on the lifting line at each azimuth, shape (n_psi, n_r, 3)."""
    return r[None, :, None] * np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], -1)[:, None]


def to_blade_grid(psi_wake, values, psi_blade):
    """Periodic linear interpolation in azimuth of ``values`` (n_psi_wake, n_r) to ``psi_blade``."""
    return np.stack(
        [np.interp(psi_blade, psi_wake, column, period=2 * np.pi) for column in values.T], axis=1
    )
