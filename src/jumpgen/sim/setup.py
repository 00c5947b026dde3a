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
from jumpgen.robot import Robot

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

SPHERE_ORDER: tuple[tuple[str, int], ...] = (("toe", 0), ("toe", 1), ("heel", 0), ("heel", 1))
"""Contact spheres in table order: l_toe, r_toe, l_heel, r_heel (site key, side 0=left)."""
SITE_MATCH_TOL_M = 1e-9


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
        sphere_sites: Site names of the contact spheres in `SPHERE_ORDER`.
        sphere_site_ids: MuJoCo site ids of the spheres, (4,).
        is_toe: True for the toe spheres, (4,).
        sphere_of_geom: Sphere index (0-3) of each geom, -1 for other geoms, (ngeom,).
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
    is_toe: npt.NDArray[np.bool_]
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


def _sphere_geom(model: mujoco.MjModel, site_id: int) -> int:
    """Return the colliding sphere geom centred on a site."""
    body = model.site_bodyid[site_id]
    for g in range(model.ngeom):
        if (
            model.geom_bodyid[g] == body
            and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
            and (model.geom_contype[g] or model.geom_conaffinity[g])
            and np.linalg.norm(model.geom_pos[g] - model.site_pos[site_id]) < SITE_MATCH_TOL_M
        ):
            return g
    raise SimulationError(f"site {model.site(site_id).name!r} has no contact sphere")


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
    sites = tuple(
        getattr(robot.spec.sites[key], ("left", "right")[side]) for key, side in SPHERE_ORDER
    )
    site_ids = np.array([model.site(s).id for s in sites], dtype=np.int64)
    sphere_of_geom = np.full(model.ngeom, -1, dtype=np.int64)
    for k, sid in enumerate(site_ids):
        sphere_of_geom[_sphere_geom(model, int(sid))] = k
    act_of_joint = {n: a for a, n in enumerate(names)}
    roles = {
        role: (act_of_joint[pair.left], act_of_joint[pair.right])
        for role, pair in robot.spec.roles.items()
    }
    trunk_joint = model.joint(robot.spec.roles["trunk"].left).id
    return SimModel(
        model=model,
        joint_names=names,
        act_qpos=np.asarray(model.jnt_qposadr[jids], dtype=np.int64),
        act_dof=np.asarray(model.jnt_dofadr[jids], dtype=np.int64),
        kp=kp,
        kv=kv,
        velocity_limits=np.array([robot.spec.velocity_limit(n) for n in names]),
        sphere_sites=sites,
        sphere_site_ids=site_ids,
        is_toe=np.array([key == "toe" for key, _ in SPHERE_ORDER]),
        sphere_of_geom=sphere_of_geom,
        is_ground_geom=np.asarray(model.geom_bodyid == 0),
        radius_m=robot.contact_radius_m,
        root_body=int(model.jnt_bodyid[0]),
        trunk_body=int(model.jnt_bodyid[trunk_joint]),
        role_actuators=roles,
    )
