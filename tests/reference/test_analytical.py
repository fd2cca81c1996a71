"""The reference solutions of aeroelastic.reference.analytical checked against each other."""

import numpy as np

from aeroelastic.reference.analytical import cantilever_roots, rotating_beam_frequencies


def test_collocation_reference_reproduces_exact_cantilever():
    # The reference solver must itself be right: its non-rotating limit is (βL)² √EI
    omega = rotating_beam_frequencies(1.0, spin=0.0)
    # 1e-6: spectral collocation with 36 points is accurate to ~1e-7 (round-off of D⁴)
    np.testing.assert_allclose(omega, cantilever_roots(4) ** 2, rtol=1e-6)
