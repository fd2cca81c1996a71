"""Spanwise quadrature: Gauss stations per blade segment, with cumulative-integral operators.

The loads and generalised forces are integrated along the span at Gauss–Legendre stations placed
element by element (the finite-element shapes are piecewise polynomials, so per-segment Gauss
rules integrate the structural terms exactly), and the running integrals that the
moderate-deflection terms need (axial foreshortening, its rate) come from matrices that
integrate the per-segment interpolating polynomial of a sampled function.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SpanQuadrature:
    """Stations, weights and running-integral operators along the blade.

    Attributes
    ----------
    r : ndarray, shape (Nr,)
        Stations (units R), increasing.
    weights : ndarray, shape (Nr,)
        Gauss weights (units R): ∫ f dr ≈ weights @ f(r).
    from_root : ndarray, shape (Nr, Nr)
        (from_root @ f)[i] ≈ ∫ from the first segment's start to r_i of f, exact for a function
        that is a polynomial of degree < points per segment on each segment.
    segment : ndarray of int, shape (Nr,)
        Index of the segment of each station.
    """

    r: np.ndarray
    weights: np.ndarray
    from_root: np.ndarray
    segment: np.ndarray

    @classmethod
    def on_segments(cls, edges, points_per_segment):
        """Gauss stations on each interval between consecutive ``edges``.

        Parameters
        ----------
        edges : array_like, shape (n_segments + 1,)
            Increasing segment boundaries (units R), e.g. the finite-element nodes.
        points_per_segment : int
            Gauss–Legendre points per segment.
        """
        edges = np.asarray(edges, dtype=float)
        if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
            raise ValueError(f"edges must be strictly increasing with at least 2 values: {edges}")
        if points_per_segment < 1:
            raise ValueError(f"points_per_segment must be >= 1, got {points_per_segment}")
        x, w = np.polynomial.legendre.leggauss(points_per_segment)
        local = _local_running_integral(x)  # on [-1, 1]
        n_seg, n_pt = edges.size - 1, points_per_segment
        half = 0.5 * np.diff(edges)
        r = (0.5 * (edges[:-1] + edges[1:])[:, None] + half[:, None] * x).ravel()
        weights = (half[:, None] * w).ravel()
        from_root = np.zeros((r.size, r.size))
        for s in range(n_seg):
            rows = slice(s * n_pt, (s + 1) * n_pt)
            from_root[rows, : s * n_pt] = weights[: s * n_pt]  # whole earlier segments
            from_root[rows, rows] = half[s] * local
        return cls(r, weights, from_root, np.repeat(np.arange(n_seg), n_pt))

    def running_from_root(self, values):
        """∫ from the root to each station of ``values`` sampled at the stations (last axis)."""
        return values @ self.from_root.T


def _local_running_integral(nodes):
    """Matrix A with (A f)_i = ∫_{-1}^{x_i} p(x) dx, p the interpolant of f at ``nodes``."""
    n = nodes.size
    vandermonde = np.vander(nodes, n, increasing=True)
    powers = np.arange(1, n + 1)
    integrated = (nodes[:, None] ** powers - (-1.0) ** powers) / powers
    return integrated @ np.linalg.inv(vandermonde)
