"""Finite-element convergence study of the rotating modes (the paper's Sec. IV.B, Figs. 5-7)."""

from __future__ import annotations

import numpy as np

from aeroelastic.results.variables import labelled_dataset
from aeroelastic.structure.mesh import blade_mesh
from aeroelastic.structure.modes import PAPER_MODE_COUNTS, modal_basis

#: The paper's range of meshes: 5 to 19 elements (Fig. 4).
PAPER_ELEMENT_COUNTS = (5, 7, 9, 11, 13, 15, 17, 19)


def fe_convergence(rotor, element_counts=PAPER_ELEMENT_COUNTS, counts=None, r=None):
    """Frequencies and mode shapes of the same modes on meshes of increasing element count.

    Modes are matched across meshes by kind and number within the kind ('flap 1' ... ), so a
    change of frequency order between meshes does not mix them.

    Parameters
    ----------
    rotor : Rotor
    element_counts : sequence of int
        Meshes of :func:`~aeroelastic.structure.mesh.blade_mesh`; the first is the reference of
        the changes.
    counts : dict, optional
        Modes per kind (default 4 flap, 4 lag, 2 torsion: the first ten, up to ~20/rev).
    r : array_like, optional
        Stations [R] of the shapes (default 41 uniform points over the elastic span).

    Returns
    -------
    xarray.Dataset
        Dimensions ``n_elements``, ``mode`` (labelled by ``label``, in the reference mesh's
        frequency order) and ``r``: ``frequency`` (1/rev), ``relative_change`` from the first
        mesh, and the mass-normalised shapes ``w``, ``v`` (R) and ``phi`` (rad).
    """
    counts = PAPER_MODE_COUNTS if counts is None else counts
    element_counts = [int(n) for n in element_counts]
    r = np.linspace(rotor.hub_offset, 1.0, 41) if r is None else np.asarray(r, dtype=float)
    bases = [modal_basis(rotor, mesh=blade_mesh(rotor, n), counts=counts) for n in element_counts]
    labels = list(bases[0].label)
    freq = np.empty((len(bases), len(labels)))
    shapes = {q: np.empty((len(bases), len(labels), r.size)) for q in ("w", "v", "phi")}
    for i, basis in enumerate(bases):
        order = [basis.label.index(lab) for lab in labels]
        freq[i] = basis.frequency[order]
        values = basis.shapes_at(r)
        for q in shapes:
            shapes[q][i] = getattr(values, q)[:, order].T
    stacked = dict.fromkeys(("frequency", "w", "v", "phi"), ("n_elements",))
    return labelled_dataset(
        {"frequency": freq, "relative_change": freq / freq[0] - 1.0, **shapes},
        {
            "n_elements": element_counts,
            "mode": np.arange(len(labels)),
            "label": labels,
            "kind": [lab.split()[0] for lab in labels],
            "r": r,
        },
        attrs={"title": "finite-element convergence of the rotating modes", "rotor": rotor.name},
        leading=stacked,
    )
