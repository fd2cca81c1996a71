"""rotorvib's aeroelastic analysis: rotor model, blade finite elements, modes, response, trim.

Results are labelled :class:`xarray.Dataset` objects; physical units at the edges,
nondimensional units (R, 1/Ω, m0) inside. See ``docs/conventions.md``.
"""

__version__ = "0.1.0"

from aeroelastic.control.optimize import optimize_stiffness
from aeroelastic.errors import RotorConfigError, TrimError
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.structure.devices import DEVICES, StiffnessSchedule
from aeroelastic.structure.modes import PAPER_MODE_COUNTS, ModalBasis, modal_basis, natural_modes
from aeroelastic.structure.rotor import Rotor, load_rotor, rotor_from_dict
from aeroelastic.trim.solve import solve

__all__ = [
    "DEVICES",
    "PAPER_MODE_COUNTS",
    "FlightCondition",
    "ModalBasis",
    "Rotor",
    "RotorConfigError",
    "SolverSettings",
    "StiffnessSchedule",
    "TrimError",
    "load_rotor",
    "modal_basis",
    "natural_modes",
    "optimize_stiffness",
    "rotor_from_dict",
    "solve",
]
