"""The rotor description: frozen, validated dataclasses read from a TOML rotor file.

The file states physical quantities with their unit in the key name (``radius_ft``,
``omega_rad_s``) and the nondimensional groups of the paper's Table 1 with an ``_nd`` suffix
(lengths by R, stiffness by m0 Ω² R⁴). Every key, its unit and its allowed range are declared once,
in the field metadata of the dataclasses below; the loader, the error messages and
``docs/rotor_file.md`` all follow that declaration.

Variants (a softer flexure, a stiffer device) are made with :meth:`Rotor.with_changes`,
:meth:`Rotor.scaled_flexure` and :meth:`Rotor.scaled_devices`, which re-validate the result.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import numbers
import reprlib
import types
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aeroelastic.errors import RotorConfigError
from aeroelastic.structure.toml_file import read_toml

DATA_DIR = Path(__file__).parents[1] / "data"

#: Optional top-level tables owned by other modules, by the function ("module:name", loaded on
#: first use) that validates each at load, raising RotorConfigError; the loader keeps them as
#: plain dicts in :attr:`Rotor.extra_sections`. The free wake's settings: the one table.
PASS_THROUGH_SECTIONS = {"wake": "aeroelastic.aero.free_wake:wake_settings_from_rotor"}

#: Relative tolerance of the stated Lock number against ρ a c R⁴ / I_b: Table 1's Lock number
#: 6.34 agrees with its own m0, c, a, R and sea-level density to 0.25 %.
LOCK_NUMBER_RTOL = 0.01
#: Relative tolerance of the stated solidity against N_b c / (π R). Table 1 gives c/R = 0.08 to
#: two decimals (a rounding of ±6 %), and 4 · 0.08 / π = 0.1019 is 1.9 % above its σ = 0.1; a
#: 1 % check would reject the paper's own data, so the check allows 2.5 %.
SOLIDITY_RTOL = 0.025


def _key(
    unit, long_name, lo=None, hi=None, *, lo_open=False, hi_open=False, kind=float, why=None, **kw
):
    """Declare one rotor-file key: its unit, meaning, allowed range (and why), Python type."""
    meta = {
        "why": why,
        "unit": unit,
        "long_name": long_name,
        "lo": lo,
        "hi": hi,
        "lo_open": lo_open,
        "hi_open": hi_open,
        "kind": kind,
    }
    return field(metadata=meta, **kw)


@dataclass(frozen=True)
class MainRotor:
    """Main-rotor properties (Table 1 'main rotor', plus the hub geometry Table 1 lacks)."""

    n_blades: int = _key("1", "number of blades", 2, 12, kind=int)
    radius_ft: float = _key(
        "ft", "rotor radius R", 0.1, 200.0, why="a model rotor to 3 x the largest built, 57 ft"
    )
    omega_rad_s: float = _key(
        "rad/s", "rotor speed Omega", 0.0, 2000.0, lo_open=True, why="model rotors turn below 300"
    )
    hub_offset_nd: float = _key(
        "R", "hub (root) offset e of the elastic blade", 0.0, 0.5, hi_open=True
    )
    precone_deg: float = _key(
        "deg",
        "precone: the undeformed blade axis coned up from the hub plane at the hub offset",
        -5.0,
        10.0,
        why="built rotors have 0 to 3 deg; the inflow is taken at the span station, not at its "
        "hub-plane radius: a cos error, 1.5 % at 10 deg",
    )
    shaft_tilt_deg: float = _key("deg", "built-in forward shaft tilt", -20.0, 20.0)
    ct_over_sigma: float = _key(
        "1", "design thrust coefficient over solidity", 0.0, 0.3, lo_open=True
    )
    lock_number: float | None = _key(
        "1",
        "stated Lock number (checked against rho a c R^4 / I_b)",
        0.0,
        50.0,
        lo_open=True,
        why="rotors have 3 to 12",
        default=None,
    )
    solidity: float | None = _key(
        "1",
        "stated solidity (checked against N_b c / (pi R))",
        0.0,
        1.0,
        lo_open=True,
        default=None,
    )
    pitch_bearing_nd: float | None = _key(
        "R",
        "pitch-bearing station: inboard of it the blade does not pitch with the controls",
        0.0,
        1.0,
        why="default (absent): at the hub offset, the whole blade pitches, flexure included",
        default=None,
    )
    pitch_flap_coupling: float = _key(
        "1",
        "kinematic pitch-flap coupling K_Pbeta = tan(delta3): pitch -K_Pbeta beta_e, beta_e = w' "
        "at the flexure's outer end",
        -2.0,
        2.0,
        why="delta3 within +-63 deg; default 0 (none)",
        default=0.0,
    )
    pitch_lag_coupling: float = _key(
        "1",
        "kinematic pitch-lag coupling K_Pzeta: pitch -K_Pzeta zeta_e, zeta_e = -v' (lag aft) at "
        "the flexure's outer end",
        -2.0,
        2.0,
        why="default 0 (none)",
        default=0.0,
    )


@dataclass(frozen=True)
class Blade:
    """Blade section properties (uniform outside the flexure) and aerodynamic coefficients."""

    chord_nd: float = _key("R", "blade chord c/R", 0.0, 0.5, lo_open=True)
    mass_per_length_slug_ft: float = _key(
        "slug/ft", "blade mass per length m0", 0.0, 100.0, lo_open=True, why="50 x a heavy blade's"
    )
    flap_stiffness_nd: float = _key(
        "m0 Omega^2 R^4",
        "flap bending stiffness EI_beta",
        0.0,
        100.0,
        lo_open=True,
        why="1e4 x the BO-105's: a rigid blade long before",
    )
    lag_stiffness_nd: float = _key(
        "m0 Omega^2 R^4",
        "lag bending stiffness EI_zeta",
        0.0,
        100.0,
        lo_open=True,
        why="1e4 x the BO-105's: a rigid blade long before",
    )
    torsion_stiffness_nd: float = _key(
        "m0 Omega^2 R^4",
        "torsional stiffness GJ",
        0.0,
        100.0,
        lo_open=True,
        why="1e4 x the BO-105's: a rigid blade long before",
    )
    polar_radius_of_gyration_nd: float = _key(
        "R",
        "polar mass radius of gyration k_m",
        1e-4,
        0.2,
        why="the torsion inertia: k_m -> 0 makes the mass matrix singular",
    )
    flatwise_radius_of_gyration_nd: float = _key(
        "R", "mass radius of gyration k_m1 about the chord line (k_m2^2 = k_m^2 - k_m1^2)", 0.0, 0.2
    )
    structural_pretwist_deg: float = _key(
        "deg/R", "linear structural pretwist of the principal axes (FE model)", -45.0, 45.0
    )
    aerodynamic_pretwist_deg: float = _key(
        "deg/R", "linear aerodynamic pretwist of the blade pitch", -45.0, 45.0
    )
    pretwist_reference_nd: float = _key("R", "station of zero pretwist", 0.0, 1.0)
    root_cutout_nd: float = _key("R", "aerodynamic root cutout", 0.0, 1.0, hi_open=True)
    lift_curve_slope_per_rad: float = _key("1/rad", "lift curve slope a", 0.0, 10.0, lo_open=True)
    drag_coefficient_cd0: float = _key("1", "profile drag coefficient C_d0", 0.0, 0.1)
    drag_coefficient_cd2_per_rad2: float = _key(
        "1/rad^2", "drag coefficient C_d2 (C_d = C_d0 + C_d2 alpha^2)", 0.0, 5.0
    )
    pitching_moment_coefficient: float = _key(
        "1", "section pitching moment coefficient C_m", -0.2, 0.2
    )


@dataclass(frozen=True)
class Flexure:
    """The softened root element ('flexure') from the hub offset to ``outer_radius_nd``."""

    outer_radius_nd: float = _key("R", "outer end of the flexure", 0.0, 1.0, lo_open=True)
    flap_stiffness_ratio: float = _key("1", "EI_beta^root / EI_beta", 0.0, 10.0, lo_open=True)
    lag_stiffness_ratio: float = _key("1", "EI_zeta^root / EI_zeta", 0.0, 10.0, lo_open=True)
    torsion_stiffness_ratio: float = _key("1", "GJ^root / GJ", 0.0, 10.0, lo_open=True)


@dataclass(frozen=True)
class Devices:
    """The discrete controllable-stiffness devices of the paper's Eqs. (1)-(4), baseline values."""

    location_nd: float = _key(
        "R", "blade station of the device attachment node", 0.0, 1.0, lo_open=True
    )
    flap_stiffness_over_EI_R3: float = _key(
        "EI_beta/R^3", "flap device stiffness Kbar_w", 0.0, 1.0e5
    )
    lag_stiffness_over_EI_R3: float = _key("EI_zeta/R^3", "lag device stiffness Kbar_v", 0.0, 1.0e5)
    torsion_stiffness_over_GJ_R: float = _key(
        "GJ/R", "torsion device stiffness Kbar_phi", 0.0, 1.0e3
    )
    flap_attachment_angle_deg: float = _key(
        "deg", "flap device attachment angle alpha_w", 0.0, 90.0
    )
    lag_attachment_angle_deg: float = _key("deg", "lag device attachment angle alpha_v", 0.0, 90.0)
    flap_attachment_offset_chords: float = _key("c", "flap device attachment offset e_w", 0.0, 5.0)
    lag_attachment_offset_chords: float = _key("c", "lag device attachment offset e_v", 0.0, 5.0)


@dataclass(frozen=True)
class Environment:
    """Atmosphere."""

    air_density_slug_ft3: float = _key("slug/ft^3", "air density rho", 0.0, 0.01, lo_open=True)
    gravity_ft_s2: float = _key(
        "ft/s^2", "gravitational acceleration", 0.0, 1000.0, lo_open=True, why="30 g"
    )


@dataclass(frozen=True)
class TailRotor:
    """Tail rotor; positions from the centre of gravity, hub-frame axes (x aft, z up)."""

    n_blades: int = _key("1", "number of tail-rotor blades", 2, 12, kind=int)
    radius_ft: float = _key(
        "ft", "tail-rotor radius", 0.0, 50.0, lo_open=True, why="over 3 x the largest built"
    )
    solidity: float = _key("1", "tail-rotor solidity", 0.0, 1.0, lo_open=True)
    omega_ratio: float = _key("1", "tail-rotor speed / main-rotor speed", 0.0, 20.0, lo_open=True)
    lift_curve_slope_per_rad: float = _key(
        "1/rad", "tail-rotor lift curve slope", 0.0, 10.0, lo_open=True
    )
    drag_coefficient_cd0: float = _key("1", "tail-rotor profile drag coefficient", 0.0, 0.1)
    x_nd: float = _key(
        "R",
        "tail-rotor hub position aft of the c.g.",
        0.1,
        5.0,
        why="the arm of the anti-torque thrust: aft of the c.g., not at it",
    )
    z_nd: float = _key("R", "tail-rotor hub height above the c.g.", -5.0, 5.0)


@dataclass(frozen=True)
class HorizontalTail:
    """Horizontal tail; positions from the centre of gravity, hub-frame axes (x aft, z up)."""

    area_over_disk: float = _key("pi R^2", "horizontal tail area S_ht / (pi R^2)", 0.0, 1.0)
    lift_curve_slope_per_rad: float = _key(
        "1/rad", "horizontal tail lift curve slope", 0.0, 10.0, lo_open=True
    )
    x_nd: float = _key("R", "horizontal tail position aft of the c.g.", -5.0, 5.0)
    z_nd: float = _key("R", "horizontal tail height above the c.g.", -5.0, 5.0)
    incidence_deg: float = _key("deg", "horizontal tail incidence", -20.0, 20.0)


@dataclass(frozen=True)
class Fuselage:
    """Rigid fuselage: weight, c.g., hub position and aerodynamic drag and moments."""

    weight_lb: float = _key(
        "lb", "gross weight W", 0.0, 1.0e6, lo_open=True, why="over 3 x the heaviest helicopter"
    )
    cg_x_nd: float = _key("R", "c.g. position aft of the shaft axis", -1.0, 1.0)
    cg_y_nd: float = _key("R", "c.g. position to starboard of the shaft axis", -1.0, 1.0)
    hub_height_nd: float = _key("R", "hub height h above the c.g.", 0.0, 2.0)
    flat_plate_area_over_disk: float = _key(
        "pi R^2", "fuselage flat-plate drag area f / (pi R^2)", 0.0, 1.0
    )
    pitching_moment_per_q_ft3: float = _key(
        "ft^3", "fuselage pitching moment / dynamic pressure (nose up positive)", -1.0e4, 1.0e4
    )
    rolling_moment_per_q_ft3: float = _key(
        "ft^3",
        "fuselage rolling moment / dynamic pressure (starboard down positive)",
        -1.0e4,
        1.0e4,
    )


#: Section name -> dataclass, in file order.
SECTIONS = {
    "main_rotor": MainRotor,
    "blade": Blade,
    "flexure": Flexure,
    "devices": Devices,
    "environment": Environment,
    "tail_rotor": TailRotor,
    "horizontal_tail": HorizontalTail,
    "fuselage": Fuselage,
}


@dataclass(frozen=True, eq=False)  # holds arrays: compare fields explicitly
class SectionProperties:
    """Nondimensional structural section properties at blade stations r, each of shape (n_r,).

    Attributes
    ----------
    mass : mass per length [m0]
    flap_stiffness, lag_stiffness, torsion_stiffness : EI_beta, EI_zeta, GJ [m0 Omega^2 R^4]
    polar_gyration_sq : k_m^2 [R^2]
    gyration_difference_sq : k_m2^2 - k_m1^2 [R^2] (propeller-moment term of torsion)
    structural_twist : structural pretwist of the principal axes [rad]
    """

    mass: np.ndarray
    flap_stiffness: np.ndarray
    lag_stiffness: np.ndarray
    torsion_stiffness: np.ndarray
    polar_gyration_sq: np.ndarray
    gyration_difference_sq: np.ndarray
    structural_twist: np.ndarray


@dataclass(frozen=True)
class Rotor:
    """A validated rotor: one frozen dataclass per rotor-file table.

    Build one with :func:`load_rotor` or :func:`rotor_from_dict`; derive variants with
    :meth:`with_changes`, :meth:`scaled_flexure` or :meth:`scaled_devices`.

    Attributes
    ----------
    name, description : str
    main_rotor, blade, flexure, devices, environment, tail_rotor, horizontal_tail, fuselage
        The validated tables (see ``docs/rotor_file.md``).
    extra_sections : mapping of str to dict
        Optional tables owned by other modules (:data:`PASS_THROUGH_SECTIONS`), unvalidated here.
    """

    name: str
    description: str
    main_rotor: MainRotor
    blade: Blade
    flexure: Flexure
    devices: Devices
    environment: Environment
    tail_rotor: TailRotor
    horizontal_tail: HorizontalTail
    fuselage: Fuselage
    extra_sections: types.MappingProxyType = field(
        default_factory=lambda: types.MappingProxyType({}), hash=False
    )

    # ------------------------------------------------------------------ scales
    @property
    def radius_ft(self):
        """Rotor radius R [ft]."""
        return self.main_rotor.radius_ft

    @property
    def omega_rad_s(self):
        """Rotor speed Ω [rad/s]."""
        return self.main_rotor.omega_rad_s

    @property
    def mass_scale_slug_ft(self):
        """Mass-per-length scale m0 [slug/ft]."""
        return self.blade.mass_per_length_slug_ft

    @property
    def force_scale_lb(self):
        """Force scale m0 Ω² R² [lb]."""
        return self.mass_scale_slug_ft * self.omega_rad_s**2 * self.radius_ft**2

    @property
    def moment_scale_ft_lb(self):
        """Moment scale m0 Ω² R³ [ft lb]."""
        return self.force_scale_lb * self.radius_ft

    @property
    def hub_offset(self):
        """Hub offset e [R]: the elastic blade runs from e to 1, cantilevered at e."""
        return self.main_rotor.hub_offset_nd

    @property
    def precone(self):
        """Precone β_p [rad]: the undeformed blade axis is coned up by β_p from the hub offset."""
        return math.radians(self.main_rotor.precone_deg)

    @property
    def pitch_bearing(self):
        """Pitch-bearing station [R]: the hub offset e unless the rotor file gives one."""
        given = self.main_rotor.pitch_bearing_nd
        return self.hub_offset if given is None else given

    # ------------------------------------------------------------------ derived groups
    @property
    def flapping_inertia_slug_ft2(self):
        """Blade flapping inertia about the shaft axis over the elastic span, m0 (R³ − e³)/3."""
        R = self.radius_ft
        return self.mass_scale_slug_ft * (R**3 - (self.hub_offset * R) ** 3) / 3.0

    @property
    def lock_number(self):
        """Lock number γ = ρ a c R⁴ / I_b from the blade and atmosphere (not the stated value)."""
        R = self.radius_ft
        rho = self.environment.air_density_slug_ft3
        a = self.blade.lift_curve_slope_per_rad
        return rho * a * self.blade.chord_nd * R * R**4 / self.flapping_inertia_slug_ft2

    @property
    def solidity(self):
        """Geometric solidity N_b c / (π R) (not the stated value)."""
        return self.main_rotor.n_blades * self.blade.chord_nd / math.pi

    # ------------------------------------------------------------------ structure, nondimensional
    def section_properties(self, r):
        """Structural section properties at stations ``r`` (R), flexure included.

        Parameters
        ----------
        r : array_like, shape (n_r,)
            Blade stations in [e, 1]; stations below the flexure's outer radius get its ratios.

        Returns
        -------
        SectionProperties
        """
        r = np.asarray(r, dtype=float)
        b, f = self.blade, self.flexure
        in_flexure = r < f.outer_radius_nd
        ones = np.ones_like(r)
        km2 = b.polar_radius_of_gyration_nd**2
        km1_sq = b.flatwise_radius_of_gyration_nd**2
        twist = np.deg2rad(b.structural_pretwist_deg) * (r - b.pretwist_reference_nd)
        return SectionProperties(
            mass=ones,
            flap_stiffness=b.flap_stiffness_nd * np.where(in_flexure, f.flap_stiffness_ratio, 1.0),
            lag_stiffness=b.lag_stiffness_nd * np.where(in_flexure, f.lag_stiffness_ratio, 1.0),
            torsion_stiffness=b.torsion_stiffness_nd
            * np.where(in_flexure, f.torsion_stiffness_ratio, 1.0),
            polar_gyration_sq=km2 * ones,
            gyration_difference_sq=(km2 - 2.0 * km1_sq) * ones,
            structural_twist=twist,
        )

    @property
    def device_stiffness_nd(self):
        """Baseline device stiffness K̄ (nondimensional) by device name.

        ``flap`` and ``lag`` in m0 Ω² R (force per length of spring deformation), ``torsion`` in
        m0 Ω² R³ (moment per radian). They scale the blade's (not the flexure's) EI and GJ.
        """
        b, d = self.blade, self.devices
        return {
            "flap": d.flap_stiffness_over_EI_R3 * b.flap_stiffness_nd,
            "lag": d.lag_stiffness_over_EI_R3 * b.lag_stiffness_nd,
            "torsion": d.torsion_stiffness_over_GJ_R * b.torsion_stiffness_nd,
        }

    @property
    def device_geometry_nd(self):
        """Attachment angle α [rad] and offset e_d [R] of the flap and lag devices."""
        d, c = self.devices, self.blade.chord_nd
        return {
            "flap": (
                math.radians(d.flap_attachment_angle_deg),
                d.flap_attachment_offset_chords * c,
            ),
            "lag": (math.radians(d.lag_attachment_angle_deg), d.lag_attachment_offset_chords * c),
        }

    # ------------------------------------------------------------------ variants
    def to_dict(self):
        """The rotor as a rotor-file dictionary (``rotor_from_dict(rotor.to_dict()) == rotor``)."""
        out = {"name": self.name, "description": self.description}
        for section in SECTIONS:
            values = dataclasses.asdict(getattr(self, section))
            out[section] = {k: v for k, v in values.items() if v is not None}
        for section, values in self.extra_sections.items():
            out[section] = dict(values)
        return out

    def __reduce__(self):
        # the read-only mappings of extra_sections do not pickle: a rotor travels to a worker
        # process (spawn pool, dask) as its rotor-file dictionary and is validated again there
        return rotor_from_dict, (self.to_dict(),)

    def with_changes(self, name=None, **sections):
        """A validated variant with some keys changed.

        Parameters
        ----------
        name : str, optional
            Name of the variant (default: this name with ``" (variant)"``).
        **sections : dict
            Section name -> {key: new value}, with the rotor-file keys, e.g.
            ``rotor.with_changes(flexure={"flap_stiffness_ratio": 0.875})``.

        Returns
        -------
        Rotor

        Raises
        ------
        RotorConfigError
            For an unknown section or key or a value out of range.
        """
        data = self.to_dict()
        for section, changes in sections.items():
            if section not in data:
                raise RotorConfigError(
                    f"with_changes: unknown section {section!r}; allowed: {sorted(data)}"
                )
            data[section] = {**data[section], **changes}
        data["name"] = name if name is not None else f"{self.name} (variant)"
        return rotor_from_dict(data, source="with_changes")

    def scaled_flexure(self, flap=1.0, lag=1.0, torsion=1.0):
        """The rotor with the flexure's flap, lag and torsion stiffness multiplied by factors.

        The paper's Sec. IV.C.5 varies each by ±25 %: ``rotor.scaled_flexure(flap=1.25)``.

        Raises
        ------
        RotorConfigError
            Naming the factor and its value, when it is not a number or puts the ratio outside
            its allowed range (the message gives the factors allowed).
        """
        factors = {"flap": flap, "lag": lag, "torsion": torsion}
        flexure = self._scaled(
            "scaled_flexure",
            "flexure",
            {k: (f"{k}_stiffness_ratio", v) for k, v in factors.items()},
        )
        return self.with_changes(
            name=f"{self.name} (flexure x {flap:g}/{lag:g}/{torsion:g})", flexure=flexure
        )

    def _scaled(self, method, section, factors):
        """``section``'s keys times factors (argument name -> (key, factor)), each product
        checked here so that an error names the argument the user gave, not only the product."""
        values = getattr(self, section)
        metas = {f.name: f.metadata for f in dataclasses.fields(values)}
        changes = {}
        for arg, (key, factor) in factors.items():
            if isinstance(factor, bool) or not isinstance(factor, numbers.Real):
                raise RotorConfigError(f"{method}: {arg} = {short_repr(factor)}: expected a number")
            base, meta = getattr(values, key), metas[key]
            product = float(base * factor)
            try:
                changes[key] = _check_value(section, key, product, meta)
            except RotorConfigError:
                allowed = ""
                if base > 0.0:  # the factors that keep the product in range
                    lo, hi = meta["lo"], meta["hi"]
                    span = {**meta, "lo": None if lo is None else lo / base}
                    span["hi"] = None if hi is None else hi / base
                    allowed = f"; allowed {arg}: {_span(span)}"
                raise RotorConfigError(
                    f"{method}: {arg} = {factor:g} makes [{section}] {key} = {base:g} x "
                    f"{factor:g} = {product:g}, outside its allowed range {_span(meta)}{allowed}"
                ) from None
        return changes

    def uniform_blade(self):
        """The rotor with a uniform blade: flexure ratios 1 and no devices (docs/model.md §1)."""
        return self.scaled_devices(0.0, 0.0, 0.0).with_changes(
            name=f"{self.name} (uniform blade)",
            flexure={
                "flap_stiffness_ratio": 1.0,
                "lag_stiffness_ratio": 1.0,
                "torsion_stiffness_ratio": 1.0,
            },
        )

    def scaled_devices(self, flap=1.0, lag=1.0, torsion=1.0):
        """The rotor with the baseline device stiffness multiplied by factors.

        The paper's Table 5c uses twice the torsion device: ``rotor.scaled_devices(torsion=2)``;
        ``scaled_devices(0, 0, 0)`` removes the devices.

        Raises
        ------
        RotorConfigError
            Naming the factor and its value (as :meth:`scaled_flexure`).
        """
        devices = self._scaled(
            "scaled_devices",
            "devices",
            {
                "flap": ("flap_stiffness_over_EI_R3", flap),
                "lag": ("lag_stiffness_over_EI_R3", lag),
                "torsion": ("torsion_stiffness_over_GJ_R", torsion),
            },
        )
        return self.with_changes(
            name=f"{self.name} (devices x {flap:g}/{lag:g}/{torsion:g})", devices=devices
        )


# ---------------------------------------------------------------------- loading and validation
def _check_value(section, key, value, meta):
    """Type and range check of one key; returns the value converted to its declared type."""
    where = f"[{section}] {key}"
    kind = meta["kind"]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        unit = "" if meta["unit"] == DIMENSIONLESS else f", unit {meta['unit']}"
        raise RotorConfigError(
            f"{where} = {short_repr(value)}: expected a number ({kind.__name__}{unit})"
        )
    if kind is int and not isinstance(value, int):
        raise RotorConfigError(f"{where} = {short_repr(value)}: expected an integer")
    try:
        value = kind(value)
    except OverflowError:  # an integer too large for a float
        raise RotorConfigError(f"{where} = {short_repr(value)}: too large a number") from None
    if not math.isfinite(value):
        raise RotorConfigError(f"{where} = {value!r}: expected a finite number")
    lo, hi = meta["lo"], meta["hi"]
    too_low = lo is not None and (value <= lo if meta["lo_open"] else value < lo)
    too_high = hi is not None and (value >= hi if meta["hi_open"] else value > hi)
    if too_low or too_high:
        why = f" ({meta['why']})" if meta["why"] else ""
        raise RotorConfigError(
            f"{where} = {value!r}{_unit(meta)}: outside the allowed range {_span(meta)}{why}"
        )
    return value


#: The unit of a dimensionless key, which the messages leave out ("n_blades = 1: outside ...").
DIMENSIONLESS = "1"


def _unit(meta):
    """A key's unit after its value in a message: " ft", or nothing for a dimensionless key."""
    return "" if meta["unit"] == DIMENSIONLESS else f" {meta['unit']}"


def check_known_keys(section, values, allowed):
    """Raise RotorConfigError naming the keys of table ``[section]`` not in ``allowed``."""
    unknown = sorted(set(values) - set(allowed))
    if unknown:
        raise RotorConfigError(
            f"[{section}] unknown key(s) {unknown}; allowed keys: {sorted(allowed)}"
        )


#: Characters of a value quoted in an error message: a huge array must not make a huge line.
SHORT_REPR = 60


def short_repr(value):
    """``repr(value)``, cut to :data:`SHORT_REPR` characters; a boolean as the file writes it
    (``true``, not ``True``)."""
    if isinstance(value, bool):
        return str(value).lower()
    text = reprlib.repr(value) if isinstance(value, (list, dict, tuple)) else repr(value)
    return text if len(text) <= SHORT_REPR else text[: SHORT_REPR - 3] + "..."


def _build_section(section, cls, values):
    """Validate one table against its dataclass: unknown, missing, mistyped, out of range."""
    if not isinstance(values, dict):
        raise RotorConfigError(f"[{section}] must be a table, got {short_repr(values)}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    check_known_keys(section, values, fields)
    kwargs = {}
    for name, f in fields.items():
        if name not in values:
            if f.default is dataclasses.MISSING:
                unit = f.metadata["unit"]
                unit = "dimensionless" if unit == DIMENSIONLESS else f"unit {unit}"
                raise RotorConfigError(
                    f"[{section}] missing key {name!r} ({f.metadata['long_name']}, {unit})"
                )
            kwargs[name] = f.default
            continue
        kwargs[name] = _check_value(section, name, values[name], f.metadata)
    return cls(**kwargs)


def _check_cross_fields(rotor):
    """Relations between keys: span ordering, stated derived groups."""
    e = rotor.hub_offset
    checks = [
        ("flexure", "outer_radius_nd", rotor.flexure.outer_radius_nd, "a station in (e, 1]"),
        ("devices", "location_nd", rotor.devices.location_nd, "a station in (e, 1]"),
    ]
    for section, key, value, allowed in checks:
        if not e < value <= 1.0:
            raise RotorConfigError(
                f"[{section}] {key} = {value!r}: must be {allowed} with hub offset e = {e:g} "
                f"(flexure longer than the blade or device outside the span)"
            )
    b = rotor.blade
    if not e <= b.root_cutout_nd < 1.0:
        raise RotorConfigError(
            f"[blade] root_cutout_nd = {b.root_cutout_nd!r}: must be in [e, 1) with e = {e:g}"
        )
    if not e <= rotor.pitch_bearing <= b.root_cutout_nd:
        raise RotorConfigError(
            f"[main_rotor] pitch_bearing_nd = {rotor.pitch_bearing!r}: must be in [e, root "
            f"cutout] = [{e:g}, {b.root_cutout_nd:g}] (the lifting span pitches with the controls)"
        )
    if b.flatwise_radius_of_gyration_nd > b.polar_radius_of_gyration_nd:
        raise RotorConfigError(
            f"[blade] flatwise_radius_of_gyration_nd = {b.flatwise_radius_of_gyration_nd!r}: "
            f"must not exceed polar_radius_of_gyration_nd = {b.polar_radius_of_gyration_nd!r}"
        )
    stated = [
        (
            "lock_number",
            rotor.main_rotor.lock_number,
            rotor.lock_number,
            LOCK_NUMBER_RTOL,
            "rho a c R^4 / I_b",
        ),
        ("solidity", rotor.main_rotor.solidity, rotor.solidity, SOLIDITY_RTOL, "N_b c / (pi R)"),
    ]
    for key, given, derived, rtol, formula in stated:
        if given is not None and abs(given - derived) > rtol * derived:
            raise RotorConfigError(
                f"[main_rotor] {key} = {given!r}: inconsistent with {formula} = {derived:.4g} "
                f"from the other keys (allowed relative difference {rtol:g})"
            )


def rotor_from_dict(data, source="<dict>"):
    """Build and validate a :class:`Rotor` from a rotor-file dictionary.

    Parameters
    ----------
    data : dict
        Top-level ``name`` and ``description`` strings, one table per entry of :data:`SECTIONS`,
        optionally the pass-through tables of :data:`PASS_THROUGH_SECTIONS`.
    source : str
        Where the data came from (for error messages).

    Raises
    ------
    RotorConfigError
        Naming the key, the value and what is allowed.
    """
    if not isinstance(data, dict):
        raise RotorConfigError(
            f"{source}: a rotor description must be a table, got {short_repr(data)}"
        )
    allowed = {"name", "description", *SECTIONS, *PASS_THROUGH_SECTIONS}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise RotorConfigError(
            f"{source}: unknown top-level key(s) {unknown}; allowed: {sorted(allowed)}"
        )
    if "name" not in data:
        raise RotorConfigError(
            f"{source}: missing top-level key 'name' (the rotor's name, a string)"
        )
    strings = {}
    for key in ("name", "description"):
        value = data.get(key, "")
        if not isinstance(value, str):
            raise RotorConfigError(
                f"{source}: top-level key {key!r} = {short_repr(value)}: expected a string"
            )
        strings[key] = value
    sections = {}
    for section, cls in SECTIONS.items():
        if section not in data:
            raise RotorConfigError(f"{source}: missing table [{section}]")
        sections[section] = _build_section(section, cls, data[section])
    extra = {}
    for section in PASS_THROUGH_SECTIONS:
        if section in data:
            if not isinstance(data[section], dict):
                raise RotorConfigError(
                    f"[{section}] must be a table, got {short_repr(data[section])}"
                )
            extra[section] = types.MappingProxyType(dict(data[section]))
    rotor = Rotor(**strings, **sections, extra_sections=types.MappingProxyType(extra))
    _check_cross_fields(rotor)
    for section in extra:  # the owner's validation, for every run (not only the one using it)
        module, name = PASS_THROUGH_SECTIONS[section].split(":")
        getattr(importlib.import_module(module), name)(rotor)
    return rotor


def load_rotor(name_or_path="bo105"):
    """Load and validate a rotor file.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A packaged rotor name (``"bo105"``, from ``aeroelastic/data/<name>.toml``) or a path to a
        TOML rotor file (format: ``docs/rotor_file.md``).

    Returns
    -------
    Rotor

    Raises
    ------
    RotorConfigError
        Unknown name, missing file, invalid TOML, or any invalid entry.
    """
    path = Path(name_or_path)
    packaged = DATA_DIR / f"{name_or_path}.toml"
    if path.suffix != ".toml" and packaged.is_file():
        path = packaged
    if not path.exists():
        names = sorted(p.stem for p in DATA_DIR.glob("*.toml"))
        raise RotorConfigError(
            f"rotor {str(name_or_path)!r}: no such file, and not a packaged rotor "
            f"(packaged: {names})"
        )
    return rotor_from_dict(read_toml(path, RotorConfigError, "rotor file"), source=str(path))


def _span(meta):
    """A key's allowed interval as the errors and the docs write it: "(0, 200]"."""
    lo, hi = meta["lo"], meta["hi"]
    left = "(" if meta["lo_open"] or lo is None else "["
    right = ")" if meta["hi_open"] or hi is None else "]"
    return (
        f"{left}{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}{right}"
    )


def _allowed(meta):
    """A key's allowed values in the docs: "(0, 200]", "integer [2, 12]"."""
    return ("integer " if meta["kind"] is int else "") + _span(meta)


def key_tables_markdown():
    """The "Keys" section of ``docs/rotor_file.md``: every table's keys from their declaration
    (unit, meaning, allowed range and the reason for its bound); a test checks the page."""
    lines = ["## Keys", ""]
    for section, cls in SECTIONS.items():
        lines += [f"### [{section}]", "", cls.__doc__.strip().splitlines()[0], ""]
        lines += ["| key | unit | meaning | allowed | why that bound |", "|---|---|---|---|---|"]
        for f in dataclasses.fields(cls):
            m = f.metadata
            optional = f.default is not dataclasses.MISSING
            name = f"`{f.name}`" + (" (optional)" if optional else "")
            why = m["why"] or ""
            lines.append(f"| {name} | {m['unit']} | {m['long_name']} | {_allowed(m)} | {why} |")
        lines.append("")
    return "\n".join(lines)
