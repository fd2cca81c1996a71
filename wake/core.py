"""Vortex core models and Squire's core growth.

A core model multiplies the singular (potential) swirl of a line vortex by a factor K(h) in
[0, 1] of the distance h from its axis: v_θ = Γ/(2πh) · K(h). Far from the core (h ≫ r_c) every
model tends to K = 1; on the axis the swirl vanishes. Lengths are in units of R.

- ``"none"``: K = 1 (the singular law; zero on the axis itself, so results stay finite).
- ``"rankine"``: solid-body core, K = min(h²/r_c², 1).
- ``"lamb_oseen"``: K = 1 − exp(−β h²/r_c²), β = 1.25643 places the peak swirl at h = r_c.
- ``"vatistas"``: K = h²/(r_c^{2n} + h^{2n})^{1/n} (Vatistas, Kozel & Mih 1991); n = 2 is
  Bagai & Leishman's choice, n → ∞ tends to Rankine, n = 1 is Scully's core.
"""

import numpy as np

from wake.errors import WakeInputError, check_range

CORE_MODELS = ("none", "rankine", "lamb_oseen", "vatistas")
LAMB_OSEEN_BETA = 1.25643
"""β of the Lamb–Oseen core: the swirl peaks at h = r_c for this value."""

OSEEN_ALPHA = 1.25643
"""Oseen's constant α_L in Squire's core growth (Leishman, *Principles*, 2006, §10.7)."""


def check_core(core, vatistas_n):
    """Validate a core model name and Vatistas exponent; raise :class:`WakeInputError`."""
    if core not in CORE_MODELS:
        raise WakeInputError(f"core = {core!r} is not one of {', '.join(CORE_MODELS)}")
    check_range("vatistas_n", vatistas_n, 1.0, 16.0)


def core_factor(h, core_radius, core="vatistas", vatistas_n=2.0):
    """Ratio K(h) of the cored to the singular swirl velocity.

    Parameters
    ----------
    h : array_like
        Distance from the vortex axis, units of R.
    core_radius : array_like
        Core radius r_c, units of R (broadcast against ``h``).
    core : str
        One of :data:`CORE_MODELS`.
    vatistas_n : float
        Vatistas exponent n.

    Returns
    -------
    ndarray
        K(h), dimensionless, same shape as the broadcast inputs.
    """
    check_core(core, vatistas_n)
    h2 = np.asarray(h, dtype=float) ** 2
    rc2 = np.asarray(core_radius, dtype=float) ** 2
    if core == "none":
        return np.ones(np.broadcast(h2, rc2).shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        if core == "rankine":
            return np.where(h2 < rc2, h2 / rc2, 1.0)
        if core == "lamb_oseen":
            return np.where(rc2 > 0, -np.expm1(-LAMB_OSEEN_BETA * h2 / rc2), 1.0)
        n = float(vatistas_n)
        k = h2 / (rc2**n + h2**n) ** (1.0 / n)
    return np.where(h2 > 0, k, np.where(rc2 > 0, 0.0, 1.0))


def squire_core_radius(zeta, core_radius0, gamma, kinematic_viscosity, squire_a1=6.5e-5):
    """Core radius of an ageing tip vortex by Squire's law with turbulent viscosity.

    r_c(ζ)² = r_c0² + 4 α_L δ ν ζ, with δ = 1 + a₁ Γ/ν (Bhagwat & Leishman 2002), all
    nondimensional: ζ in rad (time 1/Ω), ν in ΩR², Γ in ΩR².

    Parameters
    ----------
    zeta : array_like
        Wake age ζ ≥ 0, rad.
    core_radius0 : float
        Core radius at release, units of R.
    gamma : float
        Vortex strength |Γ| used in δ, units of ΩR².
    kinematic_viscosity : float
        ν/(ΩR²), dimensionless.
    squire_a1 : float
        Coefficient a₁ of the turbulent viscosity δ.

    Returns
    -------
    ndarray
        r_c(ζ), units of R, shape of ``zeta``.
    """
    zeta = np.asarray(zeta, dtype=float)
    if np.any(zeta < 0):
        raise WakeInputError(f"zeta: min = {zeta.min()!r} is outside the allowed range [0, inf]")
    check_range("core_radius0", core_radius0, 0.0)
    check_range("kinematic_viscosity", kinematic_viscosity, 0.0)
    check_range("squire_a1", squire_a1, 0.0)
    delta = 1.0 + squire_a1 * abs(gamma) / kinematic_viscosity if kinematic_viscosity > 0 else 1.0
    return np.sqrt(core_radius0**2 + 4.0 * OSEEN_ALPHA * delta * kinematic_viscosity * zeta)
