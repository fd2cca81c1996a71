"""Assembly of the blade finite-element model: global mass, stiffness and device matrices."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroelastic.structure.beam_element import element_matrices, hermite, lagrange_quadratic
from aeroelastic.structure.devices import DEVICES, device_nodal_stiffness
from aeroelastic.structure.mesh import BladeMesh, blade_mesh


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class BladeFEModel:
    """The assembled blade, clamped at the hub offset (nondimensional: m0, R, 1/Ω).

    Attributes
    ----------
    rotor : Rotor
    mesh : BladeMesh
    mass : ndarray, shape (n_dof, n_dof)
        Mass matrix.
    stiffness : ndarray, shape (n_dof, n_dof)
        Baseline stiffness: structure, centrifugal terms and the devices at K̄.
    device_unit : ndarray, shape (3, n_dof, n_dof)
        K_d^unit for d in (flap, lag, torsion): the stiffness of device d per unit of K̄_d, i.e.
        at K̄_d, so that K(ψ) = stiffness + Σ_d δ_d(ψ) device_unit[d].
    """

    rotor: object
    mesh: BladeMesh
    mass: np.ndarray
    stiffness: np.ndarray
    device_unit: np.ndarray

    @property
    def structural_stiffness(self):
        """Stiffness without the devices, shape (n_dof, n_dof)."""
        return self.stiffness - self.device_unit.sum(axis=0)


def _scatter(matrices, dof_map, n_dof):
    """Sum element matrices (n_el, 11, 11) into one (n_dof, n_dof) matrix; clamped DOF dropped."""
    rows = np.broadcast_to(dof_map[:, :, None], matrices.shape)
    cols = np.broadcast_to(dof_map[:, None, :], matrices.shape)
    keep = (rows >= 0) & (cols >= 0)
    out = np.zeros((n_dof, n_dof))
    np.add.at(out, (rows[keep], cols[keep]), matrices[keep])
    return out


def assemble_blade(rotor, mesh=None, n_elements=5, rotating=True):
    """Assemble the blade of ``rotor`` on ``mesh`` (default: ``blade_mesh(rotor, n_elements)``).

    ``rotating=False`` gives the non-rotating blade (see :func:`element_matrices`).

    Returns
    -------
    BladeFEModel
    """
    mesh = blade_mesh(rotor, n_elements) if mesh is None else mesh
    k_el, m_el = element_matrices(rotor, mesh.nodes, rotating)
    dof_map = mesh.dof_map
    stiffness = _scatter(k_el, dof_map, mesh.n_dof)
    mass = _scatter(m_el, dof_map, mesh.n_dof)

    nodal = device_nodal_stiffness(rotor)
    r_d = rotor.devices.location_nd
    where = {
        "flap": [mesh.node_dof(r_d, "w"), mesh.node_dof(r_d, "w_r")],
        "lag": [mesh.node_dof(r_d, "v"), mesh.node_dof(r_d, "v_r")],
        "torsion": [mesh.node_dof(r_d, "phi")],
    }
    device_unit = np.zeros((len(DEVICES), mesh.n_dof, mesh.n_dof))
    for i, name in enumerate(DEVICES):
        idx = np.array(where[name])
        device_unit[i][np.ix_(idx, idx)] = nodal[name]
    return BladeFEModel(rotor, mesh, mass, stiffness + device_unit.sum(axis=0), device_unit)


#: Quantities interpolated by :func:`interpolation_matrices`.
SHAPE_QUANTITIES = ("w", "w_r", "w_rr", "v", "v_r", "v_rr", "phi", "phi_r")


def interpolation_matrices(mesh, r):
    """Matrices that map the global DOF vector to w, w', w'', v, v', v'', φ, φ' at stations r.

    Parameters
    ----------
    mesh : BladeMesh
    r : array_like, shape (n_r,)
        Stations in [e, 1] [R].

    Returns
    -------
    dict of str to ndarray, shape (n_r, n_dof)
        Keyed by :data:`SHAPE_QUANTITIES`; derivatives are with respect to r (in R).
    """
    element, xi = mesh.locate(r)
    h = mesh.element_lengths[element]
    n, dn, ddn = hermite(xi, h)
    ell, dell = lagrange_quadratic(xi, h)
    dmap = mesh.dof_map[element]  # (n_r, 11)
    local = {
        "w": (n, slice(0, 4)),
        "w_r": (dn, slice(0, 4)),
        "w_rr": (ddn, slice(0, 4)),
        "v": (n, slice(4, 8)),
        "v_r": (dn, slice(4, 8)),
        "v_rr": (ddn, slice(4, 8)),
        "phi": (ell, slice(8, 11)),
        "phi_r": (dell, slice(8, 11)),
    }
    n_r = xi.size
    out = {}
    for name, (values, block) in local.items():
        mat = np.zeros((n_r, mesh.n_dof))
        cols = dmap[:, block]
        free = cols >= 0
        rows = np.broadcast_to(np.arange(n_r)[:, None], cols.shape)
        np.add.at(mat, (rows[free], cols[free]), values[free])
        out[name] = mat
    return out
