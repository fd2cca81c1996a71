"""Periodic response of M q'' = F(ψ, q, q') by time integration: the cross-check of the TFE.

Two routes to the same periodic orbit, both on the first-order form y = (q, q'),
y' = (q', M⁻¹F):

- :func:`march_to_periodic` integrates revolution after revolution with
  ``scipy.integrate.solve_ivp`` until the state at ψ = 2πk repeats (the transient decays at the
  rate of the least-damped mode, so lightly damped systems need many revolutions);
- :func:`shoot_periodic` solves the periodicity condition y(2π; y₀) − y₀ = 0 by Newton's method,
  with the monodromy matrix ∂y(2π)/∂y₀ from forward differences; the 2n + 1 trajectories of one
  Newton step are integrated together as one stacked system, so the step-size control sees all.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from aeroelastic.errors import ResponseConvergenceError
from aeroelastic.response.temporal_fe import TWO_PI, SecondOrderSystem


@dataclass
class MarchingSolution:
    """Periodic orbit from time integration.

    Attributes
    ----------
    initial_state : ndarray, shape (2n,)
        (q, q') at ψ = 0 on the periodic orbit.
    revolutions : int
        Revolutions integrated (marching) or Newton iterations (shooting).
    periodicity_history : list of float
        ‖y(2π) − y(0)‖∞ after each revolution / Newton iterate.
    """

    system: SecondOrderSystem
    initial_state: np.ndarray
    revolutions: int
    periodicity_history: list = field(default_factory=list)
    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12

    def evaluate(self, psi):
        """q, q', q'' at azimuths ``psi`` (rad, taken modulo 2π), each (Nt, n).

        Integrates the periodic orbit once more from ψ = 0 with dense output; q'' is M⁻¹F.
        """
        psi = np.mod(np.atleast_1d(np.asarray(psi, dtype=float)), TWO_PI)
        n = self.system.n_dof
        result = _integrate(
            self.system, self.initial_state, self.method, self.rtol, self.atol, dense=True
        )
        y = result.sol(psi).T
        q, qd = y[:, :n], y[:, n:]
        qdd = np.linalg.solve(self.system.mass, self.system.force(psi, q, qd).T).T
        return q, qd, qdd

    def harmonics(self, n_harmonics: int, n_points: int = 256) -> np.ndarray:
        """Fourier coefficients of q, shape (n_harmonics + 1, 2, n), as in the TFE solution.

        The periodic orbit is smooth, so the trapezoidal rule on ``n_points`` equally spaced
        azimuths converges spectrally.
        """
        if n_points <= 2 * n_harmonics:
            raise ValueError(f"n_points must exceed 2*n_harmonics = {2 * n_harmonics}")
        psi = TWO_PI * np.arange(n_points) / n_points
        q, _, _ = self.evaluate(psi)
        k = np.arange(n_harmonics + 1)[:, None]
        basis = np.stack([np.cos(k * psi), np.sin(k * psi)], axis=1)
        coeffs = np.einsum("kpt,tn->kpn", basis, q) * (2.0 / n_points)
        coeffs[0] *= 0.5
        return coeffs


def _first_order(system: SecondOrderSystem, copies: int):
    """Right-hand side of the stacked first-order system, ``copies`` trajectories at once."""
    n = system.n_dof
    minv = np.linalg.inv(system.mass)

    def rhs(psi, y):
        y = y.reshape(copies, 2 * n)
        q, qd = y[:, :n], y[:, n:]
        force = np.asarray(system.force(np.full(copies, psi), q, qd), dtype=float)
        return np.concatenate([qd, force @ minv.T], axis=1).ravel()

    return rhs


def _integrate(system, y0, method, rtol, atol, dense=False):
    y0 = np.asarray(y0, dtype=float)
    copies = y0.size // (2 * system.n_dof)
    result = solve_ivp(
        _first_order(system, copies),
        (0.0, TWO_PI),
        y0.ravel(),
        method=method,
        rtol=rtol,
        atol=atol,
        dense_output=dense,
    )
    if not result.success:
        raise ResponseConvergenceError(f"solve_ivp failed: {result.message}", 0, [np.nan])
    return result


def _initial_state(system, initial_state):
    if initial_state is None:
        return np.zeros(2 * system.n_dof)
    y0 = np.asarray(initial_state, dtype=float).ravel()
    if y0.size != 2 * system.n_dof:
        raise ValueError(f"initial_state must have 2n = {2 * system.n_dof} entries, got {y0.size}")
    return y0


def march_to_periodic(
    system: SecondOrderSystem,
    initial_state=None,
    *,
    tol: float = 1e-9,
    max_revolutions: int = 200,
    method: str = "DOP853",
    rtol: float = 1e-11,
    atol: float = 1e-13,
) -> MarchingSolution:
    """Integrate revolution after revolution until the state at ψ = 0 repeats.

    Parameters
    ----------
    system : SecondOrderSystem
    initial_state : array_like, shape (2n,), optional
        (q, q') at ψ = 0 to start from; default zero.
    tol : float
        Periodic when ‖y(2π) − y(0)‖∞ ≤ tol·max(1, ‖y‖∞) over one revolution.
    max_revolutions : int
        Revolutions before :class:`ResponseConvergenceError`.
    method, rtol, atol
        Passed to ``solve_ivp``; the defaults keep the integration error well below ``tol``.

    Raises
    ------
    ResponseConvergenceError
        Not periodic after ``max_revolutions`` (e.g. an unstable or very lightly damped mode);
        carries the periodicity history.
    """
    y = _initial_state(system, initial_state)
    history = []
    for revolution in range(1, max_revolutions + 1):
        y_end = _integrate(system, y, method, rtol, atol).y[:, -1]
        history.append(float(np.max(np.abs(y_end - y))))
        y = y_end
        if history[-1] <= tol * max(1.0, float(np.max(np.abs(y)))):
            return MarchingSolution(system, y, revolution, history, method, rtol, atol)
        if not np.all(np.isfinite(y)):
            break
    raise ResponseConvergenceError(
        f"time marching not periodic to tol={tol:g}", len(history), history
    )


def shoot_periodic(
    system: SecondOrderSystem,
    initial_state=None,
    *,
    tol: float = 1e-10,
    max_iterations: int = 20,
    method: str = "DOP853",
    rtol: float = 1e-12,
    atol: float = 1e-14,
    perturbation: float = 1e-6,
) -> MarchingSolution:
    """Periodic orbit by shooting: Newton on y(2π; y₀) − y₀ = 0.

    Parameters
    ----------
    system : SecondOrderSystem
    initial_state : array_like, shape (2n,), optional
        Starting guess of (q, q') at ψ = 0; default zero.
    tol : float
        Converged when ‖y(2π) − y₀‖∞ ≤ tol·max(1, ‖y₀‖∞).
    max_iterations : int
        Newton iterations before :class:`ResponseConvergenceError`.
    perturbation : float
        Forward-difference step of the monodromy matrix, relative to max(1, |y₀ⱼ|); its error
        only slows Newton (the residual itself is integrated without it).

    Raises
    ------
    ResponseConvergenceError
        If the periodicity condition is not met, or the monodromy matrix has an eigenvalue at 1
        (a neutrally stable mode makes the periodic orbit non-unique).
    """
    y0 = _initial_state(system, initial_state)
    m = y0.size
    history = []
    for iteration in range(1, max_iterations + 1):
        steps = perturbation * np.maximum(1.0, np.abs(y0))
        stacked = np.vstack([y0, y0 + np.diag(steps)])  # (m + 1, m)
        ends = _integrate(system, stacked, method, rtol, atol).y[:, -1].reshape(m + 1, m)
        defect = ends[0] - y0
        history.append(float(np.max(np.abs(defect))))
        if history[-1] <= tol * max(1.0, float(np.max(np.abs(y0)))):
            return MarchingSolution(system, y0, iteration, history, method, rtol, atol)
        monodromy = ((ends[1:] - ends[0]) / steps[:, None]).T  # [i, j] = ∂y_i(2π)/∂y0_j
        try:
            y0 = y0 - np.linalg.solve(monodromy - np.eye(m), defect)
        except np.linalg.LinAlgError as err:
            raise ResponseConvergenceError(
                "shooting: monodromy − I is singular (neutrally stable mode)", iteration, history
            ) from err
    raise ResponseConvergenceError(
        f"shooting did not meet periodicity tol={tol:g}", max_iterations, history
    )
