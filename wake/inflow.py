"""Inflow: Glauert's momentum theory (start and reference) and the wake's inflow at the blade.

Inflow ratios are positive down through the disk. All geometry is in the hub (disk) frame,
x aft, y starboard, z up along the shaft. The disk angle α_d is positive nose-down (forward
tilt, as in trimmed forward flight): the relative wind, blowing aft, then crosses the disk from
above, V∞ = (μ, 0, −μ tan α_d) ΩR, with μ = V cos α_d/ΩR the advance ratio. The total inflow is
λ = λ_i + μ tan α_d (Leishman, *Principles of Helicopter Aerodynamics*, 2006, Eq. 2.123).
"""

import numpy as np

from wake.errors import MomentumInflowError, check_range


def free_stream(mu, alpha_disk):
    """Free-stream velocity in the hub frame, units of ΩR, shape (3,)."""
    return np.array([mu, 0.0, -mu * np.tan(alpha_disk)])


def glauert_inflow(ct, mu, alpha_disk, tolerance=1e-13, max_iterations=50):
    """Uniform induced inflow of Glauert's momentum theory (the one solver of the project).

    Solves λ_i = C_T / (2 √(μ² + λ²)), λ = λ_i + μ tan α_d, by Newton's method. The residual
    f(λ_i) has f' = 1 + C_T λ / (2 (μ² + λ²)^{3/2}) ≥ 1 wherever C_T λ ≥ 0, so Newton from the
    hover value √(|C_T|/2) (signed as C_T) converges monotonically there; the steps are limited
    to half of |λ| + μ to stay out of the μ = λ = 0 singularity.

    Parameters
    ----------
    ct : float
        Thrust coefficient, positive up, [-0.1, 0.1] (negative: the induced flow is upward).
    mu : float
        Advance ratio, [0, 1].
    alpha_disk : float
        Disk angle, rad, positive nose-down (forward tilt), (-π/2, π/2).
    tolerance : float
        Converged when the Newton step |Δλ_i| ≤ tolerance.

    Returns
    -------
    float
        λ_i, positive down.

    Raises
    ------
    MomentumInflowError
        With the residual history (e.g. deep in the vortex-ring state, where momentum theory
        has no solution).
    """
    check_range("ct", ct, -0.1, 0.1)
    check_range("mu", mu, 0.0, 1.0)
    check_range("alpha_disk", alpha_disk, -np.pi / 2, np.pi / 2, low_open=True, high_open=True)
    if ct == 0.0:
        return 0.0
    through = mu * np.tan(alpha_disk)  # free-stream part of the inflow
    lam_i = float(np.copysign(np.sqrt(abs(ct) / 2.0), ct))
    history = []
    for _ in range(max_iterations):
        total = lam_i + through
        root = np.hypot(mu, total)
        residual = lam_i - ct / (2.0 * root)
        history.append(abs(float(residual)))
        slope = 1.0 + ct * total / (2.0 * root**3)
        step = -residual / slope if slope > 0.0 else -residual
        limit = 0.5 * (abs(total) + mu)
        step = float(np.clip(step, -limit, limit))
        lam_i += step
        if abs(step) <= tolerance:
            return float(lam_i)
    raise MomentumInflowError(
        f"Glauert inflow did not converge for ct = {ct}, mu = {mu}, alpha_disk = {alpha_disk}",
        max_iterations,
        history,
    )


def station_points(psi, r):
    """Blade-0 aerodynamic stations on the lifting line at each azimuth, shape (n_psi, n_r, 3)."""
    return r[None, :, None] * np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], -1)[:, None]


def to_blade_grid(psi_wake, values, psi_blade):
    """Periodic linear interpolation in azimuth of ``values`` (n_psi_wake, n_r) to ``psi_blade``."""
    return np.stack(
        [np.interp(psi_blade, psi_wake, column, period=2 * np.pi) for column in values.T], axis=1
    )
