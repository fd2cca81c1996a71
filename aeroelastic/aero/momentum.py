"""Glauert's momentum theory: the uniform inflow of a rotor disk (the one solver of the project).

Inflow ratios are in units of ΩR, positive down through the disk. The disk angle α is positive
nose-down (forward tilt, as in trimmed forward flight), so that the free stream crosses the disk
from above and adds μ tan α to the inflow: λ = λ_i + μ tan α, with μ = V cos α / ΩR
(Leishman, *Principles of Helicopter Aerodynamics*, 2006, Eq. 2.123). The momentum models, the
trim's starting point and the free wake's starting geometry all use :func:`glauert_inflow`.
"""

from __future__ import annotations

import math

import numpy as np

from aeroelastic.errors import InflowConvergenceError


def check_momentum_state(thrust_coefficient, advance_ratio, disk_angle):
    """Raise ValueError naming the input unless C_T, μ, α are inside momentum theory's range.

    Parameters
    ----------
    thrust_coefficient : float
        C_T = T / (ρ π R² (ΩR)²), positive up; allowed |C_T| ≤ 0.1 (ten times a heavy rotor's).
    advance_ratio : float
        μ, allowed [0, 1].
    disk_angle : float
        α (rad), allowed (−π/2, π/2): the disk edge-on to the flow at the ends.
    """
    if not (math.isfinite(thrust_coefficient) and abs(thrust_coefficient) <= 0.1):
        raise ValueError(
            f"thrust_coefficient = {thrust_coefficient!r}: must be finite with |C_T| ≤ 0.1"
        )
    if not (math.isfinite(advance_ratio) and 0.0 <= advance_ratio <= 1.0):
        raise ValueError(f"advance_ratio = {advance_ratio!r}: must be in [0, 1]")
    if not (math.isfinite(disk_angle) and abs(disk_angle) < 0.5 * np.pi):
        raise ValueError(f"disk_angle = {disk_angle!r}: must be in (−π/2, π/2) rad")


def glauert_induced_inflow(ct, mu, alpha_disk, tolerance=1e-13, max_iterations=50):
    """Uniform induced inflow λ_i of Glauert's momentum theory.

    Solves λ_i = C_T / (2 √(μ² + λ²)), λ = λ_i + μ tan α, by Newton's method. The residual
    f(λ_i) has f' = 1 + C_T λ / (2 (μ² + λ²)^{3/2}) ≥ 1 wherever C_T λ ≥ 0, so Newton from the
    hover value √(|C_T|/2) (signed as C_T) converges monotonically there; the steps are limited
    to half of |λ| + μ to stay out of the μ = λ = 0 singularity.

    Parameters
    ----------
    ct, mu, alpha_disk : float
        C_T (negative: the induced flow is upward), μ, α (rad), as in
        :func:`check_momentum_state`.
    tolerance : float
        Converged when the Newton step |Δλ_i| ≤ tolerance.
    max_iterations : int

    Returns
    -------
    float
        λ_i, positive down.

    Raises
    ------
    ValueError
        For an input outside its range (named).
    InflowConvergenceError
        With the residual history (e.g. deep in the vortex-ring state, where momentum theory
        has no solution).
    """
    check_momentum_state(ct, mu, alpha_disk)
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
    raise InflowConvergenceError(
        f"Glauert inflow did not converge for C_T = {ct}, mu = {mu}, alpha = {alpha_disk}",
        max_iterations,
        history,
    )


def glauert_inflow(
    thrust_coefficient, advance_ratio, disk_angle=0.0, *, tol=1e-13, max_iterations=50
):
    """Total inflow λ = μ tan α + λ_i of Glauert's momentum theory (:func:`glauert_induced_inflow`).

    Returns
    -------
    float
        λ (positive down).
    """
    induced = glauert_induced_inflow(
        thrust_coefficient, advance_ratio, disk_angle, tol, max_iterations
    )
    return float(advance_ratio * np.tan(disk_angle) + induced)
