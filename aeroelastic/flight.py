"""The flight condition and the numerical settings of a trimmed solution, validated at the edge."""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, replace


def _require(name, value, lo, hi, *, integer=False, lo_open=False):
    """Raise ValueError naming ``name`` unless lo ≤ value ≤ hi (lo < value if lo_open)."""
    kind = numbers.Integral if integer else numbers.Real  # NumPy scalars included
    ok = isinstance(value, kind) and not isinstance(value, bool)
    if ok and not integer:
        ok = math.isfinite(value)
    if ok:
        ok = (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        bracket = "(" if lo_open else "["
        what = "an integer" if integer else "a number"
        raise ValueError(f"{name} = {value!r}: must be {what} in {bracket}{lo}, {hi}]")


@dataclass(frozen=True)
class FlightCondition:
    """Steady level flight of the helicopter.

    Attributes
    ----------
    mu : float
        Advance ratio V / (ΩR), 0 (hover) to 0.5.
    weight_lb : float, optional
        Gross weight [lb]; default the rotor file's ``fuselage.weight_lb``.
    """

    mu: float
    weight_lb: float | None = None

    def __post_init__(self):
        _require("mu", self.mu, 0.0, 0.5)
        object.__setattr__(self, "mu", float(self.mu))  # a NumPy scalar becomes a float
        if self.weight_lb is not None:
            _require("weight_lb", self.weight_lb, 0.0, 1.0e6, lo_open=True)
            object.__setattr__(self, "weight_lb", float(self.weight_lb))


#: Default azimuth samples per blade of the outputs: 18 (72, every 5°, for four blades; 54 for
#: three, 90 for five), so that the grid holds every blade and resolves the hub's N_b/rev and
#: 2 N_b/rev loads with margin.
AZIMUTHS_PER_BLADE = 18


@dataclass(frozen=True)
class SolverSettings:
    """Discretisation and tolerances of the trimmed periodic solution.

    Attributes
    ----------
    n_elements : int
        Blade finite elements (paper: 5).
    modes : dict
        Modes kept per kind (paper: 4 flap, 4 lag, 2 torsion).
    time_elements, time_order : int
        Temporal finite elements over one revolution and their polynomial order.
    response_tolerance : float
        Newton tolerance of the periodic response (relative update).
    trim_tolerance : float
        Trim converged when every equilibrium residual is below this fraction of the weight.
    trim_iterations : int
        Newton iterations of the trim before :class:`TrimError`.
    n_psi : int, optional
        Azimuth samples of the outputs over one revolution, a multiple of the blade count.
        Default: :data:`AZIMUTHS_PER_BLADE` per blade (72, 5° steps, for four blades), set by
        :meth:`for_rotor`.
    n_harmonics : int
        Highest harmonic of the reported loads.
    """

    n_elements: int = 5
    modes: tuple = (("flap", 4), ("lag", 4), ("torsion", 2))
    time_elements: int = 8
    time_order: int = 5
    response_tolerance: float = 1e-10
    trim_tolerance: float = 1e-7
    trim_iterations: int = 30
    n_psi: int | None = None
    n_harmonics: int = 8

    def __post_init__(self):
        _require("n_elements", self.n_elements, 1, 60, integer=True)
        modes = dict(self.modes)
        object.__setattr__(self, "modes", tuple(sorted(modes.items())))
        _require("time_elements", self.time_elements, 1, 200, integer=True)
        _require("time_order", self.time_order, 1, 12, integer=True)
        _require("response_tolerance", self.response_tolerance, 0.0, 1e-3, lo_open=True)
        _require("trim_tolerance", self.trim_tolerance, 0.0, 1e-2, lo_open=True)
        _require("trim_iterations", self.trim_iterations, 1, 500, integer=True)
        if self.n_psi is not None:
            _require("n_psi", self.n_psi, 8, 4096, integer=True)
        # the harmonics the azimuth grid resolves: n < n_psi/2 (the default grid's at least)
        n_psi = 2 * AZIMUTHS_PER_BLADE if self.n_psi is None else self.n_psi
        _require("n_harmonics", self.n_harmonics, 1, n_psi // 2 - 1, integer=True)

    def for_rotor(self, n_blades):
        """These settings with the azimuth grid of a rotor of ``n_blades`` blades.

        Raises
        ------
        ValueError
            If ``n_psi`` was given and is not a multiple of the blade count (the hub sum needs
            every blade on the grid), or the harmonics exceed the grid.
        """
        if self.n_psi is None:
            return replace(self, n_psi=AZIMUTHS_PER_BLADE * n_blades)
        if self.n_psi % n_blades:
            raise ValueError(
                f"n_psi = {self.n_psi}: must be a multiple of the blade count {n_blades}"
            )
        return self

    def require_resolved(self, harmonics, what):
        """Raise ValueError naming ``what`` unless every harmonic is below n_psi/2.

        An n/rev variation at or above half the azimuth samples aliases onto a lower harmonic
        of the outputs (and of the hub sum): its "optimum" would be an artefact of the grid.
        Call on settings with their ``n_psi`` (:meth:`for_rotor`).
        """
        limit = self.n_psi // 2 - 1
        too_high = sorted(int(n) for n in harmonics if n > limit)
        if too_high:
            raise ValueError(
                f"{what}: harmonics {too_high} above {limit}/rev, the highest the azimuth grid of "
                f"{self.n_psi} samples resolves (n < n_psi/2)"
            )

    def as_attrs(self):
        """The settings as netCDF-safe attributes (prefix ``settings_``)."""
        out = {}
        for key, value in asdict(self).items():
            if key == "modes":
                value = ", ".join(f"{k}={v}" for k, v in value)
            out[f"settings_{key}"] = value
        return out
