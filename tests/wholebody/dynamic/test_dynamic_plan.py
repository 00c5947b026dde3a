"""The dynamic resolution's plan against independent truth: Pinocchio's RNEA, Newton, MuJoCo.

One Arm Swing plan with ``wholebody.method = "dynamic"`` (module scope) is checked for the
equation of motion (RNEA to 1e-6), the ground force (Σ f = m (a_G + g), a_G from Pinocchio's
COM acceleration), the friction pyramids and torque limits, contacts at rest (finite
differences of the positions) and the torques against MuJoCo's `mj_inverse`.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import pin_to_mj_qpos, pin_to_mj_qvel, quat_xyzw_to_matrix
from jumpgen.vocabulary import GRAVITY_M_S2, Phase

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def dynamic_plan(robot: Robot) -> PlannedJump:
    """The jump's plan, ending in flight (``landing.planned = false``; the planned landing,
    the default, is tested in test_landing_plan.py). With its landing, this uncalibrated
    stroke's plan is infeasible: its CoP comes 0.1 mm short of the 20 mm margin for 1 ms at
    2.150 s, just after its touchdown (2.149 s), where the QP applies forces at points the
    checks do not count as loaded (that one sample)."""
    base = JumpgenConfig()
    cfg = dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        landing=dataclasses.replace(base.landing, planned=False),
    )
    return plan_jump(robot, cfg, Scenario.ARM_SWING)


@pytest.fixture(scope="module")
def rigid_plan(robot: Robot) -> PlannedJump:
    """The plan with rigid contacts (`dynamic.contact_model = "rigid"`)."""
    base = JumpgenConfig()
    cfg = dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        dynamic=dataclasses.replace(base.dynamic, contact_model="rigid"),
    )
    return plan_jump(robot, cfg, Scenario.ARM_SWING)


def _ground(plan: PlannedJump) -> np.ndarray:
    return np.asarray(plan.trajectory.phase != Phase.FLIGHT)


def _force_jacobians(robot: Robot, q: np.ndarray) -> list[np.ndarray]:
    """Per contact point, the Jacobian of its sphere's lowest point (world axes)."""
    model = robot.pin_model
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    out = []
    for frame in robot.point_frame_ids:
        J = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        r = np.array((0.0, 0.0, -robot.contact_radius_m))
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        out.append(J[:3] - skew @ J[3:])
    return out


def test_equation_of_motion_holds_against_rnea(robot: Robot, dynamic_plan: PlannedJump) -> None:
    traj = dynamic_plan.trajectory
    forces = traj.extras["contact_forces_world_n"]
    torques = traj.extras["joint_torques_nm"]
    model, data = robot.pin_model, robot.pin_model.createData()
    worst, scale = 0.0, 0.0
    for k in range(0, len(traj.t), 7):
        gen = pin.rnea(model, data, traj.q[k], traj.v[k], traj.a[k]).copy()
        for J, f in zip(_force_jacobians(robot, traj.q[k]), forces[k], strict=True):
            gen -= J.T @ f
        expected = np.concatenate((np.zeros(6), torques[k]))
        worst = max(worst, float(np.max(np.abs(gen - expected))))
        scale = max(scale, float(np.max(np.abs(torques[k]))))
    assert scale > 50.0  # the legs carry the body: a real comparison
    assert worst < 1e-6


def test_contact_forces_carry_the_com_acceleration(robot: Robot, dynamic_plan: PlannedJump) -> None:
    traj = dynamic_plan.trajectory
    forces = traj.extras["contact_forces_world_n"]
    model, data = robot.pin_model, robot.pin_model.createData()
    ground = np.flatnonzero(_ground(dynamic_plan))
    assert len(ground) > 1000
    for k in ground:
        pin.centerOfMass(model, data, traj.q[k], traj.v[k], traj.a[k])
        expected = robot.mass_kg * (data.acom[0] + np.array((0.0, 0.0, GRAVITY_M_S2)))
        np.testing.assert_allclose(forces[k].sum(axis=0), expected, atol=1e-6)


def test_forces_in_their_pyramids_and_torques_within_limits(
    robot: Robot, dynamic_plan: PlannedJump
) -> None:
    traj = dynamic_plan.trajectory
    f = traj.extras["contact_forces_world_n"]
    mu = robot.contact_friction[None, :]
    assert np.all(f[..., 2] >= -1e-9)
    assert np.all(np.abs(f[..., 0]) <= mu * f[..., 2] + 1e-9)
    assert np.all(np.abs(f[..., 1]) <= mu * f[..., 2] + 1e-9)
    assert np.all(np.abs(traj.extras["joint_torques_nm"]) <= robot.torque_limits_nm + 1e-9)
    kinds = {v.kind for v in dynamic_plan.feasibility.violations}
    assert not kinds & {"torque", "pull", "friction"}  # the plan's own check agrees


def test_closed_contacts_do_not_move(robot: Robot, rigid_plan: PlannedJump) -> None:
    traj = rigid_plan.trajectory
    loaded = np.abs(traj.extras["contact_forces_world_n"][..., 2]) > 0.0
    points = np.array([robot.contact_points_world(q) for q in traj.q])
    dt = float(traj.t[1] - traj.t[0])
    speed = np.linalg.norm(np.diff(points, axis=0), axis=2) / dt
    both = loaded[:-1] & loaded[1:]
    assert both.sum() > 1000
    assert np.max(speed[both]) < 5e-3  # [m/s]: against ~1 m/s of the body
    first = np.argmax(loaded, axis=0)
    for i in range(points.shape[1]):
        held = np.flatnonzero(loaded[:, i])
        drift = np.linalg.norm(points[held, i] - points[first[i], i], axis=1)
        assert np.max(drift) < 5e-4  # [m]


def test_torques_agree_with_mujoco_inverse(robot: Robot, dynamic_plan: PlannedJump) -> None:
    traj = dynamic_plan.trajectory
    forces = traj.extras["contact_forces_world_n"]
    torques = traj.extras["joint_torques_nm"]
    model = mujoco.MjModel.from_xml_path(str(robot.spec.mjcf_path))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    data = mujoco.MjData(model)
    worst, scale = 0.0, 0.0
    for k in range(0, len(traj.t), 11):
        q, v, a = traj.q[k], traj.v[k], traj.a[k]
        R = quat_xyzw_to_matrix(q[3:7])
        qacc = a.copy()  # the base's world linear acceleration: d/dt (R v_local)
        qacc[:3] = R @ (a[:3] + np.cross(v[3:6], v[:3]))
        data.qpos[:], data.qvel[:], data.qacc[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v), qacc
        mujoco.mj_inverse(model, data)
        # qfrc_inverse = M q̈ + c − passive (the joints' damping): add the passive part back
        inverse = data.qfrc_inverse + data.qfrc_passive
        for site, f in zip(robot.foot.sites, forces[k], strict=True):
            sid = model.site(site).id
            point = data.site_xpos[sid] - [0.0, 0.0, robot.contact_radius_m]
            jac = np.zeros((3, model.nv))
            mujoco.mj_jac(model, data, jac, None, point, int(model.site_bodyid[sid]))
            inverse -= jac.T @ f
        worst = max(worst, float(np.max(np.abs(inverse[6:] - torques[k]))))
        worst = max(worst, float(np.max(np.abs(inverse[:6]))))
        scale = max(scale, float(np.max(np.abs(torques[k]))))
    assert scale > 50.0
    assert worst < 1e-6 * scale


def test_the_checks_read_the_plans_own_forces_and_torques(
    robot: Robot, dynamic_plan: PlannedJump
) -> None:
    """The plan's checks use its QP's forces: the checked torques are the plan's own τ."""
    traj, dyn = dynamic_plan.trajectory, dynamic_plan.dynamics
    assert dyn.forces_from_plan
    torques = traj.extras["joint_torques_nm"]
    assert float(np.max(np.abs(torques))) > 50.0
    np.testing.assert_allclose(dyn.joint_torques_nm, torques, rtol=0.0, atol=1e-6)
    model, data = robot.pin_model, robot.pin_model.createData()
    ground = np.flatnonzero(_ground(dynamic_plan))
    for k in ground:
        pin.centerOfMass(model, data, traj.q[k], traj.v[k], traj.a[k])
        expected = robot.mass_kg * (data.acom[0] + np.array((0.0, 0.0, GRAVITY_M_S2)))
        np.testing.assert_allclose(dyn.contact_forces_world_n[k].sum(axis=0), expected, atol=1e-6)
    # every force the plan applies is at a point the checks count as loaded
    applied = np.abs(traj.extras["contact_forces_world_n"]).sum(axis=2) > 0.0
    assert not np.any(applied & ~dyn.loaded)


def test_the_arm_swing_plan_passes_its_own_checks(dynamic_plan: PlannedJump) -> None:
    """Ground force, friction, centre of pressure, torque, flight power and clearance."""
    assert dynamic_plan.feasibility.feasible, dynamic_plan.feasibility.to_dict()["violations"]


def test_a_heel_the_tiptoe_opens_carries_nothing_while_still_near_the_floor(
    robot: Robot, dynamic_plan: PlannedJump
) -> None:
    """The phase plan opens the heels at the tiptoe start; the quintic raises them from rest.

    For its first milliseconds a heel is within the contact tolerance of the floor but open:
    the checks give it no load (the centre of pressure must then be on the toe line), as the
    plan's QP does.
    """
    import pinocchio as pin

    traj, dyn = dynamic_plan.trajectory, dynamic_plan.dynamics
    tiptoe = np.asarray(traj.phase) == "tiptoe"
    model, data = robot.pin_model, robot.pin_model.createData()
    heels = np.flatnonzero(dyn.raised_points)
    frames = [robot.point_frame_ids[i] for i in heels]

    def heights(k: int) -> np.ndarray:
        pin.framesForwardKinematics(model, data, traj.q[k])
        return np.array([data.oMf[f].translation[2] for f in frames])

    tolerance = JumpgenConfig().foot.heel_contact_tolerance_m
    near = [k for k in np.flatnonzero(tiptoe) if np.all(heights(int(k)) <= heights(0) + tolerance)]
    assert len(near) >= 5  # the first milliseconds of the tiptoe: the heels still down
    assert not dyn.loaded[np.ix_(near, heels)].any()
    assert np.all(dyn.contact_forces_world_n[np.ix_(near, heels)] == 0.0)
    assert dyn.loaded[np.ix_(near, np.flatnonzero(~dyn.raised_points))].all()
