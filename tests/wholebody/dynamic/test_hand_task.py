"""The arm swing as a hand task (``dynamic.arm_task = "hand"``) against independent truth.

The hand's motion relative to the shoulder (trunk frame) and its Jacobian against finite
differences of the configuration; the planned hand paths measured in MuJoCo (the forearm's
centre of mass, the shoulder body's origin, the torso's axes: MuJoCo's own kinematics) for
the built-in robot with either arm task and for a variant whose shoulders start with a roll
joint; the flight clearance row against one integrator step; the config key's bad input.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import JumpgenConfig, default_config, with_value
from jumpgen.errors import ConfigError
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.vocabulary import Phase
from jumpgen.wholebody.dynamic.constraints import FlightClearance
from jumpgen.wholebody.dynamic.references import sample_dynamic_references
from jumpgen.wholebody.dynamic.tasks import arm_points
from jumpgen.wholebody.dynamic.tasks.hand import hand_jacobian, hand_motion
from jumpgen.wholebody.dynamic.terms import DynamicModel

from .roll_first_arm import write_roll_first_robot


def _random_state(robot: Robot, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A configuration inside the joint ranges (base tilted and moving), a rate, an acceleration."""
    rng = np.random.default_rng(seed)
    model = robot.pin_model
    q = robot.stance_q(0.0, -0.3)
    lo, hi = robot.joint_ranges_rad[:, 0], robot.joint_ranges_rad[:, 1]
    q[7:] = lo + (hi - lo) * rng.uniform(0.2, 0.8, robot.dof)
    q = pin.integrate(model, q, np.concatenate((rng.normal(0, 0.3, 6), np.zeros(robot.dof))))
    return q, rng.normal(0.0, 1.0, model.nv), rng.normal(0.0, 5.0, model.nv)


def _motion(robot: Robot, arm, q, v, a):  # type: ignore[no-untyped-def]
    model, data = robot.pin_model, robot.pin_model.createData()
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    return hand_motion(model, data, arm)


def test_hand_motion_and_jacobian_match_finite_differences(any_robot: Robot) -> None:
    robot, model = any_robot, any_robot.pin_model
    elbows = robot.role_joint_names["elbow"]
    arm = arm_points(model, robot.stance_q(0.0, -0.3), elbows[0], elbows[1])
    worst_v = worst_a = worst_j = 0.0
    for seed in range(3):
        q, v, a = _random_state(robot, seed)
        now = _motion(robot, arm, q, v, a)
        eps = 1e-5

        def along(t: float, q=q, v=v, a=a) -> np.ndarray:  # type: ignore[no-untyped-def]
            return np.asarray(
                _motion(robot, arm, pin.integrate(model, q, v * t + 0.5 * a * t * t), v, a).pos
            )

        fd_v = (along(eps) - along(-eps)) / (2 * eps)
        fd_a = (along(1e-4) - 2 * along(0.0) + along(-1e-4)) / 1e-8
        worst_v = max(worst_v, float(np.max(np.abs(fd_v - now.vel))))
        worst_a = max(worst_a, float(np.max(np.abs(fd_a - now.acc))))
        terms = DynamicModel(robot).evaluate(q, v, ())
        J = hand_jacobian(terms, arm)
        fd_J = np.column_stack(
            [
                (
                    _motion(robot, arm, pin.integrate(model, q, eps * e), v, a).pos
                    - _motion(robot, arm, pin.integrate(model, q, -eps * e), v, a).pos
                )
                / (2 * eps)
                for e in np.eye(model.nv)
            ]
        )
        worst_j = max(worst_j, float(np.max(np.abs(J - fd_J))))
        # the terms' data (q̈ = 0) gives the drift: J a + drift is the acceleration at a
        drift = hand_motion(model, terms.data, arm).acc
        np.testing.assert_allclose(J @ a + drift, now.acc, atol=1e-9)
        # the Jacobian reaches the arm's chain only (the rest moves the trunk and shoulder alike)
        arm_v = [model.joints[j].idx_v for j in arm.arm_joints]
        others = np.setdiff1d(np.arange(model.nv), arm_v)
        assert np.max(np.abs(J[:, others])) < 1e-12
        assert np.min(np.max(np.abs(J[:, arm_v]), axis=0)) > 1e-3
    assert np.linalg.norm(now.vel) > 0.1 and np.linalg.norm(now.acc) > 1.0  # a real test
    assert worst_v < 1e-7
    assert worst_a < 1e-4
    assert worst_j < 1e-7


def test_the_arm_task_key_rejects_other_values_in_one_line() -> None:
    assert default_config().dynamic.arm_task == "joints"
    assert with_value(default_config(), "dynamic.arm_task", "hand").dynamic.arm_task == "hand"
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "dynamic.arm_task", "elbow")
    message = str(err.value)
    assert err.value.key == "dynamic.arm_task" and "dynamic.arm_task" in message
    assert "'joints'" in message and "'hand'" in message and "\n" not in message


def test_the_clearance_row_keeps_a_sinking_point_at_its_height_over_a_step(robot: Robot) -> None:
    """At their floor heights, each sinking point's least q̈ on its row stops it there.

    One semi-implicit Euler step (as the resolution integrates) with the row met with
    equality: the point ends within 0.1 µm of its floor height (the step's arc, the ``½ J̇ q̇``
    term, is in the row; the rest is of third order in the step).
    """
    model = robot.pin_model
    q = robot.stance_q(0.0, -0.3)
    dt = 1e-3
    v = np.random.default_rng(2).normal(0.0, 0.3, model.nv)
    clearance = FlightClearance(model, robot.point_frame_ids, dt)
    clearance.set_target(q)
    rows = clearance.compute_qp_inequalities(DynamicModel(robot).evaluate(q, v, ()))
    sinking = np.flatnonzero(rows.G[:, : model.nv] @ v > 0.0)  # J_z v < 0: moving down
    assert len(sinking) >= 2
    speeds, errors = [], []
    for i in sinking:
        g = rows.G[i, : model.nv]
        acc = g * rows.h[i] / (g @ g)  # the least q̈ with G_i q̈ = h_i
        after = clearance.heights_m(pin.integrate(model, q, (v + acc * dt) * dt))
        speeds.append(float(g @ v))
        errors.append(abs(float(after[i] - clearance.heights_m(q)[i])))
    assert max(speeds) > 0.1  # m/s: really sinking
    assert max(errors) < 1e-7, errors


# -- planned jumps (module scope) ----------------------------------------------------------


def _cfg(arm_task: str) -> JumpgenConfig:
    """The arm task of the jump (the plans end in flight, ``landing.planned = false``: the
    two tasks' plans would otherwise touch down at different steps)."""
    base = JumpgenConfig()
    return dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        landing=dataclasses.replace(base.landing, planned=False),
        dynamic=dataclasses.replace(base.dynamic, arm_task=arm_task),
    )


@pytest.fixture(scope="module")
def roll_first_robot(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    return load_robot(write_roll_first_robot(tmp_path_factory.mktemp("roll-first")))


@pytest.fixture(scope="module")
def plans(robot: Robot, roll_first_robot: Robot) -> dict[str, PlannedJump]:
    return {
        "joints": plan_jump(robot, _cfg("joints"), Scenario.ARM_SWING),
        "hand": plan_jump(robot, _cfg("hand"), Scenario.ARM_SWING),
        "roll_first": plan_jump(roll_first_robot, _cfg("hand"), Scenario.ARM_SWING),
    }


def _mujoco_hand_paths(robot: Robot, qs: np.ndarray, side: str = "l") -> np.ndarray:
    """The left hand relative to the shoulder, torso axes, by MuJoCo's kinematics, (n, 3) [m].

    The hand point is the forearm's centre of mass (the elbow carries nothing else); the
    shoulder is the origin of the arm's first body (its joints sit there).
    """
    m = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    d = mujoco.MjData(m)
    forearm = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{side}_forearm")
    shoulder = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{side}_shoulder_pitch_link")
    torso = int(m.body_parentid[shoulder])
    out = np.zeros((len(qs), 3))
    for k, q in enumerate(qs):
        d.qpos[:] = pin_to_mj_qpos(q)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        R = d.xmat[torso].reshape(3, 3)
        out[k] = R.T @ (d.subtree_com[forearm] - d.xpos[shoulder])
    return out


def _ground(plan: PlannedJump) -> np.ndarray:
    return np.flatnonzero(np.asarray(plan.trajectory.phase) != Phase.FLIGHT)


def _reference_paths(robot: Robot, plan: PlannedJump, n: int) -> np.ndarray:
    """The splines' hand path: MuJoCo at the stance with the reference shoulder and elbow."""
    cfg = _cfg("hand")
    refs = sample_dynamic_references(plan.references, cfg.wholebody.rate_hz, hold_arms=False)
    qs = np.array(
        [
            robot.stance_q(float(s), float(e))
            for s, e in zip(refs.shoulder.pos, refs.elbow.pos, strict=True)
        ]
    )[:n]
    return _mujoco_hand_paths(robot, qs)


@pytest.mark.slow
def test_the_hand_task_gives_the_joint_tasks_hand_path_on_the_built_in_robot(
    robot: Robot, plans: dict[str, PlannedJump]
) -> None:
    joints, hand = plans["joints"], plans["hand"]
    n = min(len(_ground(joints)), len(_ground(hand)))
    path_j = _mujoco_hand_paths(robot, joints.trajectory.q[:n])
    path_h = _mujoco_hand_paths(robot, hand.trajectory.q[:n])
    ref = _reference_paths(robot, hand, n)
    assert np.ptp(ref[:, 0]) > 0.3 and np.ptp(ref[:, 2]) > 0.2  # the swing is large
    gap = float(np.max(np.linalg.norm(path_h - path_j, axis=1)))
    own = float(np.max(np.linalg.norm(path_h - ref, axis=1)))
    assert gap < 0.003, gap  # the same arm: within a few millimetres
    assert own < 0.003, own
    assert hand.feasibility.feasible, hand.feasibility.to_dict()["violations"]
    # the take-off and its velocity stay those of the joint task
    assert abs(hand.trajectory.takeoff_time_s - joints.trajectory.takeoff_time_s) < 0.003
    v_j = np.array(joints.trajectory.takeoff_com_velocity_mps)
    v_h = np.array(hand.trajectory.takeoff_com_velocity_mps)
    assert float(np.max(np.abs(v_h - v_j))) < 0.02


@pytest.mark.slow
def test_the_hand_task_drives_an_arm_whose_first_joint_is_a_roll(
    roll_first_robot: Robot, plans: dict[str, PlannedJump]
) -> None:
    robot, plan = roll_first_robot, plans["roll_first"]
    model = robot.pin_model
    elbows = robot.role_joint_names["elbow"]
    arm = arm_points(model, plan.trajectory.q[0], elbows[0], elbows[1])
    assert model.names[arm.arm_joints[0]] == "l_shoulder_roll"
    assert [model.names[j] for j in arm.arm_joints].index("l_shoulder_pitch") == 1
    n = len(_ground(plan))
    path = _mujoco_hand_paths(robot, plan.trajectory.q[:n])
    ref = _reference_paths(robot, plan, n)
    own = float(np.max(np.linalg.norm(path - ref, axis=1)))
    assert own < 0.003, own
    assert plan.feasibility.feasible, plan.feasibility.to_dict()["violations"]


def test_the_variant_keeps_the_built_in_arm_geometry_at_the_stance(
    robot: Robot, roll_first_robot: Robot
) -> None:
    assert Path(roll_first_robot.mjcf_path).name == "wathlete.xml"
    assert roll_first_robot.joint_names != robot.joint_names  # the roll joints come first
    np.testing.assert_allclose(
        _mujoco_hand_paths(roll_first_robot, roll_first_robot.stance_q(0.4, -1.0)[None]),
        _mujoco_hand_paths(robot, robot.stance_q(0.4, -1.0)[None]),
        atol=1e-12,
    )
