"""Biot–Savart kernels: Taichi against the NumPy reference, and both against exact solutions."""

import os
import subprocess
import sys

import numpy as np
import pytest

from wake.biot_savart import _LANES, MAX_COORDINATE, chain_table, induced_velocity
from wake.core import CORE_MODELS, LAMB_OSEEN_BETA, core_factor, squire_core_radius
from wake.errors import WakeInputError

CASES = [(c, 2.0) for c in CORE_MODELS] + [("vatistas", 1.0), ("vatistas", 3.5)]


def _rel_diff(a, b):
    """Largest difference relative to the largest velocity of the case (norm-wise)."""
    return np.abs(a - b).max() / np.abs(b).max()


def _random_case(rng, m=300, n=250):
    points = rng.normal(size=(m, 3))
    start = rng.normal(size=(n, 3))
    end = start + 0.2 * rng.normal(size=(n, 3))
    return points, start, end, rng.normal(size=n), rng.uniform(0.01, 0.1, size=n)


def _near_singular_case(rng):
    """Points on segments, at their ends, on their lines' extensions, within 1e-9 of the axis,
    and zero-length segments."""
    points, start, end, gamma, rc = _random_case(rng, m=200, n=60)
    end[:5] = start[:5]  # zero-length segments
    t = rng.uniform(-0.5, 1.5, size=(40, 1))
    on_line = start[10:50] + t * (end[10:50] - start[10:50])
    near_axis = on_line + 1e-9 * rng.normal(size=on_line.shape)
    points = np.concatenate([points, start[:60], end[:60], on_line, near_axis])
    return points, start, end, gamma, rc


@pytest.mark.parametrize(("core", "n"), CASES)
def test_taichi_matches_numpy_reference(core, n):
    # Same formula in two codes; 1e-12 leaves room for the different association of the
    # floating-point operations (measured ~1e-15) and fails on any algebraic slip.
    rng = np.random.default_rng(1)
    near = _near_singular_case(rng)
    if core == "none":
        # Without a core, near a line the velocity ~ 1/h is ill-conditioned (condition number
        # |r|/h, up to 1e16 for points rounded onto a line): keep the exact segment ends only.
        near = (near[0][:-80], *near[1:])
    for case in (_random_case(rng), near):
        v_ti = induced_velocity(*case, core=core, vatistas_n=n)
        v_np = induced_velocity(*case, core=core, vatistas_n=n, backend="numpy")
        assert np.all(np.isfinite(v_ti))
        assert _rel_diff(v_ti, v_np) <= 1e-12


def test_taichi_matches_numpy_on_batches():
    # Batch t of the points must see only batch t of the segments (the wake at one azimuth).
    rng = np.random.default_rng(2)
    points = rng.normal(size=(3, 50, 3))
    start = rng.normal(size=(3, 40, 3))
    end = start + 0.3 * rng.normal(size=(3, 40, 3))
    gamma = rng.normal(size=(3, 40))
    v_ti = induced_velocity(points, start, end, gamma, 0.05)
    v_np = induced_velocity(points, start, end, gamma, 0.05, backend="numpy")
    assert _rel_diff(v_ti, v_np) <= 1e-12
    one = induced_velocity(points[1], start[1], end[1], gamma[1], 0.05)
    assert np.array_equal(one, v_ti[1])


@pytest.mark.parametrize("backend", ["taichi", "numpy"])
def test_finite_segment_exact(backend):
    # (Γ/4πh)(cos θ1 − cos θ2), θ the angles between the segment and the rays to its ends,
    # pointing along start→end × start→point: exact, so only round-off is allowed.
    rng = np.random.default_rng(3)
    start, end = np.array([[0.0, 0.0, 0.0]]), np.array([[1.3, 0.0, 0.0]])
    points = np.column_stack(
        [rng.uniform(-1, 2.5, 20), rng.uniform(-1, 1, 20), rng.uniform(-1, 1, 20)]
    )
    v = induced_velocity(points, start, end, 0.7, 0.0, core="none", backend=backend)
    r1, r2 = points - start, points - end
    h = np.hypot(points[:, 1], points[:, 2])
    cos1, cos2 = r1[:, 0] / np.linalg.norm(r1, axis=1), r2[:, 0] / np.linalg.norm(r2, axis=1)
    speed = 0.7 / (4 * np.pi * h) * (cos1 - cos2)
    direction = np.column_stack([np.zeros(20), -points[:, 2], points[:, 1]]) / h[:, None]
    np.testing.assert_allclose(v, speed[:, None] * direction, rtol=1e-13, atol=1e-15)


def _ngon(n_sides, radius):
    angle = 2 * np.pi * np.arange(n_sides + 1) / n_sides
    ring = radius * np.column_stack([np.cos(angle), np.sin(angle), np.zeros(n_sides + 1)])
    return ring[:-1], ring[1:]


@pytest.mark.parametrize("n_sides", [3, 4, 7, 36])
def test_regular_polygon_centre_and_axis(n_sides):
    # Each side at distance a = R cos(π/N) from the axis, half-length s = R sin(π/N): at height z
    # it induces Γ/(4πh) · 2s/√(h²+s²), h² = z² + a², of which a/h along the axis. Exact.
    radius, gamma = 0.8, 1.7
    start, end = _ngon(n_sides, radius)
    z = np.array([0.0, 0.1, 0.5, 2.0, -1.0])
    points = np.column_stack([np.zeros_like(z), np.zeros_like(z), z])
    v = induced_velocity(points, start, end, gamma, 0.0, core="none")
    a, s = radius * np.cos(np.pi / n_sides), radius * np.sin(np.pi / n_sides)
    h2 = z**2 + a**2
    axial = n_sides * gamma * a * s / (2 * np.pi * h2 * np.sqrt(h2 + s**2))
    np.testing.assert_allclose(v[:, 2], axial, rtol=1e-13)
    np.testing.assert_allclose(v[:, :2], 0.0, atol=1e-14 * axial.max())
    assert np.isclose(v[0, 2], n_sides * gamma * np.tan(np.pi / n_sides) / (2 * np.pi * radius))


def test_polygon_tends_to_circular_ring():
    # The N-gon's axis velocity tends to the ring's Γ R²/(2(R²+z²)^{3/2}) with an O(1/N²)
    # error: quadrupling N must cut the error by about 16 (12 allows the next-order term).
    z = np.array([0.0, 0.3, 1.0])
    points = np.column_stack([np.zeros(3), np.zeros(3), z])
    ring = 1.0 / (2 * (1.0 + z**2) ** 1.5)
    errors = []
    for n in (24, 96):
        v = induced_velocity(points, *_ngon(n, 1.0), 1.0, 0.0, core="none")
        errors.append(np.abs(v[:, 2] / ring - 1).max())
    assert errors[1] < 2e-3
    assert errors[0] / errors[1] > 12


@pytest.mark.parametrize(("core", "n"), CASES)
def test_segment_equals_sum_of_halves(core, n):
    # The core factor depends on the distance from the common line, so splitting is exact
    # for every model: only round-off is allowed.
    rng = np.random.default_rng(4)
    start, end = rng.normal(size=(1, 3)), rng.normal(size=(1, 3))
    mid = start + rng.uniform(0.2, 0.8) * (end - start)
    points = rng.normal(size=(100, 3))
    whole = induced_velocity(points, start, end, 1.1, 0.2, core=core, vatistas_n=n)
    halves = induced_velocity(
        points, np.vstack([start, mid]), np.vstack([mid, end]), 1.1, 0.2, core=core, vatistas_n=n
    )
    assert _rel_diff(halves, whole) < 1e-12


@pytest.mark.parametrize(("core", "n"), CASES)
def test_long_cored_vortex_swirl_profile(core, n):
    # Seen from its middle, a segment of half-length ℓ induces (Γ/4πh)·2ℓ/√(ℓ²+h²) times the
    # core factor K(h) of the model, across the core and far outside it: exact to round-off.
    rc, half = 0.05, 3.0
    h = np.geomspace(0.01, 20, 40) * rc
    points = np.column_stack([np.zeros_like(h), h, np.zeros_like(h)])
    v = induced_velocity(points, [[-half, 0, 0]], [[half, 0, 0]], 2.0, rc, core, "taichi", n)
    singular = 2.0 / (4 * np.pi * h) * 2 * half / np.sqrt(half**2 + h**2)
    np.testing.assert_allclose(v[:, 2], singular * core_factor(h, rc, core, n), rtol=1e-12)
    np.testing.assert_allclose(v[:, :2], 0.0, atol=1e-14)
    if core in ("lamb_oseen", "vatistas") and n == 2.0:
        peak = h[np.argmax(v[:, 2])]  # both models put the peak swirl at h = r_c
        assert abs(peak / rc - 1) < 0.2  # the grid spacing in h is 21 %


def test_core_models_reduce_to_singular_law_far_from_core():
    # Analytical far-field deficits 1 − K(h) at h = 10 r_c: Rankine 0, Lamb–Oseen e^{-100β},
    # Vatistas (1/n)(r_c/h)^{2n} to first order; the kernel must reproduce them.
    rng = np.random.default_rng(5)
    start, end = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    rc = 1e-3
    points = rng.normal(size=(200, 3))
    singular = induced_velocity(points, start, end, 1.0, 0.0, core="none")
    r1, r2 = points[:, None] - start, points[:, None] - end
    h = np.linalg.norm(np.cross(r1, r2), axis=2) / np.linalg.norm(end - start, axis=1)
    far = h.min() > 10 * rc
    assert far, "random points must lie far from the cores for this test"
    for core, deficit in (("rankine", 1e-13), ("lamb_oseen", 1e-13), ("vatistas", 0.5e-4)):
        v = induced_velocity(points, start, end, 1.0, rc, core=core)
        assert _rel_diff(v, singular) < deficit
    assert np.exp(-100 * LAMB_OSEEN_BETA) < 1e-13


def test_singular_configurations_are_finite():
    # On a segment, at its ends and on its line the cross product vanishes, so does the velocity;
    # a zero-length segment induces nothing anywhere, itself included. Every core, even none.
    start, end = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0]])
    on_line = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.5, 0, 0], [2.0, 0, 0], [-3.0, 0, 0]])
    dot, anywhere = np.array([[1.0, 1.0, 1.0]]), np.array([[1.0, 1, 1], [1.0, 1, 1.5], [0.0, 0, 0]])
    for core, n in CASES:
        for backend in ("taichi", "numpy"):
            for p, a, b in ((on_line, start, end), (anywhere, dot, dot)):
                v = induced_velocity(p, a, b, 1.0, 0.0, core, backend, n)
                assert np.array_equal(v, np.zeros_like(v)), (core, backend)


def test_bad_inputs_name_the_field():
    p, a, b = np.zeros((2, 3)), np.zeros((1, 3)), np.ones((1, 3))
    with pytest.raises(WakeInputError, match="core = 'scully'"):
        induced_velocity(p, a, b, 1.0, 0.1, core="scully")
    with pytest.raises(WakeInputError, match="backend"):
        induced_velocity(p, a, b, 1.0, 0.1, backend="cuda")
    with pytest.raises(WakeInputError, match="core_radius"):
        induced_velocity(p, a, b, 1.0, -0.1)
    with pytest.raises(WakeInputError, match="seg_end"):
        induced_velocity(p, a, np.ones((2, 3)), 1.0, 0.1)
    with pytest.raises(WakeInputError, match="points"):
        induced_velocity(np.zeros((2, 2)), a, b, 1.0, 0.1)
    with pytest.raises(WakeInputError, match="vatistas_n"):
        induced_velocity(p, a, b, 1.0, 0.1, vatistas_n=0.5)
    with pytest.raises(WakeInputError, match=r"seg_end: max \|coordinate\|"):
        induced_velocity(p, a, np.full((1, 3), 2 * MAX_COORDINATE), 1.0, 0.1)
    for bad in (np.nan, np.inf, -np.inf):  # one reduction per array finds either kind
        for name, args in (
            ("points", (np.full((2, 3), bad), a, b, 1.0)),
            ("seg_start", (p, np.full((1, 3), bad), b, 1.0)),
            ("seg_end", (p, a, np.full((1, 3), bad), 1.0)),
            ("gamma", (p, a, b, bad)),
        ):
            with pytest.raises(WakeInputError, match=f"{name} contains non-finite"):
                induced_velocity(*args, 0.1)
        with pytest.raises(WakeInputError, match=r"core_radius: min .*finite values only"):
            induced_velocity(p, a, b, 1.0, bad)
    # a non-finite value is named before another field's out-of-range one
    with pytest.raises(WakeInputError, match="seg_end contains non-finite"):
        induced_velocity(np.full((2, 3), 2 * MAX_COORDINATE), a, np.full((1, 3), np.nan), 1.0, 0.1)


def test_squire_core_growth():
    # r_c² grows linearly with age at 4 α_L δ ν; δ = 1 + a₁Γ/ν. Hand values: Γ = 0.01 ΩR²,
    # ν = 1.5e-8 ΩR², a₁ = 6.5e-5: δ = 44.33, slope 4·1.25643·44.33·1.5e-8 = 3.342e-6 R²/rad.
    zeta = np.array([0.0, 1.0, 10.0])
    rc = squire_core_radius(zeta, 0.005, 0.01, 1.5e-8)
    np.testing.assert_allclose(rc**2 - 0.005**2, 3.342e-6 * zeta, rtol=1e-3)
    assert squire_core_radius(zeta, 0.005, 0.01, 0.0).tolist() == [0.005] * 3
    with pytest.raises(WakeInputError, match="core_radius0"):
        squire_core_radius(zeta, -1.0, 0.01, 1e-8)


@pytest.mark.parametrize(("core", "n"), CASES)
def test_chained_filaments_match_reference_and_are_detected(core, n):
    # Wake filaments share end points; the kernel walks them as chains of nodes. Two random
    # polylines (one with a zero-length link) and a lone segment: 3 chains, so N + 3 nodes.
    # Points include the nodes (singular for every segment meeting there).
    rng = np.random.default_rng(8)
    line = np.cumsum(rng.normal(scale=0.1, size=(3, 13, 3)), axis=1)
    line[:, 5] = line[:, 4]  # zero-length link inside the first chain
    start = np.concatenate([line[:, :6], line[:, 7:-1], rng.normal(size=(3, 1, 3))], axis=1)
    end = np.concatenate([line[:, 1:7], line[:, 8:], rng.normal(size=(3, 1, 3))], axis=1)
    gamma, rc = rng.normal(size=start.shape[:2]), 0.03
    table = chain_table(start, end, gamma, np.full(gamma.shape, rc))
    assert table.shape[2] == start.shape[1] + 3
    points = rng.normal(scale=0.5, size=(3, 80, 3))
    points[:, :13] = line[:, :13]  # on the nodes themselves
    v_ti = induced_velocity(points, start, end, gamma, rc, core, "taichi", n)
    v_np = induced_velocity(points, start, end, gamma, rc, core, "numpy", n)
    assert np.all(np.isfinite(v_ti))
    assert _rel_diff(v_ti, v_np) <= 1e-12


def _chain_or_random_segments(rng, chained):
    """29 segments: one chained filament (a random walk of 30 nodes) or random ones."""
    if chained:
        nodes = np.cumsum(rng.normal(scale=0.1, size=(30, 3)), axis=0)
        return nodes[:-1], nodes[1:]
    start = rng.normal(size=(29, 3))
    return start, start + 0.2 * rng.normal(size=(29, 3))


@pytest.mark.parametrize("chained", [False, True])
def test_point_counts_that_do_not_fill_the_last_group(chained):
    # The Vatistas n = 2 kernels take points in groups of eight (the lanes of one vector); a
    # last group that is not full repeats its last point and must write nothing more. Every
    # count from 1 to 17 (every remainder, and two groups and one point) against the reference.
    rng = np.random.default_rng(10)
    start, end = _chain_or_random_segments(rng, chained)
    gamma = rng.normal(size=29)
    points = rng.normal(size=(2 * _LANES + 1, 3))
    for m in range(1, 2 * _LANES + 2):
        v_ti = induced_velocity(points[:m], start, end, gamma, 0.05)
        v_np = induced_velocity(points[:m], start, end, gamma, 0.05, backend="numpy")
        assert v_ti.shape == (m, 3)
        assert _rel_diff(v_ti, v_np) <= 1e-12


@pytest.mark.parametrize("chained", [False, True])
@pytest.mark.parametrize("min_tasks", [1, 40, 10_000])
def test_segments_split_into_blocks_add_up_to_the_whole(chained, min_tasks, monkeypatch):
    # The Vatistas n = 2 kernels split the segments into blocks when there are few groups of
    # points (wake.biot_savart._segment_blocks), each block writing its own part; the
    # chain kernel starts each block from |P - node| at its first node. One block, a few
    # blocks with uneven lengths (29 links) and the most blocks against the reference.
    import wake.biot_savart as biot_savart

    monkeypatch.setattr(biot_savart, "_MIN_TASKS", min_tasks)
    rng = np.random.default_rng(11)
    start, end = _chain_or_random_segments(rng, chained)
    gamma = np.stack([rng.normal(size=29), rng.normal(size=29)])
    if chained:  # the second batch the same filament walked backwards
        start, end = np.stack([start, end[::-1]]), np.stack([end, start[::-1]])
    else:
        start, end = np.stack([start, start[::-1]]), np.stack([end, end[::-1]])
    points = rng.normal(size=(2, 25, 3))  # two batches, a partial last group of one point
    groups = 4  # per batch
    blocks = biot_savart._segment_blocks(groups)
    assert blocks == {1: 1, 40: 8, 10_000: biot_savart._MAX_BLOCKS}[min_tasks]
    v_ti = induced_velocity(points, start, end, gamma, 0.05)
    v_np = induced_velocity(points, start, end, gamma, 0.05, backend="numpy")
    assert _rel_diff(v_ti, v_np) <= 1e-12
    # the blocks' parts are summed in a fixed order: the same bits whatever the threads did
    for _ in range(5):
        assert np.array_equal(induced_velocity(points, start, end, gamma, 0.05), v_ti)


def test_taichi_thread_count_from_the_environment():
    # ROTORVIB_TAICHI_THREADS=1 (the one-core benchmark) gives the same velocities; a value that
    # is not a positive integer is refused by name. Fresh processes: Taichi starts once each.
    code = (
        "import numpy as np; from wake.biot_savart import induced_velocity; "
        "r = np.random.default_rng(0); a = r.normal(size=(9, 3)); "
        "print(repr(induced_velocity(r.normal(size=(5, 3)), a, a + 0.1, 1.0, 0.05).sum()))"
    )
    results = []
    for value in ("1", "2", "0", "two"):
        env = {**os.environ, "ROTORVIB_TAICHI_THREADS": value}
        run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
        results.append(run)
    assert results[0].returncode == 0 and results[0].stdout == results[1].stdout
    for run in results[2:]:
        assert run.returncode != 0 and "ROTORVIB_TAICHI_THREADS" in run.stderr
