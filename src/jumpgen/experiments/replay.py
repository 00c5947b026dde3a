"""Replaying a controller export in the project's simulator (what a robot would be sent).

`replay` turns a `ControllerTrack` (read back from ``jumpgen export``'s file) into the motion
the simulation tracks (`jumpgen.sim.motion.ServoMotion`): Pinocchio configurations from the
base pose and joint positions, velocities from the export's base twist (world frame, turned
into Pinocchio's local one) and joint rates, and the export's feed-forward torques, so the
replay runs exactly the servo controller that verified the plan, fed only with what the file
holds. `replay_config` gives that controller the export's gains (the jump's, their damping's
rule, the landing's); `export_tracking` compares the simulated motion with the export.

An export with a planned landing (its ``landing.planned``) is replayed into the landing as the
plan was verified: from the apex the simulation's landing controller (``sim.landing =
"controlled"``) follows the planned landing's references, rebuilt from the export's state
at its touchdown by the dynamic resolution's own rule (`export_landing`), to a standstill, a
fall or a bounce.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.errors import SimulationError
from jumpgen.planning.landing import LandingReference
from jumpgen.results.controller_export import ControllerTrack
from jumpgen.robot import Robot
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.sim import SimResult, simulate
from jumpgen.wholebody.dynamic.landing import landing_reference, touchdown_rule
from jumpgen.wholebody.dynamic.setup import build_setup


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


def has_landing(track: ControllerTrack) -> bool:
    """Whether the export carries a planned landing (its metadata's ``landing.planned``)."""
    landing = track.meta.get("landing")
    return isinstance(landing, dict) and landing.get("planned") is True


def _one_gain(values: Any, what: str) -> float:
    gains = {float(x) for x in dict(values).values()}
    if len(gains) != 1:
        raise SimulationError(
            f"the export's {what} differ between joints; the simulation has one pair for "
            "every joint (pass --config to choose them)"
        )
    return gains.pop()


def replay_config(track: ControllerTrack, cfg: JumpgenConfig) -> JumpgenConfig:
    """`cfg` with the servo controller the export was verified with (its ``servo`` entry).

    The jump's gains, feed-forward and timestep; the servos' damping as it was applied
    (``servo_damping.applied``: sampled or implicit, whatever the method in `cfg`); the
    landing's gains and control (``landing``): an export with a planned landing is always
    replayed into a controlled landing, with the plan's landing settings (its metadata's
    ``landing.params``, `jumpgen.config.LandingParams`).

    Raises:
        SimulationError: The export's gains differ between joints (the simulation has one
            gain pair for every joint) or are missing.
    """
    try:
        servo: dict[str, Any] = dict(track.meta["servo"])
        changes: dict[str, Any] = {
            "kp_nm_per_rad": _one_gain(servo["kp_nm_per_rad"], "servo gains"),
            "kv_nms_per_rad": _one_gain(servo["kd_nms_per_rad"], "servo gains"),
            "feedforward": str(servo["feedforward"]),
            "timestep_s": float(servo["timestep_s"]),
        }
        damping = servo.get("servo_damping")
        if isinstance(damping, dict):
            changes["servo_damping"] = str(damping["applied"])
        landing = servo.get("landing")
        if isinstance(landing, dict):
            controlled = landing["mode"] == "controlled" or has_landing(track)
            changes["landing"] = "controlled" if controlled else "none"
            if landing["mode"] == "controlled":
                changes["landing_kp_nm_per_rad"] = _one_gain(
                    landing["kp_nm_per_rad"], "landing gains"
                )
                changes["landing_kv_nms_per_rad"] = _one_gain(
                    landing["kd_nms_per_rad"], "landing gains"
                )
        elif has_landing(track):
            changes["landing"] = "controlled"
        sim = dataclasses.replace(cfg.sim, **changes)
        params = track.meta.get("landing", {}).get("params")
        planned = dataclasses.replace(cfg.landing, **params) if params else cfg.landing
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise SimulationError(
            f"the export's servo gains are missing or malformed ({exc})"
        ) from None
    return dataclasses.replace(cfg, sim=sim, landing=planned)


def export_landing(robot: Robot, track: ControllerTrack, cfg: JumpgenConfig) -> LandingReference:
    """The planned landing's references, rebuilt from an export with one (`has_landing`).

    The dynamic resolution made them from its state at the touchdown step
    (`jumpgen.wholebody.dynamic.landing.landing_reference`: the COM, its velocity and
    ``L_y`` there, rest over the touched-down feet at the stance's height and posture,
    ``cfg.landing``'s spring-damper, recovery and standing); here the same function is given
    the export's state at its first landing row: its configuration, and the velocity that
    reaches it from the row before (``q_k = q_(k-1) ⊕ v_k Δt``, the resolution's own
    integration step: at the plan's rate its state there; at another rate the first row at
    or after the touchdown, approximately). Not the spline's rate: it smooths the touchdown's
    velocity step.

    Raises:
        SimulationError: The export has no planned landing or no row after its touchdown.
    """
    if not has_landing(track):
        raise SimulationError("the export carries no planned landing")
    after = np.nonzero(track.t >= float(track.meta["landing"]["touchdown_s"]) - 1e-9)[0]
    if not after.size:
        raise SimulationError("the export has no row after its touchdown")
    k = int(after[0])
    motion = replay_motion(robot, track)
    setup = build_setup(robot, cfg, robot.contact_friction)
    rule = touchdown_rule(setup, robot.contact_radius_m)
    v = motion.v[k]
    if k > 0:
        dt = float(track.t[k] - track.t[k - 1])
        v = pin.difference(robot.pin_model, motion.q[k - 1], motion.q[k]) / dt
    terms = setup.model.evaluate(motion.q[k], v, ())
    return landing_reference(rule, terms, float(track.t[k]), setup, cfg)


def replay(robot: Robot, track: ControllerTrack, cfg: JumpgenConfig) -> SimResult:
    """Simulate an export like the plan it came from.

    The export's feed-forward torques are added unless ``cfg.sim.feedforward`` is ``none``;
    with ``cfg.sim.landing = "controlled"`` the landing controller follows the export's
    planned landing (`export_landing`), where it has one.
    """
    torques = track.tau_nm if cfg.sim.feedforward == "plan" else None
    planned = (
        export_landing(robot, track, cfg)
        if has_landing(track) and cfg.sim.landing == "controlled"
        else None
    )
    return simulate(
        robot,
        replay_motion(robot, track),
        cfg,
        feedforward_nm=torques,
        planned_landing=planned,
    )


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
