"""The trunk pitch task: off by default, and on it measures and drives the trunk link's pitch."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.wholebody.dynamic.setup import build_setup
from jumpgen.wholebody.dynamic.terms import DynamicModel


def _with_trunk(weight: float) -> JumpgenConfig:
    cfg = JumpgenConfig()
    return dataclasses.replace(cfg, dynamic=dataclasses.replace(cfg.dynamic, trunk_weight=weight))


def test_without_a_weight_there_is_no_trunk_task(robot: Robot) -> None:
    setup = build_setup(robot, JumpgenConfig(), np.full(len(robot.point_frame_ids), 1.0))
    assert setup.trunk is None


def test_the_trunk_task_reads_the_waist_pitch_and_drives_the_trunk_link(robot: Robot) -> None:
    setup = build_setup(robot, _with_trunk(100.0), np.full(len(robot.point_frame_ids), 1.0))
    task = setup.trunk
    assert task is not None and task.cost == 100.0
    model = robot.pin_model
    waist = 7 + robot.joint_index(robot.role_joint_names["trunk"][0])
    q = setup.q0.copy()
    evaluator = DynamicModel(robot)
    assert abs(task.pitch(evaluator.evaluate(q, np.zeros(model.nv), ()))) < 1e-12
    q[waist] += 0.1  # the waist's axis is the pitch axis: the trunk link pitches by it
    rng = np.random.default_rng(3)
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    terms = evaluator.evaluate(q, v, ())
    assert abs(abs(task.pitch(terms)) - 0.1) < 1e-9
    err = task.compute_error(terms)
    assert err.error[0] == task.pitch(terms)
    # its row against q̈ plus its drift is the trunk link's angular y acceleration (Pinocchio)
    data = model.createData()
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    frame = task.frame
    assert model.frames[frame].parentJoint == model.getJointId(robot.role_joint_names["trunk"][0])
    acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
    row = task.compute_jacobian(terms)[0, terms.layout.acc]
    drift = terms.frame_drift(frame)[4]
    assert abs(row @ a + drift - acc.angular[1]) < 1e-9
    # the commanded acceleration is the PD toward upright: −k_d ω_y − k_p φ − drift
    omega = terms.frame_velocity(frame)[4]
    assert abs(err.commanded[0] - (-task.kd * omega - task.kp * task.pitch(terms) - drift)) < 1e-9
