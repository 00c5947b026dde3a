"""Flight part after take-off: posture held, COM ballistic, base pitching at constant rate.

With every joint held, the robot is one rigid body: its COM follows the ballistic parabola from
the take-off COM velocity and it rotates about the COM at ``ω_y = L_y / I_yy`` (centroidal
inertia from Pinocchio's `ccrba`), which conserves the take-off angular momentum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.layout import BASE_PITCH, BASE_POSITION, BASE_X, BASE_Z, N_STATE

#: Standard gravity [m/s²].
G = 9.81


@dataclass(frozen=True)
class TakeoffState:
    """Kinematic state at take-off.

    Attributes:
        state: Reduced state [x_0, z_0, pitch_0, roles] [m, m, rad, rad], (9,).
        com_world: COM (x, z) [m].
        com_vel_world: COM velocity (x, z) [m/s].
        L_y: Centroidal angular momentum [kg·m²/s].
    """

    state: np.ndarray
    com_world: np.ndarray
    com_vel_world: np.ndarray
    L_y: float


def centroidal_pitch_inertia(model: pin.Model, q: np.ndarray) -> float:
    """``I_yy`` of the centroidal composite inertia at ``q`` [kg·m²]."""
    data = model.createData()
    pin.ccrba(model, data, q, np.zeros(model.nv))
    return float(data.Ig.inertia[1, 1])


def flight_states(
    takeoff: TakeoffState, inertia_yy: float, ts: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reduced states and rates at times ``ts`` after take-off (``ts[0] > 0``).

    Returns:
        ``(states, rates)``, each (len(ts), 9).
    """
    s0, c0, v0 = takeoff.state, takeoff.com_world, takeoff.com_vel_world
    omega = takeoff.L_y / inertia_yy
    p0 = s0[BASE_PITCH]
    c, sn = np.cos(p0), np.sin(p0)
    rel = s0[BASE_POSITION] - c0  # base - COM in the world x-z plane at take-off
    r_body = np.array([c * rel[0] - sn * rel[1], sn * rel[0] + c * rel[1]])  # R(p0)ᵀ rel
    pitch = p0 + omega * ts
    com_x = c0[0] + v0[0] * ts
    com_z = c0[1] + v0[1] * ts - 0.5 * G * ts**2
    cp, sp = np.cos(pitch), np.sin(pitch)
    # x-z rotation by pitch about +y: (x, z) -> (c x + s z, -s x + c z)
    base_x = com_x + cp * r_body[0] + sp * r_body[1]
    base_z = com_z - sp * r_body[0] + cp * r_body[1]
    states = np.tile(s0, (len(ts), 1))
    states[:, BASE_X], states[:, BASE_Z], states[:, BASE_PITCH] = base_x, base_z, pitch
    rates = np.zeros((len(ts), N_STATE))
    rates[:, BASE_X] = v0[0] + omega * (-sp * r_body[0] + cp * r_body[1])
    rates[:, BASE_Z] = v0[1] - G * ts + omega * (-cp * r_body[0] - sp * r_body[1])
    rates[:, BASE_PITCH] = omega
    return states, rates
