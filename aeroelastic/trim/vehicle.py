"""Vehicle force and moment equilibrium for propulsive (free-flight) trim.

The six equations balance, about the centre of gravity and in the hub (body) frame, the steady
main-rotor hub loads, the tail-rotor thrust, the horizontal-tail lift, the fuselage drag and
moments, and the weight. Nondimensional throughout: forces in m0Ω²R², moments in m0Ω²R³,
lengths in R, air density as ρR²/m0, flight speed as μ (docs/conventions.md).

Attitude: the shaft (body) frame is the inertial frame (x aft, y starboard, z up) pitched
nose-down by α_s and then rolled starboard-down by φ_s.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

CONTROL_NAMES = ("theta0", "theta1c", "theta1s", "theta_tr", "alpha_s", "phi_s")
CONTROL_LONG_NAMES = {
    "theta0": "main-rotor collective pitch",
    "theta1c": "lateral cyclic pitch (cos psi)",
    "theta1s": "longitudinal cyclic pitch (sin psi)",
    "theta_tr": "tail-rotor collective pitch",
    "alpha_s": "longitudinal shaft tilt (forward positive)",
    "phi_s": "lateral shaft tilt (starboard down positive)",
}


@dataclass(frozen=True)
class TailRotor:
    """Tail rotor described by blade-element theory with uniform momentum inflow.

    Attributes
    ----------
    radius : float
        R_tr / R.
    solidity : float
        Thrust-weighted solidity σ_tr.
    lift_curve_slope : float
        a_tr (1/rad).
    speed_ratio : float
        Ω_tr / Ω.
    position : tuple of float
        (x, z) of the hub of the tail rotor relative to the centre of gravity, units R
        (x aft, z up). Its thrust points to starboard (+y) to balance the main-rotor torque of a
        rotor that turns counter-clockwise seen from above.
    """

    radius: float
    solidity: float
    lift_curve_slope: float
    speed_ratio: float
    position: tuple[float, float]

    def thrust_coefficient(self, theta, mu):
        """Thrust coefficient C_T,tr (on the tail rotor's own disk and tip speed).

        Solves C_T = (σ a / 2) [θ/3 (1 + 3μ_t²/2) − λ_t/2] together with the edgewise momentum
        inflow λ_t = C_T / (2 √(μ_t² + λ_t²)), μ_t the advance ratio on the tail rotor.

        Parameters
        ----------
        theta : float
            Tail-rotor collective pitch (rad).
        mu : float
            Main-rotor advance ratio.
        """
        mu_t = mu / (self.speed_ratio * self.radius)
        k = 0.5 * self.solidity * self.lift_curve_slope

        def blade_element(lam):
            return k * (theta / 3.0 * (1.0 + 1.5 * mu_t**2) - 0.5 * lam)

        def mismatch(lam):
            return 2.0 * lam * np.sqrt(mu_t**2 + lam**2) - blade_element(lam)

        # mismatch is monotonic in λ: the root lies between 0 and ±1 on the side of the thrust
        thrust_at_zero_inflow = blade_element(0.0)
        if thrust_at_zero_inflow == 0.0:
            return 0.0
        limit = np.copysign(1.0, thrust_at_zero_inflow)
        lam = brentq(mismatch, 0.0, limit, xtol=1e-15, rtol=1e-14)
        return blade_element(lam)

    def thrust(self, theta, mu, air_density):
        """Tail-rotor thrust, m0Ω²R², positive to starboard."""
        tip_speed = self.speed_ratio * self.radius
        area = np.pi * self.radius**2
        return self.thrust_coefficient(theta, mu) * air_density * area * tip_speed**2


@dataclass(frozen=True)
class Vehicle:
    """The helicopter around the main rotor, nondimensional.

    Attributes
    ----------
    weight : float
        Gross weight, m0Ω²R².
    air_density : float
        ρR²/m0.
    flat_plate_area : float
        Fuselage equivalent drag area f / R².
    cg : tuple of float
        (x, y) of the centre of gravity relative to the shaft axis, units R.
    hub_height : float
        Height of the hub above the centre of gravity, units R.
    tail_rotor : TailRotor
    tail_area : float
        Horizontal-tail area S_ht / R².
    tail_lift_slope : float
        Horizontal-tail lift-curve slope (1/rad).
    tail_position : tuple of float
        (x, z) of the horizontal tail relative to the centre of gravity, units R.
    tail_incidence : float
        Horizontal-tail incidence relative to the shaft-normal plane (rad, leading edge up).
    fuselage_moment_coefficients : tuple of float
        Fuselage moments about the hub-frame x and y axes divided by the dynamic pressure ½ρV²,
        units R³.
    """

    weight: float
    air_density: float
    flat_plate_area: float
    cg: tuple[float, float]
    hub_height: float
    tail_rotor: TailRotor
    tail_area: float
    tail_lift_slope: float
    tail_position: tuple[float, float]
    tail_incidence: float = 0.0
    fuselage_moment_coefficients: tuple[float, float] = (0.0, 0.0)


def attitude_axes(alpha_s, phi_s):
    """Body (shaft) axes expressed in the inertial frame, shape (3, 3), rows x_b, y_b, z_b."""
    ca, sa, cp, sp = np.cos(alpha_s), np.sin(alpha_s), np.cos(phi_s), np.sin(phi_s)
    x_b = np.array([ca, 0.0, sa])
    y_p, z_p = np.array([0.0, 1.0, 0.0]), np.array([-sa, 0.0, ca])
    return np.stack([x_b, cp * y_p - sp * z_p, cp * z_p + sp * y_p])


def free_stream_in_hub_frame(mu, alpha_s, phi_s):
    """Free-stream velocity relative to the hub (ΩR), in the hub frame, shape (3,)."""
    return attitude_axes(alpha_s, phi_s) @ np.array([mu, 0.0, 0.0])


def equilibrium_residual(vehicle, mu, controls, hub_loads):
    """Net force and moment on the vehicle about its centre of gravity, divided by the weight.

    Parameters
    ----------
    vehicle : Vehicle
    mu : float
        Advance ratio (flight speed / ΩR).
    controls : ndarray, shape (6,)
        (θ0, θ1c, θ1s, θ_tr, α_s, φ_s) in rad (only the last three enter here directly).
    hub_loads : ndarray, shape (6,)
        Steady main-rotor loads on the hub (F_x, F_y, F_z, M_x, M_y, M_z) in the hub frame.

    Returns
    -------
    ndarray, shape (6,)
        (ΣF_x, ΣF_y, ΣF_z, ΣM_x, ΣM_y, ΣM_z) / W; moments with lengths in R.
    """
    theta_tr, alpha_s, phi_s = controls[3], controls[4], controls[5]
    axes = attitude_axes(alpha_s, phi_s)
    dynamic_pressure = 0.5 * vehicle.air_density * mu**2
    drag = dynamic_pressure * vehicle.flat_plate_area * (axes @ np.array([1.0, 0.0, 0.0]))
    gravity = axes @ np.array([0.0, 0.0, -vehicle.weight])
    tail_rotor = np.array([0.0, vehicle.tail_rotor.thrust(theta_tr, mu, vehicle.air_density), 0.0])
    tail_lift = (
        dynamic_pressure
        * vehicle.tail_area
        * vehicle.tail_lift_slope
        * (vehicle.tail_incidence - alpha_s)
    )
    horizontal_tail = np.array([0.0, 0.0, tail_lift])

    rotor_force, rotor_moment = hub_loads[:3], hub_loads[3:]
    hub_arm = np.array([-vehicle.cg[0], -vehicle.cg[1], vehicle.hub_height])
    tr_arm = np.array([vehicle.tail_rotor.position[0], 0.0, vehicle.tail_rotor.position[1]])
    ht_arm = np.array([vehicle.tail_position[0], 0.0, vehicle.tail_position[1]])
    fuselage_moment = dynamic_pressure * np.array([*vehicle.fuselage_moment_coefficients, 0.0])

    force = rotor_force + tail_rotor + horizontal_tail + drag + gravity
    moment = (
        rotor_moment
        + np.cross(hub_arm, rotor_force)
        + np.cross(tr_arm, tail_rotor)
        + np.cross(ht_arm, horizontal_tail)
        + fuselage_moment
    )
    return np.concatenate([force, moment]) / vehicle.weight


def vehicle_from_rotor(rotor, weight_lb=None):
    """The nondimensional :class:`Vehicle` of a rotor file (weight default from the file).

    Parameters
    ----------
    rotor : Rotor
    weight_lb : float, optional
        Gross weight [lb] overriding ``fuselage.weight_lb``.
    """
    radius = rotor.radius_ft
    tail, ht, fus = rotor.tail_rotor, rotor.horizontal_tail, rotor.fuselage
    moment_scale = radius**3  # fuselage moments per dynamic pressure: ft³ → R³
    weight = fus.weight_lb if weight_lb is None else weight_lb
    return Vehicle(
        weight=weight / rotor.force_scale_lb,
        air_density=rotor.environment.air_density_slug_ft3 * radius**2 / rotor.mass_scale_slug_ft,
        flat_plate_area=fus.flat_plate_area_over_disk * np.pi,
        cg=(fus.cg_x_nd, fus.cg_y_nd),
        hub_height=fus.hub_height_nd,
        tail_rotor=TailRotor(
            radius=tail.radius_ft / radius,
            solidity=tail.solidity,
            lift_curve_slope=tail.lift_curve_slope_per_rad,
            speed_ratio=tail.omega_ratio,
            position=(tail.x_nd, tail.z_nd),
        ),
        tail_area=ht.area_over_disk * np.pi,
        tail_lift_slope=ht.lift_curve_slope_per_rad,
        tail_position=(ht.x_nd, ht.z_nd),
        tail_incidence=np.deg2rad(ht.incidence_deg),
        fuselage_moment_coefficients=(
            # hub axes: +M_x lifts the starboard side, +M_y raises the nose
            -fus.rolling_moment_per_q_ft3 / moment_scale,
            fus.pitching_moment_per_q_ft3 / moment_scale,
        ),
    )
