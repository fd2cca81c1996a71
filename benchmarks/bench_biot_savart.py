"""Biot–Savart throughput: the Taichi kernels against the best Numba kernels a user would write.

Interactions per second (points × segments / wall time) in float64 with the Vatistas n = 2 core,
the wake's production case, for M = N = 3e3, 1e4, 3e4 and two sets of segments:

- random segments 0.05 R long (no shared end points): ``wake.induced_velocity`` uses its
  per-segment kernel;
- four helical filaments of N/4 chained segments (end points shared, like tip vortices): the
  chain kernel.

The Numba kernels are the plain formula written as well as Numba allows: structure of arrays
(contiguous x, y, z), ``njit(parallel=True, fastmath=True)`` over the points, three square roots
and one division per interaction for random segments, two square roots and one division for
filaments (|P − node| once per node, the filaments walked as one chain), no guards (valid away
from the segments' lines, as for the random points here). Both sides are timed on the whole call
from segment end points (their O(N) tables included), alternately, after a warm-up call that
compiles them: best of five rounds, or of up to twenty while the rounds so far took under 2 s
(the M = N = 3e3 cases, whose 10–40 ms calls a shared machine's load otherwise decides). Under
load the two-thread ratios still scatter, probably because Numba splits the points into equal
shares ahead of time while Taichi hands them out in blocks: quote a quiet run, or ``--one-core``.
Both are checked against the NumPy reference (``backend="numpy"``, timed on 200 points, its cost
being linear in M) to 1e-12 of the largest velocity.

The column "overhead" is the share of the Taichi call spent outside its kernel launch (checks,
chain detection, table, the blocks' sum: :func:`wake.biot_savart.prepared_launch` timed alone,
alternately with the rest); "kernels" is the Taichi kernel launch against the Numba kernel
launch, each on its prepared arrays (Numba's columns, link constants and output allocated
beforehand), the kernels compared like for like.

Run: ``.venv/bin/python benchmarks/bench_biot_savart.py``; with ``--baseline FILE`` (an older
wake/biot_savart.py, e.g. ``git show REV:wake/biot_savart.py``) that version's kernels are timed
beside, in the same process; with ``--one-core`` both run one thread and are timed by CPU time,
rates per core that a shared machine's load barely moves.
"""

import argparse
import importlib.util
import os
import time
from pathlib import Path

# Numba's OpenMP threads otherwise spin for a while after each parallel loop, taking the cores
# from the Taichi call that follows (M = N = 3e3: Taichi 653 M/s after Numba, 890 alone); with
# them waiting passively Numba's own rate is unchanged (632 against 635 M/s, measured).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numpy as np

from wake.biot_savart import _check_inputs, induced_velocity, prepared_launch

SIZES = (3_000, 10_000, 30_000)
N_FILAMENTS = 4
NUMPY_POINTS = 200
AGREEMENT = 1e-12  # of max |v|: both compiled kernels reach the reference to round-off


def _numba_kernels():
    """The Numba kernels (bench extra only): random segments, and chained filaments."""
    import numba

    @numba.njit(parallel=True, fastmath=True, cache=True)
    def segments(px, py, pz, ax, ay, az, r0x, r0y, r0z, coef, core, ox, oy, oz):
        for m in numba.prange(px.shape[0]):
            vx = vy = vz = 0.0
            for j in range(ax.shape[0]):
                r1x, r1y, r1z = px[m] - ax[j], py[m] - ay[j], pz[m] - az[j]
                r2x, r2y, r2z = r1x - r0x[j], r1y - r0y[j], r1z - r0z[j]
                cx = r0y[j] * r1z - r0z[j] * r1y
                cy = r0z[j] * r1x - r0x[j] * r1z
                cz = r0x[j] * r1y - r0y[j] * r1x
                c2 = cx * cx + cy * cy + cz * cz
                n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
                n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
                d1 = r0x[j] * r1x + r0y[j] * r1y + r0z[j] * r1z
                d2 = r0x[j] * r2x + r0y[j] * r2y + r0z[j] * r2z
                s = coef[j] * (d1 * n2 - d2 * n1) / (n1 * n2 * np.sqrt(core[j] + c2 * c2))
                vx += s * cx
                vy += s * cy
                vz += s * cz
            ox[m], oy[m], oz[m] = vx, vy, vz

    @numba.njit(parallel=True, fastmath=True, cache=True)
    def filaments(px, py, pz, nx, ny, nz, r0x, r0y, r0z, coef, core, ox, oy, oz):
        # link j joins node j to node j + 1 (zero strength between two filaments)
        for m in numba.prange(px.shape[0]):
            vx = vy = vz = 0.0
            r1x, r1y, r1z = px[m] - nx[0], py[m] - ny[0], pz[m] - nz[0]
            n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
            for j in range(nx.shape[0] - 1):
                r2x, r2y, r2z = px[m] - nx[j + 1], py[m] - ny[j + 1], pz[m] - nz[j + 1]
                n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
                cx = r0y[j] * r1z - r0z[j] * r1y
                cy = r0z[j] * r1x - r0x[j] * r1z
                cz = r0x[j] * r1y - r0y[j] * r1x
                c2 = cx * cx + cy * cy + cz * cz
                d1 = r0x[j] * r1x + r0y[j] * r1y + r0z[j] * r1z
                d2 = r0x[j] * r2x + r0y[j] * r2y + r0z[j] * r2z
                s = coef[j] * (d1 * n2 - d2 * n1) / (n1 * n2 * np.sqrt(core[j] + c2 * c2))
                vx += s * cx
                vy += s * cy
                vz += s * cz
                r1x, r1y, r1z, n1 = r2x, r2y, r2z, n2
            ox[m], oy[m], oz[m] = vx, vy, vz

    def link_constants(r0, gamma, core_radius):
        length2 = np.einsum("nk,nk->n", r0, r0)
        return (*_columns(r0), gamma / (4 * np.pi), (core_radius**2 * length2) ** 2)

    def prepare_segments(points, seg_start, seg_end, gamma, core_radius):
        """The call split at its kernel launch: returns the launch (no arguments)."""
        out = [np.empty(len(points)) for _ in range(3)]
        consts = link_constants(seg_end - seg_start, gamma, core_radius)
        columns = (*_columns(points), *_columns(seg_start), *consts, *out)

        def launch():
            segments(*columns)
            return np.column_stack(out)

        return launch

    def prepare_filaments(points, nodes, gamma, core_radius):
        """``nodes`` (F, K + 1, 3): F filaments of K segments; gamma, core_radius (F, K). The
        filaments are walked as one chain of nodes (one loop: faster than a loop per filament,
        measured 420 against 265 M interactions/s on one core). Returns the launch."""
        flat = nodes.reshape(-1, 3)
        r0 = np.zeros_like(flat)
        r0[:-1] = flat[1:] - flat[:-1]
        link = np.zeros((2, *nodes.shape[:2]))
        link[:, :, :-1] = gamma, core_radius  # the link leaving a filament's last node: Γ = 0
        consts = link_constants(r0, link[0].ravel(), link[1].ravel())
        out = [np.empty(len(points)) for _ in range(3)]
        columns = (*_columns(points), *_columns(flat), *consts, *out)

        def launch():
            filaments(*columns)
            return np.column_stack(out)

        return launch

    return prepare_segments, prepare_filaments


def _columns(xyz):
    """Contiguous x, y, z columns of an (N, 3) array (structure of arrays)."""
    return tuple(np.ascontiguousarray(xyz[:, k]) for k in range(3))


def _helices(n_seg, rng):
    """Four interleaved helices of n_seg/4 segments (4 turns each) and random points around them."""
    per = n_seg // N_FILAMENTS
    theta = np.linspace(0.0, 8 * np.pi, per + 1)
    phase = 2 * np.pi * np.arange(N_FILAMENTS)[:, None] / N_FILAMENTS
    angle = theta + phase  # (4, per + 1)
    nodes = np.stack(
        [np.cos(angle), np.sin(angle), np.broadcast_to(-0.05 * theta, angle.shape)], -1
    )
    points = rng.uniform([-1.5, -1.5, -1.3], [1.5, 1.5, 0.1], size=(n_seg, 3))
    return points, nodes


def _best_times(calls, repeats=5, clock=time.perf_counter, budget=2.0, max_repeats=20):
    """Best time of each call, the calls alternating so that load hits them alike: ``repeats``
    rounds, then more (up to ``max_repeats``) while the rounds so far took less than ``budget``
    seconds, so that the short cases (M = N = 3e3: 10–40 ms a call) get the extra chances a
    shared machine's load needs to leave one quiet round in each."""
    best = [np.inf] * len(calls)
    results = [None] * len(calls)
    start = clock()
    rounds = 0
    while rounds < repeats or (rounds < max_repeats and clock() - start < budget):
        for i, call in enumerate(calls):
            t0 = clock()
            results[i] = call()
            best[i] = min(best[i], clock() - t0)
        rounds += 1
    return best, results


def _case(kind, n, rng, numba_runs, taichi_runs, clock):
    """Rates (M interactions/s) on one case, with the accuracy checked: the whole calls of each
    Taichi version and of Numba, the two kernel launches alone (the current Taichi version's
    and Numba's), and NumPy."""
    prepare_segments, prepare_filaments = numba_runs
    if kind == "segments":
        points = rng.uniform(-1.5, 1.5, size=(n, 3))
        start = rng.uniform(-1.5, 1.5, size=(n, 3))
        end = start + 0.05 * rng.normal(size=(n, 3))
        gamma, rc = rng.normal(size=n) * 0.01, np.full(n, 0.01)

        def numba_prepared(p):
            return prepare_segments(p, start, end, gamma, rc)
    else:
        points, nodes = _helices(n, rng)
        gamma = rng.normal(size=(N_FILAMENTS, nodes.shape[1] - 1)) * 0.01
        rc = np.full(gamma.shape, 0.01)
        start, end = nodes[:, :-1].reshape(-1, 3), nodes[:, 1:].reshape(-1, 3)

        def numba_prepared(p):
            return prepare_filaments(p, nodes, gamma, rc)

    args = (start, end, gamma.ravel(), rc.ravel())
    # the kernel launches alone: the rest of each call is that call's overhead
    taichi_kernel = prepared_launch(*_check_inputs(points, *args)[:5], "vatistas", 2.0)
    numba_kernel = numba_prepared(points)
    calls = [lambda f=f: f(points, *args) for f in taichi_runs]
    calls += [lambda: numba_prepared(points)(), taichi_kernel, numba_kernel]
    for f in taichi_runs:
        f(points[:10], *args)  # compile / load from cache
    numba_prepared(points[:10])()
    times, results = _best_times(calls, clock=clock)
    sub = points[:NUMPY_POINTS]
    (t_np,), (v_np,) = _best_times(
        [lambda: induced_velocity(sub, *args, backend="numpy")], 1, clock, max_repeats=1
    )
    scale = np.abs(v_np).max()
    results[-2] = results[-2][0]  # the Taichi launch keeps the batch axis
    for v in results:
        error = np.abs(v[:NUMPY_POINTS] - v_np).max() / scale
        assert error <= AGREEMENT, f"a kernel differs from the NumPy reference by {error:.1e}"
    work = len(points) * len(start) / 1e6
    rates = [work / t for t in times]
    return rates[:-2], rates[-2:], len(sub) * len(start) / 1e6 / t_np


def _load_baseline(path):
    """``induced_velocity`` of another version of wake/biot_savart.py (e.g. from git show)."""
    spec = importlib.util.spec_from_file_location("baseline_biot_savart", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.induced_velocity


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--baseline",
        type=Path,
        help="another version of wake/biot_savart.py, timed beside this one (column 'before')",
    )
    parser.add_argument(
        "--one-core",
        action="store_true",
        help="one thread each, timed by CPU time: rates per core that a busy machine barely moves",
    )
    options = parser.parse_args(argv)
    clock = time.perf_counter
    if options.one_core:
        os.environ["ROTORVIB_TAICHI_THREADS"] = "1"  # read at Taichi's first launch
        clock = time.process_time
    taichi_runs = [induced_velocity]
    names = ["Taichi"]
    if options.baseline:
        taichi_runs.append(_load_baseline(options.baseline))
        names.append("before")
    numba_runs = _numba_kernels()
    if options.one_core:
        import numba

        numba.set_num_threads(1)
    rng = np.random.default_rng(0)
    unit = "per CPU second, one thread each" if options.one_core else "per second"
    print(f"Biot–Savart, float64, Vatistas n = 2: million interactions {unit}")
    print(f"load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} CPUs)")
    ratios = [f"{name}/Numba" for name in names]
    print(
        f"{'case':>9} {'M = N':>7} "
        + " ".join(f"{c:>8}" for c in [*names, "Numba", "NumPy"])
        + "".join(f"{c:>13}" for c in [*ratios, "Taichi/NumPy", "overhead", "kernels"])
    )
    rows = []
    for kind in ("segments", "filaments"):
        for n in SIZES:
            rates, kernels, numpy_rate = _case(kind, n, rng, numba_runs, taichi_runs, clock)
            rows.append((kind, n, *rates, numpy_rate))
            figures = [f"{r:>8.1f}" for r in rates] + [f"{numpy_rate:>8.2f}"]
            quotients = [f"{r / rates[-1]:>13.2f}" for r in rates[:-1]]
            quotients.append(f"{rates[0] / numpy_rate:>13.0f}")
            # the share of the Taichi call outside its kernel launch, and launch against launch
            quotients.append(f"{1.0 - rates[0] / kernels[0]:>12.1%}")
            quotients.append(f"{kernels[0] / kernels[1]:>13.2f}")
            print(f"{kind:>9} {n:>7} " + " ".join(figures) + "".join(quotients), flush=True)
    print(f"load average at end: {os.getloadavg()[0]:.2f}")
    return rows


if __name__ == "__main__":
    main()
