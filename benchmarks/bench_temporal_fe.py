"""Temporal FE vs time marching on a 10-mode nonlinear periodic system: time and agreement.

The system has the shape of the blade's modal equations (4 flap, 4 lag, 2 torsion modes with the
Table 1 rotating frequencies): aerodynamic-like periodic damping and stiffness at μ = 0.35,
light lag and torsion damping, 1–5/rev forcing, and quadratic flap-lag-torsion coupling.
Run: ``.venv/bin/python benchmarks/bench_temporal_fe.py``. Prints one table.
"""

import time

import numpy as np

from aeroelastic.reference.time_marching import shoot_periodic
from aeroelastic.response.temporal_fe import SecondOrderSystem, solve_periodic

FREQUENCIES = np.array([1.147, 3.399, 7.447, 13.342, 0.750, 4.364, 10.963, 20.653, 4.590, 13.595])
FLAP, LAG, TORSION = slice(0, 4), slice(4, 8), slice(8, 10)
MU, LOCK = 0.35, 6.34


def ten_mode_system():
    n = FREQUENCIES.size
    rng = np.random.default_rng(0)
    damping = np.zeros(n)
    damping[FLAP] = LOCK / 8.0  # aerodynamic flap damping
    damping[LAG] = 0.02 * FREQUENCIES[LAG]  # 1 % structural
    damping[TORSION] = 0.05 * FREQUENCIES[TORSION]
    coupling = 0.1 * rng.standard_normal((n, n))  # periodic aerodynamic coupling
    quadratic = 0.5 * rng.standard_normal((n, n, n)) / n
    forcing = 0.02 * rng.standard_normal((n, 6, 2)) / (1 + np.arange(6))[None, :, None]
    mass = np.eye(n) + 0.02 * (rng.standard_normal((n, n)) + rng.standard_normal((n, n)).T)
    harmonics = np.arange(6)

    def force(psi, q, qd):
        s, c = np.sin(psi)[:, None], np.cos(psi)[:, None]
        basis = np.stack(
            [np.cos(np.outer(psi, harmonics)), np.sin(np.outer(psi, harmonics))], axis=-1
        )  # (Nt, 6, 2)
        f = np.einsum("nkp,tkp->tn", forcing, basis)
        periodic_damping = damping * (1 + 4 / 3 * MU * s * (np.arange(n) < 4))
        linear = -periodic_damping * qd - FREQUENCIES**2 * q - MU * c * (q @ coupling.T)
        return f + linear + np.einsum("ijk,tj,tk->ti", quadratic, q, qd + 0.5 * q)

    return SecondOrderSystem(mass, force)


def main():
    system = ten_mode_system()
    psi = np.linspace(0, 2 * np.pi, 72, endpoint=False)
    solve_periodic(system, 4, 3)  # warm-up (imports, first allocations)
    t0 = time.perf_counter()
    reference = shoot_periodic(system, tol=1e-11, rtol=1e-11, atol=1e-13)
    t_shoot = time.perf_counter() - t0
    q_ref = reference.evaluate(psi)[0]
    h_ref = reference.harmonics(5)
    scale = np.abs(q_ref).max()
    print(f"10-mode nonlinear system, response max |q| = {scale:.3e}")
    print(f"shooting (DOP853, rtol 1e-11): {t_shoot:8.3f} s, {reference.revolutions} Newton steps")
    print(
        f"{'TFE':>14} {'time s':>8} {'speed-up':>9} {'iter':>5} {'LU':>3} "
        f"{'max err/max q':>14} {'harm 0-5 err':>13}"
    )
    for n_elements, order, modified in (
        (8, 4, True),
        (10, 5, True),
        (12, 5, True),
        (24, 5, True),
        (10, 5, False),
    ):
        t0 = time.perf_counter()
        repeats = 5
        for _ in range(repeats):
            solution = solve_periodic(
                system, n_elements, order, modified_newton=modified, tol=1e-10
            )
        elapsed = (time.perf_counter() - t0) / repeats
        error = np.abs(solution.evaluate(psi)[0] - q_ref).max() / scale
        harmonic_error = np.abs(solution.harmonics(5) - h_ref).max() / scale
        label = f"{n_elements}x{order}{'' if modified else ' full'}"
        print(
            f"{label:>14} {elapsed:8.4f} {t_shoot / elapsed:9.0f} {solution.iterations:5d} "
            f"{solution.jacobian_evaluations:3d} {error:14.2e} {harmonic_error:13.2e}"
        )
    warm = solve_periodic(system, 10, 5, tol=1e-10)
    t0 = time.perf_counter()
    again = solve_periodic(system, 10, 5, tol=1e-10, initial=warm, jacobian=warm.factorization)
    print(
        f"warm start 10x5 (trim-loop reuse): {time.perf_counter() - t0:.4f} s, "
        f"{again.iterations} iterations, {again.jacobian_evaluations} factorisations"
    )


if __name__ == "__main__":
    main()
