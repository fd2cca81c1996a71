"""Wall time of a BO-105-type free wake at μ = 0.3 relaxed from a prescribed (rigid) start.

4 blades, C_T = 0.007 (C_T/σ = 0.07), disk angle 5° nose-down, Δψ = 5°, 4 free turns (7.5 R of
wake, so the far-wake length criterion adds no far wake), default settings otherwise (Vatistas
core, near wake and root vortex, PIPC with ω = 0.8, tolerance 1e-3 R). The bound circulation
is a smooth distribution, Γ ∝ r√(1 − r²)(1 − μ/2 sin ψ) (less on the advancing side), scaled
so that its blade-element thrust gives C_T (see ``bound_circulation``).
The first call compiles the kernel (Taichi's offline cache keeps it for later runs); the time
reported is the second, warm call. Run: ``.venv/bin/python benchmarks/bench_wake_relaxation.py``.
"""

import time

import numpy as np
import xarray as xr

from aeroelastic.aero.momentum import glauert_induced_inflow
from wake import WakeSettings, solve_wake

N_BLADES, MU, CT, ALPHA_DEG = 4, 0.3, 0.007, 5.0


def bound_circulation(n_psi=72, n_r=20):
    """Γ(ψ, r) whose blade-element thrust gives C_T.

    Thrust per blade dT = ρ U_T Γ dr, so C_T = (N_b/π) · (1/2π)∫∫ Γ U_T dr dψ in ΩR units.
    """
    psi = np.arange(n_psi) * 2 * np.pi / n_psi
    r = np.linspace(0.15, 0.97, n_r)
    shape = r * np.sqrt(1.0 - r**2) * (1.0 - 0.5 * MU * np.sin(psi)[:, None])
    u_t = r[None, :] + MU * np.sin(psi)[:, None]
    thrust = N_BLADES / np.pi * np.trapezoid(shape * u_t, r, axis=1).mean()
    return xr.DataArray(CT * shape / thrust, dims=("psi", "r"), coords={"psi": psi, "r": r})


def main(dpsi_deg=5.0, n_free_turns=4):
    settings = WakeSettings(dpsi_deg=dpsi_deg, n_free_turns=n_free_turns, progress=False)
    gamma = bound_circulation()
    alpha = np.radians(ALPHA_DEG)
    kwargs = dict(n_blades=N_BLADES, mu=MU, alpha_disk=alpha, ct=CT)
    kwargs["momentum_inflow"] = glauert_induced_inflow(CT, MU, alpha)
    solve_wake(
        WakeSettings(dpsi_deg=30.0, n_free_turns=1, progress=False), gamma_bound=gamma, **kwargs
    )  # compile or load the kernel from the cache
    t0 = time.perf_counter()
    ds = solve_wake(settings, gamma_bound=gamma, **kwargs)
    wall = time.perf_counter() - t0
    lam = ds.lambda_induced
    print(
        f"BO-105 mu = {MU}: dpsi = {dpsi_deg} deg, {n_free_turns} free turns, "
        f"{ds.sizes['zeta_far'] * settings.far_wake_stride / settings.n_psi:g} far turns: "
        f"{ds.iterations} PIPC iterations, "
        f"final RMS change {float(ds.residual[-1]):.1e} R, {wall:.2f} s "
        f"(target <= 10 s); mean lambda_i {float(lam.mean()):.4f}, "
        f"Glauert {ds.momentum_inflow:.4f}"
    )
    return wall, ds


if __name__ == "__main__":
    main()
