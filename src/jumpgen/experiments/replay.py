"""Replaying a controller export in the project's simulator (what a robot would be sent).

`replay` turns a `ControllerTrack` (read back from ``jumpgen export``'s file) into the motion
the simulation tracks (`jumpgen.sim.motion.ServoMotion`): Pinocchio configurations from the
base pose and joint positions, joint rates from the export (the base twist is not used by the
servos), and the export's feed-forward torques, so the replay runs exactly the servo
controller that verified the plan, fed only with what the file holds.
"""

from __future__ import annotations

from dataclasses import dataclass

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
        v: Pinocchio velocities (base twist zero), (n, nv).
        phase: Phase per sample.
        joint_names: Joint names (model order).
        joint_q_idx: Index of each joint in ``q``.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    phase: np.ndarray
    joint_names: tuple[str, ...]
    joint_q_idx: tuple[int, ...]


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
    v[:, BASE_NV:] = track.v_rad_s
    idx = tuple(range(BASE_NQ, BASE_NQ + robot.dof))
    return ReplayMotion(track.t, q, v, np.asarray(track.phase), robot.joint_names, idx)


def replay(robot: Robot, track: ControllerTrack, cfg: JumpgenConfig) -> SimResult:
    """Simulate an export with its feed-forward torques, like the plan it came from."""
    return simulate(robot, replay_motion(robot, track), cfg, feedforward_nm=track.tau_nm)
