"""Public entry point: the relaxed tip-vortex free wake of a rotor and its inflow at the blade."""

from importlib.metadata import version

import numpy as np
import xarray as xr

from wake.biot_savart import evaluate_batched
from wake.blade_vortices import blade_vortex_segments, peak_circulation, span_edges
from wake.core import squire_core_radius
from wake.errors import WakeConvergenceError, WakeInputError, check_range
from wake.inflow import free_stream, station_points, to_blade_grid
from wake.lattice import WakeLattice, landgrebe_wake, rigid_wake
from wake.relaxation import relax
from wake.results import wake_dataset
from wake.time_marching import march


def _bound_circulation(gamma_bound):
    """Validate Γ(ψ, r) and return (psi, r, values)."""
    if not isinstance(gamma_bound, xr.DataArray) or set(gamma_bound.dims) != {"psi", "r"}:
        raise WakeInputError(
            "gamma_bound must be an xarray.DataArray with dims ('psi', 'r') "
            "(psi in rad, r in units of R, values in Omega R^2)"
        )
    gamma_bound = gamma_bound.transpose("psi", "r")
    psi = np.asarray(gamma_bound["psi"], dtype=float)
    values = np.asarray(gamma_bound, dtype=float)
    if np.any(np.diff(psi) <= 0) or psi[0] < 0 or psi[-1] >= 2 * np.pi:
        raise WakeInputError(
            f"gamma_bound psi spans [{psi[0]:g}, {psi[-1]:g}] rad; it must increase "
            "within [0, 2 pi)"
        )
    if not np.all(np.isfinite(values)):
        raise WakeInputError("gamma_bound contains non-finite values")
    return psi, np.asarray(gamma_bound["r"], dtype=float), values


def _start_geometry(initial, lattice, resample=True):
    """Blade 0's free markers (n_psi, n_free + 1, 3) of a previous wake, on ``lattice``.

    On the same lattice they are taken as they are; with ``resample``, a wake of another Δψ
    and the same free length (grid sequencing: a converged coarse wake starts a fine one) is
    interpolated linearly in ζ and in ψ (periodic: blade 0's wake at ψ + 2π is the one at ψ),
    which puts its markers within O(Δψ²) of the coarse solution's smooth geometry.
    """
    geometry = initial["geometry"].isel(blade=0).transpose("psi", "zeta", "xyz")
    shape = (lattice.n_psi, lattice.n_free + 1, 3)
    if geometry.shape == shape:
        return np.array(geometry)
    length = float(geometry["zeta"][-1])
    if not resample or not np.isclose(length, lattice.zeta[-1]):
        raise WakeInputError(
            f"initial geometry has shape {geometry.shape} (free length {length:.4g} rad); "
            f"this lattice needs {shape}"
            + (" (a coarse start needs the same free length)" if resample else "")
        )
    closed = xr.concat([geometry, geometry.isel(psi=[0]).assign_coords(psi=[2 * np.pi])], "psi")
    return np.array(closed.interp(psi=lattice.psi, zeta=lattice.zeta))


class _RotorWake:
    """The fixed parts of one wake problem and its induced-velocity field."""

    def __init__(self, settings, lattice, gamma, edges, convection, distributed_root):
        self.settings, self.lattice = settings, lattice
        self.gamma_tip, peak = peak_circulation(gamma)
        self.n_near = n_near = round(settings.near_wake_deg / settings.dpsi_deg)
        if n_near >= lattice.n_free:
            raise WakeInputError(
                f"near_wake_deg = {settings.near_wake_deg!r} must be shorter than the free "
                f"wake's {lattice.n_free * settings.dpsi_deg:g} degrees"
            )
        stride = settings.far_wake_stride
        n_root = (lattice.n_free - n_near) // stride if settings.root_vortex else 0
        *fixed, self.prescribed = blade_vortex_segments(
            lattice,
            gamma,
            peak,
            edges,
            n_near,
            convection,
            settings.sheet_core,
            settings.release_height,
            n_root,
            stride,
            settings.shed_wake,
            distributed_root,
        )
        self.fixed_start, self.fixed_end, fixed_gamma, fixed_core = (
            lattice.all_blades(a) for a in fixed
        )
        zeta_nodes = np.concatenate([lattice.zeta, lattice.zeta_far])
        zeta_mid = 0.5 * (zeta_nodes[1:] + zeta_nodes[:-1])
        strength = np.mean(np.abs(self.gamma_tip))
        squire = (settings.core_radius0, strength, settings.kinematic_viscosity, settings.squire_a1)
        self.core_nodes = squire_core_radius(zeta_nodes, *squire)
        shed_at = lattice.psi[:, None] - zeta_mid[None, :]
        tip_gamma = np.interp(shed_at, lattice.psi, self.gamma_tip, period=2 * np.pi)
        tip_gamma[:, :n_near] = 0.0  # the sheet has not rolled up yet
        tip_core = np.broadcast_to(squire_core_radius(zeta_mid, *squire), tip_gamma.shape)
        self.gamma = np.concatenate([lattice.all_blades(tip_gamma), fixed_gamma], axis=1)
        self.core = np.concatenate([lattice.all_blades(tip_core), fixed_core], axis=1)
        self.station_core = self.core
        if settings.station_core_radius is not None:  # the tip vortices as the blade sees them
            n_tip = lattice.n_blades * tip_core.shape[1]  # the free and far tip segments
            self.station_core = self.core.copy()
            floor = settings.station_core_radius
            self.station_core[:, :n_tip] = np.maximum(self.core[:, :n_tip], floor)

    def marker_strength(self):
        """Tip-vortex strength at blade 0's markers, Γ_max at their release, zero before the
        roll-up; shape (n_psi, n_free + 1)."""
        lat = self.lattice
        rows = (np.arange(lat.n_psi)[:, None] - np.arange(lat.n_free + 1)) % lat.n_psi
        strength = self.gamma_tip[rows]
        strength[:, : self.n_near] = 0.0
        return strength

    def segments(self, markers):
        """All segments of the wake whose blade-0 free markers are ``markers``."""
        chain = np.concatenate([markers, self.lattice.far_markers(markers)], axis=1)
        start = np.concatenate([self.lattice.all_blades(chain[:, :-1]), self.fixed_start], 1)
        end = np.concatenate([self.lattice.all_blades(chain[:, 1:]), self.fixed_end], 1)
        return start, end

    def near_wake_influence(self, gamma, peak, edges, convection, stations):
        """∂λ_i/∂Γ of blade 0's own bound vortex, near-wake trailers and roll-up links at its
        stations, for a change of Γ at one station that is the same at every age of the near
        wake (quasi-steady), at this wake's near-wake geometry.

        The strengths are linear in Γ for a given spanwise peak, so the derivative is the
        strength difference of Γ + e_k and Γ, exactly; the geometry is that of Γ.

        Returns
        -------
        ndarray, shape (n_psi, n_stations, n_r)
            Induced inflow (ΩR, positive down) per unit Γ (ΩR²) at each station.
        """
        s, lat = self.settings, self.lattice
        args = (edges, self.n_near, convection, s.sheet_core, s.release_height)
        start, end, base, core, _ = blade_vortex_segments(lat, gamma, peak, *args)
        out = np.empty((lat.n_psi, stations.shape[1], gamma.shape[1]))
        for k in range(gamma.shape[1]):  # (a change equal at every age sheds no vorticity)
            unit = gamma + np.eye(gamma.shape[1])[k]
            strength = blade_vortex_segments(lat, unit, peak, *args)[2] - base
            v = evaluate_batched(
                stations, start, end, strength, core, s.core, s.backend, s.vatistas_n
            )
            out[:, :, k] = -v[..., 2]
        return out

    def velocity(self, points, markers, core=None):
        """Induced velocity (ΩR) at ``points`` (n_psi, M, 3) of the wake ``markers``, its
        segments' core radii ``core`` (default their own, :attr:`core`)."""
        start, end = self.segments(markers)
        s = self.settings
        core = self.core if core is None else core
        return evaluate_batched(
            points, start, end, self.gamma, core, s.core, s.backend, s.vatistas_n
        )

    def row_velocity(self, points, markers, j, far_velocity, core=None):
        """Induced velocity (ΩR) at ``points`` (M, 3) of the wake at time ψ_j alone, its
        blades' markers the rows j + b·n_psi/N_b of ``markers`` and its far wake convected at
        ``far_velocity`` (ΩR), its segments' core radii ``core`` (default :attr:`core`);
        shape (M, 3)."""
        lat = self.lattice
        rows = (j + lat.blade_shift * np.arange(lat.n_blades)) % lat.n_psi
        far = lat.far_markers(markers, far_velocity, rows)
        chain = np.concatenate([markers[rows], far], axis=1)
        start = np.concatenate([chain[:, :-1].reshape(-1, 3), self.fixed_start[j]])
        end = np.concatenate([chain[:, 1:].reshape(-1, 3), self.fixed_end[j]])
        s = self.settings
        return evaluate_batched(
            np.ascontiguousarray(points[None]),
            start[None],
            end[None],
            self.gamma[j : j + 1],
            (self.core if core is None else core)[j : j + 1],
            s.core,
            s.backend,
            s.vatistas_n,
        )[0]


def solve_wake(
    settings,
    *,
    n_blades,
    mu,
    alpha_disk,
    ct,
    momentum_inflow,
    gamma_bound,
    r_stations=None,
    psi_blade=None,
    solidity=0.1,
    twist_deg=0.0,
    initial=None,
    frozen=False,
    near_wake_influence=False,
    budget=None,
):
    """Solve the tip-vortex free wake (relaxed, or marched in time at low μ) and return it with
    the inflow at the blade.

    Parameters
    ----------
    settings : wake.settings.WakeSettings
        Discretisation, core, iteration and backend settings.
    n_blades : int
        Number of blades; 360/dpsi_deg must be a multiple of it.
    mu : float
        Advance ratio μ (in-plane free stream / ΩR), [0, 1].
    alpha_disk : float
        Disk angle α_d, rad, positive nose-down (forward tilt: the free stream crosses the
        disk from above), V∞ = (μ, 0, −μ tan α_d) ΩR in the hub frame (x aft, y starboard,
        z up), total inflow λ = λ_i + μ tan α_d. [−π/6, π/6].
    ct : float
        Thrust coefficient (prescribed starting wake and the near-wake convection), [0, 0.05].
    momentum_inflow : float
        Uniform induced inflow λ_i of momentum theory at ``ct``, ``mu``, ``alpha_disk`` (ΩR,
        positive down; e.g. ``aeroelastic.aero.momentum.glauert_induced_inflow``): the
        convection of the starting wake and the scale of the inflow's convergence test.
        [0, 0.5].
    gamma_bound : xarray.DataArray, dims ("psi", "r")
        Bound circulation Γ(ψ, r) of a blade at azimuth ψ (rad, increasing in [0, 2π)), at
        stations r (units of R, increasing, below the release radius), units of ΩR².
    r_stations : array_like, optional
        Radial stations (R) where the inflow is wanted; default the ``r`` of ``gamma_bound``.
    psi_blade : array_like, optional
        Azimuths (rad) where the inflow is wanted; default the ``psi`` of ``gamma_bound``.
    solidity, twist_deg : float
        Rotor solidity σ and linear twist (degrees), used by Landgrebe's starting wake only.
    initial : xarray.Dataset, optional
        A previous :func:`solve_wake` result to start from (warm start): on the same lattice,
        or (not ``frozen``) of another Δψ with the same free turns, interpolated onto this
        lattice (a coarse wake starting a fine one).
    frozen : bool
        Keep the free markers of ``initial`` (required) as they are, without relaxing them:
        the wake of this Γ at a frozen geometry (only the strengths and the rigid near wake
        follow Γ), whose inflow at the blade is linear in Γ for a given spanwise peak.
    near_wake_influence : bool
        Also return ``near_wake_influence`` (psi, r, r_source): the induced inflow at blade 0's
        stations per unit change of its own bound circulation at each station, through its
        bound vortex, near-wake trailers and roll-up links, the change being the same at every
        age of the near wake (quasi-steady); ``r_stations`` must then be Γ's stations.
    budget : int, optional
        An inexact relaxation inside an outer iteration: at most this many iterations, then
        return the wake reached without raising (a budget of ``max_iterations`` is the full
        solve, which raises). [1, max_iterations]. The attribute ``converged`` says whether
        the last iteration met the settings' own tolerances. The time march ignores it (it
        has its own test on its average).

    Returns
    -------
    xarray.Dataset
        ``geometry`` (blade, psi, zeta, xyz), ``far_geometry``, ``gamma_tip`` (psi),
        ``gamma`` (psi, zeta), ``core_radius`` (zeta), ``lambda_induced`` and ``inflow``
        (psi_blade, r), ``residual`` and ``inflow_residual`` (iteration: a relaxation
        iteration, or a revolution of the time march); inputs and settings in the attributes,
        ``method`` the scheme used ("relaxation" or "time_marching", see
        ``WakeSettings.scheme``), ``root_wake_model`` the inboard wake used ("concentrated" or
        "distributed", see ``WakeSettings.root_wake``). From the march, ``lambda_induced`` is
        the inflow averaged over its revolutions and ``geometry`` each row's latest state;
        ``converged`` 1 when the relaxation's last iteration met the settings' tolerances
        (always for the march and a frozen geometry), 0 after a ``budget`` stop short of them.

    Raises
    ------
    WakeInputError
        For an invalid input, naming it.
    WakeConvergenceError
        When the relaxation diverges or does not converge.
    """
    check_range("mu", mu, 0.0, 1.0)
    check_range("alpha_disk", alpha_disk, -np.pi / 6, np.pi / 6)
    check_range("ct", ct, 0.0, 0.05)
    check_range("solidity", solidity, 0.0, 1.0, low_open=True)
    check_range("twist_deg", twist_deg, -30.0, 30.0)
    check_range("momentum_inflow", momentum_inflow, 0.0, 0.5)
    if budget is not None:
        if not isinstance(budget, int | np.integer) or isinstance(budget, bool):
            raise WakeInputError(f"budget = {budget!r} must be an integer or None")
        check_range("budget", budget, 1, settings.max_iterations)
    if not isinstance(n_blades, int | np.integer) or n_blades < 1:
        raise WakeInputError(f"n_blades = {n_blades!r} must be a positive integer")
    v_inf = free_stream(mu, alpha_disk)
    lam_mom = float(momentum_inflow)
    convection = v_inf - np.array([0.0, 0.0, lam_mom])
    lattice = WakeLattice.from_settings(settings, n_blades, float(np.linalg.norm(convection)))
    psi_gamma, r_gamma, gamma = _bound_circulation(gamma_bound)
    edges = span_edges(r_gamma, settings.release_radius)
    r = r_gamma if r_stations is None else np.asarray(r_stations, dtype=float)
    psi_out = psi_gamma if psi_blade is None else np.asarray(psi_blade, dtype=float)
    if r.ndim != 1 or np.any(r <= 0) or np.any(r > settings.release_radius):
        raise WakeInputError(f"r_stations = {r!r} must lie in (0, release_radius]")

    gamma_wake = to_blade_grid(psi_gamma, gamma, lattice.psi)
    root_wake = settings.root_wake
    if root_wake == "auto":
        root_wake = "distributed" if 0 < mu < settings.marching_below_mu else "concentrated"
    distributed_root = root_wake == "distributed"
    rotor = _RotorWake(settings, lattice, gamma_wake, edges, convection, distributed_root)
    prescribed = rotor.prescribed
    start = settings.start if settings.start != "auto" else ("landgrebe" if mu < 0.05 else "rigid")
    if frozen and initial is None:
        raise WakeInputError("frozen = True needs the initial wake whose geometry it keeps")
    if initial is not None:
        markers = _start_geometry(initial, lattice, resample=not frozen)
        start = "initial"
    elif start == "landgrebe":
        drift = np.array([v_inf[0], v_inf[1], 0.0])
        markers = landgrebe_wake(
            lattice,
            ct,
            solidity,
            twist_deg,
            settings.release_radius,
            settings.release_height,
            drift,
        )
    else:
        markers = rigid_wake(lattice, prescribed, convection)
    markers[:, : prescribed.shape[1]] = prescribed  # this Γ's near wake, whatever the start

    stations = np.ascontiguousarray(
        np.broadcast_to(station_points(lattice.psi, r), (lattice.n_psi, r.size, 3))
    )

    def induced_inflow(x):
        return -rotor.velocity(stations, x, rotor.station_core)[..., 2]

    def induced_and_inflow(x):  # at the markers and the stations, one pass over the segments
        if rotor.station_core is not rotor.core:
            return rotor.velocity(x, x), induced_inflow(x)
        v = rotor.velocity(np.concatenate([x, stations], axis=1), x)
        return v[:, : x.shape[1]], -v[:, x.shape[1] :, 2]

    scheme = settings.scheme
    if scheme == "auto":
        scheme = "time_marching" if 0 < mu < settings.marching_below_mu else "relaxation"
    if frozen and scheme != "relaxation":
        raise WakeInputError(
            f"frozen = True keeps a periodic (relaxed) geometry; at mu = {mu:g} the wake is "
            f"marched in time (scheme {scheme!r}): relax it fully (e.g. optimize_stiffness "
            "freeze_wake=False)"
        )
    history, inflow_history, relaxation_failure = [], [], None
    if scheme == "relaxation":
        start_markers = markers
        try:
            if not frozen:  # frozen: the geometry of ``initial``; only the strengths follow Γ
                markers, history, inflow_history, lambda_wake = relax(
                    lattice,
                    prescribed,
                    markers,
                    lambda x: rotor.velocity(x, x),
                    v_inf,
                    settings,
                    inflow=induced_inflow,
                    inflow_scale=lam_mom,
                    budget=budget,
                    induced_and_inflow=induced_and_inflow,
                )
        except WakeConvergenceError as failure:
            # no periodic wake found: under "auto", march in time from the same start (the
            # revolution-averaged inflow of an aperiodic wake); else the caller sees the error
            if settings.scheme != "auto":
                raise
            relaxation_failure, scheme, markers = str(failure), "time_marching", start_markers
        else:
            if frozen:
                lambda_wake = induced_inflow(markers)
            far_velocity = None
            title = "tip-vortex free wake (Bagai-Leishman PIPC relaxation)"
    if scheme == "time_marching":
        far_velocity = v_inf - np.array([0.0, 0.0, 2.0 * lam_mom])  # developed slipstream
        blade_stations = station_points(lattice.psi, r)
        offsets = lattice.blade_shift * np.arange(n_blades)

        def row_inflow(x, j):
            points = blade_stations[(j + offsets) % lattice.n_psi].reshape(-1, 3)
            w = rotor.row_velocity(points, x, j, far_velocity, rotor.station_core)[:, 2]
            return -w.reshape(n_blades, r.size)

        markers, lambda_wake, history, inflow_history = march(
            lattice,
            prescribed,
            markers,
            lambda points, x, j: rotor.row_velocity(points, x, j, far_velocity),
            row_inflow,
            v_inf,
            settings,
            inflow_scale=lam_mom,
            warm=initial is not None,
        )
        title = "tip-vortex free wake (time-accurate predictor-corrector march)"
    lambda_i = to_blade_grid(lattice.psi, lambda_wake, psi_out)
    attrs = {
        "title": title,
        "method": scheme,
        "root_wake_model": root_wake,
        "source": f"rotorvib {version('rotorvib')} wake.solve_wake",
        "n_blades": int(n_blades),
        "mu": float(mu),
        "alpha_disk_rad": float(alpha_disk),
        "ct": float(ct),
        "solidity": float(solidity),
        "twist_deg": float(twist_deg),
        "start": "frozen" if frozen else start,
        "momentum_inflow": lam_mom,
        "iterations": len(history),
        "converged": int(
            scheme != "relaxation"
            or frozen
            or (history[-1] < settings.tolerance and inflow_history[-1] < settings.inflow_tolerance)
        ),
        **settings.as_attrs(),
    }
    if relaxation_failure is not None:
        attrs["relaxation_failure"] = relaxation_failure
    ds = wake_dataset(
        lattice,
        markers,
        lattice.far_markers(markers, far_velocity),
        rotor.gamma_tip,
        rotor.marker_strength(),
        rotor.core_nodes[: lattice.n_free + 1],
        r,
        psi_out,
        lambda_i,
        lambda_i + mu * np.tan(alpha_disk),
        history,
        inflow_history,
        attrs,
    )
    if near_wake_influence:
        if r.shape != r_gamma.shape or np.any(r != r_gamma):
            raise WakeInputError("near_wake_influence needs r_stations equal to gamma_bound's r")
        influence = rotor.near_wake_influence(
            gamma_wake, peak_circulation(gamma_wake)[1], edges, convection, stations
        )
        ds["near_wake_influence"] = xr.Variable(
            ("psi", "r", "r_source"),
            influence,
            {
                "units": "1",
                "long_name": "induced inflow (Omega R) at blade 0's stations per unit bound "
                "circulation (Omega R^2) at r_source, quasi-steady near wake",
            },
        )
        ds = ds.assign_coords(
            r_source=xr.Variable(
                "r_source",
                r_gamma,
                {"units": "R", "long_name": "station of the circulation change"},
            )
        )
    return ds
