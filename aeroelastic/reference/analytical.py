"""Closed-form and independent reference solutions that the tests compare the analysis with.

Each function here solves its problem in its own way: a closed form, a characteristic equation,
spectral collocation or a plain fixed-point iteration. None of them calls the code it checks
(the finite elements, the temporal finite elements, the blade-element section loads, the
momentum solver); they import only NumPy and SciPy. Quantities are nondimensional in the
project's units (lengths in R, time in 1/Ω, so that frequencies are per rev) unless a
docstring says otherwise.

Contents

- beams: :func:`cantilever_roots` (clamped-free Euler–Bernoulli beam),
  :func:`rotating_beam_frequencies` (rotating cantilever by Chebyshev collocation);
- periodic response: :func:`fourier_collocation` (harmonic balance of a periodic-coefficient
  oscillator), :func:`forced_oscillator_response` (steady state of a damped oscillator),
  :func:`classical_flap_harmonics` and :func:`classical_coning` (the classical linear rigid
  flap equation);
- aerodynamics: :func:`section_loads_by_inflow_angle` (the textbook lift/drag resolution of
  blade-element loads), :func:`rigid_blade_velocities` (exact relative air velocity of a
  rigidly flapped and lagged blade), :func:`glauert_inflow_fixed_point` (Glauert's momentum
  inflow).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from scipy.optimize import brentq


# ------------------------------------------------------------------------------------ beams
def cantilever_roots(n):
    """Eigenvalue roots β_k L of a uniform clamped-free (cantilever) Euler–Bernoulli beam.

    The roots of the characteristic equation 1 + cos x cosh x = 0, found by Brent's method in
    the bracket (k − ½)π ± ½, which holds exactly one root for every k (the roots approach
    (k − ½)π). The natural frequencies are ω_k = (β_k L)² √(EI / (m L⁴)) (the textbook
    clamped-free beam, e.g. Meirovitch, *Fundamentals of Vibrations*, 2001).

    Parameters
    ----------
    n : int
        Number of roots.

    Returns
    -------
    numpy.ndarray
        Shape (n,): 1.8751, 4.6941, 7.8548, ... (dimensionless).
    """
    f = lambda x: 1.0 + np.cos(x) * np.cosh(x)  # noqa: E731
    return np.array(
        [brentq(f, (k - 0.5) * np.pi - 0.5, (k - 0.5) * np.pi + 0.5) for k in range(1, n + 1)]
    )


def _chebyshev(n):
    """Chebyshev points x_j = cos(jπ/n) on [−1, 1] and the differentiation matrix.

    Trefethen, *Spectral Methods in MATLAB*, 2000, program ``cheb``; the diagonal by the
    negative-sum trick (each row of D annihilates constants).
    """
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.r_[2.0, np.ones(n - 1), 2.0] * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :] + np.eye(n + 1)
    d = np.outer(c, 1.0 / c) / dx
    return d - np.diag(d.sum(axis=1)), x


def rotating_beam_frequencies(ei, e=0.0, lag=False, n=36, n_modes=4, spin=1.0):
    """Bending frequencies of a uniform rotating cantilever by Chebyshev collocation.

    Solves the eigenproblem of the rotating-beam equation (nondimensional: m0, R, Ω)

        EI w'''' − spin · [(T w')' + lag · w] = ω² w,   T(r) = (1 − r²)/2,

    on [e, 1], clamped at the hub offset e (w = w' = 0) and free at the tip (w'' = w''' = 0;
    the shear condition has no tension term since T(1) = 0). T is the centrifugal tension of a
    uniform blade measured from the rotation axis; ``lag`` adds the −m Ω² v term of in-plane
    bending, so that with equal stiffness ω_lag² = ω_flap² − 1. The equation is collocated
    at the n + 1 Chebyshev points (:func:`_chebyshev`), the four boundary conditions replace
    the rows of the two end points and their neighbours, and the generalised eigenproblem is
    solved by QZ. Spectral collocation has no shape functions and no weak form: it is
    independent of the finite elements. With 36 points the frequencies are accurate to about
    1e-7 (round-off of D⁴); the non-rotating limit (``spin = 0``) is (β_k L)² √EI of
    :func:`cantilever_roots` (checked in ``tests/reference/test_analytical.py``), and the
    first rotating flap frequencies agree to all five printed digits with the values commonly
    quoted from Wright, Smith, Thresher & Wang (1982, *J. Appl. Mech.* 49:197).

    Parameters
    ----------
    ei : float
        Bending stiffness EI / (m0 Ω² R⁴) (a rotation parameter λ² = 1 / ei for e = 0).
    e : float
        Hub offset (r/R), the clamped end, 0 ≤ e < 1.
    lag : bool
        In-plane (lag) bending: adds the −w term.
    n : int
        Chebyshev polynomial degree (n + 1 collocation points).
    n_modes : int
        Number of frequencies returned.
    spin : float
        Multiplies the centrifugal terms (0: the non-rotating beam).

    Returns
    -------
    numpy.ndarray
        Shape (n_modes,): the lowest frequencies ω (per rev), ascending.
    """
    d, x = _chebyshev(n)
    r = e + (1.0 - e) * (x + 1.0) / 2.0
    d = d * 2.0 / (1.0 - e)
    d2 = d @ d
    d3, d4 = d2 @ d, d2 @ d2
    a = ei * d4 - spin * (np.diag(0.5 * (1 - r**2)) @ d2 - np.diag(r) @ d + lag * np.eye(n + 1))
    b = np.eye(n + 1)
    a[[0, 1, n - 1, n]] = d2[0], d3[0], d[n], np.eye(n + 1)[n]  # x_0 is the tip, x_n the root
    b[[0, 1, n - 1, n]] = 0.0
    ev = scipy.linalg.eig(a, b, right=False)
    ev = np.sort(ev[np.isfinite(ev)].real)
    return np.sqrt(ev[ev > 0][:n_modes])


# -------------------------------------------------------------------------- periodic response
def fourier_collocation(damping, stiffness, forcing, n_points=96):
    """Periodic solution of x'' + c(ψ) x' + k(ψ) x = f(ψ) by Fourier collocation.

    Harmonic balance in collocation form: x is represented by its values at n_points equal
    azimuths ψ_j = 2πj / n_points, the derivatives by the Fourier differentiation matrices
    (multiplication by ik and −k² of the discrete Fourier transform, the Nyquist mode's
    derivative set to zero for even n_points), and the equation is enforced at every ψ_j:
    one linear solve, (D² + diag c D + diag k) x = f. For smooth periodic coefficients the
    error decays geometrically with n_points (Boyd, *Chebyshev and Fourier Spectral
    Methods*, 2001, Ch. 2); trigonometric-polynomial coefficients, as in the classical flap
    equation, are resolved to round-off with a few dozen points.

    Parameters
    ----------
    damping, stiffness, forcing : callable
        c(ψ), k(ψ), f(ψ), each mapping azimuths (n_points,) in rad to values (n_points,).
    n_points : int
        Number of collocation azimuths.

    Returns
    -------
    psi : numpy.ndarray
        Shape (n_points,): the azimuths (rad).
    x : numpy.ndarray
        Shape (n_points,): the periodic solution there.
    """
    psi = 2.0 * np.pi * np.arange(n_points) / n_points
    k = np.fft.fftfreq(n_points, 1.0 / n_points)
    if n_points % 2 == 0:
        k[n_points // 2] = 0.0  # the Nyquist mode has no resolvable derivative
    eye = np.eye(n_points)
    d1 = np.real(np.fft.ifft(1j * k[:, None] * np.fft.fft(eye, axis=0), axis=0))
    d2 = np.real(np.fft.ifft(-(k[:, None] ** 2) * np.fft.fft(eye, axis=0), axis=0))
    matrix = d2 + np.diag(damping(psi)) @ d1 + np.diag(stiffness(psi))
    return psi, np.linalg.solve(matrix, forcing(psi))


def forced_oscillator_response(psi, omega, zeta, forcing):
    """Steady-state response of x'' + 2ζω x' + ω² x = Σ_n a_n cos(nψ + φ_n), exact.

    Each harmonic of the forcing is multiplied by the complex receptance
    H(n) = 1 / (ω² − n² + 2iζωn): x(ψ) = Σ_n a_n Re(H(n) e^{i(nψ + φ_n)}) (the transient has
    decayed; ζω > 0).

    Parameters
    ----------
    psi : numpy.ndarray
        Azimuths (rad), any shape.
    omega : float
        Natural frequency ω (per rev).
    zeta : float
        Damping ratio ζ.
    forcing : sequence of (int, float, float)
        (n, a_n, φ_n): harmonic number, amplitude and phase (rad) of each forcing term.

    Returns
    -------
    numpy.ndarray
        x(ψ), the shape of ``psi``.
    """
    out = np.zeros_like(psi)
    for n, amplitude, phase in forcing:
        h = 1.0 / (omega**2 - n**2 + 2j * zeta * omega * n)
        out += amplitude * np.real(h * np.exp(1j * (n * psi + phase)))
    return out


def _span_moments(cutout):
    """I_k = ∫_{r0}^1 r^k dr = (1 − r0^{k+1}) / (k + 1), k = 1..4."""
    return {k: (1 - cutout ** (k + 1)) / (k + 1) for k in range(1, 5)}


def classical_flap_harmonics(
    mu,
    nu,
    cutout,
    *,
    air_density,
    chord,
    lift_slope,
    collective,
    twist,
    cyclic_cos,
    cyclic_sin,
    inflow,
    n_harmonics=3,
    n_points=64,
):
    """Flap harmonics of the classical linear rigid-blade flap equation in forward flight.

    A rigid blade hinged on the rotation axis (I_b = 1/3 in m0 R³), with a rotating flap
    frequency ν, lifting on [r0, 1] with C_l = aα, no drag, uniform inflow λ and small angles:

        I_b(β'' + ν²β) = K_a[θ_c(I3 + 2μs I2 + μ²s² I1) + θ_tw(I4 + 2μs I3 + μ²s² I2)
                            − λ(I2 + μs I1) − β'(I3 + μs I2) − μcβ(I2 + μs I1)],

    K_a = ½ρ̂ca, I_k = ∫_{r0}^1 r^k dr, s = sin ψ, c = cos ψ, θ_c = θ0 + θ1c c + θ1s s. For
    r0 = 0 it is the textbook β'' + (γ/8)(1 + (4/3)μs)β' + (ν² + (γ/8)((4/3)μc + μ² sin 2ψ/2))β
    = (γ/8)(...) (Johnson, *Helicopter Theory*, 1980, the flapping equation of forward
    flight, here with a root cutout). Its periodic solution is found by :func:`fourier_collocation`,
    spectrally exact because the coefficients are trigonometric polynomials.

    Parameters
    ----------
    mu : float
        Advance ratio μ.
    nu : float
        Rotating flap frequency ν (per rev).
    cutout : float
        Inner end r0 of the lifting span (r/R).
    air_density : float
        ρ̂ = ρR²/m0 (the Lock number is γ = 3ρ̂ca for the blade hinged on the axis).
    chord, lift_slope : float
        c/R and a (1/rad).
    collective, twist, cyclic_cos, cyclic_sin : float
        θ0, θ_tw (per R, zero-twist reference at r = 0), θ1c, θ1s (rad).
    inflow : float
        Uniform inflow ratio λ, positive down through the disk.
    n_harmonics : int
        Highest harmonic K returned.
    n_points : int
        Collocation azimuths.

    Returns
    -------
    numpy.ndarray
        Shape (K + 1, 2) (rad): row 0 is (β0, 0), row n is (β_nc, β_ns), the cosine and sine
        coefficients of β = β0 + Σ β_nc cos nψ + β_ns sin nψ.
    """
    moments = _span_moments(cutout)
    ka = 0.5 * air_density * chord * lift_slope / (1.0 / 3.0)
    t0, ttw, t1c, t1s = collective, twist, cyclic_cos, cyclic_sin
    lam = inflow

    def damping(psi):
        return ka * (moments[3] + mu * np.sin(psi) * moments[2])

    def stiffness(psi):
        return nu**2 + ka * mu * np.cos(psi) * (moments[2] + mu * np.sin(psi) * moments[1])

    def forcing(psi):
        s, c = np.sin(psi), np.cos(psi)
        theta = t0 + t1c * c + t1s * s
        return ka * (
            theta * (moments[3] + 2 * mu * s * moments[2] + mu**2 * s**2 * moments[1])
            + ttw * (moments[4] + 2 * mu * s * moments[3] + mu**2 * s**2 * moments[2])
            - lam * (moments[2] + mu * s * moments[1])
        )

    psi, beta = fourier_collocation(damping, stiffness, forcing, n_points)
    h = np.fft.rfft(beta)[: n_harmonics + 1] / psi.size * 2
    out = np.stack([h.real, -h.imag], axis=1)
    out[0, 0] *= 0.5
    return out


def classical_coning(
    mu, nu, cutout, beta2s, *, air_density, chord, lift_slope, collective, twist, cyclic_sin, inflow
):
    """Coning β0 of the classical linear flap equation, exact by harmonic balance.

    The constant term of the equation of :func:`classical_flap_harmonics` gives

        ν²β0 = (K_a/I_b)[θ0(I3 + μ²I1/2) + μθ1s I2 + θ_tw(I4 + μ²I2/2) − λI2 − μ²I1β2s/4];

    the β1c terms cancel, and the 2/rev sine flapping β2s enters through μ² cos ψ sin ψ. For
    r0 = 0 (K_a/I_b = γ/2) it is Johnson's ν²β0 = γ[θ0(1 + μ²)/8 + θ_tw(1 + 5μ²/6)/10 +
    μθ1s/6 − λ/6] (*Helicopter Theory*, 1980) plus the usually dropped −γμ²β2s/16.

    Parameters
    ----------
    mu, nu, cutout : float
        μ, ν (per rev), r0 (r/R), as in :func:`classical_flap_harmonics`.
    beta2s : float
        The 2/rev sine flap coefficient β2s (rad) of the same solution.
    air_density, chord, lift_slope : float
        ρ̂ = ρR²/m0, c/R, a (1/rad).
    collective, twist, cyclic_sin : float
        θ0, θ_tw (per R), θ1s (rad).
    inflow : float
        Uniform inflow ratio λ.

    Returns
    -------
    float
        β0 (rad).
    """
    i1, i2, i3, i4 = (_span_moments(cutout)[k] for k in (1, 2, 3, 4))
    ka = 0.5 * air_density * chord * lift_slope / (1.0 / 3.0)
    theta0, t1s = collective, cyclic_sin
    return (
        ka
        / nu**2
        * (
            theta0 * (i3 + mu**2 * i1 / 2)
            + mu * t1s * i2
            + twist * (i4 + mu**2 * i2 / 2)
            - inflow * i2
            - mu**2 * i1 * beta2s / 4
        )
    )


# ------------------------------------------------------------------------------ aerodynamics
def section_loads_by_inflow_angle(ut, up, ur, theta, *, air_density, chord, lift_slope, cd0, cd2):
    """Blade-element section loads in the textbook form, through the inflow angle φ.

    Quasi-steady lift and drag of a section with pitch θ in forward flow (U_T > 0) and in the
    linear lift range: φ = atan(U_P/U_T), α = θ − φ, q = ½ρ̂cU² with U² = U_T² + U_P²,
    L = q a α, D = q (C_d0 + C_d2 α²), resolved on the blade axes as

        F_z = L cos φ − D sin φ,   F_y = −(L sin φ + D cos φ),   F_r = D U_R / U

    (the blade-element theory of Johnson, *Helicopter Theory*, 1980). The radial force, the
    drag of the radial flow ½ρ̂c C_d U U_R, is the analysis's own modelling choice
    (:mod:`aeroelastic.aero.sections`), restated here in the same form.
    The analysis resolves the same loads from the velocity components without the angle φ.

    Parameters
    ----------
    ut, up, ur : float
        Tangential (ahead of the blade: U_T > 0), perpendicular (down through the disk) and
        radial air-velocity components relative to the section (ΩR).
    theta : float
        Section pitch (rad).
    air_density : float
        ρ̂ = ρR²/m0.
    chord, lift_slope, cd0, cd2 : float
        c/R, a (1/rad), C_d = C_d0 + C_d2 α² (C_d2 in 1/rad²).

    Returns
    -------
    tuple of float
        (F_z, F_y, F_r) per unit span (m0 Ω² R): normal (up), in-plane (positive ahead of the
        blade, so drag is negative) and radial (outward).
    """
    phi = math.atan(up / ut)
    alpha = theta - phi
    speed2 = ut * ut + up * up
    q = 0.5 * air_density * chord * speed2
    lift = q * lift_slope * alpha
    drag = q * (cd0 + cd2 * alpha**2)
    return (
        lift * math.cos(phi) - drag * math.sin(phi),
        -(lift * math.sin(phi) + drag * math.cos(phi)),
        drag / math.sqrt(speed2) * ur,
    )


def rigid_blade_velocities(psi, distance, mu, lam, beta, beta_rate, zeta, zeta_rate):
    """Exact relative air velocity of a section of a blade rigidly lagged by ζ, flapped by β.

    The blade rotates with Ω = 1 about the hub's z axis (up), at azimuth ψ (0 downstream). Its
    axes follow from the hub's rotating axes by the lag rotation ζ about z, then the flap
    rotation β about the lagged −y axis (tip up): e_x = (cos β cos ζ, cos β sin ζ, sin β),
    e_y = (−sin ζ, cos ζ, 0), e_z = e_x × e_y. The section at ``distance`` along e_x moves at
    (1 + ζ') ẑ × ρ e_x + ρ β' ∂e_x/∂β, and the air at (μ cos ψ, −μ sin ψ, −λ) in the rotating
    hub frame; the relative velocity is resolved on the blade axes, finite rotations and no
    small-angle approximation.

    Parameters
    ----------
    psi : float
        Blade azimuth (rad).
    distance : float
        Distance ρ of the section from the hub along the blade (r/R).
    mu, lam : float
        Advance ratio μ and inflow ratio λ (positive down).
    beta, beta_rate : float
        Flap angle β (rad, tip up) and its rate dβ/dψ.
    zeta, zeta_rate : float
        Lag angle ζ (rad, in the direction of rotation) and its rate dζ/dψ.

    Returns
    -------
    tuple of float
        (U_T, U_P, U_R) (ΩR): the air velocity relative to the section, tangential (from
        ahead, −e_y), perpendicular (from above, −e_z) and radial (outward, e_x).
    """
    cz, sz, cb, sb = np.cos(zeta), np.sin(zeta), np.cos(beta), np.sin(beta)
    ex = np.array([cb * cz, cb * sz, sb])
    ey = np.array([-sz, cz, 0.0])
    ez = np.cross(ex, ey)
    position = distance * ex
    omega = np.array([0.0, 0.0, 1.0 + zeta_rate])
    velocity = np.cross(omega, position) + distance * beta_rate * np.array([-sb * cz, -sb * sz, cb])
    air = np.array([mu * np.cos(psi), -mu * np.sin(psi), -lam])
    rel = air - velocity
    return -rel @ ey, -rel @ ez, rel @ ex


def glauert_inflow_fixed_point(ct, mu, alpha, iterations=500):
    """Glauert's uniform induced inflow by plain under-relaxed fixed-point iteration.

    λ_i = C_T / (2 √(μ² + (λ_i + μ tan α)²)) (Leishman, *Principles of Helicopter
    Aerodynamics*, 2006, Eq. 2.123), iterated as λ_i ← ½λ_i + ½ C_T / (2 √(...)) from the
    hover value √(C_T/2); the map contracts for C_T > 0, and 500 steps converge it to
    round-off. Independent of :func:`aeroelastic.aero.momentum.glauert_induced_inflow`
    (Newton's method).

    Parameters
    ----------
    ct : float
        Thrust coefficient C_T > 0.
    mu : float
        Advance ratio μ.
    alpha : float
        Disk angle α (rad), positive nose-down.
    iterations : int
        Fixed-point steps.

    Returns
    -------
    float
        λ_i (ΩR), positive down.
    """
    lam = np.sqrt(ct / 2)
    for _ in range(iterations):
        lam = 0.5 * lam + 0.5 * ct / (2 * np.hypot(mu, lam + mu * np.tan(alpha)))
    return lam
