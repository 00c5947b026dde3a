"""Replaying a controller export in the project's simulator (what a robot would be sent).

`replay` turns a `ControllerTrack` (read back from ``jumpgen export``'s file) into the motion
the simulation tracks (`jumpgen.sim.motion.ServoMotion`): Pinocchio configurations from the
base pose and joint positions, velocities from the export's base twist (world frame, turned
into Pinocchio's local one) and joint rates, and the export's feed-forward torques, so the
replay runs exactly the servo controller that verified the plan, fed only with what the file
holds. `replay_config` gives that controller the export's gains; `export_tracking` compares
the simulated motion with the export.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.errors import SimulationError
from jumpgen.results.controller_export import ControllerTrack
from jumpgen.robot import Robot
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.sim import SimResult, simulate


@dataclass(frozen=True)
class ReplayMotion:
    """A controller export in the simulation's conventions (a `ServoMotion`).

    Attributes:
        t: Time [s], (n,).
        q: Pinocchio configurations, (n, nq).
        v: Pinocchio velocities (base twist in the base frame, joint rates), (n, nv).
        phase: Phase per sample.
        joint_names: Joint names (model order).
        joint_q_idx: Index of each joint in ``q``.
        ends_in_flight: Whether no contact point carries load at the export's last sample.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    phase: np.ndarray
    joint_names: tuple[str, ...]
    joint_q_idx: tuple[int, ...]
    ends_in_flight: bool = True


def _rotation_matrices(quat_wxyz: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices (base to world) of unit quaternions, w first."""
    w, x, y, z = (quat_wxyz[:, k] for k in range(4))
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def replay_motion(robot: Robot, track: ControllerTrack) -> ReplayMotion:
    """The motion of an export, joints in the robot's order.

    Raises:
        SimulationError: The export's joints are not the robot's.
    """
    if tuple(track.joint_names) != robot.joint_names:
        raise SimulationError(
            f"the export's joints {track.joint_names[:3]}... are not robot {robot.name}'s"
        )
    n = len(track.t)
    q = np.zeros((n, BASE_NQ + robot.dof))
    q[:, :3] = track.base_pos_m
    q[:, 3:6], q[:, 6] = track.base_quat_wxyz[:, 1:], track.base_quat_wxyz[:, 0]
    q[:, BASE_NQ:] = track.q_rad
    v = np.zeros((n, BASE_NV + robot.dof))
    world_to_base = np.transpose(_rotation_matrices(track.base_quat_wxyz), (0, 2, 1))
    v[:, :3] = np.einsum("nij,nj->ni", world_to_base, track.base_vel_mps)
    v[:, 3:6] = np.einsum("nij,nj->ni", world_to_base, track.base_omega_rad_s)
    v[:, BASE_NV:] = track.v_rad_s
    idx = tuple(range(BASE_NQ, BASE_NQ + robot.dof))
    airborne = not track.contact[-1].any() if len(track.contact) else True
    return ReplayMotion(track.t, q, v, np.asarray(track.phase), robot.joint_names, idx, airborne)


def replay_config(track: ControllerTrack, cfg: JumpgenConfig) -> JumpgenConfig:
    """`cfg` with the servo controller the export was verified with (its ``servo`` entry).

    Raises:
        SimulationError: The export's gains differ between joints (the simulation has one
            gain pair for every joint) or are missing.
    """
    try:
        servo: dict[str, Any] = dict(track.meta["servo"])
        kp = {float(x) for x in servo["kp_nm_per_rad"].values()}
        kd = {float(x) for x in servo["kd_nms_per_rad"].values()}
        sim = dataclasses.replace(
            cfg.sim,
            kp_nm_per_rad=kp.pop(),
            kv_nms_per_rad=kd.pop(),
            feedforward=str(servo["feedforward"]),
            timestep_s=float(servo["timestep_s"]),
        )
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise SimulationError(
            f"the export's servo gains are missing or malformed ({exc})"
        ) from None
    if kp or kd:
        raise SimulationError(
            "the export's servo gains differ between joints; the simulation has one pair "
            "for every joint (pass --config to choose them)"
        )
    return dataclasses.replace(cfg, sim=sim)


def replay(robot: Robot, track: ControllerTrack, cfg: JumpgenConfig) -> SimResult:
    """Simulate an export like the plan it came from.

    The export's feed-forward torques are added unless ``cfg.sim.feedforward`` is ``none``.
    """
    torques = track.tau_nm if cfg.sim.feedforward == "plan" else None
    return simulate(robot, replay_motion(robot, track), cfg, feedforward_nm=torques)


@dataclass(frozen=True)
class ExportTracking:
    """The simulated motion against the export it replayed, over every recorded sample.

    Attributes:
        joint_rms_error_rad: RMS of every joint's angle error [rad].
        joint_max_error_rad: Largest |angle error| [rad].
        joint_max_error_joint: The joint where it occurs.
        joint_max_error_time_s: When it occurs [s].
        base_pos_max_error_m: Largest distance between the simulated and exported base [m].
        samples: Samples compared.
    """

    joint_rms_error_rad: float
    joint_max_error_rad: float
    joint_max_error_joint: str
    joint_max_error_time_s: float
    base_pos_max_error_m: float
    samples: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return dataclasses.asdict(self)


def export_tracking(result: SimResult, track: ControllerTrack) -> ExportTracking:
    """Compare the simulation's table with the export.

    The export is taken linearly between its samples (as the servos are fed), over the
    recorded samples within its time span that its servos tracked: up to the jump's end
    (`SimResult.jump_table`), where a simulated landing's controller takes over.
    """
    table = result.jump_table
    t_sim = np.asarray(table["t"], dtype=float)
    rows = t_sim <= track.t[-1] - track.t[0] + 1e-9
    t_sim = t_sim[rows]
    t_exp = track.t - track.t[0]

    def planned(values: np.ndarray) -> np.ndarray:
        return np.column_stack(
            [np.interp(t_sim, t_exp, values[:, k]) for k in range(values.shape[1])]
        )

    sim_q = np.column_stack([np.asarray(table[f"q:{j}"])[rows] for j in track.joint_names])
    err = sim_q - planned(track.q_rad)
    k, j = np.unravel_index(int(np.argmax(np.abs(err))), err.shape)
    base = np.column_stack([np.asarray(table[f"base_{c}"])[rows] for c in "xyz"])
    return ExportTracking(
        joint_rms_error_rad=float(np.sqrt(np.mean(err**2))),
        joint_max_error_rad=float(abs(err[k, j])),
        joint_max_error_joint=track.joint_names[j],
        joint_max_error_time_s=float(t_sim[k]),
        base_pos_max_error_m=float(np.linalg.norm(base - planned(track.base_pos_m), axis=1).max()),
        samples=int(t_sim.size),
    )
