"""The flight's foot placement task: the stance offset, moved ahead by the capture offset."""

from __future__ import annotations

import dataclasses

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.vocabulary import GRAVITY_M_S2
from jumpgen.wholebody.dynamic.setup import build_setup
from jumpgen.wholebody.dynamic.terms import DynamicModel


def _with_gain(gain: float) -> JumpgenConfig:
    cfg = JumpgenConfig()
    return dataclasses.replace(cfg, landing=dataclasses.replace(cfg.landing, capture_gain=gain))


def test_the_capture_gain_moves_each_foot_target_ahead_by_its_share_of_v_over_omega(
    robot: Robot,
) -> None:
    friction = np.full(len(robot.point_frame_ids), 1.0)
    plain = build_setup(robot, JumpgenConfig(), friction).landing_feet
    gain = 0.7
    moved = build_setup(robot, _with_gain(gain), friction).landing_feet
    setup = build_setup(robot, JumpgenConfig(), friction)
    evaluator = DynamicModel(robot)
    q0 = setup.q0
    # in the stance at rest the plain task has no error: its targets are the stance offsets
    rest = evaluator.evaluate(q0, np.zeros(robot.pin_model.nv), ())
    assert np.max(np.abs(plain.compute_error(rest).error)) < 1e-12
    v = np.zeros(robot.pin_model.nv)
    v[0] = 0.3  # the whole body moving forward at 0.3 m/s: the COM's x speed
    terms = evaluator.evaluate(q0, v, ())
    vx = float(terms.com_velocity[0])
    assert abs(vx - 0.3) < 1e-9
    # ω from the stance COM height over the feet' points, computed here from the model
    heights = [
        float(terms.com[2] - terms.data.oMf[f].translation[2]) for f in robot.pivot_frame_ids
    ]
    omega = np.sqrt(GRAVITY_M_S2 / np.mean(heights))
    e0, e1 = plain.compute_error(terms), moved.compute_error(terms)
    # x rows (0, 2): the foot now lags its target by gain v_x / ω; z rows unchanged
    shift = gain * vx / omega
    assert 0.05 < shift < 0.1  # 0.3 m/s: about 7 cm at gain 0.7 on the built-in robot
    np.testing.assert_allclose(e0.error[[0, 2]] - e1.error[[0, 2]], shift, atol=1e-12)
    np.testing.assert_allclose(e0.error[[1, 3]], e1.error[[1, 3]], atol=0)
    np.testing.assert_allclose(
        e1.commanded - e0.commanded, plain.kp * np.array([shift, 0.0, shift, 0.0]), atol=1e-9
    )
