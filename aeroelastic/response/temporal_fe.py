"""Periodic response of M q'' = F(ψ, q, q') by temporal finite elements.

Hamilton's weak form over one revolution (Borri 1986; Panda & Chopra, JAHS 1987). For any
periodic variation δq,

    ∫₀^{2π} [δq'ᵀ M q' + δqᵀ F(ψ, q, q')] dψ = 0,

which is M q'' = F after integration by parts; the boundary term [δqᵀ M q'] vanishes because q
and δq are periodic. The revolution is cut into ``n_elements`` equal time elements, each carrying
a Lagrange polynomial of degree ``order`` on Gauss–Lobatto nodes, continuous from element to
element and wrapped (the last node of the last element is the first node of the first), so the
unknowns are the ``n_elements * order`` distinct nodal values of the ``n`` coordinates. The
element integrals use Gauss–Legendre quadrature; F is evaluated once per residual at all
quadrature points of all elements together. Newton's method (optionally modified: the factorised
Jacobian is reused while the residual keeps falling fast) solves the nonlinear algebraic system;
the global Jacobian is assembled from per-element blocks into a sparse matrix (banded plus the
periodic corner block) and factorised by SuperLU.

ψ is the nondimensional time Ωt (rad); q is whatever coordinates the caller uses (modal
amplitudes, flap angle, ...).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from aeroelastic.errors import ResponseConvergenceError

TWO_PI = 2.0 * np.pi

ForceFunction = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
JacobianFunction = Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class SecondOrderSystem:
    """The periodic system M q'' = F(ψ, q, q') shared by the TFE and time-marching solvers.

    Parameters
    ----------
    mass : ndarray, shape (n, n)
        Constant, nonsingular mass matrix M (nondimensional).
    force : callable
        ``force(psi, q, qd) -> F`` with psi (Nt,), q (Nt, n), qd (Nt, n) and F (Nt, n): all
        the generalised forces (aerodynamic, elastic, damping, inertial nonlinear terms),
        2π-periodic in ψ. It must be pointwise: row t of F depends on psi[t], q[t], qd[t]
        only (the solvers stack many states, with repeated ψ, into one call).
    jacobians : callable, optional
        ``jacobians(psi, q, qd) -> (dF/dq, dF/dqd)``, each (Nt, n, n) with ``[t, i, j] =
        ∂F_i/∂q_j``. Without it the solvers use central finite differences (2n extra force
        evaluations per Jacobian, each over all time points at once).
    """

    mass: np.ndarray
    force: ForceFunction
    jacobians: JacobianFunction | None = None

    def __post_init__(self):
        mass = np.atleast_2d(np.asarray(self.mass, dtype=float))
        if mass.ndim != 2 or mass.shape[0] != mass.shape[1]:
            raise ValueError(f"mass must be a square (n, n) matrix, got shape {mass.shape}")
        if not np.all(np.isfinite(mass)):
            raise ValueError("mass contains non-finite entries")
        object.__setattr__(self, "mass", mass)

    @property
    def n_dof(self) -> int:
        """Number of coordinates n."""
        return self.mass.shape[0]

    def evaluate_jacobians(self, psi, q, qd):
        """Return (dF/dq, dF/dqd), each (Nt, n, n), analytic if given else by central differences.

        The finite differences perturb each coordinate at all time points at once and stack the
        2n perturbed states into one force call of 2n·Nt points (F is pointwise in time). The
        step for coordinate j is ε^(1/3)·max(1, max|q_j|) (ε the machine epsilon), the optimum
        of central differences for a force smooth on the scale of its argument.
        """
        if self.jacobians is not None:
            return self.jacobians(psi, q, qd)
        return (
            _central_difference(
                lambda p, x: self.force(p, x, np.tile(qd, (len(x) // len(qd), 1))), psi, q
            ),
            _central_difference(
                lambda p, x: self.force(p, np.tile(q, (len(x) // len(q), 1)), x), psi, qd
            ),
        )


def _central_difference(func, psi, x):
    """Pointwise Jacobian of func(psi, x): (Nt, n) -> (Nt, n), row t depending on x[t] only."""
    nt, n = x.shape
    steps = np.finfo(float).eps ** (1.0 / 3.0) * np.maximum(1.0, np.abs(x).max(axis=0))
    offsets = np.concatenate([np.diag(steps), -np.diag(steps)])  # (2n, n)
    states = (x[None, :, :] + offsets[:, None, :]).reshape(2 * n * nt, n)
    values = np.asarray(func(np.tile(psi, 2 * n), states), dtype=float).reshape(2, n, nt, n)
    # values[0, j] − values[1, j] is the difference for coordinate j: (n_j, Nt, n_i).
    return np.transpose((values[0] - values[1]) / (2.0 * steps[:, None, None]), (1, 2, 0))


def lobatto_nodes(order: int) -> np.ndarray:
    """Gauss–Lobatto–Legendre nodes on [-1, 1], shape (order + 1,), ascending."""
    if order == 1:
        return np.array([-1.0, 1.0])
    interior = np.polynomial.legendre.Legendre.basis(order).deriv().roots()
    return np.concatenate(([-1.0], np.sort(interior.real), [1.0]))


def lagrange_basis(nodes: np.ndarray, x: np.ndarray):
    """Lagrange basis on ``nodes`` and its first two derivatives at the points ``x``.

    Parameters
    ----------
    nodes : ndarray, shape (m,)
        Distinct interpolation nodes.
    x : ndarray, shape (k,)
        Evaluation points.

    Returns
    -------
    values, first, second : ndarray, shape (k, m)
        ``values[i, a]`` = N_a(x_i) and its first and second derivatives in x.
    """
    m = nodes.size
    # Coefficients of each basis polynomial in the monomial basis (m is at most ~10: well posed).
    vander = np.vander(nodes, m, increasing=True)
    coeffs = np.linalg.solve(vander, np.eye(m))  # column a: coefficients of N_a
    powers = np.vander(np.asarray(x, dtype=float), m, increasing=True)  # (k, m)
    k = np.arange(m)
    d1 = np.zeros_like(coeffs)
    d1[:-1] = coeffs[1:] * k[1:, None]
    d2 = np.zeros_like(coeffs)
    d2[:-1] = d1[1:] * k[1:, None]
    return powers @ coeffs, powers @ d1, powers @ d2


@dataclass(frozen=True)
class TemporalMesh:
    """Equal time elements over one revolution with periodic Lagrange interpolation.

    Parameters
    ----------
    n_elements : int
        Number of time elements over 0 ≤ ψ < 2π (≥ 1).
    order : int
        Polynomial degree in each element (1–10); order + 1 Gauss–Lobatto nodes per element.
    n_quadrature : int, optional
        Gauss–Legendre points per element; default order + 2, which integrates the linear
        terms (degree ≤ 2·order plus the periodic coefficients' smooth variation) to well below
        the discretisation error.
    """

    n_elements: int
    order: int
    n_quadrature: int | None = None

    def __post_init__(self):
        if int(self.n_elements) != self.n_elements or self.n_elements < 1:
            raise ValueError(f"n_elements must be an integer ≥ 1, got {self.n_elements!r}")
        if int(self.order) != self.order or not 1 <= self.order <= 10:
            raise ValueError(f"order must be an integer in [1, 10], got {self.order!r}")
        nq = self.order + 2 if self.n_quadrature is None else self.n_quadrature
        if int(nq) != nq or nq < self.order:
            raise ValueError(
                f"n_quadrature must be an integer ≥ order = {self.order}, got {self.n_quadrature!r}"
            )
        object.__setattr__(self, "n_quadrature", int(nq))

    @property
    def h(self) -> float:
        """Element length in ψ (rad)."""
        return TWO_PI / self.n_elements

    @property
    def n_nodes(self) -> int:
        """Distinct nodes over the revolution (the wrap node counted once)."""
        return self.n_elements * self.order

    @property
    def reference_nodes(self) -> np.ndarray:
        """Gauss–Lobatto nodes of one element on [-1, 1], shape (order + 1,)."""
        return lobatto_nodes(self.order)

    @property
    def node_psi(self) -> np.ndarray:
        """Azimuth of the distinct nodes, shape (n_nodes,), in [0, 2π)."""
        xi = self.reference_nodes[:-1]
        starts = self.h * np.arange(self.n_elements)
        return (starts[:, None] + 0.5 * self.h * (xi + 1.0)).ravel()

    @property
    def connectivity(self) -> np.ndarray:
        """Global node index of each element node, shape (n_elements, order + 1), wrapped."""
        local = np.arange(self.order + 1)
        return (self.order * np.arange(self.n_elements)[:, None] + local) % self.n_nodes


@dataclass
class PeriodicSolution:
    """Converged periodic response on a temporal mesh.

    Attributes
    ----------
    mesh : TemporalMesh
    nodal : ndarray, shape (n_nodes, n)
        Values of q at ``mesh.node_psi``.
    iterations : int
        Newton iterations used.
    residual_history : list of float
        Max-norm of the weak-form residual at each iterate, oldest first.
    jacobian_evaluations : int
        How many times the Jacobian was assembled and factorised.
    factorization : scipy.sparse.linalg.SuperLU or None
        The last factorised Jacobian, to pass back to :func:`solve_periodic` (``jacobian=``)
        for a warm start on the same mesh.
    """

    mesh: TemporalMesh
    nodal: np.ndarray
    iterations: int = 0
    residual_history: list = field(default_factory=list)
    jacobian_evaluations: int = 0
    factorization: object = field(default=None, repr=False)

    @property
    def psi(self) -> np.ndarray:
        """Node azimuths (rad), shape (n_nodes,)."""
        return self.mesh.node_psi

    def evaluate(self, psi):
        """q, q', q'' of the element polynomials at arbitrary azimuths.

        Parameters
        ----------
        psi : array_like, shape (Nt,)
            Azimuths (rad), any real values (taken modulo 2π).

        Returns
        -------
        q, qd, qdd : ndarray, shape (Nt, n)
            q'' is the second derivative of the element polynomial, one order less accurate
            than q'; where the forces are known, M⁻¹F(ψ, q, q') is the better acceleration.
        """
        mesh = self.mesh
        psi = np.mod(np.atleast_1d(np.asarray(psi, dtype=float)), TWO_PI)
        element = np.minimum((psi // mesh.h).astype(int), mesh.n_elements - 1)
        xi = 2.0 * (psi - element * mesh.h) / mesh.h - 1.0
        values, first, second = lagrange_basis(mesh.reference_nodes, xi)
        local = self.nodal[mesh.connectivity[element]]  # (Nt, order + 1, n)
        scale = 2.0 / mesh.h
        q = np.einsum("ta,tan->tn", values, local)
        qd = scale * np.einsum("ta,tan->tn", first, local)
        qdd = scale**2 * np.einsum("ta,tan->tn", second, local)
        return q, qd, qdd

    def harmonics(self, n_harmonics: int) -> np.ndarray:
        """Fourier coefficients of q, integrated element by element.

        Parameters
        ----------
        n_harmonics : int
            Highest harmonic kept.

        Returns
        -------
        ndarray, shape (n_harmonics + 1, 2, n)
            ``[k, 0]`` the cos and ``[k, 1]`` the sin coefficient of harmonic k, so that
            q(ψ) = q₀ + Σ_k [q_kc cos kψ + q_ks sin kψ]; ``[0, 0]`` is the mean q₀ and
            ``[0, 1]`` is zero.
        """
        # Gauss points per element enough to integrate polynomial × cos(kψ) to round-off.
        n_points = self.mesh.order + 2 * int(np.ceil(n_harmonics * self.mesh.h)) + 8
        xg, wg = np.polynomial.legendre.leggauss(n_points)
        starts = self.mesh.h * np.arange(self.mesh.n_elements)
        psi = (starts[:, None] + 0.5 * self.mesh.h * (xg + 1.0)).ravel()
        weights = np.tile(0.5 * self.mesh.h * wg, self.mesh.n_elements)
        q, _, _ = self.evaluate(psi)
        k = np.arange(n_harmonics + 1)[:, None]
        basis = np.stack([np.cos(k * psi), np.sin(k * psi)], axis=1)  # (K+1, 2, Nt)
        coeffs = np.einsum("kpt,t,tn->kpn", basis, weights, q) / np.pi
        coeffs[0] *= 0.5
        return coeffs


class _Assembler:
    """Residual and Jacobian of the discrete weak form, vectorised over elements and points."""

    def __init__(self, system: SecondOrderSystem, mesh: TemporalMesh):
        self.system = system
        self.mesh = mesh
        n = system.n_dof
        xg, wg = np.polynomial.legendre.leggauss(mesh.n_quadrature)
        self.values, self.first, _ = lagrange_basis(mesh.reference_nodes, xg)  # (ng, m)
        self.first = self.first * (2.0 / mesh.h)  # d/dψ
        self.weights = 0.5 * mesh.h * wg  # dψ = (h/2) dξ
        starts = mesh.h * np.arange(mesh.n_elements)
        self.psi = (starts[:, None] + 0.5 * mesh.h * (xg + 1.0)).ravel()  # (Ne*ng,)
        self.conn = mesh.connectivity
        # Constant inertia block ∫ N_a' N_b' dψ ⊗ M of every element, (m, n, m, n).
        stiff = np.einsum("g,ga,gb->ab", self.weights, self.first, self.first)
        self.inertia_block = np.einsum("ab,ij->aibj", stiff, system.mass)
        # Sparse pattern: rows and columns of every element block entry.
        m = mesh.order + 1
        dof = self.conn[:, :, None] * n + np.arange(n)  # (Ne, m, n)
        self.rows = np.broadcast_to(dof[:, :, :, None, None], (mesh.n_elements, m, n, m, n))
        self.cols = np.broadcast_to(dof[:, None, None, :, :], (mesh.n_elements, m, n, m, n))
        self.rows = self.rows.ravel()
        self.cols = self.cols.ravel()
        self.size = mesh.n_nodes * n

    def states(self, nodal):
        """ψ, q, q' at all quadrature points, (Ne*ng,), (Ne*ng, n), (Ne*ng, n)."""
        local = nodal[self.conn]  # (Ne, m, n)
        n = nodal.shape[1]
        q = np.einsum("ga,ean->egn", self.values, local).reshape(-1, n)
        qd = np.einsum("ga,ean->egn", self.first, local).reshape(-1, n)
        return self.psi, q, qd

    def residual(self, nodal):
        """Weak-form residual, flattened (n_nodes * n,), and the states it used."""
        psi, q, qd = self.states(nodal)
        ne, ng = self.mesh.n_elements, self.mesh.n_quadrature
        n = nodal.shape[1]
        force = np.asarray(self.system.force(psi, q, qd), dtype=float).reshape(ne, ng, n)
        mqd = (qd @ self.system.mass.T).reshape(ne, ng, n)
        element = np.einsum("g,ga,egn->ean", self.weights, self.first, mqd) + np.einsum(
            "g,ga,egn->ean", self.weights, self.values, force
        )
        out = np.zeros((self.mesh.n_nodes, n))
        np.add.at(out, self.conn, element)
        return out.ravel(), (psi, q, qd)

    def jacobian(self, states):
        """Sparse global Jacobian ∂R/∂(nodal values), CSC, (n_nodes*n, n_nodes*n)."""
        psi, q, qd = states
        ne, ng = self.mesh.n_elements, self.mesh.n_quadrature
        n = q.shape[1]
        dfdq, dfdqd = self.system.evaluate_jacobians(psi, q, qd)
        dfdq = np.asarray(dfdq, dtype=float).reshape(ne, ng, n, n)
        dfdqd = np.asarray(dfdqd, dtype=float).reshape(ne, ng, n, n)
        wn = self.weights[:, None] * self.values  # (ng, m)
        blocks = (
            np.einsum("ga,egij,gb->eaibj", wn, dfdq, self.values)
            + np.einsum("ga,egij,gb->eaibj", wn, dfdqd, self.first)
            + self.inertia_block[None]
        )
        return sp.csc_matrix((blocks.ravel(), (self.rows, self.cols)), shape=(self.size, self.size))


def _initial_nodal(initial, mesh: TemporalMesh, n: int) -> np.ndarray:
    if initial is None:
        return np.zeros((mesh.n_nodes, n))
    if isinstance(initial, PeriodicSolution):
        return initial.evaluate(mesh.node_psi)[0]
    if callable(initial):
        nodal = np.asarray(initial(mesh.node_psi), dtype=float)
    else:
        nodal = np.asarray(initial, dtype=float)
    if nodal.shape != (mesh.n_nodes, n):
        raise ValueError(
            f"initial guess must have shape (n_nodes, n) = {(mesh.n_nodes, n)}, got {nodal.shape}"
        )
    return nodal.copy()


def solve_periodic(
    system: SecondOrderSystem,
    n_elements: int = 8,
    order: int = 4,
    *,
    n_quadrature: int | None = None,
    initial=None,
    tol: float = 1e-10,
    max_iterations: int = 30,
    modified_newton: bool = True,
    contraction: float = 0.1,
    jacobian=None,
) -> PeriodicSolution:
    """Periodic response of ``system`` by temporal finite elements and Newton iterations.

    Parameters
    ----------
    system : SecondOrderSystem
        M q'' = F(ψ, q, q'), F 2π-periodic in ψ.
    n_elements, order, n_quadrature : int
        Time discretisation (see :class:`TemporalMesh`).
    initial : None, PeriodicSolution, callable or ndarray, optional
        Warm start: a previous solution (any mesh; it is interpolated), a function
        ``psi (n_nodes,) -> q (n_nodes, n)``, or nodal values (n_nodes, n). Default zero.
    tol : float
        Converged when the Newton update satisfies ‖Δq‖∞ ≤ tol·max(1, ‖q‖∞) (the residual's
        scale depends on the mesh and the units of F; its history is recorded).
    max_iterations : int
        Newton iterations before :class:`ResponseConvergenceError`.
    modified_newton : bool
        Reuse the factorised Jacobian while each step reduces the update by at least the factor
        ``contraction``; refactorise otherwise. With False, full Newton (refactorise every step).
    jacobian : scipy.sparse.linalg.SuperLU, optional
        A factorisation from a previous solve on the same mesh (``solution.factorization``)
        to start from, e.g. inside a trim loop.

    Returns
    -------
    PeriodicSolution
        With ``factorization`` (the last SuperLU object) for reuse.

    Raises
    ------
    ResponseConvergenceError
        If the update does not meet ``tol`` within ``max_iterations``, or the iterate becomes
        non-finite; carries the residual history.
    """
    mesh = TemporalMesh(n_elements, order, n_quadrature)
    if not (tol > 0.0):
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if int(max_iterations) != max_iterations or max_iterations < 1:
        raise ValueError(f"max_iterations must be an integer ≥ 1, got {max_iterations!r}")
    n = system.n_dof
    assembler = _Assembler(system, mesh)
    nodal = _initial_nodal(initial, mesh, n)
    lu = jacobian
    if lu is not None and lu.shape != (assembler.size, assembler.size):
        lu = None
    history = []
    factorizations = 0
    previous_step = np.inf
    residual, states = assembler.residual(nodal)
    for iteration in range(1, max_iterations + 1):
        history.append(float(np.max(np.abs(residual))))
        if not np.all(np.isfinite(residual)):
            raise ResponseConvergenceError(
                "temporal FE residual became non-finite", iteration, history
            )
        if lu is None or not modified_newton:
            lu = spla.splu(assembler.jacobian(states))
            factorizations += 1
            fresh = True
        else:
            fresh = False
        step = lu.solve(-residual)
        step_norm = float(np.max(np.abs(step)))
        if not fresh and step_norm > contraction * previous_step:
            # The stale Jacobian no longer contracts fast enough: refactorise and redo the step.
            lu = spla.splu(assembler.jacobian(states))
            factorizations += 1
            step = lu.solve(-residual)
            step_norm = float(np.max(np.abs(step)))
        nodal = nodal + step.reshape(nodal.shape)
        previous_step = step_norm
        residual, states = assembler.residual(nodal)
        if step_norm <= tol * max(1.0, float(np.max(np.abs(nodal)))):
            history.append(float(np.max(np.abs(residual))))
            return PeriodicSolution(mesh, nodal, iteration, history, factorizations, lu)
    raise ResponseConvergenceError(
        f"temporal FE Newton did not converge to tol={tol:g} "
        f"(last update {previous_step:.3e}, {mesh.n_elements} elements of order {mesh.order})",
        max_iterations,
        history,
    )
