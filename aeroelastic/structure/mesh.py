"""Spanwise finite-element mesh of the elastic blade and its degree-of-freedom numbering.

The elastic blade runs from the hub offset e to the tip (lengths in R) and is cantilevered at e.
Each element carries 11 degrees of freedom, in this local order::

    0-3   w1, w1', w2, w2'        flap, Hermite cubic
    4-7   v1, v1', v2, v2'        lag, Hermite cubic
    8-10  phi1, phi_mid, phi2     torsion, quadratic Lagrange (ends and midpoint)

Globally, free node i (i = 1 ... n_elements, node 0 is the clamped root) owns
``5 (i - 1) + [0, 1, 2, 3, 4]`` = (w, w', v, v', phi), and element j's midpoint twist is global
DOF ``5 n_elements + j``: ``6 n_elements`` DOF in all (30 for the paper's five elements).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Kind of each local element DOF: 0 flap, 1 lag, 2 torsion.
LOCAL_DOF_KIND = np.array([0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2])
#: Names of the DOF kinds, indexed by the codes of LOCAL_DOF_KIND.
DOF_KINDS = ("flap", "lag", "torsion")
#: Number of DOF per free node: w, w', v, v', phi.
NODE_DOF = 5


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class BladeMesh:
    """Element nodes along the elastic span and the global DOF numbering.

    Attributes
    ----------
    nodes : ndarray, shape (n_elements + 1,)
        Node stations [R], increasing from the hub offset e to 1.
    """

    nodes: np.ndarray

    @property
    def n_elements(self):
        return self.nodes.size - 1

    @property
    def n_dof(self):
        """Number of free DOF (root clamped)."""
        return 6 * self.n_elements

    @property
    def element_lengths(self):
        """Element lengths [R], shape (n_elements,)."""
        return np.diff(self.nodes)

    @property
    def dof_map(self):
        """Global index of each local element DOF, shape (n_elements, 11); -1 where clamped."""
        n = self.n_elements
        j = np.arange(n)
        node_dof = NODE_DOF * (j[:, None] - 1) + np.arange(NODE_DOF)  # inner node j (free if j > 0)
        inner = np.where(j[:, None] > 0, node_dof, -1)
        outer = NODE_DOF * j[:, None] + np.arange(NODE_DOF)
        mid = NODE_DOF * n + j[:, None]
        # local order: w1 w1' w2 w2' | v1 v1' v2 v2' | phi1 phi_mid phi2
        return np.hstack(
            [
                inner[:, 0:2],
                outer[:, 0:2],
                inner[:, 2:4],
                outer[:, 2:4],
                inner[:, 4:5],
                mid,
                outer[:, 4:5],
            ]
        )

    @property
    def dof_kind(self):
        """Kind code (0 flap, 1 lag, 2 torsion) of each global DOF, shape (n_dof,)."""
        kind = np.empty(self.n_dof, dtype=int)
        dmap = self.dof_map
        free = dmap >= 0
        kind[dmap[free]] = np.broadcast_to(LOCAL_DOF_KIND, dmap.shape)[free]
        return kind

    def node_dof(self, r, component):
        """Global DOF of ``component`` ('w', 'w_r', 'v', 'v_r', 'phi') at the node at station r."""
        i = int(np.argmin(np.abs(self.nodes - r)))
        if not np.isclose(self.nodes[i], r, rtol=0.0, atol=1e-12) or i == 0:
            raise ValueError(f"station r = {r!r} is not a free node of the mesh {self.nodes}")
        return NODE_DOF * (i - 1) + ("w", "w_r", "v", "v_r", "phi").index(component)

    def locate(self, r):
        """Element index and local coordinate ξ ∈ [0, 1] of stations r, each of shape (n_r,).

        Raises
        ------
        ValueError
            For a station outside the elastic span [e, 1].
        """
        r = np.atleast_1d(np.asarray(r, dtype=float))
        lo, hi = self.nodes[0], self.nodes[-1]
        bad = (r < lo - 1e-12) | (r > hi + 1e-12)
        if np.any(bad):
            raise ValueError(f"r = {r[bad][0]!r}: outside the elastic span [{lo:g}, {hi:g}] (R)")
        element = np.clip(np.searchsorted(self.nodes, r, side="right") - 1, 0, self.n_elements - 1)
        xi = (r - self.nodes[element]) / self.element_lengths[element]
        return element, np.clip(xi, 0.0, 1.0)


def _graded(lo, hi, n, grading):
    """n element lengths from lo to hi growing geometrically; last/first = grading."""
    q = grading ** (1.0 / (n - 1)) if n > 1 else 1.0
    lengths = q ** np.arange(n)
    return lo + (hi - lo) * np.concatenate([[0.0], np.cumsum(lengths) / lengths.sum()])


def blade_mesh(rotor, n_elements=5, grading=None):
    """The paper's meshes (Fig. 4): a node at the flexure end and at the device, finer at the root.

    The span is cut at the required stations (flexure end, device), giving inboard segments and one
    outboard segment. The inboard segments get ``round((n - 1) / 4)`` elements together (at least
    one each, shared by length), the outboard segment the rest, with lengths growing
    geometrically toward the tip. For the BO-105 and five elements this is the paper's mesh: the
    flexure (0.04-0.20 R) and four equal elements outboard. The finer meshes follow the paper's
    description (finer near the root, Sec. IV.B); its Fig. 4 itself is not in the text, so the
    rule and the grading are this module's choice.

    Parameters
    ----------
    rotor : Rotor
    n_elements : int
        Number of elements (the paper uses 5 to 19).
    grading : float, optional
        Ratio of the outermost to the innermost outboard element length; default 1 with up to
        four outboard elements, else 2 (finer toward the root).

    Returns
    -------
    BladeMesh

    Raises
    ------
    ValueError
        If n_elements is not an integer or is below the number of segments, or grading <= 0.
    """
    e = rotor.hub_offset
    stations = np.unique([rotor.flexure.outer_radius_nd, rotor.devices.location_nd])
    stations = stations[(stations > e) & (stations < 1.0)]
    bounds = np.concatenate([[e], stations, [1.0]])
    n_segments = bounds.size - 1
    if isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)):
        raise ValueError(f"n_elements = {n_elements!r}: expected an integer")
    if n_elements < n_segments:
        raise ValueError(
            f"n_elements = {n_elements}: need at least {n_segments} elements "
            f"for nodes at the required stations {stations.tolist()} (R)"
        )
    if n_segments == 1:
        n_inboard, inboard = 0, []
    else:
        n_inboard = max(n_segments - 1, round((n_elements - 1) / 4))
        n_inboard = min(n_inboard, n_elements - 1)
        lengths = np.diff(bounds[:-1])
        share = np.maximum(1, np.round(n_inboard * lengths / lengths.sum()).astype(int))
        share[-1] += n_inboard - share.sum()  # keep the total exact
        if share[-1] < 1:
            raise ValueError(f"n_elements = {n_elements}: too few for the inboard segments")
        inboard = [
            np.linspace(a, b, k + 1)[:-1]
            for a, b, k in zip(bounds[:-2], bounds[1:-1], share, strict=True)
        ]
    n_outboard = n_elements - n_inboard
    if grading is None:
        grading = 1.0 if n_outboard <= 4 else 2.0
    if not grading > 0:
        raise ValueError(f"grading = {grading!r}: must be > 0")
    outboard = _graded(bounds[-2], 1.0, n_outboard, grading)
    return BladeMesh(nodes=np.concatenate([*inboard, outboard]))
