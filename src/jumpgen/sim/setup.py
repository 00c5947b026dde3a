"""The simulation model: a copy of the robot's MuJoCo model with the run-time settings.

Everything the stepping loop needs per step is precomputed here as index arrays, so the loop
itself does no name lookups.
"""

from __future__ import annotations

import copy
import logging
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.config.params import SimParams
from jumpgen.errors import SimulationError
from jumpgen.robot import FootModel, Robot
from jumpgen.robot.trunk import trunk_body_id
from jumpgen.vocabulary import Role

logger = logging.getLogger(__name__)
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
#: ``Δt kv / M_jj`` below which a joint's sampled damping is stable (explicit Euler on a
#: damped inertia: ``|1 − Δt kv / M| < 1``).
SAMPLED_STABILITY_LIMIT = 2.0
#: The joints whose servo damping is sampled (`damping_control`): the leg's pitch joints, which
#: carry the load between the floor and the body (their damping integrated implicitly makes
#: the contact forces of MuJoCo's solver assume an acceleration the step does not take). The
#: light roll, yaw and arm joints keep MuJoCo's implicit damping: sampled, a shoulder yaw of
#: 0.014 kg·m² with kv = 100 N·m·s/rad at 0.5 ms (``Δt kv / M`` = 3.5 > 2) is unstable.
SAMPLED_DAMPING_ROLES: tuple[Role, ...] = (Role.HIP, Role.KNEE, Role.ANKLE)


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
        sampled_damping: Per actuator, whether its servo damping is left out of the actuator
            (MuJoCo would integrate it implicitly) and applied by the stepping loop from the
            velocity of each physics step (`damping_control`), (nu,); the leg's pitch joints
            (`SAMPLED_DAMPING_ROLES`) when sampled, none otherwise.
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
    sampled_damping: npt.NDArray[np.bool_]

    @cached_property
    def sampled_gain(self) -> FloatArray:
        """``kv / kp`` on the actuators of `sampled_damping`, 0 elsewhere [s], (nu,)."""
        return np.asarray(np.where(self.sampled_damping, self.kv / self.kp, 0.0))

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


def apply_servo_gains(
    model: mujoco.MjModel,
    kp: FloatArray,
    kv: FloatArray,
    sampled_damping: npt.NDArray[np.bool_] | None = None,
) -> None:
    """Turn every actuator into a PD servo ``kp (ctrl - q) - kv q̇`` (force range untouched).

    The actuators marked in ``sampled_damping`` are ``kp (ctrl - q)`` only: the stepping loop
    folds ``- kv q̇`` of the step's own state into ``ctrl`` (`damping_control`), so MuJoCo's
    implicitfast step has no damping of theirs to integrate implicitly.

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
    sampled = np.zeros(model.nu, dtype=bool) if sampled_damping is None else sampled_damping
    model.actuator_biasprm[:, 2] = np.where(sampled, 0.0, -kv)
    model.actuator_ctrllimited[:] = 0


def damping_control(sm: SimModel, ctrl: FloatArray, qvel: FloatArray) -> FloatArray:
    """The actuator controls of one physics step with the servos' damping folded in.

    ``ctrl - (kv / kp) q̇`` on the actuators of `SimModel.sampled_damping` gives their
    ``kp (ctrl - q) - kv q̇`` with ``q̇`` the step's velocity; the others' ``ctrl`` unchanged.

    Args:
        sm: The simulation model.
        ctrl: The step's controls (`jumpgen.sim.servo_targets.servo_controls`), (nu,).
        qvel: MuJoCo's qvel at the step, (nv,).
    """
    return np.asarray(ctrl - sm.sampled_gain * qvel[sm.act_dof])


def _sampled_actuators(
    model: mujoco.MjModel, roles: dict[str, tuple[int, int]], kv: FloatArray
) -> npt.NDArray[np.bool_]:
    """The leg pitch actuators (`SAMPLED_DAMPING_ROLES`) if all are stable sampled, else none.

    A damping applied from the step's velocity is stable for ``Δt kv / M_jj < 2``
    (`SAMPLED_STABILITY_LIMIT`, ``M_jj`` the joint's diagonal mass-matrix entry at the model's
    reference pose); a leg with one joint beyond it keeps MuJoCo's implicit damping on all of
    them (logged), since the feet carry the planned load only with the whole chain sampled.
    """
    acts = [a for role in SAMPLED_DAMPING_ROLES for a in roles.get(role.value, ())]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sampled = np.zeros(model.nu, dtype=bool)
    ratios = []
    for a in acts:
        dof = int(model.jnt_dofadr[model.actuator_trnid[a, 0]])
        unit, out = np.zeros(model.nv), np.zeros(model.nv)
        unit[dof] = 1.0
        mujoco.mj_mulM(model, data, out, unit)
        ratios.append(model.opt.timestep * kv[a] / out[dof])
    if ratios and max(ratios) < SAMPLED_STABILITY_LIMIT:
        sampled[acts] = True
    elif ratios:
        worst = acts[int(np.argmax(ratios))]
        logger.info(
            "servo damping stays implicit: sampled, %s would be unstable (dt kv / M = %.2f)",
            model.actuator(worst).name,
            max(ratios),
        )
    return sampled


def restore_implicit_damping(sm: SimModel) -> None:
    """Give the sampled actuators their damping back (``- kv q̇``, integrated implicitly).

    Called at the plan's take-off: in flight the free foot's ankle (0.026 kg·m² on the
    built-in robot, ``Δt kv / M`` = 1.9) rings with a sampled damping, and no contact law is
    left to honour.
    """
    sampled = sm.sampled_damping
    sm.model.actuator_biasprm[sampled, 2] = -sm.kv[sampled]


def build_sim_model(robot: Robot, params: SimParams, sampled_damping: bool = False) -> SimModel:
    """Copy the robot's MuJoCo model and apply the timestep and servo gains.

    Args:
        robot: The loaded robot.
        params: Simulation parameters.
        sampled_damping: Apply the leg pitch servos' damping from each step's velocity
            (`damping_control`) instead of MuJoCo's implicit integration
            (`jumpgen.sim.run.servo_damping_sampled` resolves ``params.servo_damping``).

    Returns:
        The model with its precomputed index maps.

    Raises:
        SimulationError: The model does not fit (an actuator is not a joint servo ...).
    """
    model = copy.deepcopy(robot.mj_model)
    model.opt.timestep = params.timestep_s
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    kp, kv = servo_gains(model, params)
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
    trunk_body = trunk_body_id(model, robot.spec)  # the trunk tilt's body (jumpgen.robot.trunk)
    sampled = _sampled_actuators(model, roles, kv) if sampled_damping else np.zeros(model.nu, bool)
    apply_servo_gains(model, kp, kv, sampled)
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
        sampled_damping=sampled,
    )
