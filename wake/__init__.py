"""Free-vortex-wake engine: Biot–Savart kernels (Taichi, float64) and wake relaxation.

`wake` knows nothing about blade structure. It takes a wake lattice, vortex strengths and
core radii, and returns geometry and induced velocities. Every Taichi kernel has a plain
NumPy reference implementation with the same signature, used by the accuracy tests.

Public API
----------
- :func:`induced_velocity` — velocity of straight vortex segments at points (Taichi or NumPy).
- :class:`WakeSettings` — validated settings of the free wake.
- :func:`solve_wake` — relaxed tip-vortex wake and the inflow λ(ψ, r) at the blade, as a Dataset.
- :class:`WakeInputError`, :class:`WakeConvergenceError`.
"""

import importlib
import os

# Taichi prints a version banner when it is imported, in every worker process too: off unless
# the user asks for it (ENABLE_TAICHI_HEADER_PRINT=1).
os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")

from wake.errors import WakeConvergenceError, WakeInputError
from wake.settings import WakeSettings

# The Taichi-backed parts load on first use (PEP 562), so that the settings and the errors
# import without Taichi (whose import takes about a second and prints a banner).
_LAZY = {"induced_velocity": "wake.biot_savart", "solve_wake": "wake.solve"}


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'wake' has no attribute {name!r}")


__all__ = [
    "WakeConvergenceError",
    "WakeInputError",
    "WakeSettings",
    "induced_velocity",
    "solve_wake",
]
