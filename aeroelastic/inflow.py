"""Rotor inflow models behind one interface: uniform (Glauert) and linear (Drees).

The inflow ratio λ(ψ, r) is the air velocity down through the rotor disk in units of ΩR, the
free-stream part μ tan α plus the induced part λ_i. Every model is used the same way::

    model.update(InflowState(thrust_coefficient=ct, advance_ratio=mu, disk_angle=alpha))
    lam = model.inflow(psi, r)          # (Nψ, Nr), positive down

``update`` takes what the current iterate of the rotor solution knows (thrust, flight state,
and the bound circulation Γ(ψ, r) for a wake model) and does the model's work (momentum
iteration here; wake relaxation for the free wake of the next issue); ``inflow`` is then a cheap
evaluation on any (ψ, r) grid. ψ follows ARCHITECTURE.md: ψ = 0 aft, 90° advancing, so ψ = 180°
is the front of the disk.

Sign of the disk angle: α > 0 when the disk is tilted forward (nose down), the forward-flight
attitude, so that the free stream passes down through it and μ tan α adds to λ.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from aeroelastic.errors import ConvergenceError
from wake.errors import MomentumInflowError
from wake.inflow import glauert_inflow as momentum_induced_inflow


class InflowConvergenceError(ConvergenceError):
    """The momentum-theory iteration for the inflow did not converge."""


@dataclass(frozen=True)
class InflowState:
    """What an inflow model is updated with (nondimensional).

    Parameters
    ----------
    thrust_coefficient : float
        C_T = T / (ρ π R² (ΩR)²), positive up (along the shaft).
    advance_ratio : float
        μ = V cos α / (ΩR) ≥ 0.
    disk_angle : float
        α (rad), positive for a forward (nose-down) tilt; |α| < π/2.
    circulation : ndarray, shape (Nψ, Nr), optional
        Bound circulation Γ/(ΩR²) of the reference blade on the grid (``psi``, ``r``); unused by
        the momentum models, the input of the free wake.
    psi, r : ndarray, optional
        Grid of ``circulation`` (rad; r/R).
    """

    thrust_coefficient: float
    advance_ratio: float
    disk_angle: float = 0.0
    circulation: np.ndarray | None = None
    psi: np.ndarray | None = None
    r: np.ndarray | None = None

    def __post_init__(self):
        if not np.isfinite(self.thrust_coefficient) or abs(self.thrust_coefficient) > 0.1:
            raise ValueError(
                "thrust_coefficient must be finite with |C_T| ≤ 0.1, "
                f"got {self.thrust_coefficient!r}"
            )
        if not (np.isfinite(self.advance_ratio) and 0.0 <= self.advance_ratio <= 1.0):
            raise ValueError(f"advance_ratio must be in [0, 1], got {self.advance_ratio!r}")
        if not (np.isfinite(self.disk_angle) and abs(self.disk_angle) < 0.5 * np.pi):
            raise ValueError(f"disk_angle must be in (−π/2, π/2) rad, got {self.disk_angle!r}")


def glauert_inflow(
    thrust_coefficient, advance_ratio, disk_angle=0.0, *, tol=1e-13, max_iterations=50
):
    """Total inflow λ = μ tan α + λ_i of Glauert's momentum theory.

    λ_i is :func:`wake.inflow.glauert_inflow` (Newton's method, signed C_T); this adds the
    free-stream part and reports a failure as :class:`InflowConvergenceError`.

    Parameters
    ----------
    thrust_coefficient, advance_ratio, disk_angle : float
        C_T, μ, α as in :class:`InflowState`.
    tol : float
        Converged when the Newton step |Δλ| ≤ tol.

    Returns
    -------
    float
        λ (positive down).

    Raises
    ------
    InflowConvergenceError
        Carrying the residual history (e.g. deep in the vortex-ring state where momentum
        theory has no solution).
    """
    state = InflowState(thrust_coefficient, advance_ratio, disk_angle)
    ct, mu, alpha = state.thrust_coefficient, state.advance_ratio, state.disk_angle
    try:
        induced = momentum_induced_inflow(ct, mu, alpha, tol, max_iterations)
    except MomentumInflowError as exc:
        raise InflowConvergenceError(
            f"Glauert inflow did not converge for C_T={ct}, μ={mu}, α={alpha}",
            exc.iterations,
            exc.residual_history,
        ) from exc
    return float(mu * np.tan(alpha) + induced)


def drees_coefficients(advance_ratio, inflow_ratio):
    """Drees's linear-inflow gradients (k_x, k_y).

    k_x = (4/3)(1 − cos χ − 1.8μ²)/sin χ and k_y = −2μ, with the wake skew angle
    χ = atan(μ/λ). Written as k_x = (4/3)[tan(χ/2) − 1.8 μ √(μ² + λ²)] (the same value, as
    (1 − cos χ)/sin χ = tan(χ/2) and μ²/sin χ = μ√(μ² + λ²)), which is regular in hover, where
    k_x = 0.

    Parameters
    ----------
    advance_ratio : float
        μ ≥ 0.
    inflow_ratio : float
        Total inflow λ (positive down).

    Returns
    -------
    (float, float)
        k_x (fore-aft: with ψ = 0 aft, k_x > 0 means more downwash at the rear of the disk) and
        k_y (lateral: k_y < 0, more downwash on the retreating side ψ = 270°).
    """
    mu, lam = float(advance_ratio), float(inflow_ratio)
    chi = np.arctan2(mu, lam)
    kx = (4.0 / 3.0) * (np.tan(0.5 * chi) - 1.8 * mu * np.hypot(mu, lam))
    return float(kx), -2.0 * mu


class InflowModel(ABC):
    """Interface of every inflow model (uniform, Drees, free wake).

    Call :meth:`update` with the current rotor state, then :meth:`inflow` on any grid.
    """

    @abstractmethod
    def update(self, state: InflowState) -> None:
        """Recompute the model for the rotor state (thrust, flight condition, circulation)."""

    @abstractmethod
    def inflow(self, psi, r) -> np.ndarray:
        """Total inflow ratio λ (positive down) on the grid ψ × r.

        Parameters
        ----------
        psi : array_like, shape (Nψ,)
            Azimuth of the blade (rad).
        r : array_like, shape (Nr,)
            Radial stations r/R.

        Returns
        -------
        ndarray, shape (Nψ, Nr)
        """

    def _require_state(self):
        if getattr(self, "state", None) is None:
            raise RuntimeError(f"{type(self).__name__}.update(state) must be called before inflow")


class UniformInflow(InflowModel):
    """Uniform inflow of Glauert's momentum theory over the whole disk.

    After :meth:`update`, ``total`` holds λ and ``induced`` holds λ_i = λ − μ tan α.
    """

    def __init__(self):
        self.state: InflowState | None = None
        self.total = np.nan
        self.induced = np.nan

    def update(self, state: InflowState) -> None:
        self.state = state
        self.total = glauert_inflow(state.thrust_coefficient, state.advance_ratio, state.disk_angle)
        self.induced = self.total - state.advance_ratio * np.tan(state.disk_angle)

    def inflow(self, psi, r) -> np.ndarray:
        self._require_state()
        psi, r = np.atleast_1d(psi), np.atleast_1d(r)
        return np.full((psi.size, r.size), self.total)


class DreesInflow(UniformInflow):
    """Linear inflow of Drees: λ = μ tan α + λ_i0 (1 + k_x r cos ψ + k_y r sin ψ).

    λ_i0 is Glauert's uniform induced inflow; the gradients multiply the induced part only, the
    free-stream part μ tan α being uniform. k_x, k_y from :func:`drees_coefficients` with the
    total uniform λ; after :meth:`update` they are the attributes ``kx``, ``ky``.
    """

    def __init__(self):
        super().__init__()
        self.kx = np.nan
        self.ky = np.nan

    def update(self, state: InflowState) -> None:
        super().update(state)
        self.kx, self.ky = drees_coefficients(state.advance_ratio, self.total)

    def inflow(self, psi, r) -> np.ndarray:
        self._require_state()
        psi, r = np.atleast_1d(psi)[:, None], np.atleast_1d(r)[None, :]
        free = self.state.advance_ratio * np.tan(self.state.disk_angle)
        return free + self.induced * (1.0 + self.kx * r * np.cos(psi) + self.ky * r * np.sin(psi))
