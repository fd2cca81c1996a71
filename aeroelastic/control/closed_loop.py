"""Closed-loop adaptive multicyclic control: the discrete-time controller of flight-test HHC.

Johnson (1982, NASA TP-1996) and Shaw et al. (1989, JAHS 34(1)): each step k the plant,
under the inputs a_k = u_k + d_k (the controller's u_k and a dither d_k, zero unless asked
for, below), returns the measured outputs z_k; the controller

1. updates its estimate of T from Δa_k = a_k − a_{k−1}, Δz_k = z_k − z_{k−1}
   (:class:`~aeroelastic.control.identification.TransferKalmanFilter`; or keeps T fixed);
2. computes the optimum of the linear model about the current point (Eq. 11),
   u*_k = −(TᵀW_zT + W_u)⁻¹ TᵀW_z (z_k − T a_k) (:func:`~aeroelastic.control.law.optimal_input`),
   i.e. the optimum for the current estimate of the uncontrolled z_0 = z_k − T a_k;
3. moves part of the way there: u_{k+1} = (1 − α) u_k + α u*_k.

With the exact T on a linear plant u*_k is the optimum u* at every step, so
u_k − u* = (1 − α)^k (u_0 − u*): geometric convergence at the rate 1 − α. The relaxation
α < 1 trades speed for robustness: with a fixed estimate T̂ on a linear plant the iteration
matrix is (1 − α) I − α G (T − T̂), G = (T̂ᵀW_zT̂ + W_u)⁻¹ T̂ᵀW_z; for W_u = 0 it is I − α G T,
stable while the eigenvalues of G T (T̂⁺T) lie in the disc of radius 1/α about 1/α. A T̂ half
the size of T (G T = 2 I) oscillates undamped at α = 1 and converges at the rate 0 at α = 0.5.
Identification needs excitation: near convergence the controller's own steps Δu_k shrink
below what the plant's scatter lets the filter learn from (its dead zone), and steps that all
point one way leave T unknown across them. A **dither** d_k (:class:`Dither`, random signs of a
stated amplitude, zero mean, independent between steps) is then added to the input the plant
sees, a_k = u_k + d_k, as flight-test identification does; the filter learns from Δa_k, the
controller uses z_k − T̂ a_k as its estimate of z_0. With the exact T on a linear plant the
dither leaves u_k untouched (z_k − T a_k = z_0 still) and adds T d_k to z_k: the price in J_z
is E[d_kᵀ TᵀW_zT d_k] = Σ_j a_j² (TᵀW_zT)_jj.
The plant is a callable ``plant(u, step)``
(:mod:`aeroelastic.control.plants`): for the rotor, the quasi-static trimmed periodic solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aeroelastic.control.law import (
    optimal_input,
    perturbed_inputs,
    quadratic_index,
    transfer_matrix,
)
from aeroelastic.errors import InputError

#: Default relaxation α: half the way to the current optimum each step. On the exact linear
#: model the error halves per step (1e-3 in 10 steps); a fixed T̂ = c T converges for any
#: c > α/2 = 0.25 (real eigenvalues of T̂⁺T in (0, 2/α) = (0, 4)), where α = 1 needs c > 0.5.
DEFAULT_ALPHA = 0.5


@dataclass
class LoopHistory:
    """What the closed loop did, step by step (k = 0 … steps).

    Attributes
    ----------
    u : ndarray, shape (n_k, n_u)
        The controller's input at step k (u_0 the start); the plant saw u + dither.
    u_star : ndarray, shape (n_k, n_u)
        Optimum of the linear model at step k (the target of the next update).
    z, z_measured : ndarray, shape (n_k, n_z)
        The plant's output at step k, and what the controller measured (with noise).
    transfer : ndarray, shape (n_k, n_z, n_u)
        T estimate used at step k (after that step's update).
    dither : ndarray, shape (n_k, n_u)
        Dither added at step k: the plant saw u_k + dither_k (zero without a dither).
    """

    u: np.ndarray
    u_star: np.ndarray
    z: np.ndarray
    z_measured: np.ndarray
    transfer: np.ndarray
    dither: np.ndarray

    def indices(self, output_weight, input_weight):
        """J_z (true), J_z (measured) and J_u per step, each shape (n_k,).

        J_u is that of the input the plant saw, u + dither: the dither is actuation too.
        """
        return (
            quadratic_index(self.z, output_weight),
            quadratic_index(self.z_measured, output_weight),
            quadratic_index(self.u + self.dither, input_weight),
        )


#: Largest seed: numpy's generators take any integer >= 0, netCDF attributes hold int64.
MAX_SEED = 2**63 - 1


def check_seed(seed, name="seed"):
    """A generator seed, an integer in [0, :data:`MAX_SEED`] (``name`` for the message)."""
    integer = isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)
    if not (integer and 0 <= seed <= MAX_SEED):
        raise InputError(f"{name} = {seed!r}: must be an integer in [0, 2**63 - 1]")
    return int(seed)


@dataclass(frozen=True)
class Dither:
    """Persistent excitation for the identification: d_k = a ∘ s_k, s_k random signs (±1).

    The signs of step k come from ``numpy.random.default_rng((seed, k))``, so a run is
    reproducible and a step's dither does not depend on the steps before it; d_0 = 0 (the
    loop starts from the uncontrolled rotor). Random signs rather than a sinusoid: the steps'
    differences Δd_k have the covariance 2 diag(a²), full rank every step on average, so every
    direction of the input space informs the T estimate, at no mean offset of the input.

    Attributes
    ----------
    amplitude : ndarray, shape (n_u,)
        a ≥ 0 per input (units of u).
    seed : int
    """

    amplitude: np.ndarray
    seed: int = 0

    def __post_init__(self):
        amplitude = np.array(self.amplitude, dtype=float, ndmin=1)
        if amplitude.ndim != 1 or not np.all(np.isfinite(amplitude) & (amplitude >= 0.0)):
            raise InputError(f"dither amplitude {self.amplitude!r}: must be finite and >= 0")
        check_seed(self.seed, "dither seed")
        object.__setattr__(self, "amplitude", amplitude)

    def __call__(self, step):
        """d_k, shape (n_u,)."""
        if step == 0:
            return np.zeros_like(self.amplitude)
        signs = np.random.default_rng((int(self.seed), int(step))).integers(
            0, 2, self.amplitude.size
        )
        return self.amplitude * (2.0 * signs - 1.0)

    def index_increase(self, transfer, output_weight):
        """Σ_j a_j² (TᵀW_zT)_jj: the mean rise of J_z the dither causes (exact T, linear plant).

        With ``transfer`` = I and ``output_weight`` = W_u it is the mean rise of J_u,
        Σ_j a_j² W_u,jj (the dither's signs are independent of u and of each other).
        """
        t = np.asarray(transfer, dtype=float)
        return float(np.einsum("j,ij,ik,kj->", self.amplitude**2, t, output_weight, t))


def check_alpha(alpha):
    """The relaxation α, a number in (0, 1]."""
    ok = isinstance(alpha, (int, float)) and not isinstance(alpha, bool) and math.isfinite(alpha)
    if not (ok and 0.0 < alpha <= 1.0):
        raise InputError(f"alpha = {alpha!r}: must be in (0, 1] (relaxation of the input update)")
    return float(alpha)


def check_steps(steps):
    """The number of control updates, an integer >= 1."""
    if not isinstance(steps, (int, np.integer)) or isinstance(steps, bool) or steps < 1:
        raise InputError(f"steps = {steps!r}: must be an integer >= 1")
    return int(steps)


def run_closed_loop(
    plant,
    transfer,
    output_weight,
    input_weight,
    steps,
    alpha=DEFAULT_ALPHA,
    *,
    u0=None,
    estimator=None,
    measurement=None,
    dither=None,
    callback=None,
):
    """Run the adaptive controller for ``steps`` updates.

    Parameters
    ----------
    plant : callable
        ``plant(u, step) -> z`` (n_z,): the output under the input u at step k.
    transfer : ndarray, shape (n_z, n_u)
        The initial T (kept fixed when ``estimator`` is None).
    output_weight, input_weight : ndarray
        W_z (n_z, n_z) and W_u (n_u, n_u) of J = zᵀW_z z + uᵀW_u u.
    steps : int
        Control updates; the plant is called steps + 1 times (k = 0 … steps).
    alpha : float
        Relaxation α in (0, 1].
    u0 : ndarray, shape (n_u,), optional
        Starting input; default zero (the uncontrolled rotor).
    estimator : TransferKalmanFilter, optional
        On-line identification of T, started from ``transfer``'s value; None keeps T fixed.
    measurement : callable, optional
        ``measurement(z) -> z_measured`` (e.g. :class:`MeasurementNoise`); default exact.
    dither : Dither, optional
        Excitation added to the plant's input (module docstring); default none.
    callback : callable, optional
        ``callback(k, history_so_far)`` after each step (progress, logging).

    Returns
    -------
    LoopHistory
    """
    transfer = np.array(transfer, dtype=float)
    n_z, n_u = transfer.shape
    steps, alpha = check_steps(steps), check_alpha(alpha)
    u = np.zeros(n_u) if u0 is None else np.array(u0, dtype=float)
    if u.shape != (n_u,):
        raise InputError(f"u0: expected {n_u} values, got shape {u.shape}")
    if estimator is not None and estimator.estimate.shape != transfer.shape:
        raise InputError("estimator: its T has another shape than the initial T")
    if dither is not None and dither.amplitude.shape != (n_u,):
        raise InputError(f"dither: expected {n_u} amplitudes, got {dither.amplitude.size}")
    rows = {"u": [], "u_star": [], "z": [], "z_measured": [], "transfer": [], "dither": []}
    for k in range(steps + 1):
        d = np.zeros(n_u) if dither is None else dither(k)
        applied = u + d
        z = np.asarray(plant(applied, k), dtype=float)
        if z.shape != (n_z,):
            raise InputError(f"plant output at step {k}: shape {z.shape}, expected ({n_z},)")
        measured = z if measurement is None else measurement(z)
        if k > 0 and estimator is not None:
            previous = rows["u"][-1] + rows["dither"][-1]
            transfer = estimator.update(applied - previous, measured - rows["z_measured"][-1])
        u_star = optimal_input(transfer, measured - transfer @ applied, output_weight, input_weight)
        for name, value in zip(rows, (u, u_star, z, measured, transfer, d), strict=True):
            rows[name].append(np.array(value))
        if callback is not None:
            callback(k, rows)
        u = (1.0 - alpha) * u + alpha * u_star
    return LoopHistory(**{name: np.array(values) for name, values in rows.items()})


def transfer_error(estimates, reference):
    """‖T_k − T_ref‖_F / ‖T_ref‖_F per step, shape (n_k,)."""
    reference = np.asarray(reference, dtype=float)
    difference = np.asarray(estimates) - reference
    return np.linalg.norm(difference, axis=(-2, -1)) / np.linalg.norm(reference)


def finite_difference_transfer(plant, u, step, perturbation=0.01, difference="forward"):
    """T of a plant about u at a step, by perturbing each input (as the open loop does).

    Parameters
    ----------
    plant : callable
        ``plant(u, step) -> z``.
    u : ndarray, shape (n_u,)
    step : int
        The step whose condition (flight) the plant is identified in.
    perturbation : float
        Step h (units of u; 0.01 = 1 % of K̄, the open loop's default).
    difference : {"forward", "central"}

    Returns
    -------
    ndarray, shape (n_z, n_u)
    """
    u = np.asarray(u, dtype=float)
    z = np.asarray(plant(u, step), dtype=float)
    points = perturbed_inputs(u, perturbation, difference)
    z_points = [plant(point, step) for point in points]
    return transfer_matrix(z_points, z, perturbation, difference)
