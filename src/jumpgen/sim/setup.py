"""The simulation model: a copy of the robot's MuJoCo model with the run-time settings.

Everything the stepping loop needs per step is precomputed here as index arrays, so the loop
itself does no name lookups.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.config.params import SimParams
from jumpgen.errors import SimulationError
from jumpgen.robot import FootModel, Robot

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class SimModel:
    """A MuJoCo model ready to run, with the index maps of the recording.

    Attributes:
        model: Copy of `Robot.mj_model` with the timestep and servo gains applied.
        joint_names: Actuated joint names, one per actuator, actuator order.
        act_qpos: qpos address of each actuator's joint, (nu,).
        act_dof: qvel address of each actuator's joint, (nu,).
        kp: Servo stiffness per actuator [N·m/rad], (nu,).
        kv: Servo damping per actuator [N·m·s/rad], (nu,).
        velocity_limits: Velocity limit per actuator from the robot spec [rad/s], (nu,).
        sphere_sites: Site names of the contact spheres, in the foot model's order
            (`jumpgen.robot.FootModel`).
        sphere_site_ids: MuJoCo site ids of the spheres, (n_points,).
        foot: The robot's foot model: each sphere's point name, side and whether it stays on
            the floor on the tiptoe (`jumpgen.robot.FootModel`, the spheres' order).
        sphere_of_geom: Sphere index of each geom, -1 for other geoms, (ngeom,).
        is_ground_geom: True for geoms of the world body (the floor), (ngeom,).
        radius_m: Contact sphere radius [m].
        root_body: Body id of the free-joint body (its subtree is the whole robot).
        trunk_body: Body id moved by the trunk-role joint (its tilt is the trunk tilt).
        role_actuators: Pitch role -> (left, right) actuator index.
    """

    model: mujoco.MjModel
    joint_names: tuple[str, ...]
    act_qpos: IntArray
    act_dof: IntArray
    kp: FloatArray
    kv: FloatArray
    velocity_limits: FloatArray
    sphere_sites: tuple[str, ...]
    sphere_site_ids: IntArray
    foot: FootModel
    sphere_of_geom: IntArray
    is_ground_geom: npt.NDArray[np.bool_]
    radius_m: float
    root_body: int
    trunk_body: int
    role_actuators: dict[str, tuple[int, int]]

    @property
    def timestep_s(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)


def servo_gains(model: mujoco.MjModel, params: SimParams) -> tuple[FloatArray, FloatArray]:
    """Return the stiffness and damping of every actuator [N·m/rad, N·m·s/rad].

    Args:
        model: The MuJoCo model (for the actuator count).
        params: Simulation parameters (one gain pair for every joint).
    """
    kp = np.full(model.nu, params.kp_nm_per_rad)
    kv = np.full(model.nu, params.kv_nms_per_rad)
    return kp, kv


def apply_servo_gains(model: mujoco.MjModel, kp: FloatArray, kv: FloatArray) -> None:
    """Turn every actuator into a PD servo ``kp (ctrl - q) - kv q̇`` (force range untouched).

    Raises:
        SimulationError: An actuator is not a position servo on a hinge joint.
    """
    for a in range(model.nu):
        if model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
            raise SimulationError(f"actuator {model.actuator(a).name!r} does not drive a joint")
        if model.actuator_dyntype[a] != mujoco.mjtDyn.mjDYN_NONE:
            raise SimulationError(f"actuator {model.actuator(a).name!r} has activation dynamics")
    model.actuator_gaintype[:] = mujoco.mjtGain.mjGAIN_FIXED
    model.actuator_biastype[:] = mujoco.mjtBias.mjBIAS_AFFINE
    model.actuator_gainprm[:, :] = 0.0
    model.actuator_biasprm[:, :] = 0.0
    model.actuator_gainprm[:, 0] = kp
    model.actuator_biasprm[:, 1] = -kp
    model.actuator_biasprm[:, 2] = -kv
    model.actuator_ctrllimited[:] = 0


def build_sim_model(robot: Robot, params: SimParams) -> SimModel:
    """Copy the robot's MuJoCo model and apply the timestep and servo gains.

    Args:
        robot: The loaded robot.
        params: Simulation parameters.

    Returns:
        The model with its precomputed index maps.

    Raises:
        SimulationError: The model does not fit (an actuator is not a joint servo ...).
    """
    model = copy.deepcopy(robot.mj_model)
    model.opt.timestep = params.timestep_s
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    kp, kv = servo_gains(model, params)
    apply_servo_gains(model, kp, kv)
    jids = model.actuator_trnid[:, 0]
    names = tuple(model.joint(int(j)).name for j in jids)
    spheres = robot.foot.points  # the copied model keeps every id
    sphere_of_geom = np.full(model.ngeom, -1, dtype=np.int64)
    for k, sphere in enumerate(spheres):
        sphere_of_geom[sphere.geom_id] = k
    act_of_joint = {n: a for a, n in enumerate(names)}
    roles = {
        role: (act_of_joint[pair.left], act_of_joint[pair.right])
        for role, pair in robot.spec.roles.items()
    }
    # the trunk tilt: the body the trunk pitch joint moves, or the base itself on a robot
    # without one (its torso is rigid with the pelvis)
    trunk = robot.spec.roles.get("trunk")
    trunk_body = int(model.jnt_bodyid[0 if trunk is None else model.joint(trunk.left).id])
    return SimModel(
        model=model,
        joint_names=names,
        act_qpos=np.asarray(model.jnt_qposadr[jids], dtype=np.int64),
        act_dof=np.asarray(model.jnt_dofadr[jids], dtype=np.int64),
        kp=kp,
        kv=kv,
        velocity_limits=robot.velocity_limits_rad_s[[robot.joint_index(n) for n in names]],
        sphere_sites=tuple(sphere.site for sphere in spheres),
        sphere_site_ids=np.array([sphere.site_id for sphere in spheres], dtype=np.int64),
        foot=robot.foot,
        sphere_of_geom=sphere_of_geom,
        is_ground_geom=np.asarray(model.geom_bodyid == 0),
        radius_m=robot.contact_radius_m,
        root_body=int(model.jnt_bodyid[0]),
        trunk_body=trunk_body,
        role_actuators=roles,
    )
