"""Rotating coupled natural modes of the blade and the modal basis of the response solver.

The modes solve K φ = ω² M φ for the baseline blade (devices at K̄), with ω in 1/rev (time in
1/Ω). Each mode is classified as flap, lag or torsion by its dominant kinetic energy (the mass
matrix has no coupling between the kinds, so the three fractions sum to one), mass-normalised
(φᵀ M φ = 1) and signed so that its dominant displacement at the tip is positive.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from aeroelastic.errors import InputError
from aeroelastic.results.variables import labelled_dataset
from aeroelastic.structure.assembly import (
    SHAPE_QUANTITIES,
    BladeFEModel,
    assemble_blade,
    interpolation_matrices,
)
from aeroelastic.structure.mesh import DOF_KINDS
from aeroelastic.version import __version__

#: The paper's modal basis (Sec. IV.B): 4 flap, 4 lag and 2 torsion modes.
PAPER_MODE_COUNTS = {"flap": 4, "lag": 4, "torsion": 2}
#: Default radial grid points of the mode-shape variables of the datasets.
N_SHAPE_POINTS = 49


class ModeSelectionError(InputError):
    """A mode selection is invalid, or the FE model has fewer modes of a kind than it asks for."""


def check_mode_counts(counts):
    """Raise ModeSelectionError unless ``counts`` names known kinds with integers ≥ 0, one > 0.

    Parameters
    ----------
    counts : dict
        Modes kept per kind ({"flap": 4, ...}); a kind not listed keeps none.
    """
    unknown = set(counts) - set(DOF_KINDS)
    if unknown:
        raise ModeSelectionError(f"counts: unknown kind(s) {sorted(unknown)}; allowed {DOF_KINDS}")
    for name, wanted in counts.items():
        if isinstance(wanted, bool) or not isinstance(wanted, (int, np.integer)) or wanted < 0:
            raise ModeSelectionError(f"counts[{name!r}] = {wanted!r}: must be an integer >= 0")
    if not any(counts.values()):
        raise ModeSelectionError(f"counts = {counts}: select at least one mode")


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class _Eigen:
    frequency: np.ndarray  # (n,) 1/rev, ascending
    shapes: np.ndarray  # (n_dof, n), mass-normalised
    energy: np.ndarray  # (3, n) kinetic-energy fractions flap, lag, torsion
    kind: np.ndarray  # (n,) kind codes


def _solve(model):
    """All modes of an assembled model, classified, normalised and signed."""
    k, m = model.stiffness, model.mass
    eigval, shapes = scipy.linalg.eigh(k, m)
    if eigval[0] <= 0.0:
        raise ValueError(
            f"blade stiffness is not positive definite (lowest eigenvalue {eigval[0]:.3e}): "
            "check the stiffness and device values of the rotor"
        )
    dof_kind = model.mesh.dof_kind
    energy_dof = shapes * (m @ shapes)  # (n_dof, n): per-DOF share of φᵀ M φ = 1
    energy = np.stack([energy_dof[dof_kind == code].sum(axis=0) for code in range(len(DOF_KINDS))])
    kind = np.argmax(energy, axis=0)
    mesh = model.mesh
    r_tip = mesh.nodes[-1]
    tip = np.array([mesh.node_dof(r_tip, c) for c in ("w", "v", "phi")])
    sign = np.sign(shapes[tip[kind], np.arange(shapes.shape[1])])
    shapes = shapes * np.where(sign == 0.0, 1.0, sign)
    return _Eigen(np.sqrt(eigval), shapes, energy, kind)


def _labels(kind_codes):
    """'flap 1', 'lag 1', ... numbering each kind in frequency order."""
    counter = dict.fromkeys(range(len(DOF_KINDS)), 0)
    labels = []
    for code in kind_codes:
        counter[code] += 1
        labels.append(f"{DOF_KINDS[code]} {counter[code]}")
    return labels


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class ModeShapes:
    """Mode-shape values at stations r; each array has shape (n_r, n_modes), nondimensional (R).

    ``w_r`` is dw/dr, ``w_rr`` d²w/dr², likewise for v; ``phi`` in rad, ``phi_r`` in rad/R.
    """

    r: np.ndarray
    w: np.ndarray
    w_r: np.ndarray
    w_rr: np.ndarray
    v: np.ndarray
    v_r: np.ndarray
    v_rr: np.ndarray
    phi: np.ndarray
    phi_r: np.ndarray


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class ModalBasis:
    """Retained rotating modes of the baseline blade and the modal matrices of the response.

    The modal coordinates q give the FE DOF as x = Φ q. With the baseline modal mass I and
    stiffness Ω_k = diag(ω²), the periodic device stiffness is
    Δk(ψ) = Σ_d δ_d(ψ) G_d with G_d = Φᵀ K_d^unit Φ (:meth:`device_stiffness`).

    Attributes
    ----------
    model : BladeFEModel
        Rotor, mesh and FE matrices (mass, stiffness, device_unit).
    frequency : ndarray, shape (n_modes,)
        Natural frequencies [1/rev], ascending.
    kind : tuple of str
        'flap', 'lag' or 'torsion' per mode.
    label : tuple of str
        'flap 1', 'lag 2', ... (number within the kind, counted over all FE modes).
    shapes : ndarray, shape (n_dof, n_modes)
        Mass-normalised mode shapes Φ in the FE DOF of :mod:`aeroelastic.structure.mesh`.
    modal_mass : ndarray, shape (n_modes, n_modes)
        Φᵀ M Φ (the identity to round-off).
    modal_stiffness : ndarray, shape (n_modes, n_modes)
        Φᵀ K Φ (diag ω² to round-off), devices at K̄.
    device_projection : ndarray, shape (3, n_modes, n_modes)
        G_d for d in :data:`aeroelastic.structure.devices.DEVICES` (flap, lag, torsion).
    """

    model: BladeFEModel
    frequency: np.ndarray
    kind: tuple
    label: tuple
    shapes: np.ndarray
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    device_projection: np.ndarray

    @property
    def rotor(self):
        return self.model.rotor

    @property
    def mesh(self):
        return self.model.mesh

    @property
    def n_modes(self):
        return self.frequency.size

    def device_stiffness(self, schedule, psi):
        """Periodic modal stiffness Δk(ψ) = Σ_d δ_d(ψ) G_d of a device schedule.

        Parameters
        ----------
        schedule : StiffnessSchedule
        psi : array_like, shape (n_psi,)
            Azimuth [rad].

        Returns
        -------
        ndarray, shape (n_psi, n_modes, n_modes)
        """
        delta = schedule.delta(psi)  # (3, n_psi)
        return np.einsum("dp,dij->pij", delta, self.device_projection)

    def shapes_at(self, r):
        """Mode shapes and their spanwise derivatives at stations r (element interpolation).

        Parameters
        ----------
        r : array_like, shape (n_r,)
            Stations in [e, 1] [R].

        Returns
        -------
        ModeShapes
        """
        r = np.atleast_1d(np.asarray(r, dtype=float))
        mats = interpolation_matrices(self.mesh, r)
        return ModeShapes(r=r, **{q: mats[q] @ self.shapes for q in SHAPE_QUANTITIES})


def _shape_grid(mesh, r):
    """Default r grid of a dataset: uniform points plus the mesh nodes."""
    if r is not None:
        return np.atleast_1d(np.asarray(r, dtype=float))
    return np.unique(np.concatenate([np.linspace(mesh.nodes[0], 1.0, N_SHAPE_POINTS), mesh.nodes]))


def _modes_dataset(model, eig, index, r, rotating=True):
    """Dataset of the modes ``index`` of ``eig``, shapes on the grid r."""
    labels = np.array(_labels(eig.kind))[index]
    mats = interpolation_matrices(model.mesh, r)
    shapes = eig.shapes[:, index]
    rotor = model.rotor
    freq = eig.frequency[index]
    ds = labelled_dataset(
        {
            "frequency": freq,
            "frequency_hz": freq * rotor.omega_rad_s / (2 * np.pi),
            "kind": np.array(DOF_KINDS)[eig.kind[index]],
            "energy_fraction": eig.energy[:, index].T,
            "w": (mats["w"] @ shapes).T,
            "v": (mats["v"] @ shapes).T,
            "phi": (mats["phi"] @ shapes).T,
        },
        {"mode": np.arange(index.size), "label": labels, "dof_kind": None, "r": r},
        attrs={
            "title": "rotating natural modes of the blade (devices at baseline stiffness)",
            "rotor": rotor.name,
            "n_elements": model.mesh.n_elements,
            "mesh_nodes_R": model.mesh.nodes,
            "mass_normalisation": "phi^T M phi = 1 in m0, R units",
            "rotating": int(rotating),
            "rotor_file": json.dumps(rotor.to_dict()),
            "rotorvib_version": __version__,
        },
    )
    return ds


def natural_modes(rotor, n_elements=5, n_modes=10, r=None, mesh=None, rotating=True):
    """Rotating natural modes of the baseline blade as a labelled dataset.

    Parameters
    ----------
    rotor : Rotor
    n_elements : int
        Number of elements of :func:`~aeroelastic.structure.mesh.blade_mesh` (ignored if mesh is
        given).
    n_modes : int or None
        Lowest modes kept (default 10, the paper's Table 1); None keeps all 6 n_elements.
    r : array_like, optional
        Stations [R] of the shape variables (default: 49 uniform points and the nodes).
    mesh : BladeMesh, optional
    rotating : bool
        False: the non-rotating blade (no centrifugal terms), frequencies still per Ω.

    Returns
    -------
    xarray.Dataset
        Dimension ``mode`` (ascending frequency): ``frequency`` (1/rev), ``frequency_hz``,
        ``kind`` ('flap', 'lag', 'torsion'), ``energy_fraction`` (mode, dof_kind), and the
        mass-normalised shapes ``w``, ``v`` (R) and ``phi`` (rad) on ``r``; coordinate ``label``.
    """
    model = assemble_blade(rotor, mesh=mesh, n_elements=n_elements, rotating=rotating)
    eig = _solve(model)
    total = eig.frequency.size
    if n_modes is None:
        n_modes = total
    if (
        isinstance(n_modes, bool)
        or not isinstance(n_modes, (int, np.integer))
        or not 1 <= n_modes <= total
    ):
        raise ValueError(f"n_modes = {n_modes!r}: must be an integer in [1, {total}]")
    return _modes_dataset(model, eig, np.arange(n_modes), _shape_grid(model.mesh, r), rotating)


def modal_basis(rotor, n_elements=5, counts=None, mesh=None):
    """The modal basis of the response solver: the lowest modes of each kind.

    Parameters
    ----------
    rotor : Rotor
    n_elements : int
        Elements of the default mesh (ignored if mesh is given).
    counts : dict, optional
        Modes kept per kind, default :data:`PAPER_MODE_COUNTS` (4 flap, 4 lag, 2 torsion).
    mesh : BladeMesh, optional

    Returns
    -------
    ModalBasis
        Modes in ascending frequency.

    Raises
    ------
    ModeSelectionError
        If a kind is unknown or the FE model has fewer modes of it than asked.
    """
    counts = dict(PAPER_MODE_COUNTS if counts is None else counts)
    check_mode_counts(counts)  # before the FE model is assembled
    model = assemble_blade(rotor, mesh=mesh, n_elements=n_elements)
    eig = _solve(model)
    keep = []
    for code, name in enumerate(DOF_KINDS):
        wanted = counts.get(name, 0)
        available = np.flatnonzero(eig.kind == code)
        if wanted > available.size:
            raise ModeSelectionError(
                f"counts[{name!r}] = {wanted}: the {model.mesh.n_elements}-element model has only "
                f"{available.size} {name} modes"
            )
        keep.extend(available[:wanted])
    index = np.sort(np.array(keep, dtype=int))
    phi = eig.shapes[:, index]
    labels = np.array(_labels(eig.kind))[index]
    return ModalBasis(
        model=model,
        frequency=eig.frequency[index],
        kind=tuple(str(DOF_KINDS[c]) for c in eig.kind[index]),
        label=tuple(str(x) for x in labels),
        shapes=phi,
        modal_mass=phi.T @ model.mass @ phi,
        modal_stiffness=phi.T @ model.stiffness @ phi,
        device_projection=np.einsum("ai,dab,bj->dij", phi, model.device_unit, phi),
    )
