"""`Robot`: the MuJoCo and Pinocchio models of one MJCF, with its spec and derived data."""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from types import MappingProxyType

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin
from scipy.optimize import brentq

from jumpgen.errors import RobotSpecError
from jumpgen.robot.contacts import ContactSphere, contact_spheres
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.robot.roles import apply_roles, role_joint_indices, role_matrix
from jumpgen.robot.spec import ROLES, SITES, RobotSpec, SidePair, load_spec

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
BASE_NQ = 7
BASE_NV = 6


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
        contact_spheres: The four foot contact spheres (l_toe, r_toe, l_heel, r_heel).
        contact_radius_m: Radius of the contact spheres at the toe/heel sites [m].
        site_frame_ids: ``"toe"`` / ``"heel"`` -> Pinocchio frame ids (left, right).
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
    contact_spheres: tuple[ContactSphere, ...]
    contact_radius_m: float
    site_frame_ids: Mapping[str, tuple[int, int]]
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
        """Return the (4, 3) world positions of l_toe, r_toe, l_heel, r_heel site frames."""
        data = self.pin_model.createData()
        pin.framesForwardKinematics(self.pin_model, data, np.asarray(q, dtype=float))
        ids = [*self.site_frame_ids["toe"], *self.site_frame_ids["heel"]]
        return np.array([data.oMf[i].translation for i in ids])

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


def _load_mujoco(spec: RobotSpec) -> mujoco.MjModel:
    try:
        model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    except ValueError as exc:
        raise RobotSpecError(f"MJCF {spec.mjcf_path}: {str(exc).strip()}") from None
    if model.njnt == 0 or model.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE:
        raise RobotSpecError(
            f"MJCF {spec.mjcf_path}: the base body needs a <freejoint/> as the first joint"
        )
    return model


def _load_pinocchio(spec: RobotSpec, joint_names: tuple[str, ...]) -> pin.Model:
    # The MJCF <freejoint> becomes a JointModelFreeFlyer; passing a root joint would add a
    # second one on top of it, so the one-argument form is the right call. A URDF (or a
    # maker's MJCF without a free joint) has no base joint: Pinocchio adds the free flyer.
    # A maker's model is loaded from the maker's file itself, not from its conversion.
    source = spec.source_path
    try:
        if source is not None and source.suffix.lower() == ".urdf":
            model = pin.buildModelFromUrdf(str(source), pin.JointModelFreeFlyer())
        else:
            model = pin.buildModelFromMJCF(str(source or spec.mjcf_path))
            if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
                model = pin.buildModelFromMJCFAndRootJoint(
                    str(source), pin.JointModelFreeFlyer(), "root"
                )
    except (RuntimeError, ValueError) as exc:
        raise RobotSpecError(
            f"robot spec {spec.spec_path}: Pinocchio cannot load {source or spec.mjcf_path}: "
            f"{str(exc).strip()}"
        ) from None
    if model.nq != BASE_NQ + len(joint_names) or model.nv != BASE_NV + len(joint_names):
        raise RobotSpecError(
            f"MJCF {spec.mjcf_path}: Pinocchio sees nq={model.nq}, "
            f"nv={model.nv}; expected a free flyer plus {len(joint_names)} "
            "one-DOF joints"
        )
    pin_names = tuple(model.names[2:])
    if pin_names != joint_names:
        raise RobotSpecError(
            f"MJCF {spec.mjcf_path}: Pinocchio joint order {pin_names} "
            f"differs from MuJoCo's {joint_names}"
        )
    return model


def _site_frame(pin_model: pin.Model, mj_model: mujoco.MjModel, site: str) -> int:
    """Return the Pinocchio frame id of an MJCF site, adding the frame if the parser did not."""
    if pin_model.existFrame(site):
        return int(pin_model.getFrameId(site))
    sid = mj_model.site(site).id
    body = mj_model.body(int(mj_model.site_bodyid[sid])).name
    parent = pin_model.frames[pin_model.getFrameId(body)]
    placement = parent.placement * pin.SE3(np.eye(3), mj_model.site_pos[sid].copy())
    logger.debug("adding Pinocchio frame for site %s on body %s", site, body)
    return int(
        pin_model.addFrame(pin.Frame(site, parent.parentJoint, placement, pin.FrameType.OP_FRAME))
    )


def _torque_limits(spec: RobotSpec, model: mujoco.MjModel, joints: tuple[str, ...]) -> FloatArray:
    """Per joint, the servo's force range bound [N·m]; the spec's overrides set it first."""
    limits = np.full(len(joints), np.inf)
    for a in range(model.nu):
        jid = int(model.actuator_trnid[a, 0])
        name = model.joint(jid).name
        if name in spec.torque_nm:  # the simulation uses this very model: one limit
            model.actuator_forcelimited[a] = 1
            model.actuator_forcerange[a] = (-spec.torque_nm[name], spec.torque_nm[name])
        if name in joints and model.actuator_forcelimited[a]:
            limits[joints.index(name)] = float(np.max(np.abs(model.actuator_forcerange[a])))
    missing = [n for n, t in zip(joints, limits, strict=True) if not np.isfinite(t)]
    if missing:
        raise RobotSpecError(
            f"MJCF {spec.mjcf_path}: joints without a force-limited actuator: {', '.join(missing)}"
        )
    return limits


def robot_from_spec(spec: RobotSpec) -> Robot:
    """Build a `Robot` from a validated spec.

    Both models come from `spec.mjcf_path`, or, for a URDF spec, Pinocchio from the URDF and
    MuJoCo from its conversion, checked to agree (`check_same_dynamics`); a URDF spec's
    ``stance.ankle = "flat"`` is solved here (`flat_ankle_rad`).
    """
    mj_model = _load_mujoco(spec)
    joints = tuple(mj_model.joint(i).name for i in range(1, mj_model.njnt))
    pin_model = _load_pinocchio(spec, joints)
    if spec.source_path is not None:
        check_same_dynamics(spec, pin_model, mj_model)
    site_ids = {
        key: (
            _site_frame(pin_model, mj_model, spec.sites[key].left),
            _site_frame(pin_model, mj_model, spec.sites[key].right),
        )
        for key in SITES
    }
    indices = role_joint_indices(spec.roles, joints)
    ranges = np.array(mj_model.jnt_range[1:], dtype=float)
    velocities = np.array([spec.velocity_limit(n) for n in joints])
    spheres = contact_spheres(spec, mj_model)
    robot = Robot(
        spec=spec,
        mj_model=mj_model,
        pin_model=pin_model,
        joint_names=joints,
        joint_ranges_rad=ranges,
        torque_limits_nm=_torque_limits(spec, mj_model, joints),
        velocity_limits_rad_s=velocities,
        mass_kg=float(pin.computeTotalMass(pin_model)),
        contact_spheres=spheres,
        contact_radius_m=spheres[0].radius_m,
        site_frame_ids=MappingProxyType(site_ids),
        role_indices=indices,
        role_matrix=role_matrix(indices, len(joints)),
        role_joint_names=MappingProxyType({role: spec.role_joints(role) for role in ROLES}),
        role_velocity_limits_rad_s=np.array(
            [velocities[list(idx)].min() if idx else np.inf for idx in indices]
        ),
        role_ranges_rad=np.array(
            [
                [ranges[list(idx), 0].max(), ranges[list(idx), 1].min()]
                if idx
                else [-np.inf, np.inf]
                for idx in indices
            ]
        ),
    )
    check_contacts_on_feet(robot)
    robot = _with_flat_stance(robot)
    logger.info(
        "loaded robot %s: %d joints, %.3f kg from %s",
        spec.name,
        robot.dof,
        robot.mass_kg,
        spec.mjcf_path,
    )
    return robot


DYNAMICS_TOL = 1e-9
"""Largest difference allowed between the MuJoCo and Pinocchio models of one URDF [SI]."""
FLAT_TOL_M = 1e-6
"""Soles count as flat when toe and heel points differ in height by at most this [m]."""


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
            f"robot spec {spec.spec_path}: MuJoCo's model of {spec.source_path} differs from "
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


def _sole_tilt_m(robot: Robot, ankle_rad: float, side: int) -> float:
    """Toe minus heel height [m] of one foot in the stance with the given ankle pitch."""
    st = dict(robot.spec.stance, ankle=ankle_rad)
    roles = np.array([0.0, 0.0, st["trunk"], st["hip"], st["knee"], st["ankle"]])
    q = pin.neutral(robot.pin_model)
    q[BASE_NQ:] = apply_roles(np.zeros(robot.dof), roles, robot.role_indices)
    pts = robot.contact_points_world(q)
    return float(pts[side, 2] - pts[2 + side, 2])


def flat_ankle_rad(robot: Robot) -> float:
    """The ankle pitch [rad] at which the stance's toe and heel points are at one height.

    Raises:
        RobotSpecError: No ankle angle within the ankle's range makes the left sole flat.
    """
    lo, hi = robot.role_ranges_rad[ROLES.index("ankle")]
    grid = np.linspace(lo, hi, 41)
    f = np.array([_sole_tilt_m(robot, a, 0) for a in grid])
    sign = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
    if sign.size == 0:
        raise RobotSpecError(
            f'robot spec {robot.spec.spec_path}: stance.ankle = "flat": no ankle pitch in '
            f"[{lo:.3f}, {hi:.3f}] rad levels the sole with hip {robot.spec.stance['hip']:g}, "
            f"knee {robot.spec.stance['knee']:g} rad"
        )
    i = int(sign[np.argmin(np.abs(grid[sign]))])
    return float(brentq(lambda a: _sole_tilt_m(robot, a, 0), grid[i], grid[i + 1], xtol=1e-12))


FOOT_MARGIN_M = 0.02
"""A contact point may lie this far outside its foot link's geometry box [m]."""


def foot_box_m(model: mujoco.MjModel, body: int, skip: set[int]) -> FloatArray | None:
    """(2, 3) lower and upper corner of a body's geoms' bounding box in the body frame [m].

    Every geom of the body (visual or colliding) but those in `skip` counts, by the corners of
    its MuJoCo bounding box (``geom_aabb``); None when the body has no other geom.
    """
    corners = []
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body or g in skip:
            continue
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, model.geom_quat[g])
        local = centre + signs * half
        corners.append(model.geom_pos[g] + local @ R.reshape(3, 3).T)
    if not corners:
        return None
    pts = np.vstack(corners)
    return np.array([pts.min(axis=0), pts.max(axis=0)])


def check_contacts_on_feet(robot: Robot) -> None:
    """Raise when a toe/heel point lies outside its foot link's geometry (`FOOT_MARGIN_M`).

    A point given in the wrong frame or unit (millimetres, the shank's frame) lands away from
    the foot; the foot's geometry box is the independent evidence of where the foot is.
    """
    model = robot.mj_model
    spheres = {s.geom_id for s in robot.contact_spheres}
    section = "contacts" if robot.spec.source_path is not None else "sites"
    for sphere in robot.contact_spheres:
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
                f"robot spec {robot.spec.spec_path}: {section}.{sphere.key}.{sphere.side} point "
                f"{np.round(point, 4).tolist()} m lies {outside:.3f} m outside link "
                f"{model.body(body).name!r} (its geometry spans {ranges} m in the link frame; "
                f"allowed {FOOT_MARGIN_M} m)"
            )


def _with_flat_stance(robot: Robot) -> Robot:
    """`robot` with the stance ankle solved (if the spec asks) and its soles checked flat."""
    spec = robot.spec
    if spec.stance_flat_ankle:
        stance = MappingProxyType(dict(spec.stance, ankle=flat_ankle_rad(robot)))
        spec = dataclasses.replace(spec, stance=stance)
        robot = dataclasses.replace(robot, spec=spec)
    for side, name in ((0, "left"), (1, "right")):
        tilt = _sole_tilt_m(robot, spec.stance["ankle"], side)
        if abs(tilt) > FLAT_TOL_M:
            raise RobotSpecError(
                f"robot spec {spec.spec_path}: in the stance the {name} toe is {tilt:+.4f} m "
                'above the heel; set stance.ankle = "flat" to solve the ankle for flat soles'
            )
    return robot


def load_robot(path: str | Path | None = None) -> Robot:
    """Load a robot from its spec TOML; ``None`` loads the built-in WATHLETE-class humanoid.

    Raises:
        RobotSpecError: The spec or its MJCF is missing, malformed or inconsistent.
    """
    return robot_from_spec(load_spec(path))


__all__ = ["ROLES", "Robot", "SidePair", "load_robot", "robot_from_spec"]
