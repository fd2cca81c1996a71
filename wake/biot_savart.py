"""Velocity induced by straight vortex segments (Biot–Savart law): Taichi kernel, NumPy reference.

For a segment from A to B of circulation Γ (vorticity pointing from A to B) and a point P, with
r1 = P − A, r2 = P − B, r0 = B − A (Katz & Plotkin, *Low-Speed Aerodynamics*, 2001, §10.4):

    v = Γ/(4π) · (r1 × r2)/|r1 × r2|² · r0·(r1/|r1| − r2/|r2|) · K(h),

h = |r1 × r2|/|r0| the distance from the segment's line and K the core factor of
:mod:`wake.core`. The product K/|r1 × r2|² is finite on the axis for every cored model, so it is
computed as one regularised factor F; points on a segment, at its ends or on its line, and
zero-length segments, give finite values.

The Taichi kernels work on batches: ``T`` independent sets (the wake at ``T`` azimuths), each with
``M`` points and ``N`` segments, as a structure of arrays with the per-segment constants r0,
Γ/4π, the core term and L² precomputed. Wake filaments are chains of segments sharing their end
points: where at least half the segments continue the previous one they are stored as chains of
nodes (a segment that does not continue the previous one starts a new chain after a zero-strength
link), so that |P − node| serves two segments; unchained sets use the per-segment kernel. With
c2 = |r0 × r1|² and L² = |r0|², the Vatistas n = 2 factor is F = 1/√(r_c⁴ L⁴ + c2²).

The Vatistas n = 2 kernels, the wake's production case, take eight points as the lanes of one
vector (Taichi's real-matrix mode, :mod:`wake.taichi_runtime`), so that the code is eight wide
whatever vector width Taichi's LLVM assumes for the host (it took the host for generic x86-64,
two lanes, on a CPU its LLVM 15 does not know: ``benchmarks/README.md``). They evaluate the
plain formula: the per-segment kernel three square roots and one division per interaction, the
chain kernel two (|P − node| once per node). Where there are few groups of points they split
the segments into blocks as well, so that the threads share the work evenly; the blocks' parts
are summed in a fixed order, so that a result does not depend on the threads' timing. Both
reach the NumPy reference to round-off of the largest velocity; the chain kernel's
r0·r1 = r0·r2 + L² cancels near node j, so within 1e-6 R of a node of a link with a small core
(r_c = 1e-3 R) a velocity there is good to a few 1e-12 of itself (measured), coreless links
being no wake's.
"""

import numpy as np
import taichi as ti

from wake.core import LAMB_OSEEN_BETA, check_core
from wake.errors import WakeInputError
from wake.taichi_runtime import ensure_taichi

BACKENDS = ("taichi", "numpy")
MAX_COORDINATE = 1e20
"""Largest |coordinate| accepted, units of R: the Vatistas n = 2 kernels, the wake's, form
products of up to the eighth power of distances and lengths (c2² = |r0 × r|⁴), which stay
normal numbers, far below 1e300, for distances below 1e21 R."""
_TINY = 1e-300  # guards 0/0 of exactly singular configurations; far below any physical value
_ZERO_LENGTH = 1e-28  # squared length (R²) below which a segment is treated as zero-length
# Node rows of the structure of arrays: node, r0 to the next node, Γ/4π, core term and L² = |r0|²
# of that link.
_NX, _R0X, _COEF, _CORE, _LENGTH2 = 0, 3, 6, 7, 8
_N_ROWS = 9
# Models of the general kernels (Vatistas n = 2 has its own kernels).
_MODEL_CODE = {"none": 0, "rankine": 1, "lamb_oseen": 2, "vatistas": 3}
# Added to the Vatistas n = 2 kernels' denominator |r1||r2|√(r_c⁴L⁴ + c2²): at an end of a
# segment (|r| = 0, where the numerator and r0 × r are zero) the velocity is then 0, not 0/0;
# it changes a denominator only below 1e-84, i.e. for a point within about 1e-28 R of an end of
# a singular (r_c = 0) segment 1 R long (1e-14 R of one 1e-14 R long, the shortest:
# _ZERO_LENGTH), within far less with a core.
_DIVISION_GUARD = 1e-100
# Work split of the Vatistas n = 2 kernels (_segment_blocks).
_MIN_TASKS = 1500
_MAX_BLOCKS = 8


def _as_batch(name, array, trailing):
    """Return ``array`` as float64 C-contiguous with shape (T, K, *trailing) and a squeeze flag."""
    try:
        a = np.ascontiguousarray(array, dtype=np.float64)
    except (TypeError, ValueError):  # strings, ragged lists
        raise WakeInputError(f"{name} = {array!r:.60}: expected an array of numbers") from None
    if a.ndim == 1 + len(trailing) and a.shape[1:] == tuple(trailing):
        return a[None], True
    if a.ndim != 2 + len(trailing) or a.shape[2:] != tuple(trailing):
        raise WakeInputError(
            f"{name} has shape {a.shape}; expected (K, {', '.join(map(str, trailing))}) "
            f"or (T, K, {', '.join(map(str, trailing))})".replace(", )", ")")
        )
    return a, False


def _check_inputs(points, seg_start, seg_end, gamma, core_radius):
    pts, squeeze = _as_batch("points", points, (3,))
    a, _ = _as_batch("seg_start", seg_start, (3,))
    b, _ = _as_batch("seg_end", seg_end, (3,))
    if a.shape != b.shape or a.shape[0] != pts.shape[0]:
        raise WakeInputError(
            f"seg_start {a.shape}, seg_end {b.shape} and points {pts.shape} do not match: "
            "segments must be (N, 3) or (T, N, 3) with the same T as points"
        )
    shape = a.shape[:2]
    try:
        g = np.broadcast_to(np.asarray(gamma, dtype=np.float64), shape)
        rc = np.broadcast_to(np.asarray(core_radius, dtype=np.float64), shape)
    except (TypeError, ValueError):
        raise WakeInputError(
            f"gamma {gamma!r:.40} and core_radius {core_radius!r:.40} must be numbers that "
            f"broadcast to the segments' shape {shape}"
        ) from None
    coordinates = {"points": pts, "seg_start": a, "seg_end": b}
    # one reduction per array: the largest |coordinate| is NaN or inf where any is
    largest = {name: np.abs(arr).max() if arr.size else 0.0 for name, arr in coordinates.items()}
    for name, value in largest.items():
        if not np.isfinite(value):
            raise WakeInputError(f"{name} contains non-finite values")
    if not np.all(np.isfinite(g)):
        raise WakeInputError("gamma contains non-finite values")
    for name, value in largest.items():
        if value > MAX_COORDINATE:
            raise WakeInputError(
                f"{name}: max |coordinate| = {float(value)!r} is outside the allowed range "
                f"[0, {MAX_COORDINATE:g}] R"
            )
    if not np.all(np.isfinite(rc)) or np.any(rc < 0):
        raise WakeInputError(
            f"core_radius: min = {float(np.min(rc))!r} is outside the allowed range [0, inf) "
            "(finite values only)"
        )
    return pts, a, b, g, rc, squeeze


def chain_starts(seg_start, seg_end):
    """Where a new chain begins: segment i continues segment i − 1 when its start equals the
    previous end exactly, in every batch. Shape (N,) bool, True at segment 0."""
    starts = np.ones(seg_start.shape[1], dtype=bool)
    starts[1:] = np.any(seg_start[:, 1:] != seg_end[:, :-1], axis=(0, 2))
    return starts


def chain_table(
    seg_start, seg_end, gamma, core_radius, core="vatistas", vatistas_n=2.0, starts=None
):
    """Chain the segments and precompute the per-link constants of the Taichi kernel.

    A segment that does not continue the previous one (:func:`chain_starts`) starts a new
    chain, joined to the previous one by a link of zero strength.

    Parameters
    ----------
    seg_start, seg_end : ndarray, shape (T, N, 3)
        Segment end points, units of R.
    gamma : ndarray, shape (T, N)
        Circulation Γ, units of ΩR², positive from start to end.
    core_radius : ndarray, shape (T, N)
        Core radius, units of R.
    core : str
        Core model name.
    vatistas_n : float
        Vatistas exponent.
    starts : ndarray, shape (N,) bool, optional
        :func:`chain_starts` of these segments, where the caller has it already.

    Returns
    -------
    ndarray, shape (T, 9, K)
        For the K nodes: position (3 rows), r0 to the next node (3), Γ/4π of that link (zero for
        joining links, zero-length segments and the last node), its core term (r_c²L² for
        Rankine, β/(r_c²L²) for Lamb–Oseen, (r_c²L²)^n for Vatistas; zero, like Γ/4π, for
        joining links and the last node) and L² = |r0|².
    """
    starts = chain_starts(seg_start, seg_end) if starts is None else starts
    n_batch, n_seg = seg_start.shape[:2]
    end_index = np.arange(n_seg) + np.cumsum(starts)  # node of each segment's end
    # written in place into the structure of arrays: the table's size is the wake's, and its
    # temporaries were a third of a call's overhead at N = 3e3 (benchmarks/README.md)
    table = np.zeros((n_batch, _N_ROWS, n_seg + int(starts.sum())))
    nodes, r0 = table[:, _NX : _NX + 3], table[:, _R0X : _R0X + 3]
    nodes[:, :, end_index] = seg_end.transpose(0, 2, 1)
    nodes[:, :, end_index[starts] - 1] = seg_start[:, starts].transpose(0, 2, 1)
    np.subtract(nodes[:, :, 1:], nodes[:, :, :-1], out=r0[:, :, :-1])
    length2 = table[:, _LENGTH2]
    np.multiply(r0[:, 0], r0[:, 0], out=length2)
    length2 += r0[:, 1] * r0[:, 1]
    length2 += r0[:, 2] * r0[:, 2]
    links = end_index - 1
    live = length2[:, links] >= _ZERO_LENGTH
    table[:, _COEF, links] = np.where(live, gamma, 0.0) / (4.0 * np.pi)
    table[:, _CORE, links] = _core_term(core_radius, length2[:, links], core, vatistas_n)
    return table


def segment_table(seg_start, seg_end, gamma, core_radius, core="vatistas", vatistas_n=2.0):
    """Per-segment constants of the Taichi kernel for segments that do not form chains.

    Same rows as :func:`chain_table`, one column per segment: start point, r0 = end − start,
    Γ/4π (zero for zero-length segments), core term and L². Shape (T, 9, N).
    """
    r0 = seg_end - seg_start
    length2 = np.einsum("tnk,tnk->tn", r0, r0)
    gamma = np.where(length2 < _ZERO_LENGTH, 0.0, gamma)
    core_term = _core_term(core_radius, length2, core, vatistas_n)
    return _table(seg_start, r0, gamma, core_term, length2)


def _core_term(core_radius, length2, core, vatistas_n):
    """r_c²L² (Rankine), β/(r_c²L²) (Lamb–Oseen), (r_c²L²)^n (Vatistas) or 0 (none)."""
    rc2l2 = core_radius**2 * np.maximum(length2, _ZERO_LENGTH)
    if core == "rankine":
        return rc2l2
    if core == "lamb_oseen":
        return LAMB_OSEEN_BETA / np.maximum(rc2l2, _TINY)
    if core == "vatistas":
        return rc2l2 * rc2l2 if vatistas_n == 2.0 else rc2l2**vatistas_n
    return np.zeros_like(rc2l2)


def _table(points, r0, gamma, core_term, length2):
    """Structure of arrays (T, 9, K): points, r0, Γ/4π, core term, L²."""
    table = np.empty((points.shape[0], _N_ROWS, points.shape[1]))
    table[:, _NX : _NX + 3] = np.moveaxis(points, 2, 1)
    table[:, _R0X : _R0X + 3] = np.moveaxis(r0, 2, 1)
    table[:, _COEF] = gamma / (4.0 * np.pi)
    table[:, _CORE] = core_term
    table[:, _LENGTH2] = length2
    return table


# Kernels are defined here and compiled at their first launch, after ensure_taichi().


@ti.func
def _factor(c2: ti.f64, core_term: ti.f64, model: ti.template(), n: ti.f64) -> ti.f64:
    f = 0.0
    if ti.static(model == 0):
        if c2 > _TINY:
            f = 1.0 / c2
    elif ti.static(model == 1):
        f = 1.0 / ti.max(c2, core_term, _TINY)
    elif ti.static(model == 2):
        x = c2 * core_term
        if x < 1e-4:  # series of (1 − e^{−x})/c2: exact to 1e-17 below this x
            f = core_term * (1.0 - x * (0.5 - x / 6.0))
        else:
            f = (1.0 - ti.exp(-x)) / c2
    else:
        f = ti.pow(ti.max(core_term + ti.pow(c2, n), _TINY), -1.0 / n)
    return f


@ti.func
def _dot(ax, ay, az, bx, by, bz):
    """a·b of vectors given by components (scalars, or _Lanes of eight points)."""
    return ax * bx + ay * by + az * bz


@ti.func
def _cross(ax, ay, az, bx, by, bz):
    """a × b of vectors given by components (scalars, or _Lanes of eight points)."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@ti.func
def _induced(
    r0x, r0y, r0z, r1x, r1y, r1z, r0_r2, inv1, inv2, coef, core_term, model: ti.template(), n
):
    """Velocity of one segment r0 = end − start at a point with r1 from its start, r0·r2 (r2
    from its end) and the inverse lengths of r1, r2: coef·(r0·r1/|r1| − r0·r2/|r2|)·core
    factor·(r1 × r2), where r1 × r2 = r0 × r1. Scalar components, not ti.Vector: in Taichi's
    real-matrix mode (:mod:`wake.taichi_runtime`) three-vectors become LLVM vectors of three,
    which ran these kernels up to three times slower (measured, benchmarks/README.md)."""
    cx, cy, cz = _cross(r0x, r0y, r0z, r1x, r1y, r1z)
    bracket = _dot(r0x, r0y, r0z, r1x, r1y, r1z) * inv1 - r0_r2 * inv2
    s = coef * bracket * _factor(_dot(cx, cy, cz, cx, cy, cz), core_term, model, n)
    return s * cx, s * cy, s * cz


@ti.kernel
def _chain_kernel(
    pts: ti.types.ndarray(dtype=ti.f64, ndim=3),
    table: ti.types.ndarray(dtype=ti.f64, ndim=3),
    out: ti.types.ndarray(dtype=ti.f64, ndim=3),
    model: ti.template(),
    n: ti.f64,
):
    for t, m in ti.ndrange(pts.shape[0], pts.shape[1]):
        px, py, pz = pts[t, m, 0], pts[t, m, 1], pts[t, m, 2]
        vx, vy, vz = 0.0, 0.0, 0.0
        r1x, r1y, r1z = px - table[t, 0, 0], py - table[t, 1, 0], pz - table[t, 2, 0]
        inv1 = ti.rsqrt(ti.max(_dot(r1x, r1y, r1z, r1x, r1y, r1z), _TINY))
        for j in range(table.shape[2] - 1):
            r2x = px - table[t, 0, j + 1]
            r2y = py - table[t, 1, j + 1]
            r2z = pz - table[t, 2, j + 1]
            inv2 = ti.rsqrt(ti.max(_dot(r2x, r2y, r2z, r2x, r2y, r2z), _TINY))  # next link's too
            coef = table[t, 6, j]
            if coef != 0.0:
                r0x, r0y, r0z = table[t, 3, j], table[t, 4, j], table[t, 5, j]
                r0_r2 = _dot(r0x, r0y, r0z, r2x, r2y, r2z)
                dx, dy, dz = _induced(
                    r0x, r0y, r0z, r1x, r1y, r1z, r0_r2, inv1, inv2, coef, table[t, 7, j], model, n
                )
                vx, vy, vz = vx + dx, vy + dy, vz + dz
            r1x, r1y, r1z = r2x, r2y, r2z
            inv1 = inv2
        out[t, m, 0] = vx
        out[t, m, 1] = vy
        out[t, m, 2] = vz


@ti.kernel
def _segment_kernel(
    pts: ti.types.ndarray(dtype=ti.f64, ndim=3),
    table: ti.types.ndarray(dtype=ti.f64, ndim=3),
    out: ti.types.ndarray(dtype=ti.f64, ndim=3),
    model: ti.template(),
    n: ti.f64,
):
    for t, m in ti.ndrange(pts.shape[0], pts.shape[1]):
        px, py, pz = pts[t, m, 0], pts[t, m, 1], pts[t, m, 2]
        vx, vy, vz = 0.0, 0.0, 0.0
        for j in range(table.shape[2]):
            r0x, r0y, r0z = table[t, 3, j], table[t, 4, j], table[t, 5, j]
            r1x, r1y, r1z = px - table[t, 0, j], py - table[t, 1, j], pz - table[t, 2, j]
            r2x, r2y, r2z = r1x - r0x, r1y - r0y, r1z - r0z
            inv1 = ti.rsqrt(ti.max(_dot(r1x, r1y, r1z, r1x, r1y, r1z), _TINY))
            inv2 = ti.rsqrt(ti.max(_dot(r2x, r2y, r2z, r2x, r2y, r2z), _TINY))
            r0_r2 = _dot(r0x, r0y, r0z, r2x, r2y, r2z)
            coef, core_term = table[t, 6, j], table[t, 7, j]
            dx, dy, dz = _induced(
                r0x, r0y, r0z, r1x, r1y, r1z, r0_r2, inv1, inv2, coef, core_term, model, n
            )
            vx, vy, vz = vx + dx, vy + dy, vz + dz
        out[t, m, 0] = vx
        out[t, m, 1] = vy
        out[t, m, 2] = vz


_LANES = 8
"""Points per SIMD vector of the Vatistas n = 2 kernels: eight float64 lanes fill an AVX-512
register (two AVX2 registers, where the segment kernel's loop then spills to the stack; four
lanes measured no faster there within the scatter: benchmarks/README.md), whatever vector
width Taichi's LLVM assumes for the host."""
_Lanes = ti.types.vector(_LANES, ti.f64)


@ti.func
def _load_lanes(pts: ti.template(), t, first):
    """Points ``first`` … ``first + 7`` of batch t as three vectors (x, y, z); past the end the
    last point is repeated (computed, not stored)."""
    last = pts.shape[1] - 1
    return (
        _Lanes([pts[t, ti.min(first + i, last), 0] for i in ti.static(range(_LANES))]),
        _Lanes([pts[t, ti.min(first + i, last), 1] for i in ti.static(range(_LANES))]),
        _Lanes([pts[t, ti.min(first + i, last), 2] for i in ti.static(range(_LANES))]),
    )


@ti.func
def _store_lanes(out: ti.template(), t, block, first, vx, vy, vz):
    """Lanes of (vx, vy, vz) as points ``first`` … of batch t and segment block ``block``, those
    past the end left out (each block writes its own part: summed in a fixed order afterwards,
    so that the result does not depend on the threads' timing, as atomic additions would)."""
    for i in ti.static(range(_LANES)):
        if first + i < out.shape[2]:
            out[t, block, first + i, 0] = vx[i]
            out[t, block, first + i, 1] = vy[i]
            out[t, block, first + i, 2] = vz[i]


@ti.kernel
def _segment_kernel_vatistas2(
    pts: ti.types.ndarray(dtype=ti.f64, ndim=3),
    table: ti.types.ndarray(dtype=ti.f64, ndim=3),
    out: ti.types.ndarray(dtype=ti.f64, ndim=4),
):
    """Per-segment kernel, Vatistas n = 2, eight points as the lanes of one vector:

        v = Γ/4π · (r0·r1 |r2| − r0·r2 |r1|) / (|r1| |r2| √(r_c⁴L⁴ + c2²) + guard) · r0 × r1,

    three square roots and one division per interaction, as the plain formula; the guard makes
    a point at an end (|r| = 0, r0 × r1 = 0) give zero, not 0 · ∞."""
    n_segments, n_blocks = table.shape[2], out.shape[1]
    for t, block, group in ti.ndrange(
        pts.shape[0], n_blocks, (pts.shape[1] + _LANES - 1) // _LANES
    ):
        first = _LANES * group
        px, py, pz = _load_lanes(pts, t, first)
        vx, vy, vz = _Lanes(0.0), _Lanes(0.0), _Lanes(0.0)
        for j in range(block * n_segments // n_blocks, (block + 1) * n_segments // n_blocks):
            r0x, r0y, r0z = table[t, 3, j], table[t, 4, j], table[t, 5, j]
            r1x, r1y, r1z = px - table[t, 0, j], py - table[t, 1, j], pz - table[t, 2, j]
            r2x, r2y, r2z = r1x - r0x, r1y - r0y, r1z - r0z
            cx, cy, cz = _cross(r0x, r0y, r0z, r1x, r1y, r1z)
            c2 = _dot(cx, cy, cz, cx, cy, cz)
            dist1 = ti.sqrt(_dot(r1x, r1y, r1z, r1x, r1y, r1z))
            dist2 = ti.sqrt(_dot(r2x, r2y, r2z, r2x, r2y, r2z))
            bracket = (
                _dot(r0x, r0y, r0z, r1x, r1y, r1z) * dist2
                - _dot(r0x, r0y, r0z, r2x, r2y, r2z) * dist1
            )
            den = dist1 * dist2 * ti.sqrt(table[t, 7, j] + c2 * c2) + _DIVISION_GUARD
            s = table[t, 6, j] * bracket / den
            vx += s * cx
            vy += s * cy
            vz += s * cz
        _store_lanes(out, t, block, first, vx, vy, vz)


@ti.kernel
def _chain_kernel_vatistas2(
    pts: ti.types.ndarray(dtype=ti.f64, ndim=3),
    table: ti.types.ndarray(dtype=ti.f64, ndim=3),
    out: ti.types.ndarray(dtype=ti.f64, ndim=4),
):
    """Chain kernel, Vatistas n = 2, eight points as the lanes of one vector. Link j joins node
    j to node j + 1; only r2 = P − node_(j+1) is formed (r0 × r1 = r0 × r2, r0·r1 = r0·r2 +
    L²) and |P − node| is carried to the next link: two square roots and one division per
    interaction. At node j (r1 = 0) r2 = −r0 exactly, and the link must add exactly nothing,
    as the reference's r1/|r1| := 0 gives (the guard alone is left in the denominator): r0 × r2
    and the bracket are zero in exact arithmetic, and the chained test's points on the nodes
    check that the compiled kernel gives zero too (LLVM fuses some of its products into
    multiply–adds on AVX2 machines; there too it held, 300 random links, 24 Dec 2026)."""
    n_links, n_blocks = table.shape[2] - 1, out.shape[1]
    for t, block, group in ti.ndrange(
        pts.shape[0], n_blocks, (pts.shape[1] + _LANES - 1) // _LANES
    ):
        first = _LANES * group
        px, py, pz = _load_lanes(pts, t, first)
        vx, vy, vz = _Lanes(0.0), _Lanes(0.0), _Lanes(0.0)
        start, stop = block * n_links // n_blocks, (block + 1) * n_links // n_blocks
        r1x, r1y, r1z = px - table[t, 0, start], py - table[t, 1, start], pz - table[t, 2, start]
        dist1 = ti.sqrt(_dot(r1x, r1y, r1z, r1x, r1y, r1z))
        for j in range(start, stop):
            r0x, r0y, r0z = table[t, 3, j], table[t, 4, j], table[t, 5, j]
            r2x = px - table[t, 0, j + 1]
            r2y = py - table[t, 1, j + 1]
            r2z = pz - table[t, 2, j + 1]
            cx, cy, cz = _cross(r0x, r0y, r0z, r2x, r2y, r2z)
            c2 = _dot(cx, cy, cz, cx, cy, cz)
            dist2 = ti.sqrt(_dot(r2x, r2y, r2z, r2x, r2y, r2z))  # shared with the next link
            r0_r2 = _dot(r0x, r0y, r0z, r2x, r2y, r2z)
            bracket = (r0_r2 + table[t, 8, j]) * dist2 - r0_r2 * dist1
            den = dist1 * dist2 * ti.sqrt(table[t, 7, j] + c2 * c2) + _DIVISION_GUARD
            s = table[t, 6, j] * bracket / den
            vx += s * cx
            vy += s * cy
            vz += s * cz
            dist1 = dist2
        _store_lanes(out, t, block, first, vx, vy, vz)


def _segment_blocks(n_groups):
    """Blocks the segments of the Vatistas n = 2 kernels are split into: enough tasks per batch
    (groups of points × blocks, at least :data:`_MIN_TASKS`) for the threads to share the work
    evenly. Measured with the scalar kernels before the eight lanes (M = N = 3e3, two threads):
    750 groups of four points scaled from one thread to two by only 1.48; split in two, the
    segment kernel ran 883–896 M/s against 653; at 3e4 the split changed nothing
    (benchmarks/README.md). At 3e3 the eight lanes leave 375 groups: four blocks."""
    return max(1, min(_MAX_BLOCKS, -(-_MIN_TASKS // max(n_groups, 1))))


def _taichi(pts, a, b, g, rc, core, vatistas_n):
    """Chain kernel where the segments mostly continue each other, segment kernel otherwise;
    the specialised kernels for the Vatistas n = 2 core."""
    return prepared_launch(pts, a, b, g, rc, core, vatistas_n)()


def prepared_launch(pts, a, b, g, rc, core, vatistas_n):
    """The Taichi evaluation split at its kernel launch.

    Parameters
    ----------
    pts, a, b, g, rc, core, vatistas_n
        As in :func:`evaluate_batched`, already validated.

    Returns
    -------
    callable
        With no arguments: launches the kernel chosen here on the table built here and returns
        the velocities, shape (T, M, 3) (its output buffer is reused by the next launch).
        ``benchmarks/bench_biot_savart.py`` times it alone: the rest of a call (checks, chain
        detection, table) is the call's overhead.
    """
    ensure_taichi()
    if not (pts.shape[1] and a.shape[1]):
        return lambda: np.zeros_like(pts)
    starts = chain_starts(a, b)
    chained = a.shape[1] > 1 and np.mean(starts[1:]) <= 0.5
    if chained:
        table = chain_table(a, b, g, rc, core, vatistas_n, starts=starts)
    else:
        table = segment_table(a, b, g, rc, core, vatistas_n)
    if core == "vatistas" and vatistas_n == 2.0:
        kernel = _chain_kernel_vatistas2 if chained else _segment_kernel_vatistas2
        # from one batch's groups: a batch's result does not depend on the others in the call
        blocks = _segment_blocks(-(-pts.shape[1] // _LANES))
        parts = np.empty((pts.shape[0], blocks, *pts.shape[1:]))

        def launch():
            kernel(pts, table, parts)
            return parts[:, 0] if blocks == 1 else parts.sum(axis=1)

        return launch
    general = _chain_kernel if chained else _segment_kernel
    out = np.empty_like(pts)  # the general kernels write every point

    def launch_general():
        general(pts, table, out, _MODEL_CODE[core], float(vatistas_n))
        return out

    return launch_general


def _numpy(pts, a, b, g, rc, core, vatistas_n, chunk=2_000_000):
    """Reference: the textbook formula, vectorised over (points × segments) in chunks."""
    out = np.zeros_like(pts)
    n_seg = a.shape[1]
    step = max(1, chunk // max(n_seg, 1))
    for t in range(pts.shape[0]):
        r0 = b[t] - a[t]
        length2 = np.einsum("nk,nk->n", r0, r0)
        live = length2 >= _ZERO_LENGTH
        for i0 in range(0, pts.shape[1], step):
            p = pts[t, i0 : i0 + step, None, :]
            r1 = p - a[t][None]
            r2 = p - b[t][None]
            cross = np.cross(r1, r2)
            c2 = np.einsum("mnk,mnk->mn", cross, cross)
            n1 = np.sqrt(np.einsum("mnk,mnk->mn", r1, r1))
            n2 = np.sqrt(np.einsum("mnk,mnk->mn", r2, r2))
            with np.errstate(divide="ignore", invalid="ignore"):
                u1 = np.where(n1[..., None] > 0, r1 / n1[..., None], 0.0)
                u2 = np.where(n2[..., None] > 0, r2 / n2[..., None], 0.0)
                bracket = np.einsum("nk,mnk->mn", r0, u1 - u2)
                h2 = c2 / np.where(live, length2, 1.0)
                f = _regularised_factor(h2, c2, length2, rc[t], core, vatistas_n)
            coef = np.where(live, g[t] / (4.0 * np.pi), 0.0)
            out[t, i0 : i0 + step] = np.einsum("mn,mnk->mk", coef * bracket * f, cross)
    return out


def _regularised_factor(h2, c2, length2, rc, core, n):
    """K(h)/|r1 × r2|², written in terms of h² so that it stays finite on the axis."""
    rc2 = rc**2
    if core == "none":
        return np.where(c2 > _TINY, 1.0 / np.maximum(c2, _TINY), 0.0)
    if core == "rankine":
        return 1.0 / np.maximum(length2 * np.maximum(h2, rc2), _TINY)
    if core == "lamb_oseen":
        x = LAMB_OSEEN_BETA * h2 / np.maximum(rc2, _TINY)
        small = LAMB_OSEEN_BETA / np.maximum(rc2 * length2, _TINY)
        return np.where(x < 1e-8, small, -np.expm1(-x) / np.maximum(c2, _TINY))
    return 1.0 / np.maximum(length2 * (rc2**n + h2**n) ** (1.0 / n), _TINY)


def induced_velocity(
    points,
    seg_start,
    seg_end,
    gamma,
    core_radius,
    core="vatistas",
    backend="taichi",
    vatistas_n=2.0,
):
    """Velocity induced at points by straight vortex segments.

    Parameters
    ----------
    points : array_like, shape (M, 3) or (T, M, 3)
        Evaluation points, units of R.
    seg_start, seg_end : array_like, shape (N, 3) or (T, N, 3)
        Segment end points, units of R; the vorticity points from start to end. With a leading
        batch axis T, batch t of the points sees only batch t of the segments.
    gamma : array_like, broadcastable to (N,) or (T, N)
        Circulation, units of ΩR².
    core_radius : array_like, broadcastable to (N,) or (T, N)
        Core radius ≥ 0, units of R (zero gives the singular law).
    core : {"none", "rankine", "lamb_oseen", "vatistas"}
        Core model (:mod:`wake.core`).
    backend : {"taichi", "numpy"}
        The Taichi CPU kernel, or the NumPy reference.
    vatistas_n : float
        Vatistas exponent n (default 2).

    Returns
    -------
    ndarray, shape (M, 3) or (T, M, 3)
        Induced velocity, units of ΩR (for Γ in ΩR² and lengths in R).
    """
    check_core(core, vatistas_n)
    if backend not in BACKENDS:
        raise WakeInputError(f"backend = {backend!r} is not one of {BACKENDS}")
    pts, a, b, g, rc, squeeze = _check_inputs(points, seg_start, seg_end, gamma, core_radius)
    out = evaluate_batched(pts, a, b, g, rc, core, backend, float(vatistas_n))
    return out[0] if squeeze else out


def evaluate_batched(points, seg_start, seg_end, gamma, core_radius, core, backend, vatistas_n):
    """:func:`induced_velocity` on batched, already validated inputs (the wake's hot path).

    Parameters
    ----------
    points : ndarray, shape (T, M, 3), float64
    seg_start, seg_end : ndarray, shape (T, N, 3), float64
    gamma, core_radius : ndarray, shape (T, N), float64
    core, backend, vatistas_n
        As in :func:`induced_velocity`, already checked.

    Returns
    -------
    ndarray, shape (T, M, 3)
    """
    run = _taichi if backend == "taichi" else _numpy
    return run(
        np.ascontiguousarray(points),
        seg_start,
        seg_end,
        np.ascontiguousarray(gamma),
        np.ascontiguousarray(core_radius),
        core,
        vatistas_n,
    )
