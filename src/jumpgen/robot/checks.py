"""Checks of a loaded robot against independent evidence.

The two models of one robot must be one body (`check_same_dynamics`: Pinocchio's model of the
maker's file against MuJoCo's conversion), the foot contact points must be on the feet
(`check_contacts_on_feet`: against the foot links' own geometry), and each pitch role's joint
must rotate about the lateral axis at the stance (`check_role_axes`).
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from jumpgen.errors import RobotSpecError
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.robot.model import BASE_NQ, Robot
from jumpgen.robot.spec import RobotSpec

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]

DYNAMICS_TOL = 1e-9
"""Largest difference allowed between the MuJoCo and Pinocchio models of one URDF [SI]."""


def check_same_dynamics(
    spec: RobotSpec, pin_model: pin.Model, mj_model: mujoco.MjModel, samples: int = 5
) -> None:
    """Raise unless MuJoCo's model of the URDF has Pinocchio's mass, COM and momentum matrix.

    Compared at the neutral posture and at `samples` seeded random joint configurations:
    total mass, whole-body COM and the joint columns of the centroidal momentum matrix
    (MuJoCo's built body by body from its inertias and ``mj_jac``, `_mj_centroidal_map`).
    """
    pin_data = pin_model.createData()
    mj_data = mujoco.MjData(mj_model)
    rng = np.random.default_rng(0)
    lo, hi = pin_model.lowerPositionLimit[BASE_NQ:], pin_model.upperPositionLimit[BASE_NQ:]
    lo, hi = np.where(np.isfinite(lo), lo, -1.0), np.where(np.isfinite(hi), hi, 1.0)
    mass_pin = float(pin.computeTotalMass(pin_model))
    mass_mj = float(np.sum(mj_model.body_mass))
    worst = abs(mass_pin - mass_mj)
    what = "mass"
    for k in range(samples + 1):
        q = pin.neutral(pin_model)
        q[:3] = rng.uniform(-0.5, 0.5, 3) if k else 0.0
        if k:
            q[BASE_NQ:] = rng.uniform(lo, hi)
        com_pin = pin.centerOfMass(pin_model, pin_data, q)
        A_pin = pin.computeCentroidalMap(pin_model, pin_data, q)
        mj_data.qpos[:] = pin_to_mj_qpos(q)
        mujoco.mj_forward(mj_model, mj_data)
        com_mj = mj_data.subtree_com[0].copy()
        A_mj = _mj_centroidal_map(mj_model, mj_data, com_mj)
        for name, err in (
            ("COM", com_pin - com_mj),
            ("centroidal momentum matrix", A_pin[:, 6:] - A_mj[:, 6:]),
        ):
            e = float(np.max(np.abs(err)))
            if e > worst:
                worst, what = e, name
    if worst > DYNAMICS_TOL:
        raise RobotSpecError(
            f"robot spec {spec.spec_path}: MuJoCo's model of {spec.source_path or spec.mjcf_path} "
            "differs from "
            f"Pinocchio's ({what}: {worst:.3g} > {DYNAMICS_TOL:g})"
        )


def _mj_centroidal_map(model: mujoco.MjModel, data: mujoco.MjData, com: FloatArray) -> FloatArray:
    """(6, nv) centroidal momentum matrix (linear; angular about `com`) from MuJoCo's bodies."""
    A = np.zeros((6, model.nv))
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for b in range(1, model.nbody):
        m = float(model.body_mass[b])
        if m == 0.0:
            continue
        c = data.xipos[b]
        mujoco.mj_jac(model, data, jacp, jacr, c, b)
        R = data.ximat[b].reshape(3, 3)
        inertia = R @ np.diag(model.body_inertia[b]) @ R.T
        A[:3] += m * jacp
        A[3:] += m * np.cross(c - com, jacp.T).T + inertia @ jacr
    return A


PITCH_AXIS_MIN = 0.9
"""A pitch role's joint rotates about ``|axis · y| >=`` this in the world at the stance."""


def check_role_axes(robot: Robot) -> None:
    """Raise when a pitch role's joint does not rotate about the lateral axis at the stance.

    The paper's method moves the six roles in the sagittal plane; a joint about another axis
    (Talos' ``arm_left_1_joint``, a yaw about z) would move the robot out of it. The axis is
    the joint's in the world frame at the stance (arms at 0), not in its own frame.
    """
    model = robot.mj_model
    data = mujoco.MjData(model)
    data.qpos[:] = robot.stance_qpos(0.0, 0.0)
    mujoco.mj_kinematics(model, data)
    for role, pair in robot.spec.roles.items():
        for side in ("left", "right"):
            name = getattr(pair, side)
            axis = data.xaxis[model.joint(name).id]
            if abs(float(axis[1])) >= PITCH_AXIS_MIN:
                continue
            shown = ", ".join(f"{v:+.2f}" for v in axis)
            raise RobotSpecError(
                f"robot spec {robot.spec.spec_path}: roles.{role}.{side} names joint {name!r}, "
                f"which rotates about axis [{shown}] in the world at the stance, not the "
                f"lateral axis y (|axis.y| {abs(float(axis[1])):.2f} < {PITCH_AXIS_MIN}): a "
                "pitch role needs a joint about y"
            )


FOOT_MARGIN_M = 0.02
"""A contact point may lie this far outside its foot link's geometry box [m]."""


_BOX_SIGNS = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)


def geom_box_corners(model: mujoco.MjModel, g: int) -> FloatArray:
    """(8, 3) corners of a geom's MuJoCo bounding box (``geom_aabb``) in the geom frame [m]."""
    centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
    return np.asarray(centre + _BOX_SIGNS * half)


def foot_box_m(model: mujoco.MjModel, body: int, skip: set[int]) -> FloatArray | None:
    """(2, 3) lower and upper corner of a body's geoms' bounding box in the body frame [m].

    Every geom of the body (visual or colliding) but those in `skip` counts, by the corners of
    its MuJoCo bounding box (``geom_aabb``); None when the body has no other geom.
    """
    corners = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body or g in skip:
            continue
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, model.geom_quat[g])
        corners.append(model.geom_pos[g] + geom_box_corners(model, g) @ R.reshape(3, 3).T)
    if not corners:
        return None
    pts = np.vstack(corners)
    return np.array([pts.min(axis=0), pts.max(axis=0)])


def check_contacts_on_feet(robot: Robot) -> None:
    """Raise when a contact point lies outside its foot link's geometry (`FOOT_MARGIN_M`).

    A point given in the wrong frame or unit (millimetres, the shank's frame) lands away from
    the foot; the foot's geometry box is the independent evidence of where the foot is.
    """
    model = robot.mj_model
    spheres = {s.geom_id for s in robot.foot.points}
    section = "contacts" if robot.spec.source_path is not None else "sites"
    for sphere in robot.foot.points:
        body = int(model.site_bodyid[sphere.site_id])
        box = foot_box_m(model, body, spheres)
        if box is None:
            logger.debug("foot body %s has no geometry to check contacts against", body)
            continue
        point = model.site_pos[sphere.site_id]
        outside = float(np.max(np.maximum(box[0] - point, point - box[1])))
        if outside > FOOT_MARGIN_M:
            ranges = ", ".join(
                f"{axis} [{lo:+.3f}, {hi:+.3f}]"
                for axis, lo, hi in zip("xyz", box[0], box[1], strict=True)
            )
            raise RobotSpecError(
                f"robot spec {robot.spec.spec_path}: {section}.{sphere.name}.{sphere.side} point "
                f"{np.round(point, 4).tolist()} m lies {outside:.3f} m outside link "
                f"{model.body(body).name!r} (its geometry spans {ranges} m in the link frame; "
                f"allowed {FOOT_MARGIN_M} m)"
            )
