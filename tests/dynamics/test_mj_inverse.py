"""The plan's inverse dynamics against MuJoCo's, a second library, sample by sample.

`dynamics.contact_dynamics.plan_dynamics` computes the contact forces and joint torques of a
plan with Pinocchio (centroidal wrench, RNEA, frame Jacobians). Here MuJoCo recomputes the
same equations from the plan's own ``(q, v, a)`` of the No Swing jump (the shared `no_swing`
plan, every sample of the ground phase and the flight):

* the plan's state in MuJoCo's conventions (`jumpgen.robot.freejoint`): the quaternion
  reordered, the base linear velocity from Pinocchio's local frame to the world,
  ``ṗ = R v_lin``, and so its acceleration ``p̈ = R (a_lin + ω × v_lin)`` (Pinocchio's
  free-flyer ``a`` is the derivative of the local velocity; MuJoCo's ``qacc`` of the world
  one); the angular parts are local in both;
* constraints (contacts, joint limits) and joint damping disabled, so that `mj_inverse` gives
  ``qfrc_inverse = M q̈ + c`` (armature included, as in Pinocchio's RNEA);
* the contact Jacobians from `mujoco.mj_jac` at each loaded point, the sphere's lowest point
  (its site minus one radius in z), where the plan applies its force.

Then ``M q̈ + c = Sᵀτ + Σ Jcᵀ f + (base residual)``: the joint rows must equal the plan's
τ + Σ Jcᵀ f, and the free joint's rows are the whole body's Newton-Euler equations, i.e. the
wrench the floor must provide, ``m (a_G + g)`` and its moment, which the plan's forces plus its
reported wrench error must equal.

Tolerance: both libraries evaluate the same equations of the same MJCF in double precision;
measured, they agree to 3e-13 N·m on the joints (torques up to 142 N·m) and 8e-13 N on the
forces (body weight 589 N). `TORQUE_TOL_NM` and `FORCE_TOL_N` are four orders above that and
far below what a modelling or convention slip costs: the armature (0.02 kg·m² at hundreds of
rad/s²) or the joint damping (0.1 N·m·s/rad at up to 15 rad/s) are N·m, and the free-joint
velocities left unconverted move the joint torques by up to 33 N·m (checked below).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
import pytest

from jumpgen.dynamics.contact_dynamics import contact_points
from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.robot import Robot, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.robot.freejoint import quat_xyzw_to_matrix

FloatArray = npt.NDArray[np.float64]
TORQUE_TOL_NM = 1e-8
"""Largest joint-torque difference allowed between the plan and MuJoCo [N·m]."""
FORCE_TOL_N = 1e-8
"""Largest force [N] (and moment [N·m]) difference allowed in the whole-body wrench."""
CONVENTION_EFFECT_NM = 1.0
"""The free-joint conversion must matter by more than this somewhere in the plan [N·m]."""

pytestmark = pytest.mark.slow  # the shared plan (8 s) and 2366 MuJoCo inverse dynamics (3 s)


@dataclass(frozen=True)
class MujocoInverse:
    """MuJoCo's inverse dynamics of every sample of a plan.

    Attributes:
        generalized_n: (n, nv) ``M q̈ + c`` (constraints and damping off), MuJoCo's
            coordinates (free joint: world force, local moment about the base origin).
        contact_generalized_n: (n, nv) ``Σ Jcᵀ f`` of the plan's forces at the loaded points.
        contact_points_world_m: (n, n_points, 3) each point's sphere bottom (MuJoCo) [m].
        com_world_m: (n, 3) the whole-body COM (MuJoCo's subtree COM of the base) [m].
        base_world_m: (n, 3) the base origin (MuJoCo's body position) [m].
        base_rotation: (n, 3, 3) the base orientation, base to world.
        unconverted_n: (n, nv) ``M q̈ + c`` with Pinocchio's ``v`` and ``a`` passed as they are.
    """

    generalized_n: FloatArray
    contact_generalized_n: FloatArray
    contact_points_world_m: FloatArray
    com_world_m: FloatArray
    base_world_m: FloatArray
    base_rotation: FloatArray
    unconverted_n: FloatArray


def _mj_qacc(q: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray:
    """MuJoCo's ``qacc`` of a Pinocchio ``(q, v, a)``: ``p̈ = R (a_lin + ω × v_lin)``."""
    out = np.array(a, dtype=float, copy=True)
    out[0:3] = quat_xyzw_to_matrix(q[3:7]) @ (a[0:3] + np.cross(v[3:6], v[0:3]))
    return out


def mujoco_inverse(robot: Robot, jump: PlannedJump) -> MujocoInverse:
    """MuJoCo's inverse dynamics of the plan's samples, with the plan's contact forces."""
    model = mujoco.MjModel.from_xml_path(str(robot.spec.mjcf_path))
    model.opt.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONSTRAINT | mujoco.mjtDisableBit.mjDSBL_DAMPER
    )
    data = mujoco.MjData(model)
    tr, dyn = jump.trajectory, jump.dynamics
    points = contact_points(robot)
    sites = [model.site(p.name).id for p in points]
    n, nv = len(tr.t), model.nv
    gen, contact, unconverted = np.zeros((n, nv)), np.zeros((n, nv)), np.zeros((n, nv))
    where = np.zeros((n, len(points), 3))
    com, base, rot = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3, 3))
    jac = np.zeros((3, nv))
    for k in range(n):
        q, v, a = tr.q[k], tr.v[k], tr.a[k]
        data.qpos[:], data.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
        data.qacc[:] = _mj_qacc(q, v, a)
        mujoco.mj_inverse(model, data)
        gen[k] = data.qfrc_inverse
        com[k], base[k] = data.subtree_com[1], data.xpos[1]
        rot[k] = data.xmat[1].reshape(3, 3)
        for i, sid in enumerate(sites):
            where[k, i] = data.site_xpos[sid] - [0.0, 0.0, robot.contact_radius_m]
            if dyn.loaded[k, i]:
                mujoco.mj_jac(model, data, jac, None, where[k, i], int(model.site_bodyid[sid]))
                contact[k] += jac.T @ dyn.contact_forces_world_n[k, i]
        data.qvel[:], data.qacc[:] = v, a
        mujoco.mj_inverse(model, data)
        unconverted[k] = data.qfrc_inverse
    return MujocoInverse(gen, contact, where, com, base, rot, unconverted)


@pytest.fixture(scope="module")
def mj_inverse(robot: Robot, no_swing: PlannedJump) -> MujocoInverse:
    """MuJoCo's inverse dynamics of the shared No Swing plan (once per module)."""
    return mujoco_inverse(robot, no_swing)


def test_the_contact_points_are_where_mujoco_puts_them(
    no_swing: PlannedJump, mj_inverse: MujocoInverse
) -> None:
    np.testing.assert_allclose(
        no_swing.dynamics.contact_points_world_m, mj_inverse.contact_points_world_m, atol=1e-12
    )


def test_joint_torques_match_mujoco_inverse_dynamics(
    no_swing: PlannedJump, mj_inverse: MujocoInverse
) -> None:
    """Joint rows of ``M q̈ + c`` (MuJoCo) = the plan's τ + Σ Jcᵀ f, at every sample."""
    dyn = no_swing.dynamics
    assert dyn.loaded.any(axis=1).sum() > 1000 and (~dyn.loaded.any(axis=1)).sum() > 100
    assert np.abs(dyn.joint_torques_nm).max() > 100.0  # the legs carry the body: a real test
    expected = dyn.joint_torques_nm + mj_inverse.contact_generalized_n[:, 6:]
    np.testing.assert_allclose(
        mj_inverse.generalized_n[:, 6:], expected, rtol=0, atol=TORQUE_TOL_NM
    )
    # The check sees the free-joint conventions: Pinocchio's v, a passed unconverted differ.
    slip = np.abs(mj_inverse.unconverted_n[:, 6:] - mj_inverse.generalized_n[:, 6:]).max()
    assert slip > CONVENTION_EFFECT_NM


def test_the_floor_wrench_is_newton_euler_of_mujoco(
    robot: Robot, no_swing: PlannedJump, mj_inverse: MujocoInverse
) -> None:
    """Σ f + wrench error = m (a_G + g) and its moment: the free joint's rows of ``M q̈ + c``.

    MuJoCo's free-joint rows are the wrench the world must apply to the whole body for its
    motion: the force in world axes, ``Σ m_i (a_i + g e_z) = m (a_G + g e_z)``, and the
    moment about the base origin in base axes. The plan's required wrench is about the COM in
    world axes: ``M_base = Rᵀ (M_G + (c − p_base) × F)``.
    """
    dyn = no_swing.dynamics
    force = dyn.contact_forces_world_n.sum(axis=1) + dyn.wrench_error[:, :3]
    np.testing.assert_allclose(force, mj_inverse.generalized_n[:, :3], rtol=0, atol=FORCE_TOL_N)
    ground = dyn.loaded.any(axis=1)
    assert force[ground, 2].mean() > 0.9 * robot.mass_kg * 9.8  # the floor carries the body
    arm = mj_inverse.com_world_m - mj_inverse.base_world_m
    moment_world = dyn.required_wrench[:, 3:] + np.cross(arm, dyn.required_wrench[:, :3])
    moment_base = np.einsum("kji,kj->ki", mj_inverse.base_rotation, moment_world)
    np.testing.assert_allclose(
        moment_base, mj_inverse.generalized_n[:, 3:6], rtol=0, atol=FORCE_TOL_N
    )
