"""The plain numbers the planner needs about the robot, and the arm COM geometry (§II-B, D).

Another layer (``jumpgen.wholebody``) builds a `PlanningBody` from the real model; the planner
never sees the model itself.

Arm geometry (both arms together, sagittal plane): shoulder pitch ``q_s`` and elbow pitch
``q_e`` are right-handed about +y, the arm hangs along -z at zero. A rotation by ``q`` about
+y maps (0, 0, -1) to (-sin q, 0, -cos q), so with ``m_a = m_u + m_l``,
``a = m_u c_u + m_l l_u``, ``b = m_l c_l`` and ``φ = q_s + q_e`` the arm COM relative to the
shoulder is ``x = -(a sin q_s + b sin φ)/m_a`` and ``z = -(a cos q_s + b cos φ)/m_a``
(shoulder flexion ``q_s < 0`` swings the arm forward, x > 0, and up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray, Trajectory


@dataclass(frozen=True)
class ArmSegments:
    """Mass distribution of both arms together (left + right).

    Attributes:
        upper_mass_kg: Mass of both upper arms [kg].
        upper_length_m: Shoulder-to-elbow length [m].
        upper_com_m: Upper-arm COM distance from the shoulder [m].
        lower_mass_kg: Mass of both forearms with hands [kg].
        lower_com_m: Forearm+hand COM distance from the elbow [m].
    """

    upper_mass_kg: float
    upper_length_m: float
    upper_com_m: float
    lower_mass_kg: float
    lower_com_m: float

    @property
    def mass_kg(self) -> float:
        """Total arm mass ``m_a`` [kg]."""
        return self.upper_mass_kg + self.lower_mass_kg

    @property
    def _a(self) -> float:
        return self.upper_mass_kg * self.upper_com_m + self.lower_mass_kg * self.upper_length_m

    @property
    def _b(self) -> float:
        return self.lower_mass_kg * self.lower_com_m


@dataclass(frozen=True)
class PlanningBody:
    """What the planner needs to know about the robot, standing (world frame, metres).

    Attributes:
        mass_kg: Total mass ``m`` including the arms [kg].
        com_x_m: Standing COM x [m].
        com_z_m: Standing COM height [m].
        toe_x_m: Toe contact point x, standing [m]: the tiptoe pivot (the mean of the foot's
            points that stay down on the tiptoe).
        heel_x_m: Heel contact point x, standing [m]: the mean of the points it raises.
        arm: Mass distribution of both arms.
        shoulder_range_rad: Shoulder pitch (lower, upper) limits [rad].
        elbow_range_rad: Elbow pitch (lower, upper) limits [rad].
        ankle_range_rad: Ankle pitch (lower, upper) limits [rad]; lower = dorsiflexion limit.
        contact_names: The foot's contact point names (the same on both feet), in the foot
            model's order; the phase plan closes them in the ground phases.
        tiptoe_names: The names that stay closed on the tiptoe (the others open).
    """

    mass_kg: float
    com_x_m: float
    com_z_m: float
    toe_x_m: float
    heel_x_m: float
    arm: ArmSegments
    shoulder_range_rad: tuple[float, float]
    elbow_range_rad: tuple[float, float]
    ankle_range_rad: tuple[float, float]
    contact_names: tuple[str, ...]
    tiptoe_names: tuple[str, ...]


@dataclass(frozen=True)
class ArmComKinematics:
    """Arm COM relative to the shoulder and its derivatives (sagittal plane).

    Attributes:
        x: Horizontal offset [m].
        z: Vertical offset [m].
        vx: Horizontal velocity [m/s].
        vz: Vertical velocity [m/s].
        ax: Horizontal acceleration [m/s²].
        az: Vertical acceleration [m/s²].
    """

    x: FloatArray
    z: FloatArray
    vx: FloatArray
    vz: FloatArray
    ax: FloatArray
    az: FloatArray


def arm_com(
    arm: ArmSegments,
    q_s: FloatArray | float,
    q_e: FloatArray | float,
    dq_s: FloatArray | float = 0.0,
    dq_e: FloatArray | float = 0.0,
    ddq_s: FloatArray | float = 0.0,
    ddq_e: FloatArray | float = 0.0,
) -> ArmComKinematics:
    """Arm COM relative to the shoulder from shoulder/elbow pitch and their rates.

    Args:
        arm: Arm mass distribution.
        q_s: Shoulder pitch [rad].
        q_e: Elbow pitch [rad].
        dq_s: Shoulder rate [rad/s].
        dq_e: Elbow rate [rad/s].
        ddq_s: Shoulder acceleration [rad/s²].
        ddq_e: Elbow acceleration [rad/s²].

    Returns:
        Position, velocity and acceleration of the arm COM relative to the shoulder.
    """
    qs, dqs, ddqs = (np.asarray(v, dtype=float) for v in (q_s, dq_s, ddq_s))
    phi = qs + np.asarray(q_e, dtype=float)
    dphi, ddphi = dqs + np.asarray(dq_e, dtype=float), ddqs + np.asarray(ddq_e, dtype=float)
    a, b, m = arm._a, arm._b, arm.mass_kg
    s1, c1, s2, c2 = np.sin(qs), np.cos(qs), np.sin(phi), np.cos(phi)
    return ArmComKinematics(
        x=-(a * s1 + b * s2) / m,
        z=-(a * c1 + b * c2) / m,
        vx=-(a * c1 * dqs + b * c2 * dphi) / m,
        vz=(a * s1 * dqs + b * s2 * dphi) / m,
        ax=-(a * (c1 * ddqs - s1 * dqs**2) + b * (c2 * ddphi - s2 * dphi**2)) / m,
        az=(a * (s1 * ddqs + c1 * dqs**2) + b * (s2 * ddphi + c2 * dphi**2)) / m,
    )


class ArmHeightTrajectory(ClampedTrajectory):
    """Vertical arm COM relative to the shoulder, ``l_1(t)`` of Eq. 2, from joint trajectories.

    Args:
        arm: Arm mass distribution.
        shoulder: Shoulder pitch trajectory [rad].
        elbow: Elbow pitch trajectory [rad].
    """

    def __init__(self, arm: ArmSegments, shoulder: Trajectory, elbow: Trajectory) -> None:
        self.arm, self.shoulder, self.elbow = arm, shoulder, elbow
        self.t_start = min(shoulder.t_start, elbow.t_start)
        self.t_end = max(shoulder.t_end, elbow.t_end)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        """``l_1`` (order 0), its rate (1) or acceleration (2): `arm_com`'s z, vz or az.

        Only that one is computed (the SLIP's ODE reads the acceleration at every call).
        """
        s, e = self.shoulder.sample(t), self.elbow.sample(t)
        a, b, m = self.arm._a, self.arm._b, self.arm.mass_kg
        qs, phi = s.pos, s.pos + e.pos
        if order == 0:
            return np.asarray(-(a * np.cos(qs) + b * np.cos(phi)) / m, dtype=float)
        dqs, dphi = s.vel, s.vel + e.vel
        s1, s2 = np.sin(qs), np.sin(phi)
        if order == 1:
            return np.asarray((a * s1 * dqs + b * s2 * dphi) / m, dtype=float)
        ddqs, ddphi = s.acc, s.acc + e.acc
        c1, c2 = np.cos(qs), np.cos(phi)
        az = (a * (s1 * ddqs + c1 * dqs**2) + b * (s2 * ddphi + c2 * dphi**2)) / m
        return np.asarray(az, dtype=float)
