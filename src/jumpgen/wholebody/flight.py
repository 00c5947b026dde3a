"""Flight part after take-off: every joint decelerates toward the landing posture, within limits.

Each pitch role follows its own quintic (`jumpgen.planning.flight_joints`) from its take-off
angle, rate and acceleration to the target posture at rest; the duration is the shortest that
keeps the role within its velocity limit and an acceleration limit, ``wholebody.
flight_torque_share`` × torque limit / joint inertia (the diagonal of Pinocchio's mass matrix at
take-off, which bounds the floating body's effective inertia from above, so the torque stays
within that share of the limit, the rest left for the coupling between joints).

The base is not free to choose in flight: the COM follows the ballistic parabola of the
take-off COM velocity (discretised as the ground phase is, so that its finite-difference
acceleration is exactly -g), and the centroidal angular momentum keeps its take-off value. At each
step the base rates are solved from those three rows (COM x, z and L_y against ṡ, the joint
rates given), with a feedback ``wholebody.com_gain_1_s`` on the COM error (Euler integration as
in the ground phase).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from jumpgen.planning.flight_joints import JointFlight, JointLimits, joint_flight, sample_flights
from jumpgen.vocabulary import GRAVITY_M_S2 as G
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import BASE, JOINT_PART, N_ROLES, N_STATE
from jumpgen.wholebody.sagittal import SagittalMap


@dataclass(frozen=True)
class TakeoffState:
    """Kinematic state at take-off.

    Attributes:
        state: Reduced state [x_0, z_0, pitch_0, roles] [m, m, rad, rad], (9,).
        state_rate: Its rate ṡ, (9,).
        state_acceleration: Its acceleration s̈ (of the last ground samples), (9,).
        com_world: COM (x, z) [m].
        com_vel_world: COM velocity (x, z) [m/s].
        L_y: Centroidal angular momentum [kg·m²/s].
    """

    state: np.ndarray
    state_rate: np.ndarray
    state_acceleration: np.ndarray
    com_world: np.ndarray
    com_vel_world: np.ndarray
    L_y: float


@dataclass(frozen=True)
class FlightLimits:
    """What the flight motion aims for and must stay within, per pitch role.

    Attributes:
        target_rad: (6,) the posture the roles are brought to [rad].
        rate_limit_rad_s: (6,) velocity limits [rad/s].
        torque_limit_nm: (6,) torque limits (the smallest of the role's joints) [N·m].
        range_rad: (6, 2) the roles' ranges [rad].
        torque_share: Share of the torque limit the deceleration may use.
        jerk_limit_rad_s3: Largest jerk of any role [rad/s³].
    """

    target_rad: np.ndarray
    rate_limit_rad_s: np.ndarray
    torque_limit_nm: np.ndarray
    range_rad: np.ndarray
    torque_share: float
    jerk_limit_rad_s3: float


def takeoff_state(
    model: pin.Model, smap: SagittalMap, states: np.ndarray, rates: np.ndarray, dt: float
) -> TakeoffState:
    """The state at the last ground sample, its COM and centroidal momentum from Pinocchio."""
    s, ds = states[-1], rates[-1]
    dds = (rates[-1] - rates[-2]) / dt if len(rates) > 1 else np.zeros(N_STATE)
    q = smap.q_full_many(s[None])[0]
    v = smap.v_full_many(s[None], ds[None])[0]
    data = model.createData()
    h = pin.computeCentroidalMomentum(model, data, q, v)
    mass = float(pin.computeTotalMass(model))
    com = data.com[0][[0, 2]].copy()
    return TakeoffState(s, ds, dds, com, h.linear[[0, 2]] / mass, float(h.angular[1]))


def role_acceleration_limits(
    model: pin.Model, smap: SagittalMap, q_takeoff: np.ndarray, limits: FlightLimits
) -> np.ndarray:
    """(6,) acceleration limits [rad/s²]: share × torque limit / the largest joint inertia."""
    mass = pin.crba(model, model.createData(), q_takeoff)
    out = np.empty(N_ROLES)
    for r, q_idx in enumerate(smap.role_q_idx):
        # v index = q index - 1; a role the robot lacks has no joint (and no inertia)
        inertia = max((float(mass[i - 1, i - 1]) for i in q_idx), default=1.0)
        out[r] = limits.torque_share * limits.torque_limit_nm[r] / inertia
    return out


def role_flights(
    takeoff: TakeoffState,
    t_takeoff: float,
    dt: float,
    limits: FlightLimits,
    acc_limits: np.ndarray,
) -> list[JointFlight]:
    """The flight motion of each pitch role, from its take-off state to the target.

    The last ground rate is the mean over the step after the take-off sample, i.e. the rate
    at ``t_takeoff + dt / 2``: each role's motion starts there, so that rate and
    acceleration continue without a step. A role that cannot be stopped within its range at
    the share of its torque limit tries again with its whole torque limit before it is
    reported.
    """
    ds, dds = takeoff.state_rate[JOINT_PART], takeoff.state_acceleration[JOINT_PART]
    s = takeoff.state[JOINT_PART] + 0.5 * dt * ds
    t_start = t_takeoff + 0.5 * dt
    out = []
    for r in range(N_ROLES):
        flight = None
        for acc in (acc_limits[r], acc_limits[r] / limits.torque_share):
            joint = JointLimits(
                float(limits.rate_limit_rad_s[r]),
                float(acc),
                (float(limits.range_rad[r, 0]), float(limits.range_rad[r, 1])),
                limits.jerk_limit_rad_s3,
            )
            flight = joint_flight(
                t_start,
                float(s[r]),
                float(ds[r]),
                float(dds[r]),
                float(limits.target_rad[r]),
                joint,
            )
            if flight.within_limits:
                break
        assert flight is not None
        out.append(flight)
    return out


def flight_motion(
    kin: SagittalKinematics,
    takeoff: TakeoffState,
    flights: list[JointFlight],
    ts: np.ndarray,
    com_gain_1_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Reduced states and rates at times ``ts`` (after take-off, uniform step).

    Args:
        kin: The sagittal kinematics (its Pinocchio data is used for every step).
        takeoff: The state at take-off (time ``ts[0] - dt``).
        flights: The role motions (`role_flights`).
        ts: Times after take-off [s], uniform, ``ts[0] = t_takeoff + dt``.
        com_gain_1_s: Feedback gain on the COM error [1/s].

    Returns:
        ``(states, rates)``, each (len(ts), 9).
    """
    dt = float(ts[1] - ts[0]) if len(ts) > 1 else float(ts[0])
    t0 = float(ts[0]) - dt
    roles, _, _ = sample_flights(flights, ts)
    # Rates are mean velocities over the step after each sample (Euler, as the ground phase).
    role_rates = (sample_flights(flights, ts + dt)[0] - roles) / dt
    c0, v0 = takeoff.com_world, takeoff.com_vel_world
    states = np.empty((len(ts), N_STATE))
    rates = np.empty((len(ts), N_STATE))
    s = takeoff.state + takeoff.state_rate * dt  # the base one step after take-off
    for k, t in enumerate(ts):
        s[JOINT_PART] = roles[k]
        # The rate of a sample is the mean velocity over the step after it (Euler), so the
        # ballistic reference's mean velocity over [τ, τ + dt] is v0 - g τ (v0: the last
        # ground step's), and its position at τ is c0 + v0 τ + g τ (dt - τ) / 2.
        tau = float(t) - t0
        c_ref = c0 + v0 * tau + np.array([0.0, 0.5 * G * tau * (dt - tau)])
        dc_ref = v0 + np.array([0.0, -G * tau])
        kin.update(s)
        T = kin.velocity_map
        rows = np.vstack((kin.com_jacobian_xz @ T, kin.angular_momentum_y_row @ T))
        com = kin.com_world[[0, 2]]
        rhs = np.concatenate((dc_ref + com_gain_1_s * (c_ref - com), [takeoff.L_y]))
        rate = np.zeros(N_STATE)
        rate[JOINT_PART] = role_rates[k]
        rate[BASE] = np.linalg.solve(rows[:, BASE], rhs - rows[:, JOINT_PART] @ role_rates[k])
        states[k], rates[k] = s, rate
        s = s + rate * dt
    return states, rates
