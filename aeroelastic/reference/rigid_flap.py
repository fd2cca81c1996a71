"""A rigid blade on a flap hinge with a spring, in forward flight: the reference physical system.

The blade is rigid and uniform (mass m0 per length) from the hinge at r = e to the tip, flaps
by β about the hinge against a spring K_β, and carries the blade-element loads of
:mod:`aeroelastic.aero.sections` outboard of the root cutout. Its exact rigid-body equation
(nondimensional: m0, R, 1/Ω) is

    I_h β'' + (e S_h + I_h cos β_t) sin β_t + K_β β = M_a(ψ, β, β'),  β_t = β + β_p,
    I_h = (1 − e)³/3,  S_h = (1 − e)²/2,  M_a = ∫ (r − e) F_z dr,

where F_z is the section force normal to the blade, β is measured from the preconed axis (where
the spring is relaxed) and β_t from the hub plane. Linearised about β_t = 0, the rotating flap
frequency is ν² = 1 + e S_h/I_h + K_β/I_h. The aerodynamic moment uses the moderate-deflection
kinematics of a rigid blade: w = (r − e)β, w' = β, ẇ = (r − e)β', and the foreshortening
u = −(r − e)β²/2. It is the system the elastic-blade analysis must reproduce with a stiff
blade, and the test case of the periodic-response solvers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroelastic.aero.sections import section_loads, section_velocities
from aeroelastic.response.temporal_fe import SecondOrderSystem


@dataclass(frozen=True)
class RigidFlapBlade:
    """Rigid hinged blade with a flap spring in forward flight (nondimensional inputs).

    Parameters
    ----------
    flap_frequency : float
        Rotating flap frequency ν (/rev); must be ≥ the hinge-offset value √(1 + e S_h/I_h).
    air_density : float
        ρR²/m0 (:func:`aeroelastic.aero.sections.air_density_parameter`).
    chord, lift_slope, cd0, cd2 : float
        c/R, a (1/rad), C_d = C_d0 + C_d2 α².
    advance_ratio : float
        μ.
    inflow : callable
        Inflow field ``(psi, r) -> λ`` (e.g. ``DreesInflow().field(state)``).
    collective, cyclic_cos, cyclic_sin : float
        θ0, θ1c, θ1s (rad): θ = θ0 + θ_tw r + θ1c cos ψ + θ1s sin ψ.
    twist : float
        Linear twist θ_tw (rad per R), pitch zero-twist reference at r = 0.
    hinge_offset : float
        e (r/R), 0 ≤ e < root_cutout or e < 1.
    root_cutout : float
        Inner end of the lifting span (r/R).
    precone : float
        β_p (rad); the flap angle β is measured from the preconed axis.
    n_span : int
        Gauss–Legendre points of the spanwise integral.
    """

    flap_frequency: float
    air_density: float
    chord: float
    lift_slope: float
    cd0: float
    cd2: float
    advance_ratio: float
    inflow: object
    collective: float = 0.0
    cyclic_cos: float = 0.0
    cyclic_sin: float = 0.0
    twist: float = 0.0
    hinge_offset: float = 0.0
    root_cutout: float = 0.0
    precone: float = 0.0
    n_span: int = 12

    def __post_init__(self):
        if not 0.0 <= self.hinge_offset < 1.0:
            raise ValueError(f"hinge_offset must be in [0, 1), got {self.hinge_offset!r}")
        if not 0.0 <= self.root_cutout < 1.0:
            raise ValueError(f"root_cutout must be in [0, 1), got {self.root_cutout!r}")
        if not 0.0 <= self.advance_ratio <= 1.0:
            raise ValueError(f"advance_ratio must be in [0, 1], got {self.advance_ratio!r}")
        if self.spring < 0.0:
            minimum = np.sqrt(1.0 + self.hinge_offset * self.first_moment / self.inertia)
            raise ValueError(
                f"flap_frequency must be ≥ {minimum:.6f} /rev for hinge_offset "
                f"{self.hinge_offset}, got {self.flap_frequency!r}"
            )
        if int(self.n_span) != self.n_span or self.n_span < 2:
            raise ValueError(f"n_span must be an integer ≥ 2, got {self.n_span!r}")

    @property
    def inertia(self) -> float:
        """I_h = (1 − e)³/3, flap inertia about the hinge (m0R³)."""
        return (1.0 - self.hinge_offset) ** 3 / 3.0

    @property
    def first_moment(self) -> float:
        """S_h = (1 − e)²/2, first mass moment about the hinge (m0R²)."""
        return (1.0 - self.hinge_offset) ** 2 / 2.0

    @property
    def spring(self) -> float:
        """K_β (m0Ω²R³ per rad) giving the rotating flap frequency ν."""
        e = self.hinge_offset
        return self.inertia * (self.flap_frequency**2 - 1.0) - e * self.first_moment

    def span_quadrature(self):
        """Gauss points and weights over the lifting span [max(e, cutout), 1], each (n_span,)."""
        x, w = np.polynomial.legendre.leggauss(self.n_span)
        start = max(self.hinge_offset, self.root_cutout)
        half = 0.5 * (1.0 - start)
        return start + half * (x + 1.0), half * w

    def pitch(self, psi, r):
        """Section pitch θ(ψ, r) (rad), shape (Nt, Nr)."""
        psi = np.asarray(psi)[:, None]
        return (
            self.collective
            + self.twist * np.asarray(r)[None, :]
            + self.cyclic_cos * np.cos(psi)
            + self.cyclic_sin * np.sin(psi)
        )

    def normal_force(self, psi, beta, beta_rate):
        """Section normal force F_z (m0Ω²R) at the span Gauss points, shape (Nt, n_span)."""
        r, _ = self.span_quadrature()
        arm = r[None, :] - self.hinge_offset
        b, bd = beta[:, None], beta_rate[:, None]
        velocities = section_velocities(
            psi[:, None],
            r[None, :],
            self.advance_ratio,
            self.inflow(psi, r),
            w=arm * b,
            w_slope=b,
            w_rate=arm * bd,
            u=-0.5 * arm * b**2,
            u_rate=-arm * b * bd,
            precone=self.precone,
            hub_offset=self.hinge_offset,
        )
        loads = section_loads(
            velocities.tangential,
            velocities.perpendicular,
            velocities.radial,
            self.pitch(psi, r),
            chord=self.chord,
            lift_slope=self.lift_slope,
            cd0=self.cd0,
            cd2=self.cd2,
            air_density=self.air_density,
        )
        return loads.normal

    def force(self, psi, q, qd):
        """F(ψ, β, β') of I_h β'' = F: aerodynamic minus centrifugal and spring moments.

        Parameters
        ----------
        psi : ndarray, shape (Nt,)
        q, qd : ndarray, shape (Nt, 1)
            β and β' (rad, rad per rad of azimuth).

        Returns
        -------
        ndarray, shape (Nt, 1)
        """
        psi = np.asarray(psi, dtype=float)
        beta, rate = q[:, 0], qd[:, 0]
        r, weights = self.span_quadrature()
        aero = (self.normal_force(psi, beta, rate) * (r - self.hinge_offset)) @ weights
        total = beta + self.precone  # the centrifugal moment acts on the angle to the hub plane
        centrifugal = (
            self.hinge_offset * self.first_moment + self.inertia * np.cos(total)
        ) * np.sin(total)
        return (aero - centrifugal - self.spring * beta)[:, None]

    def system(self) -> SecondOrderSystem:
        """The flap equation as a :class:`SecondOrderSystem` (one coordinate, β)."""
        return SecondOrderSystem(np.array([[self.inertia]]), self.force)
