"""Settings of the free-wake solution (frozen, validated on construction).

Every value is nondimensional: lengths in R, time in 1/Ω (so azimuth and wake age are both
times, in rad), velocity in ΩR, circulation in ΩR², kinematic viscosity in ΩR².
"""

import math
import numbers
from dataclasses import asdict, dataclass, replace

from wake.core import check_core
from wake.errors import WakeInputError, check_range

FAR_WAKE_MODELS = ("none", "extend")
START_MODELS = ("auto", "rigid", "landgrebe")
SCHEMES = ("auto", "relaxation", "time_marching")
ROOT_WAKE_MODELS = ("auto", "concentrated", "distributed")
#: Allowed azimuth steps Δψ, degrees (``dpsi_deg``).
DPSI_RANGE_DEG = (0.5, 30.0)


def nearest_blade_steps(n_psi, n_blades):
    """The step counts next to ``n_psi`` (not a multiple of ``n_blades``) that are multiples of
    ``n_blades`` and give an allowed Δψ (:data:`DPSI_RANGE_DEG`): fewer first, at most two."""
    fewer = n_psi // n_blades * n_blades
    fewest, most = (round(360.0 / d) for d in DPSI_RANGE_DEG[::-1])
    return [n for n in (fewer, fewer + n_blades) if fewest <= n <= most]


@dataclass(frozen=True)
class WakeSettings:
    """Discretisation, physics and iteration settings of the tip-vortex free wake.

    Attributes
    ----------
    dpsi_deg : float
        Azimuth and wake-age step Δψ = Δζ, degrees; 360/Δψ must be a whole multiple of the
        number of blades (:meth:`require_blades`, at a rotor file's load). Allowed [0.5, 30]
        (a finer step is 720 and more markers per turn of each vortex: beyond any use, and
        quadratic in memory). Default 5.
    n_free_turns : int
        Free (relaxed) tip-vortex turns behind each blade. Allowed [1, 20]. Default 4.
    far_wake : {"none", "extend"}
        ``"extend"`` continues each tip vortex beyond the free turns with rigid turns,
        convected at the mean velocity of the last free turn (the relaxation) or at momentum
        theory's far-wake velocity V∞ − 2λ_i ẑ (the time march: at low μ the last free turn
        rolls up, and a far wake moved with it swings the mean inflow between 0.78 and 1.01
        of Glauert's from one revolution to the next, measured at μ = 0.05), so that the
        truncation does not bias the inflow (it matters in hover and at low μ). Default
        ``"extend"``.
    n_far_turns : int
        Most turns of the far wake. Allowed [0, 100]. Default 12.
    far_wake_length : float
        The far wake stops once the whole wake has travelled this far at the momentum-theory
        convection speed √(μ² + λ²) (so none is added at μ = 0.3, where 4 free turns already
        reach 7.5 R), units of R. Allowed (0, 100]. Default 5.
    far_wake_stride : int
        The far wake uses every ``far_wake_stride``-th marker (its segments are
        ``far_wake_stride`` Δζ long): it is far from the points it acts on. Allowed [1, 12].
        Default 3.
    core : {"none", "rankine", "lamb_oseen", "vatistas"}
        Vortex core model of the tip vortex and of the blade's bound and near-wake vortices.
    vatistas_n : float
        Vatistas exponent. Allowed [1, 16]. Default 2 (Bagai & Leishman).
    core_radius0 : float
        Tip-vortex core radius at release, units of R. Allowed (0, 0.2]. Default 0.05: a
        numerical core, not the physical one (about 0.1 chord): the straight segments are
        Δζ·r ≈ 0.09–0.17 R long at Δψ = 5–10°, and cores much smaller than that make the
        self-induction of the discretised filament unreliable and close vortex encounters
        stall the relaxation (measured at μ = 0.25: 0.02 R and 0.035 R do not converge in 60
        iterations, 0.05 R converges in 9). Also the core of the blades' own vortices unless
        ``sheet_core_radius`` is given.
    sheet_core_radius : float or None
        Core radius of the blades' own vortices (bound vortex, near-wake trailers and shed
        vortices, roll-up links, root vortex or distributed root trailers), units of R, no
        growth. Allowed (0, 0.2]. Default None: ``core_radius0`` (the wake of before). With a
        physical tip-vortex core keep these at a numerical core: the trailed sheet is
        discretised into filaments one panel apart (≈ 0.04 R on the BO-105's 24 stations), and
        cores much smaller than that spacing turn it into separate thin vortices; a tip vortex
        crossing the rigid root wake then gets kicks of up to 0.3 ΩR (measured at μ = 0.3,
        10°, 0.008 R: tip markers 0.007–0.009 R from root-vortex segments). The physical
        core of docs/rotor_file.md takes 0.05 R here.
    station_core_radius : float or None
        Smallest core radius of the tip vortices (free and far wake) where their inflow at the
        blade stations is evaluated, units of R; the wake's own motion keeps their core
        (``core_radius0`` with Squire growth). Allowed (0, 0.2]. Default None: their own core
        everywhere (the wake of before, bitwise). For a physical core (``core_radius0`` ≈
        0.1 c): a station stands for a blade section of chord c, whose lift follows the upwash
        over its chord, and a vortex passing within a chord of it is not resolved by the one
        point; with a 0.008 R core such a passage moves the inflow at that point by several
        times the mean, and the time march's averaged inflow settles too slowly (measured at
        μ = 0.15, Δψ = 10°, the rotor file's wake, for Γ of a Drees trim: standard error
        1.0e-2 after 60 revolutions without, 5e-3 met after 22 with 0.04 R = c/2). The
        coupled trim at μ = 0.15 (10°) with a 0.008 R core converges with this and
        ``sheet_core_radius`` = 0.05 (13 outer iterations), with neither of them alone (the
        march of one outer iteration does not settle; docs/validation.md). It does not make
        the relaxation converge at μ = 0.3 for a fixed Γ, which stalls on the wake's own
        geometry, nor change that geometry.
    kinematic_viscosity : float
        ν/(ΩR²) of the air; default 1.49e-8 (ν = 1.57e-4 ft²/s, Ω = 40.12 rad/s, R = 16.2 ft).
        Allowed [0, 1e-4].
    squire_a1 : float
        a₁ of the turbulent viscosity δ = 1 + a₁Γ/ν in Squire's core growth. Allowed
        [0, 1e-2]. Default 6.5e-5 (Bhagwat & Leishman 2002).
    near_wake_deg : float
        Roll-up age ζ_nw, degrees: up to it the trailed vorticity of the whole span is kept as
        rigid trailers (the near wake); there it rolls up into the free tip vortex (outboard of
        the peak of Γ, at Betz's circulation-weighted radius) and the root vortex (inboard).
        0 rolls up at the blade. Allowed [0, 360], below the free wake's length. Default 30.
    root_vortex : bool
        Continue the inboard trailed vorticity beyond the near wake, rigid, over the free-wake
        length, in segments of ``far_wake_stride`` Δζ: as one rolled-up root vortex (strength
        −Γ_max, at the circulation-weighted radius of the trailers) or as the distributed
        trailers (``root_wake``). False ends the inboard trailers open at the roll-up.
        Default True.
    root_wake : {"auto", "concentrated", "distributed"}
        The inboard wake beyond the roll-up, with ``root_vortex``: ``"concentrated"`` rolls
        the trailers inboard of the peak of Γ into the one root vortex above;
        ``"distributed"`` carries each of them on at its own radius as a rigid trailer (the
        inboard sheet does not roll up), in the same segments; ``"auto"`` is distributed for
        0 < μ < ``marching_below_mu`` (where ``scheme = "auto"`` marches) and concentrated
        in hover and above. A concentrated root vortex at radius r_v makes the inboard inflow
        a step: the blades' root vortices form a helical vortex cylinder of radius r_v whose
        axial velocity cancels the tip vortices' inside it, so that the stations inboard of
        r_v see almost no inflow; at low μ that cylinder stays under the disk (measured at
        μ = 0.05: 0.01–0.32 of the momentum inflow at r = 0.2–0.3 R, the re-trimmed Γ(r)
        spiky and the coupled trim not converging; with the distributed sheet it converges,
        docs/validation.md). The distributed sheet has the azimuth-mean inflow of a
        semi-infinite vortex cylinder at each radius, λ(r) = N_b Γ(r)/(4π λ_c) inboard of the
        peak of Γ (tested). Default ``"auto"``: from μ = 0.24 up the answers stay those the
        coupled trim was validated with; there the model matters (measured at μ = 0.3,
        Δψ = 10°: the distributed sheet lowers the 4/rev hub moments M_x, M_y from 25 % to
        11–14 % of M_z0, docs/validation.md). In hover the rigid sheet lies in the path of the
        contracting free tip vortex: the coupled hover solution with it does not converge
        (Δψ = 10°: the relaxation fails, and the march it hands over to still changes by
        0.1 R RMS per revolution after 60), so hover keeps the concentrated root vortex
        (whose hover inflow is an upwash inboard of 0.35 R, docs/validation.md). Cost: the
        BO-105's 24 stations trail up to 25 inboard filaments instead of one, about 3× the
        time per march revolution (measured at μ = 0.10, Δψ = 10°, 4 turns).
    shed_wake : bool
        Add the shed vorticity (∂Γ/∂ψ) of the near wake, spanwise vortices across the sheet at
        every age up to the roll-up, so that vortex lines are continuous in ψ as well as r over
        the sheet (:func:`wake.blade_vortices.shed_strengths`; with the distributed inboard
        wake the inboard nodes at the roll-up age stay unclosed, docs/validation.md). Default
        True: the lift deficiency of the near and returning wake that a quasi-steady lifting
        line lacks (docs/validation.md, "Effect of the shed wake": at μ = 0.3, Δψ = 5° and
        the BO-105's 60° near wake, the 4/rev M_x, M_y −2.2 and −3.5, M_z +2.6 points of
        M_z0; the coupled trim converges with it from hover to μ = 0.40). False gives the
        wake of the studies measured before it was the default.
    release_radius : float
        Blade tip radius, the outer edge of the bound vortex, units of R. The tip vortex rolls
        up at Betz's radius of the outboard trailed vorticity (this radius when Γ only drops at
        the last panel). Allowed (0.5, 1.1]. Default 1.
    release_height : float
        Height of the rolled-up tip vortex above the near wake, units of R. Allowed
        [−0.1, 0.1]. Default 0.
    start : {"auto", "rigid", "landgrebe"}
        Prescribed wake that the relaxation starts from: ``"rigid"`` convects the markers with
        the free stream and the uniform momentum-theory (Glauert) inflow; ``"landgrebe"`` uses
        Landgrebe's hover contraction and descent laws; ``"auto"`` takes Landgrebe for
        μ < 0.05 and rigid above.
    tolerance : float
        Relaxation: convergence tolerance on the RMS change of the free-wake geometry per iteration,
        units of R. Allowed (0, 0.1]. Default 1e-3.
    convergence_turns : float
        The RMS change is taken over the free markers younger than this many turns (default 1,
        at most ``n_free_turns``). Older markers keep being relaxed; at μ = 0.2 they keep
        changing by ~3e-2 R per iteration (roll-up far behind the rotor) while the first turn
        and the inflow at the blade have converged (measured, see docs/validation.md).
        Allowed (0, 20].
    inflow_tolerance : float
        Relaxation: also required for convergence, the RMS change over the disk of the
        induced inflow at the blade stations per iteration, relative to the momentum-theory
        (Glauert) induced inflow, below this. Allowed (0, 1]. Default 2e-3 (a fifth of the
        coupling's default outer tolerance, 1 % RMS of the mean inflow, so that the wake's own
        iteration error does not show as a change of the coupled solution).
    max_iterations : int
        Iteration limit of the relaxation. Allowed [1, 1000]. Default 60.
    relaxation : float
        Under-relaxation ω of the geometry, r ← r + ω(r_PIPC − r). Allowed (0, 1]. Default 0.8.
    divergence_limit : float
        The relaxation is declared divergent when the RMS change exceeds this, units of R.
        Allowed (0, 100]. Default 1.
    scheme : {"auto", "relaxation", "time_marching"}
        How the wake is solved: ``"relaxation"`` looks for the periodic wake by Bagai &
        Leishman's PIPC relaxation (:mod:`wake.relaxation`); ``"time_marching"`` marches the
        wake in time and averages the inflow at the blade over revolutions
        (:mod:`wake.time_marching`); ``"auto"`` marches for 0 < μ < ``marching_below_mu`` and
        relaxes in hover and above, and marches from the same start where the relaxation
        diverges or does not converge (no stable periodic wake: found at μ = 0.3 with about
        3° of 2–6/rev individual blade pitch; the result's ``relaxation_failure`` says why).
        At 0 < μ ≤ 0.15 the periodic wake is unstable: the tip
        vortices of successive blades bunch at the wake's lateral edges and orbit each other,
        and the relaxation does not converge (measured, Δψ = 10°: μ = 0.05, 0.10, 0.15 all
        stop at 60 iterations; docs/model.md). Default ``"auto"``.
    marching_below_mu : float
        Advance ratio below which ``"auto"`` marches in time. Allowed [0, 1]. Default 0.24:
        the relaxation converges down to μ = 0.2 for the wake alone, but the coupled trim was
        validated with it from a flight μ of 0.25 up (docs/validation.md), where the wake's
        μ cos α_s is 0.2497; below, the march converges also where the wake is periodic
        (μ = 0.2: the same mean inflow as the relaxation within 0.1 %).
    average_tolerance : float
        Time marching: converged when the standard error of the revolution-averaged inflow at
        the blade (RMS over the disk of its revolution-to-revolution scatter over √n, n the
        revolutions averaged), relative to the momentum-theory induced inflow, is below this.
        Allowed (0, 1]. Default 5e-3: half the coupling's outer tolerance (1 % RMS of the mean
        inflow), which judges the change of an inflow map under-relaxed by ω = 0.5, so that
        the remaining scatter of the average moves the map by about a quarter of that
        tolerance. 3e-3 took 42 revolutions at μ = 0.1, Δψ = 10° (revolution-to-revolution
        scatter 1.8 %) and did not settle in 60 with the BO-105's 60° roll-up.
    max_revolutions : int
        Time marching: most revolutions (warm-up included: ``n_free_turns`` revolutions from a
        prescribed start, one from a warm start). Allowed [2, 1000]. Default 60.
    backend : {"taichi", "numpy"}
        Biot–Savart backend. Default ``"taichi"``.
    progress : bool or None
        Show a tqdm progress bar of the iterations; ``None`` shows it on a terminal only.
    """

    dpsi_deg: float = 5.0
    n_free_turns: int = 4
    far_wake: str = "extend"
    n_far_turns: int = 12
    far_wake_length: float = 5.0
    far_wake_stride: int = 3
    core: str = "vatistas"
    vatistas_n: float = 2.0
    core_radius0: float = 0.05
    sheet_core_radius: float | None = None
    station_core_radius: float | None = None
    kinematic_viscosity: float = 1.49e-8
    squire_a1: float = 6.5e-5
    near_wake_deg: float = 30.0
    root_vortex: bool = True
    root_wake: str = "auto"
    shed_wake: bool = True
    release_radius: float = 1.0
    release_height: float = 0.0
    start: str = "auto"
    tolerance: float = 1e-3
    convergence_turns: float = 1.0
    inflow_tolerance: float = 2e-3
    max_iterations: int = 60
    relaxation: float = 0.8
    divergence_limit: float = 1.0
    scheme: str = "auto"
    marching_below_mu: float = 0.24
    average_tolerance: float = 5e-3
    max_revolutions: int = 60
    backend: str = "taichi"
    progress: bool | None = None

    def __post_init__(self):
        check_range("dpsi_deg", self.dpsi_deg, *DPSI_RANGE_DEG)
        n_psi = 360.0 / self.dpsi_deg
        if abs(n_psi - round(n_psi)) > 1e-9:
            raise WakeInputError(f"dpsi_deg = {self.dpsi_deg!r} must divide 360 degrees")
        for name, low, high in (
            ("n_free_turns", 1, 20),
            ("n_far_turns", 0, 100),
            ("far_wake_stride", 1, 12),
            ("max_iterations", 1, 1000),
            ("max_revolutions", 2, 1000),
        ):
            value = getattr(self, name)
            if not isinstance(value, numbers.Integral) or isinstance(value, bool):
                raise WakeInputError(f"{name} = {value!r} must be an integer in [{low}, {high}]")
            check_range(name, value, low, high)
        for name, allowed in (
            ("far_wake", FAR_WAKE_MODELS),
            ("start", START_MODELS),
            ("scheme", SCHEMES),
            ("root_wake", ROOT_WAKE_MODELS),
            ("backend", ("taichi", "numpy")),
        ):
            if getattr(self, name) not in allowed:
                raise WakeInputError(
                    f"{name} = {getattr(self, name)!r} is not one of {', '.join(allowed)}"
                )
        check_core(self.core, self.vatistas_n)
        check_range("core_radius0", self.core_radius0, 0.0, 0.2, low_open=True)
        for name in ("sheet_core_radius", "station_core_radius"):
            if getattr(self, name) is not None:
                check_range(name, getattr(self, name), 0.0, 0.2, low_open=True)
        check_range("kinematic_viscosity", self.kinematic_viscosity, 0.0, 1e-4)
        check_range("squire_a1", self.squire_a1, 0.0, 1e-2)
        check_range("far_wake_length", self.far_wake_length, 0.0, 100.0, low_open=True)
        check_range("near_wake_deg", self.near_wake_deg, 0.0, 360.0)
        check_range("release_radius", self.release_radius, 0.5, 1.1, low_open=True)
        check_range("release_height", self.release_height, -0.1, 0.1)
        check_range("tolerance", self.tolerance, 0.0, 0.1, low_open=True)
        check_range("inflow_tolerance", self.inflow_tolerance, 0.0, 1.0, low_open=True)
        check_range(
            "convergence_turns", self.convergence_turns, 0.0, self.n_free_turns, low_open=True
        )
        check_range("relaxation", self.relaxation, 0.0, 1.0, low_open=True)
        check_range("marching_below_mu", self.marching_below_mu, 0.0, 1.0)
        check_range("average_tolerance", self.average_tolerance, 0.0, 1.0, low_open=True)
        check_range("divergence_limit", self.divergence_limit, 0.0, 100.0, low_open=True)
        for name in ("root_vortex", "shed_wake"):
            if getattr(self, name) not in (True, False):
                raise WakeInputError(f"{name} = {getattr(self, name)!r} must be True or False")
        if self.progress not in (None, True, False):
            raise WakeInputError(f"progress = {self.progress!r} must be True, False or None")

    @property
    def sheet_core(self):
        """Core radius of the blades' own vortices, units of R: ``sheet_core_radius``, or
        ``core_radius0`` when that is None."""
        return self.core_radius0 if self.sheet_core_radius is None else self.sheet_core_radius

    @property
    def n_psi(self):
        """Azimuth steps per revolution."""
        return round(360.0 / self.dpsi_deg)

    def at_blade_step(self, dpsi_deg, n_blades):
        """These settings at the largest Δψ ≤ ``dpsi_deg`` (degrees) whose 360/Δψ steps are a
        whole multiple of ``n_blades`` (10° for 2, 3, 4, 6, 9 or 12 blades from 10°; 9° for 5,
        8 or 10; 360°/42 = 8.57° for 7), re-validated."""
        tiny = 1e-9  # 360/Δψ a whole number in floating point (as __post_init__ tests it)
        n_psi = math.ceil(360.0 / dpsi_deg / n_blades - tiny) * n_blades
        return replace(self, dpsi_deg=360.0 / n_psi)

    def require_blades(self, n_blades):
        """Raise :class:`WakeInputError` unless the ``n_psi`` steps are a multiple of
        ``n_blades`` (every blade on the azimuth grid), naming the nearest allowed steps."""
        if self.n_psi % n_blades:
            # 15 digits: a value copied from the message passes the test that 360/Δψ is whole
            nearest = [f"{360.0 / n:.15g}" for n in nearest_blade_steps(self.n_psi, n_blades)]
            lo, hi = (f"{d:g}" for d in DPSI_RANGE_DEG)
            raise WakeInputError(
                f"dpsi_deg = {self.dpsi_deg:g}: 360/dpsi_deg = {self.n_psi} azimuth steps, not a "
                f"multiple of the {n_blades} blades; allowed: 360/({n_blades} k) for a whole k, "
                f"in [{lo}, {hi}]" + (f" (nearest: {' and '.join(nearest)})" if nearest else "")
            )

    def as_attrs(self):
        """The settings as netCDF-safe attributes (strings and numbers)."""
        return {
            f"wake_{k}": ("none" if v is None else v) if not isinstance(v, bool) else int(v)
            for k, v in asdict(self).items()
        }
