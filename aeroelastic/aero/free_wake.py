"""The free-vortex wake as an inflow model of the blade (the one module that imports ``wake``).

:class:`FreeWake` is the model a user passes to ``solve``: its wake settings and the
tolerances of its coupling with the response. It converges by the outer iteration of
:mod:`aeroelastic.aero.free_wake_coupling`, which, at each outer iteration, relaxes the wake
for the bound circulation Γ(ψ, r) of the current trimmed solution (:class:`WakeRelaxation`)
and re-trims with the wake's inflow frozen (:class:`FrozenWakeInflow`):

    λ(ψ, r) = μ tan α_s + C_T · (λ_i,wake / C_T,wake)(ψ, r),

the induced part scaled with the thrust as momentum theory would scale it, so that the trim's
Jacobian sees the inflow respond to the collective as it does with the momentum models. Before
the first relaxation the inflow is Drees's linear inflow (the prescribed starting solution).
The free-stream part μ tan α_s is recomputed for every state: the wake's induced velocities do
not depend on the small change of shaft tilt within a trim step. The frozen inflow may also
carry the wake's near-wake influence on its own blade (a :class:`CirculationFeedback`; the
coupling's ``near_wake_feedback``).

A derived model serves the optimal control (:mod:`aeroelastic.control.optimize`):
:meth:`FreeWake.for_perturbations` gives a :class:`FrozenGeometryWake`, the wake of a solution
with its free geometry kept, linear in Γ, for the transfer matrix's perturbation solves.

The wake's blades lie in the hub plane: with a precone (``main_rotor.precone_deg``) the bound
vortex and the trailers' release are not raised to the coned blade ((1 − e) sin β_p at the tip,
0.042 R at 2.5°; docs/model.md §9).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np
import xarray as xr

from aeroelastic.aero.free_wake_coupling import CouplingSettings, solve_with_free_wake
from aeroelastic.aero.inflow import CirculationFeedback, DreesInflow, InflowModel, InflowState
from aeroelastic.aero.momentum import glauert_induced_inflow
from aeroelastic.errors import RotorConfigError, WakeRelaxationError
from aeroelastic.loads.harmonics import harmonics, synthesize, uniform_azimuths
from aeroelastic.structure.rotor import check_known_keys, short_repr
from wake.errors import WakeConvergenceError, WakeInputError
from wake.settings import WakeSettings


def wake_settings_from_rotor(rotor, **overrides):
    """The :class:`wake.settings.WakeSettings` of a rotor file's optional ``[wake]`` table.

    Parameters
    ----------
    rotor : Rotor
    **overrides
        Settings that replace the file's (e.g. ``dpsi_deg=10`` for a coarse case).

    Raises
    ------
    RotorConfigError
        If a ``[wake]`` key is unknown or out of its range, a switch is not a TOML boolean, or
        the azimuth step puts the rotor's blades off its grid (360/``dpsi_deg`` not a multiple
        of ``n_blades``, the default step included); the message names the key and its value.
    """
    values = {**dict(rotor.extra_sections.get("wake", {})), **overrides}
    fields = {f.name: f for f in dataclasses.fields(WakeSettings)}
    check_known_keys("wake", values, fields)
    for name, value in values.items():  # in the file's spelling (true/false), not Python's
        kind = fields[name].type
        switch = kind in (bool, bool | None)
        if switch and not isinstance(value, bool) and not (value is None and kind is not bool):
            omit = "" if kind is bool else ", or omit the key (a progress bar on a terminal only)"
            raise RotorConfigError(
                f"[wake] {name} = {short_repr(value)}: expected true or false{omit}"
            )
        if not switch and isinstance(value, bool):
            what = "a string" if kind is str else "a number"
            raise RotorConfigError(f"[wake] {name} = {short_repr(value)}: expected {what}")
    try:
        settings = WakeSettings(**values)
    except (TypeError, WakeInputError) as exc:  # a value out of range
        raise RotorConfigError(f"[wake] {exc}") from None
    try:
        settings.require_blades(rotor.main_rotor.n_blades)
    except WakeInputError as exc:
        unset = "" if "dpsi_deg" in values else " (dpsi_deg not set: the WakeSettings default)"
        raise RotorConfigError(f"[wake]{unset} {exc}") from None
    return settings


@dataclass(frozen=True)
class FreeWake(InflowModel):
    """The relaxed free-vortex wake, coupled to the trimmed response by an outer iteration.

    Parameters
    ----------
    settings : wake.settings.WakeSettings, optional
        Resolution, core, relaxation and backend of the wake; default the rotor file's
        ``[wake]`` table (:func:`wake_settings_from_rotor`), else the defaults.
    coupling : CouplingSettings
        Tolerances of the outer iteration.
    """

    name: ClassVar[str] = "free-wake"

    settings: WakeSettings | None = None
    coupling: CouplingSettings = field(default_factory=CouplingSettings)

    def for_rotor(self, rotor):
        if self.settings is not None:  # given in Python: the blades must fit its grid too
            self.settings.require_blades(rotor.main_rotor.n_blades)
            return self
        return replace(self, settings=wake_settings_from_rotor(rotor))

    def field(self, state: InflowState):
        """The prescribed start: Drees's linear inflow."""
        return DreesInflow().field(state)

    def converge(self, problem, progress=False):
        settings = WakeSettings() if self.settings is None else self.settings
        relaxation = WakeRelaxation(settings, problem.n_blades)
        return solve_with_free_wake(problem, relaxation, self.coupling, progress=progress)

    def for_perturbations(self, solution):
        """The wake of ``solution`` with its geometry frozen (:class:`FrozenGeometryWake`), or
        this model itself where that wake was marched in time (below
        ``WakeSettings.marching_below_mu``, or where the relaxation found no periodic wake):
        it has no periodic geometry to freeze, so the perturbations are full solutions.
        """
        if solution.attrs.get("wake_method", "relaxation") != "relaxation":
            return self
        settings = WakeSettings() if self.settings is None else self.settings
        coupling = replace(
            self.coupling,
            method="anderson",
            circulation_tolerance=PERTURBATION_TOLERANCE,
            controls_tolerance_deg=PERTURBATION_CONTROLS_DEG,
        )
        return FrozenGeometryWake(settings, coupling, frozen_wake(solution))


#: Coupling tolerances of the frozen-geometry solves of the transfer matrix. The 1 % stiffness
#: steps move the 4/rev loads by 0.01–0.05 points, while the default tolerance leaves the
#: solution ~0.1 points from its fixed point (measured: the frozen fixed point 0.1 points from
#: the relaxed baseline it was made from, μ = 0.3, 10° wake); at 1e-5 (7 Anderson iterations
#: from that baseline, no wake relaxation) the differences of two such solves are the
#: derivative.
PERTURBATION_TOLERANCE = 1e-5
PERTURBATION_CONTROLS_DEG = 1e-3


def frozen_wake(solution):
    """The wake of a free-wake solution Dataset as :func:`wake.solve.solve_wake` returns it:
    the geometry that a frozen-geometry solve keeps, and the inflow map and C_T it starts
    from."""
    return xr.Dataset(
        {
            "geometry": solution["wake_geometry"].rename(wake_psi="psi", wake_zeta="zeta"),
            "lambda_induced": solution["lambda_induced"].rename(
                wake_psi_blade="psi_blade", wake_r="r"
            ),
        },
        attrs={"ct": solution.attrs["wake_ct"]},
    )


def start_inflow(wake):
    """The frozen inflow of a :func:`frozen_wake` Dataset (a coupled iteration's start)."""
    induced = np.asarray(wake["lambda_induced"].transpose("psi_blade", "r"))
    per_thrust = harmonics(induced, induced.shape[0] // 2 - 1) / wake.attrs["ct"]
    return FrozenWakeInflow(per_thrust, np.asarray(wake["r"], dtype=float))


@dataclass(frozen=True, eq=False)  # holds a Dataset
class FrozenGeometryWake(InflowModel):
    """The free wake with the free geometry of another solution kept: linear in Γ.

    Its coupled solution is the fixed point of the trimmed response and the inflow of this
    geometry with the strengths of the response's Γ (bound, near-wake, tip and root vortices):
    the free wake linearised about that solution but for the motion of the vortices. The
    control's transfer matrix is identified with it (:func:`aeroelastic.control.optimize.
    optimize_stiffness`); the differences from fully relaxed perturbations are in
    docs/validation.md.

    Parameters
    ----------
    settings : wake.settings.WakeSettings
        The settings the geometry was relaxed with.
    coupling : CouplingSettings
    wake : xarray.Dataset
        ``geometry`` (blade, psi, zeta, xyz) of the relaxed wake, and the ``lambda_induced``
        and C_T (attribute ``ct``) that the iteration starts from (:func:`frozen_wake`).
    """

    name: ClassVar[str] = "free-wake"

    settings: WakeSettings
    coupling: CouplingSettings
    wake: xr.Dataset

    def field(self, state: InflowState):
        """The start: the frozen inflow of the wake it was made from."""
        return start_inflow(self.wake).field(state)

    def converge(self, problem, progress=False):
        relaxation = WakeRelaxation(self.settings, problem.n_blades, frozen=self.wake)
        coupling = replace(self.coupling, coarse_dpsi_deg=0.0)  # the geometry is the fine one
        solution = solve_with_free_wake(problem, relaxation, coupling, progress=progress)
        return replace(solution, attrs={**solution.attrs, "coupling_geometry": "frozen"})


@dataclass(frozen=True, eq=False)  # holds arrays
class FrozenWakeInflow(InflowModel):
    """The inflow of one relaxed wake, frozen, scaled with the thrust of each state.

    Parameters
    ----------
    per_thrust : ndarray, shape (n_h + 1, 2, Nr_wake)
        Harmonics along ψ (:func:`aeroelastic.loads.harmonics.harmonics`) of
        λ_i,wake / C_T,wake at the stations ``r``.
    r : ndarray, shape (Nr_wake,)
        Stations of the map (units R).
    feedback : CirculationFeedback, optional
        The wake's near-wake influence on the blade and the Γ it was relaxed for: the blade
        then sees λ = μ tan α_s + C_T · per_thrust + A(Γ − Γ_wake) (module docstring of
        :mod:`aeroelastic.aero.free_wake_coupling`).
    """

    name: ClassVar[str] = "free-wake"

    per_thrust: np.ndarray
    r: np.ndarray
    feedback: CirculationFeedback | None = None
    _interpolation: dict = field(default_factory=dict, repr=False)  # r grid -> matrix (cache)

    def induced_per_thrust(self, psi, r):
        """The frozen wake's induced inflow per unit thrust coefficient, shape (Nψ, Nr).

        Trigonometric interpolation in ψ (the wake map is periodic and sampled uniformly);
        linear in r, constant beyond the outermost stations.
        """
        psi, r = np.atleast_1d(psi), np.atleast_1d(np.asarray(r, dtype=float))
        key = r.tobytes()
        if key not in self._interpolation:
            self._interpolation[key] = np.stack(
                [np.interp(r, self.r, unit) for unit in np.eye(self.r.size)], axis=1
            )
        return synthesize(self.per_thrust, psi) @ self._interpolation[key].T

    def field(self, state: InflowState):
        return WakeField(self, state.free_stream_inflow, state.thrust_coefficient)


@dataclass(frozen=True, eq=False)
class WakeField:
    """λ = ``free`` + ``ct`` · the frozen wake's induced inflow per thrust, and its feedback."""

    wake: FrozenWakeInflow
    free: float
    ct: float

    @property
    def feedback(self):
        return self.wake.feedback

    def __call__(self, psi, r):
        return self.free + self.ct * self.wake.induced_per_thrust(psi, r)


class WakeRelaxation:
    """The wake relaxations of one outer iteration: each warm-started from the last.

    Parameters
    ----------
    settings : wake.settings.WakeSettings
        The wake's own (fine) settings.
    n_blades : int
    frozen : xarray.Dataset, optional
        A relaxed wake (of ``settings``) whose free geometry is kept: each "relaxation" then
        only recomputes the strengths for the new Γ (:func:`wake.solve.solve_wake` with
        ``frozen=True``), the linearised wake of the control's perturbation solves.

    Attributes
    ----------
    fixed_geometry : bool
        Whether the geometry is that of ``frozen`` for good.
    wake : xarray.Dataset or None
        The last relaxed wake (:func:`wake.solve.solve_wake`).
    inflow : FrozenWakeInflow or None
        Its frozen (under-relaxed) inflow.
    """

    def __init__(self, settings, n_blades, frozen=None):
        self.settings, self.n_blades = settings, int(n_blades)
        self.fixed_geometry = frozen is not None
        self.wake: xr.Dataset | None = frozen
        self.inflow: FrozenWakeInflow | None = None
        self._wake_settings = settings if self.wake is not None else None  # of self.wake

    def relax(
        self,
        r,
        psi,
        gamma,
        *,
        ct,
        mu,
        alpha_s,
        n_psi,
        relaxation=1.0,
        settings=None,
        feedback=False,
        budget=None,
        coarse_start=False,
    ):
        """Relax the wake for the bound circulation Γ(ψ, r) and freeze its inflow.

        Parameters
        ----------
        r : ndarray, shape (Na,)
            Aerodynamic stations of Γ and of the inflow (units R).
        psi : ndarray, shape (Nψ,)
            Azimuths of Γ (rad, uniform over [0, 2π)).
        gamma : ndarray, shape (Nψ, Na)
            Bound circulation (ΩR²).
        ct, mu, alpha_s : float
            Thrust coefficient, in-plane advance ratio and shaft tilt of the current solution.
        n_psi : int
            Uniform azimuths of the frozen inflow map (its ψ resolution).
        relaxation : float
            Under-relaxation ω of the inflow map between outer iterations:
            map ← map + ω (new − map); 1 takes the new wake's inflow as it is.
        settings : wake.settings.WakeSettings, optional
            Settings of this relaxation only (e.g. a coarser Δψ for the first outer
            iterations); default ``self.settings``. The map is kept across a change of
            settings (it lives on the blade's grid); the geometry warm-starts from a wake of
            the same settings (or see ``coarse_start``).
        feedback : bool
            Give the frozen inflow the wake's near-wake influence and this Γ
            (:class:`CirculationFeedback`), so that the trim sees the blade's own near wake
            respond to its Γ.
        budget : int, optional
            An inexact relaxation (:func:`wake.solve.solve_wake`): at most this many
            iterations; the wake's attribute ``converged`` says whether it met the settings'
            own tolerances.
        coarse_start : bool
            Also warm-start from a last wake that differs in Δψ only (the coarse stage's) and
            was relaxed (not marched), its geometry interpolated onto this lattice; otherwise
            such a solve starts from the prescribed wake.

        Returns
        -------
        FrozenWakeInflow
            The new inflow model (also ``self.inflow``); the wake is ``self.wake``.

        Raises
        ------
        aeroelastic.errors.WakeRelaxationError
            When the relaxation diverges or does not converge (its geometry and inflow
            histories).
        """
        from wake.solve import solve_wake  # Taichi loads with the first relaxation

        settings = self.settings if settings is None else settings
        psi_map = uniform_azimuths(n_psi)
        circulation = xr.DataArray(gamma, dims=("psi", "r"), coords={"psi": psi, "r": r})
        last = self._wake_settings
        # of another Δψ only, and relaxed: interpolated onto this lattice (a marched wake is
        # not a periodic one; the fine march warms up from the prescribed wake as before)
        if coarse_start and last is not None and self.wake.attrs.get("method") == "relaxation":
            last = replace(last, dpsi_deg=settings.dpsi_deg)
        initial = self.wake if settings == last else None
        try:
            self.wake = solve_wake(
                settings,
                n_blades=self.n_blades,
                mu=mu,
                alpha_disk=alpha_s,
                ct=ct,
                momentum_inflow=glauert_induced_inflow(ct, mu, alpha_s),
                gamma_bound=circulation,
                r_stations=r,
                psi_blade=psi_map,
                initial=initial,
                frozen=self.fixed_geometry,
                near_wake_influence=feedback,
                budget=budget,
            )
        except WakeConvergenceError as exc:  # one family of convergence errors for the caller
            error = WakeRelaxationError(
                f"{exc._message} at mu cos(alpha_s) = {mu:.4g}, dpsi = {settings.dpsi_deg:g} deg "
                f"(geometry tolerance {exc.tolerance:.1e} R)",
                exc.iterations,
                exc.residual_history,
            )
            error.inflow_history, error.tolerance = exc.inflow_history, exc.tolerance
            raise error from exc
        self._wake_settings = settings
        induced = np.asarray(self.wake["lambda_induced"].transpose("psi_blade", "r"))
        new = harmonics(induced, n_psi // 2 - 1) / ct
        last = self.inflow
        if last is not None and last.per_thrust.shape == new.shape:
            new = last.per_thrust + relaxation * (new - last.per_thrust)
        near = None
        if feedback:
            influence = self.wake["near_wake_influence"].transpose("psi", "r", "r_source")
            near = CirculationFeedback(np.asarray(influence), np.asarray(gamma))
        self.inflow = FrozenWakeInflow(new, np.asarray(r, dtype=float), near)
        return self.inflow
