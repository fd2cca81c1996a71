"""The coupled free-wake trim at low speed (issue 11): outer iterations, wake revolutions, time,
4/rev hub loads and J_z at μ = 0.05, 0.10, 0.15 beside the μ = 0.30 reference.

    python benchmarks/low_speed_coupled.py [--dpsi 10] [--root-wake auto] [--mus 0.05 0.1 0.15]
        [--reference-root-wake distributed]

The BO-105 rotor with its ``[wake]`` Δψ replaced by ``--dpsi`` and ``root_wake`` by
``--root-wake``, the default solver settings, the speed sweep's points
(:func:`aeroelastic.app.studies.speed_sweep_study`, one worker: the times are comparable
within one run). A point that does not converge is printed with its error.
``--reference-root-wake`` also solves the μ = 0.30 point with that root wake and prints J_z on
it (a baseline of the same inboard-wake model as the low-speed points).
"""

import argparse

import numpy as np

from aeroelastic.app.studies import speed_sweep_study
from aeroelastic.app.studies.cases import index_against
from aeroelastic.structure.rotor import load_rotor


def wake_variant(dpsi, root_wake):
    """The BO-105 rotor with its ``[wake]`` Δψ and root wake replaced."""
    return load_rotor("bo105").with_changes(wake={"dpsi_deg": dpsi, "root_wake": root_wake})


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dpsi", type=float, default=10.0, help="wake step, deg (default 10)")
    parser.add_argument("--root-wake", default="auto", help="WakeSettings.root_wake")
    parser.add_argument("--mus", type=float, nargs="+", default=[0.05, 0.10, 0.15])
    parser.add_argument("--reference-root-wake", help="also J_z on a mu = 0.30 of this root wake")
    args = parser.parse_args()
    rotor = wake_variant(args.dpsi, args.root_wake)
    ds = speed_sweep_study(rotor, args.mus, "free-wake", max_workers=1)
    ds = ds.sel(inflow="free-wake")
    z = ds.nb_loads.stack(output=("component", "part"))
    if args.reference_root_wake:
        rotor = wake_variant(args.dpsi, args.reference_root_wake)
        reference = speed_sweep_study(rotor, [0.3], "free-wake", max_workers=1)
        reference = reference.sel(inflow="free-wake", mu=0.3)
        z_reference = reference.nb_loads.stack(output=("component", "part"))
        other = index_against(z, z_reference)
        print(f"J_z on the mu = 0.30 point with root_wake = {args.reference_root_wake}:")
        for mu in ds.mu.values:
            print(f"{mu:.2f}  {float(other.sel(mu=mu)):7.2f}")
        loads = " ".join(f"{v:5.2f}" for v in reference.hub_vibration.values)
        print(f"its 4/rev (%): {loads}")
    print(f"dpsi = {args.dpsi:g} deg, root_wake = {args.root_wake}")
    print(
        "mu    outer its  wake its    s   4/rev Fx Fy Fz Mx My Mz (%)         J_z   controls (deg)"
    )
    for mu in ds.mu.values:
        p = ds.sel(mu=mu)
        if not int(p.converged):
            print(f"{mu:.2f}  not converged: {str(p.failure.values)[:200]}")
            continue
        loads = " ".join(f"{v:5.2f}" for v in p.hub_vibration.values)
        controls = " ".join(f"{v:6.3f}" for v in p.controls.values)
        print(
            f"{mu:.2f}  {int(p.coupling_iterations):9d}  {int(p.wake_iterations):8d}"
            f"  {float(p.seconds):5.0f}  {loads}  {float(p.J_z):7.2f}  {controls}"
        )
    print("hub_vibration", np.array2string(ds.hub_vibration.values, precision=3))


if __name__ == "__main__":
    main()
