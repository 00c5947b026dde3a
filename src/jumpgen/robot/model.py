"""`Robot`: the MuJoCo and Pinocchio models of one robot, with its spec and derived data.

Built by `jumpgen.robot.loading`; checked by `jumpgen.robot.checks`.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from jumpgen.errors import RobotSpecError
from jumpgen.robot.foot import FootModel
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.robot.roles import apply_roles
from jumpgen.robot.spec import RobotSpec

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
BASE_NQ = 7
BASE_NV = 6
SIDE_INDEX = {"left": 0, "right": 1}
"""Index of a side in the (left, right) pairs of frame ids."""


@dataclass(frozen=True)
class FootLine:
    """One foot's two ends of the tiptoe, world frame [m].

    Attributes:
        pivot_world_m: (3,) the tiptoe pivot, the mean of the points that stay down.
        raised_world_m: (3,) the mean of the points the tiptoe raises.
    """

    pivot_world_m: FloatArray
    raised_world_m: FloatArray


@dataclass(frozen=True)
class Robot:
    """A humanoid loaded once from its spec and MJCF; both models come from the same file.

    Attributes:
        spec: The validated spec.
        mj_model: MuJoCo model (with floor, light, camera and actuators).
        pin_model: Pinocchio model with the free flyer ``root`` (the MJCF ``<freejoint>``).
        joint_names: Actuated joint names, MJCF order (= Pinocchio order, checked).
        joint_ranges_rad: (n, 2) lower and upper joint limits [rad].
        torque_limits_nm: (n,) actuator force range bound per joint [N·m].
        velocity_limits_rad_s: (n,) velocity limits from the spec [rad/s].
        mass_kg: Total mass (Pinocchio).
        foot: The foot model: the named contact points of both feet, their spheres and which
            stay on the floor on the tiptoe (`jumpgen.robot.foot`).
        contact_radius_m: Radius of the contact spheres [m].
        site_frame_ids: Contact point name -> Pinocchio frame ids of its sites (left, right).
        point_frame_ids: Pinocchio frame id of every contact point, in `foot` order.
        pivot_frame_ids: Pinocchio frame ids (left, right) of each foot's tiptoe pivot, the
            mean of its tiptoe points (the point itself for a foot with one).
        role_indices: Per role in `ROLES` order, the joint indices it drives.
        role_matrix: (n, 6) selection matrix, ``v_joints = role_matrix @ v_roles``.
        role_joint_names: Role -> the distinct joints it drives (one, or left and right).
        role_velocity_limits_rad_s: (6,) per role in `ROLES` order, the smallest velocity
            limit of its joints [rad/s].
        role_ranges_rad: (6, 2) per role, the range every one of its joints allows [rad].
    """

    spec: RobotSpec
    mj_model: mujoco.MjModel
    pin_model: pin.Model
    joint_names: tuple[str, ...]
    joint_ranges_rad: FloatArray
    torque_limits_nm: FloatArray
    velocity_limits_rad_s: FloatArray
    mass_kg: float
    foot: FootModel
    contact_radius_m: float
    site_frame_ids: Mapping[str, tuple[int, int]]
    point_frame_ids: tuple[int, ...]
    pivot_frame_ids: tuple[int, int]
    role_indices: tuple[tuple[int, ...], ...]
    role_matrix: FloatArray
    role_joint_names: Mapping[str, tuple[str, ...]]
    role_velocity_limits_rad_s: FloatArray
    role_ranges_rad: FloatArray

    @property
    def dof(self) -> int:
        """Number of actuated joints (22 for the built-in robot)."""
        return len(self.joint_names)

    @property
    def mjcf_path(self) -> Path:
        """The MJCF file both models were loaded from."""
        return self.spec.mjcf_path

    @property
    def name(self) -> str:
        """The robot name from the spec."""
        return self.spec.name

    def joint_index(self, name: str) -> int:
        """Return the index of a joint in the joint vector (not in q or v)."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise RobotSpecError(f"robot {self.name}: no joint {name!r}") from None

    def stance_joints(self, shoulder_rad: float, elbow_rad: float) -> FloatArray:
        """Return the joint vector of the stance (spec angles, both arms at the given pitch)."""
        st = self.spec.stance
        roles = np.array([shoulder_rad, elbow_rad, st["trunk"], st["hip"], st["knee"], st["ankle"]])
        return apply_roles(np.zeros(self.dof), roles, self.role_indices)

    def stance_q(self, shoulder_rad: float, elbow_rad: float) -> FloatArray:
        """Return the Pinocchio q of the initial standing posture (`q_on_floor` of the stance).

        Args:
            shoulder_rad: Shoulder pitch of both arms [rad].
            elbow_rad: Elbow pitch of both arms [rad].
        """
        return self.q_on_floor(self.stance_joints(shoulder_rad, elbow_rad))

    def q_on_floor(self, joints: npt.ArrayLike) -> FloatArray:
        """Return the Pinocchio q of a joint vector with the feet on the floor.

        Base at x = y = 0, identity orientation (base pitch 0), height such that the lowest
        contact sphere touches the floor (its centre at z = `contact_radius_m`).

        Args:
            joints: The joint vector (n,) [rad].
        """
        q = pin.neutral(self.pin_model)
        q[BASE_NQ:] = np.asarray(joints, dtype=float)
        q[2] = 0.0
        lowest = float(np.min(self.contact_points_world(q)[:, 2]))
        q[2] = self.contact_radius_m - lowest
        return np.asarray(q, dtype=float)

    def stance_qpos(self, shoulder_rad: float, elbow_rad: float) -> FloatArray:
        """Return `stance_q` as MuJoCo qpos."""
        return pin_to_mj_qpos(self.stance_q(shoulder_rad, elbow_rad))

    def contact_points_world(self, q: npt.ArrayLike) -> FloatArray:
        """Return the (n_points, 3) world positions of the contact sites, in `foot` order."""
        data = self.pin_model.createData()
        pin.framesForwardKinematics(self.pin_model, data, np.asarray(q, dtype=float))
        return np.array([data.oMf[i].translation for i in self.point_frame_ids])

    def foot_line_world(self, q: npt.ArrayLike, side: str = "left") -> FootLine:
        """Return one foot's tiptoe pivot and the mean of its raised points at `q` [m].

        For a foot with one point of each kind these are the two site positions themselves.
        """
        data = self.pin_model.createData()
        pin.framesForwardKinematics(self.pin_model, data, np.asarray(q, dtype=float))
        pivot = np.array(data.oMf[self.pivot_frame_ids[SIDE_INDEX[side]]].translation)
        raised = [
            data.oMf[f].translation
            for p, f in zip(self.foot.points, self.point_frame_ids, strict=True)
            if p.side == side and not p.stays_on_tiptoe
        ]
        return FootLine(pivot, np.mean(raised, axis=0))

    @cached_property
    def contact_friction(self) -> FloatArray:
        """(n_points,) Coulomb friction of each contact sphere on the floor, `foot` order.

        The larger of the sphere's and the floor's coefficient (MuJoCo's default mixing).
        """
        m = self.mj_model
        floor = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_contype[g]]
        floor_mu = max((float(m.geom_friction[g, 0]) for g in floor), default=0.0)
        return np.array(
            [max(float(m.geom_friction[p.geom_id, 0]), floor_mu) for p in self.foot.points]
        )

    @cached_property
    def standing_height_m(self) -> float:
        """Top of the highest geom above the floor in the stance (arms at 0 rad) [m]."""
        data = mujoco.MjData(self.mj_model)
        data.qpos[:] = self.stance_qpos(0.0, 0.0)
        mujoco.mj_kinematics(self.mj_model, data)
        return max(_geom_top_z(self.mj_model, data, g) for g in _body_geoms(self.mj_model))


def _body_geoms(model: mujoco.MjModel) -> list[int]:
    return [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0]


def _geom_top_z(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> float:
    """Highest z of a geom: exact for spheres, capsules and boxes, bounding sphere otherwise."""
    z = float(data.geom_xpos[g, 2])
    R = data.geom_xmat[g].reshape(3, 3)
    size = model.geom_size[g]
    kind = model.geom_type[g]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return z + float(size[0])
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return z + abs(float(R[2, 2])) * float(size[1]) + float(size[0])
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return z + float(np.abs(R[2, :]) @ size)
    return z + float(model.geom_rbound[g])


__all__ = ["BASE_NQ", "BASE_NV", "SIDE_INDEX", "FootLine", "Robot"]
