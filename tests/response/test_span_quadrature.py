"""Spanwise quadrature and running integrals against exact integrals of polynomials."""

import numpy as np
import pytest

from aeroelastic.response.span_quadrature import SpanQuadrature


def test_weights_and_running_integral_exact_for_piecewise_polynomials():
    # Degree 2n-1 per segment for the weights and degree n-1 for the running integral: exact to
    # rounding (1e-13), here on the paper's five-element mesh.
    q = SpanQuadrature.on_segments([0.04, 0.2, 0.4, 0.6, 0.8, 1.0], 5)
    assert q.weights.sum() == pytest.approx(0.96, rel=1e-14)
    assert q.weights @ q.r**9 == pytest.approx((1 - 0.04**10) / 10, rel=1e-13)
    running = q.running_from_root(q.r**3)
    np.testing.assert_allclose(running, (q.r**4 - 0.04**4) / 4, rtol=1e-12, atol=1e-15)


def test_running_integral_of_smooth_function_converges():
    # A non-polynomial integrand: error falls with the points per segment (spectral accuracy).
    errors = []
    for n in (3, 5, 7):
        q = SpanQuadrature.on_segments(np.linspace(0.0, 1.0, 6), n)
        errors.append(np.abs(q.running_from_root(np.cos(3 * q.r)) - np.sin(3 * q.r) / 3).max())
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-10


def test_rejects_bad_edges():
    with pytest.raises(ValueError, match="strictly increasing"):
        SpanQuadrature.on_segments([0.2, 0.1, 1.0], 3)
