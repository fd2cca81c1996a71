"""The free-wake baseline at the paper's resolution: μ trend, wake-resolution ladder, inflow.

For docs/validation.md ("Free-wake coupled solution"): the trimmed free-wake solution of the
BO-105 at μ = 0.25, 0.30, 0.35 with the rotor file's [wake] (Δψ = 5°, 4 free turns), and at
μ = 0.3 also Δψ = 10° and 5 free turns, printing the N_b/rev hub loads (% of Fz0 / Mz0, as
Table 2a), the vibration index J_z = (100/6) Σ (z_i / z_i,0)² of Fig. 18 (z the N_b/rev
amplitudes in lb and ft lb, z_0 those of μ = 0.3 at the same resolution), the controls, the
outer iterations and their last changes, the mean induced inflow against Glauert's, the root
loads and the wall time. Several minutes on the 2-core machine.
"""

import time

import numpy as np

from aeroelastic.aero.free_wake import FreeWake, wake_settings_from_rotor
from aeroelastic.aero.momentum import glauert_induced_inflow
from aeroelastic.app.paper import paper_tables
from aeroelastic.flight import FlightCondition
from aeroelastic.results.solution import stacked_loads
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import solve

CASES = [
    (0.25, {}),
    (0.30, {}),
    (0.35, {}),
    (0.30, {"dpsi_deg": 10.0}),
    (0.30, {"n_free_turns": 5}),
]


def disk_mean(ds):
    """Area-weighted mean of the wake's induced inflow over the blade's aerodynamic span."""
    lam = ds.lambda_induced.mean("wake_psi_blade").values
    r = ds.wake_r.values
    return np.trapezoid(lam * r, r) / np.trapezoid(r, r)


def main():
    rotor = load_rotor("bo105")
    paper = paper_tables()["table2a"]
    print("Table 2a (mu = 0.3):", [paper[c] for c in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")])
    amplitudes = {}
    for mu, changes in CASES:
        settings = wake_settings_from_rotor(rotor, progress=False, **changes)
        start = time.perf_counter()
        ds = solve(rotor, FlightCondition(mu=mu), inflow=FreeWake(settings))
        seconds = time.perf_counter() - start
        glauert = glauert_induced_inflow(
            ds.attrs["wake_ct"], ds.attrs["wake_mu"], ds.attrs["wake_alpha_disk_rad"]
        )
        vib = ds.hub_vibration.values
        amplitudes[mu, tuple(changes.items())] = np.concatenate(
            [ds.hub_force_amplitude.values, ds.hub_moment_amplitude.values]
        )
        print(
            f"mu = {mu:.2f} dpsi = {settings.dpsi_deg:g} turns = {settings.n_free_turns}: "
            f"{ds.sizes['coupling_iteration']} outer iterations, last RMS inflow change "
            f"{float(ds.coupling_inflow_change[-1]):.4f}, controls "
            f"{float(ds.coupling_controls_change[-1]):.4f} deg, {seconds:.0f} s"
        )
        print("   4/rev % Fx..Mz:", np.round(vib, 2), f" J = sum of squares {np.sum(vib**2):.0f}")
        print(
            "   controls deg  :",
            dict(zip(ds.control.values, np.round(ds.controls.values, 3), strict=True)),
        )
        print(
            f"   mean lambda_i {disk_mean(ds):.5f}, Glauert {glauert:.5f} "
            f"({100 * (disk_mean(ds) / glauert - 1):+.1f} %)"
        )
        nd = stacked_loads(ds, "root", nondimensional=True).sel(harmonic=[1, 2, 3, 4, 5])
        amplitude = 1e4 * np.hypot(nd.sel(part="cos"), nd.sel(part="sin"))
        for c in nd.root_component.values:
            print(f"   root {c:<6}", np.round(amplitude.sel(root_component=c).values, 2))
    reference = amplitudes[0.30, ()]
    for mu in (0.25, 0.30, 0.35):
        j_z = 100.0 / 6.0 * np.sum((amplitudes[mu, ()] / reference) ** 2)
        print(f"J_z(mu = {mu:.2f}) = {j_z:.0f}  (Fig. 18 baseline: 400, 100, 320)")


if __name__ == "__main__":
    main()
