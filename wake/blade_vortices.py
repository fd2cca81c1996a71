"""The blades' own vortices: bound vortex, near-wake trailed sheet and its roll-up (lifting line).

Each blade carries a bound vortex along its lifting line, (cos ψ_b, sin ψ_b, 0)·r, split into
spanwise panels centred on the stations where Γ(r) is given. At each panel edge e it trails
T_e = Γ_{e−1} − Γ_e (Γ = 0 beyond the root and tip edges): the near wake, rigid trailing
vortices following the blade's path, convected by the free stream and the momentum inflow, up
to the roll-up age ζ_nw. There the sheet rolls up, with one collecting segment from each
trailer's end so that vortex lines stay continuous: the trailers outboard of the spanwise peak
of Γ into the tip vortex (strength Γ_max) at their circulation-weighted radius (Betz), from where
the tip vortex is free; those inboard of it into one rigid root vortex (strength −Γ_max) at
theirs, or, with ``distributed_root``, those inboard go on as rigid trailers at their own
radii (``WakeSettings.root_wake``). With ζ_nw = 0 the sheet rolls up on the blade itself.
Signs: the blade moves along (−sin ψ, cos ψ, 0), so positive lift ρ V × Γ needs the bound
vorticity to point outboard; trailed vorticity points downstream, towards older ages.
"""

import numpy as np

from wake.errors import WakeInputError


def span_edges(r, release_radius):
    """Panel edges of the bound vortex for stations ``r``, shape (len(r) + 1,), units of R.

    Edges sit midway between stations; the first is half a panel inboard of the first station
    (not below 0) and the last is the tip-vortex release radius.
    """
    r = np.asarray(r, dtype=float)
    if r.ndim != 1 or r.size < 2 or np.any(np.diff(r) <= 0):
        raise WakeInputError(f"gamma_bound r must be ≥ 2 increasing stations; got {r!r}")
    if r[0] <= 0 or r[-1] >= release_radius:
        raise WakeInputError(
            f"gamma_bound r spans [{r[0]:g}, {r[-1]:g}]; allowed (0, release_radius = "
            f"{release_radius:g})"
        )
    mids = 0.5 * (r[1:] + r[:-1])
    return np.concatenate([[max(0.0, r[0] - (mids[0] - r[0]))], mids, [release_radius]])


def peak_circulation(gamma):
    """Spanwise peak of the bound circulation, the tip-vortex strength.

    Parameters
    ----------
    gamma : ndarray, shape (n_psi, n_r)
        Bound circulation Γ(ψ, r), units of ΩR².

    Returns
    -------
    gamma_tip : ndarray, shape (n_psi,)
        Peak bound circulation Γ_max(ψ), units of ΩR².
    peak : ndarray of int, shape (n_psi,)
        Station index of the peak.
    """
    peak = np.argmax(gamma, axis=1)
    return gamma[np.arange(gamma.shape[0]), peak], peak


def _centroid(trailed, edges, part):
    """Circulation-weighted radius of the trailers selected by ``part`` (fallback: the edge of
    the largest one), and their total strength; shapes (n_psi,)."""
    selected = np.where(part, trailed, 0.0)
    total = selected.sum(axis=1)
    fallback = edges[np.argmax(np.abs(selected), axis=1)]
    ok = np.abs(total) > 1e-300
    radius = np.where(ok, selected @ edges / np.where(ok, total, 1.0), fallback)
    return np.clip(radius, edges[0], edges[-1]), total


def blade_vortex_segments(
    lattice,
    gamma,
    peak,
    edges,
    n_near,
    convection,
    core_radius,
    height,
    n_root=0,
    root_stride=1,
    shed=False,
    distributed_root=False,
):
    """Bound vortex, near-wake sheet, roll-up links and root vortex of blade 0 at every ψ_j,
    and the prescribed (rigid) tip-vortex markers up to the roll-up.

    Parameters
    ----------
    lattice : wake.lattice.WakeLattice
    gamma : ndarray, shape (n_psi, n_r)
        Bound circulation on the wake's azimuth grid, units of ΩR².
    peak : ndarray of int, shape (n_psi,)
        Station index of its spanwise peak.
    edges : ndarray, shape (n_r + 1,)
        Panel edges, units of R (the last is the blade tip).
    n_near : int
        Roll-up age ζ_nw in steps Δζ.
    convection : ndarray, shape (3,)
        Rigid convection velocity of the near wake and root vortex, units of ΩR.
    core_radius : float
        Core radius of these vortices, units of R.
    height : float
        Height of the rolled-up tip vortex above the near wake, units of R.
    n_root : int
        Segments of the root vortex (0: none, the inboard trailers end open).
    root_stride : int
        Length of one root-vortex segment, in steps Δζ.
    shed : bool
        Add the near wake's shed vorticity: spanwise segments across each panel at the ages
        0 … ζ_nw (:func:`shed_strengths`), so that vortex lines are continuous at every node
        of the sheet and of the roll-up (with ``distributed_root`` the inboard nodes at the
        roll-up age are not closed: those trailers go on with the strength of their release).
    distributed_root : bool
        Beyond the roll-up, carry every trailer inboard of the peak on at its own radius over
        the ``n_root`` segments (a rigid, unrolled inboard sheet; edges never inboard of the
        peak are left out) instead of collecting them into one root vortex at their
        circulation-weighted radius; no inboard roll-up links then.

    Returns
    -------
    start, end : ndarray, shape (n_psi, n_seg, 3)
        Segments, units of R.
    gamma : ndarray, shape (n_psi, n_seg)
        Their circulation, units of ΩR².
    core : ndarray, shape (n_psi, n_seg)
        Their core radius, units of R.
    tip_path : ndarray, shape (n_psi, n_near + 1, 3)
        Tip-vortex markers of ages 0 … ζ_nw, rigid at the roll-up radius of their release time
        (only the last carries the vortex: it is where the free tip vortex starts).
    """
    n_psi, n_r = gamma.shape
    rows = np.arange(n_psi)[:, None]

    def rigid_points(radius, steps):
        """Points released at ``radius`` (broadcast to (n_psi, ..., len(steps))) ``steps`` Δζ
        ago, rigidly convected; shape (n_psi, ..., len(steps), 3)."""
        age = np.asarray(steps) * lattice.dpsi
        angle = lattice.psi[:, None] - age
        plane = np.stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)], axis=-1)
        plane = plane.reshape(n_psi, *([1] * (radius.ndim - 2)), age.size, 3)
        return radius[..., None] * plane + age[:, None] * convection

    near_steps = np.arange(n_near + 1)
    markers = rigid_points(edges[None, :, None], near_steps)  # (n_psi, edge, age, 3)
    starts, ends, strengths = [markers[:, :-1, 0]], [markers[:, 1:, 0]], [gamma]
    padded = np.pad(gamma, ((0, 0), (1, 1)))
    trailed = padded[:, :-1] - padded[:, 1:]  # (n_psi, n_r + 1), sums to zero over the edges
    if n_near > 0:
        at_release = trailed[(rows - near_steps) % n_psi]  # (n_psi, age, edge)
        starts.append(markers[:, :, :-1].reshape(n_psi, -1, 3))
        ends.append(markers[:, :, 1:].reshape(n_psi, -1, 3))
        trailer = 0.5 * (at_release[:, :-1] + at_release[:, 1:])
        strengths.append(trailer.transpose(0, 2, 1).reshape(n_psi, -1))
        if shed:
            starts.append(markers[:, :-1].transpose(0, 2, 1, 3).reshape(n_psi, -1, 3))
            ends.append(markers[:, 1:].transpose(0, 2, 1, 3).reshape(n_psi, -1, 3))
            strengths.append(shed_strengths(gamma, n_near).reshape(n_psi, -1))
    inboard = np.arange(n_r + 1)[None, :] <= peak[:, None]  # per release time
    tip_radius, _ = _centroid(trailed, edges, ~inboard)
    tip_path = rigid_points(tip_radius[(rows - near_steps) % n_psi], near_steps)
    tip_path[..., 2] += height
    # roll-up links at ζ_nw, split at the peak of the sheet's release time
    released = (rows[:, 0] - n_near) % n_psi
    sheet, sheet_inboard = trailed[released], inboard[released]
    sheet_end = markers[:, :, -1]
    starts.append(sheet_end)
    ends.append(np.broadcast_to(tip_path[:, -1:], sheet_end.shape))
    strengths.append(np.where(sheet_inboard, 0.0, sheet))
    if n_root > 0:
        steps = n_near + root_stride * np.arange(n_root + 1)
        shed_rows = (rows - steps) % n_psi
        if distributed_root:
            # every inboard trailer goes on from the sheet's end at its own radius: no links;
            # only the edges that are inboard of the peak at some release time carry vorticity
            kept = np.flatnonzero(inboard.any(axis=0))
            carried = np.where(inboard, trailed, 0.0)[:, kept][shed_rows]  # (n_psi, age, edge)
            root = rigid_points(edges[None, kept, None], steps)  # (n_psi, edge, age, 3)
            starts.append(root[:, :, :-1].reshape(n_psi, -1, 3))
            ends.append(root[:, :, 1:].reshape(n_psi, -1, 3))
            segment = 0.5 * (carried[:, :-1] + carried[:, 1:])
            strengths.append(segment.transpose(0, 2, 1).reshape(n_psi, -1))
        else:
            root_radius, root_total = _centroid(trailed, edges, inboard)  # total = −Γ_max
            root = rigid_points(root_radius[shed_rows], steps)
            starts += [sheet_end, root[:, :-1]]
            ends += [np.broadcast_to(root[:, :1], sheet_end.shape), root[:, 1:]]
            root_gamma = root_total[shed_rows]
            strengths += [
                np.where(sheet_inboard, sheet, 0.0),
                0.5 * (root_gamma[:, :-1] + root_gamma[:, 1:]),
            ]
    gamma_all = np.concatenate(strengths, axis=1)
    return (
        np.concatenate(starts, axis=1),
        np.concatenate(ends, axis=1),
        gamma_all,
        np.full(gamma_all.shape, float(core_radius)),
        tip_path,
    )


def shed_strengths(gamma, n_near):
    """Strengths of the near wake's shed (spanwise) vortices, shape (n_psi, n_near + 1, n_r).

    The sheet between ages j and j + 1 is a row of vortex rings of strength
    g_j = ½(Γ(ψ − jΔζ) + Γ(ψ − (j+1)Δζ)), whose sides are the trailers (their strength is the
    difference of neighbouring rings). The shed vortex at age j (j = 0 … ζ_nw, along the panel,
    oriented as the bound vortex) is the difference of the rings it separates, s_j = g_j − g_{j−1},
    closed by the bound vortex before the sheet (g_{−1} = Γ(ψ)) and by the roll-up links after
    it (g_{ζ_nw} = Γ(ψ − ζ_nw), the release strength they carry). The total shed along a panel
    is Γ(ψ − ζ_nw) − Γ(ψ), Kelvin's theorem over the sheet's age; a Γ constant in ψ sheds
    nothing.

    Parameters
    ----------
    gamma : ndarray, shape (n_psi, n_r)
        Bound circulation on the wake's azimuth grid, units of ΩR².
    n_near : int
        Roll-up age ζ_nw in steps Δζ (≥ 1).
    """
    n_psi = gamma.shape[0]
    released = gamma[(np.arange(n_psi)[:, None] - np.arange(n_near + 1)) % n_psi]
    rings = 0.5 * (released[:, :-1] + released[:, 1:])
    return np.diff(np.concatenate([released[:, :1], rings, released[:, -1:]], axis=1), axis=1)
