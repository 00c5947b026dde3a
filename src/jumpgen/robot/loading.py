"""Loading a robot: its spec, MuJoCo's and Pinocchio's models of it, checked and solved."""

from __future__ import annotations

import logging
from pathlib import Path
from types import MappingProxyType

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from jumpgen.errors import RobotSpecError
from jumpgen.robot.checks import check_contacts_on_feet, check_role_axes, check_same_dynamics
from jumpgen.robot.foot import FootModel, foot_model
from jumpgen.robot.model import BASE_NQ, BASE_NV, Robot
from jumpgen.robot.packages import is_urdf
from jumpgen.robot.pinocchio_model import pinocchio_joint_names, pinocchio_model
from jumpgen.robot.roles import role_joint_indices, role_matrix
from jumpgen.robot.spec import ROLES, SIDES, RobotSpec, load_spec
from jumpgen.robot.stance import solved_stance

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]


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
    # A maker's model is loaded from the maker's file itself, not from its conversion.
    source = spec.source_path
    try:
        model = pinocchio_model(source or spec.mjcf_path, spec.repairs)
    except RobotSpecError as exc:
        raise RobotSpecError(f"robot spec {spec.spec_path}: {exc}") from None
    if model.nq != BASE_NQ + len(joint_names) or model.nv != BASE_NV + len(joint_names):
        odd = [
            f"{model.names[j]!r} ({model.joints[j].shortname()}: {model.joints[j].nq} "
            f"coordinates, {model.joints[j].nv} velocities)"
            for j in range(2, model.njoints)
            if model.joints[j].nq != 1 or model.joints[j].nv != 1
        ]
        what = "joints " + ", ".join(odd) if odd else f"nq={model.nq}, nv={model.nv}"
        raise RobotSpecError(
            f"robot spec {spec.spec_path}: {source or spec.mjcf_path}: Pinocchio sees {what}; "
            f"jumpgen needs a free base plus one-coordinate hinge joints ({len(joint_names)} "
            "in MuJoCo's model)"
        )
    _check_joint_names(spec, pinocchio_joint_names(model), joint_names)
    return model


def _check_joint_names(
    spec: RobotSpec, pin_names: tuple[str, ...], mj_names: tuple[str, ...]
) -> None:
    """Raise unless both models have the same joints, by name, in one order.

    The converter orders MuJoCo's joints as Pinocchio's (`jumpgen.robot.model_import`), so
    a joint vector means the same joints in both; this checks it, naming the joints.
    """
    if pin_names == mj_names:
        return
    only_pin = sorted(set(pin_names) - set(mj_names))
    only_mj = sorted(set(mj_names) - set(pin_names))
    if only_pin or only_mj:
        what = (
            f"joints only in Pinocchio's model: {', '.join(only_pin) or 'none'}; only in "
            f"MuJoCo's: {', '.join(only_mj) or 'none'}"
        )
    else:
        first = next(i for i, (a, b) in enumerate(zip(pin_names, mj_names, strict=True)) if a != b)
        what = (
            f"the same joints in another order (at index {first}: Pinocchio "
            f"{pin_names[first]!r}, MuJoCo {mj_names[first]!r}); convert the model again "
            "(remove the cached conversion)"
        )
    raise RobotSpecError(
        f"robot spec {spec.spec_path}: MJCF {spec.mjcf_path} and Pinocchio's model of "
        f"{spec.source_path or spec.mjcf_path} differ: {what}"
    )


def _scale_masses(scale: float, mj_model: mujoco.MjModel, pin_model: pin.Model) -> None:
    """Multiply every body's mass and rotational inertia by `scale` in both models.

    The COM of each body (and so the whole-body COM) stays where the model file puts it.
    MuJoCo's constants derived from the masses (subtree masses, the constraint solver's
    inverse weights, the actuators' reference accelerations) are recomputed (``mj_setConst``)
    as if the model had been compiled with these masses.
    """
    mj_model.body_mass[:] *= scale
    mj_model.body_inertia[:] *= scale
    mujoco.mj_setConst(mj_model, mujoco.MjData(mj_model))
    for i in range(1, pin_model.njoints):
        inertia = pin_model.inertias[i]
        pin_model.inertias[i] = pin.Inertia(
            scale * inertia.mass, inertia.lever.copy(), scale * inertia.inertia
        )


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


def _pivot_frame(
    spec: RobotSpec, pin_model: pin.Model, foot: FootModel, side: str, site_ids: list[int]
) -> int:
    """The Pinocchio frame of one foot's tiptoe pivot: the mean of its tiptoe points.

    With one tiptoe point it is that point's site frame itself; otherwise a frame is added at
    the points' mean (on their common joint, in the first point's orientation).

    Raises:
        RobotSpecError: The tiptoe points of the foot are on different joints.
    """
    stays = [
        f
        for p, f in zip(foot.points, site_ids, strict=True)
        if p.side == side and p.stays_on_tiptoe
    ]
    if len(stays) == 1:
        return stays[0]
    frames = [pin_model.frames[f] for f in stays]
    if len({f.parentJoint for f in frames}) != 1:
        raise RobotSpecError(
            f"robot spec {spec.spec_path}: the {side} foot's points with on_tiptoe = true "
            f"({', '.join(f.name for f in frames)}) are on different links; the tiptoe pivot "
            "(their mean) must move with one link"
        )
    mean = np.mean([f.placement.translation for f in frames], axis=0)
    placement = pin.SE3(frames[0].placement.rotation.copy(), mean)
    name = f"{side}_tiptoe_pivot"
    frame = pin.Frame(name, frames[0].parentJoint, placement, pin.FrameType.OP_FRAME)
    return int(pin_model.addFrame(frame))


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


def _joint_ranges(
    spec: RobotSpec, mj_model: mujoco.MjModel, pin_model: pin.Model, joints: tuple[str, ...]
) -> FloatArray:
    """(n, 2) per joint its range [rad]: the spec's override, else the model's, else ±inf.

    A joint the model leaves unlimited (MJCF ``limited="false"`` or no ``range``, URDF
    ``continuous``) has ``[-inf, inf]``; the spec's ``limits.range_rad`` sets a range in
    both models (MuJoCo then enforces it in the simulation), so the two agree.
    """
    ranges = np.tile([-np.inf, np.inf], (len(joints), 1))
    for i, name in enumerate(joints):
        jid = int(mj_model.joint(name).id)
        if name in spec.range_rad:
            mj_model.jnt_limited[jid] = 1
            mj_model.jnt_range[jid] = spec.range_rad[name]
        if mj_model.jnt_limited[jid]:
            ranges[i] = mj_model.jnt_range[jid]
    pin_model.lowerPositionLimit[BASE_NQ:] = ranges[:, 0]
    pin_model.upperPositionLimit[BASE_NQ:] = ranges[:, 1]
    return ranges


def _check_role_ranges(spec: RobotSpec, joints: tuple[str, ...], ranges: FloatArray) -> None:
    """Raise unless every joint of a pitch role has a range (the method plans within it)."""
    for role in ROLES:
        for name in spec.role_joints(role):
            lo, hi = ranges[joints.index(name)]
            if np.isfinite(lo) and np.isfinite(hi) and lo < hi:
                continue
            source = spec.source_path or spec.mjcf_path
            model = (
                "is continuous in the URDF"
                if is_urdf(source)
                else ('has limited="false" or no range in the MJCF')
            )
            why = (
                f"has no range (it {model} {source.name})"
                if not (np.isfinite(lo) or np.isfinite(hi))
                else f"has the range [{lo:g}, {hi:g}] rad"
            )
            raise RobotSpecError(
                f"robot spec {spec.spec_path}: joint {name!r} (the {role} pitch) {why}; the "
                f"method plans every pitch joint within its range: give one in the spec, "
                f"limits.range_rad = {{ {name} = [lower, upper] }} [rad]"
            )


def robot_from_spec(spec: RobotSpec) -> Robot:
    """Build a `Robot` from a validated spec.

    Both models come from `spec.mjcf_path`, or, for a URDF spec, Pinocchio from the URDF and
    MuJoCo from its conversion, checked to agree (`check_same_dynamics`); a URDF spec's
    stance asked for by the spec is solved here (`jumpgen.robot.stance.solved_stance`).
    """
    mj_model = _load_mujoco(spec)
    joints = tuple(mj_model.joint(i).name for i in range(1, mj_model.njnt))
    pin_model = _load_pinocchio(spec, joints)
    ranges = _joint_ranges(spec, mj_model, pin_model, joints)
    _check_role_ranges(spec, joints, ranges)
    if spec.mass_scale != 1.0:
        _scale_masses(spec.mass_scale, mj_model, pin_model)
    if spec.source_path is not None or spec.mass_scale != 1.0:
        check_same_dynamics(spec, pin_model, mj_model)
    foot = foot_model(spec, mj_model)
    point_frames = [_site_frame(pin_model, mj_model, p.site) for p in foot.points]
    site_ids = {
        name: (point_frames[foot.index(name, "left")], point_frames[foot.index(name, "right")])
        for name in foot.names
    }
    pivots = tuple(_pivot_frame(spec, pin_model, foot, side, point_frames) for side in SIDES)
    indices = role_joint_indices(spec.roles, joints)
    velocities = np.array([spec.velocity_limit(n) for n in joints])
    robot = Robot(
        spec=spec,
        mj_model=mj_model,
        pin_model=pin_model,
        joint_names=joints,
        joint_ranges_rad=ranges,
        torque_limits_nm=_torque_limits(spec, mj_model, joints),
        velocity_limits_rad_s=velocities,
        mass_kg=float(pin.computeTotalMass(pin_model)),
        foot=foot,
        contact_radius_m=foot.radius_m,
        site_frame_ids=MappingProxyType(site_ids),
        point_frame_ids=tuple(point_frames),
        pivot_frame_ids=(pivots[0], pivots[1]),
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
    robot = solved_stance(robot)
    check_role_axes(robot)
    logger.info(
        "loaded robot %s: %d joints, %.3f kg from %s",
        spec.name,
        robot.dof,
        robot.mass_kg,
        spec.mjcf_path,
    )
    return robot


def load_robot(path: str | Path | None = None) -> Robot:
    """Load a robot from its spec TOML; ``None`` loads the built-in WATHLETE-class humanoid.

    Raises:
        RobotSpecError: The spec or its MJCF is missing, malformed or inconsistent.
    """
    return robot_from_spec(load_spec(path))


__all__ = ["load_robot", "robot_from_spec"]
