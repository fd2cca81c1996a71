"""Free-vortex-wake engine: Biot–Savart kernels (Taichi, float64) and wake relaxation.

`wake` knows nothing about blade structure. It takes a wake lattice, vortex strengths and
core radii, and returns geometry and induced velocities. Every Taichi kernel has a plain
NumPy reference implementation with the same signature, used by the accuracy tests.

Public API
----------
- :func:`induced_velocity` — velocity of straight vortex segments at points (Taichi or NumPy).
- :class:`WakeSettings` — validated settings of the free wake.
- :func:`solve_wake` — relaxed tip-vortex wake and the inflow λ(ψ, r) at the blade, as a Dataset.
- :func:`glauert_inflow` — uniform momentum-theory inflow.
- :class:`WakeInputError`, :class:`WakeConvergenceError`, :class:`MomentumInflowError`.
"""

from wake.biot_savart import induced_velocity
from wake.errors import MomentumInflowError, WakeConvergenceError, WakeInputError
from wake.inflow import glauert_inflow
from wake.settings import WakeSettings
from wake.solve import solve_wake

__all__ = [
    "MomentumInflowError",
    "WakeConvergenceError",
    "WakeInputError",
    "WakeSettings",
    "glauert_inflow",
    "induced_velocity",
    "solve_wake",
]
