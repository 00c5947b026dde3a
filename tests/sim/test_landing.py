"""The controlled landing in physics: the built-in robot's dynamic No Swing, pushed or not.

One plan (the dynamic method's calibrated No Swing stroke), simulated six times: without a
landing (the jump's reference numbers), with the controlled landing (it stands still), with
an upward push after the touchdown (it leaves the floor again: bounced), with a backward
push (it falls over), with the torso 10 % heavier in the simulation only (it lands), and
following a planned landing that touches down later and elsewhere (it lands).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np
import pytest

from jumpgen.config import JumpgenConfig, default_config, with_value
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.model import BASE_NQ
from jumpgen.sim import SimResult, SimStatus, simulate
from jumpgen.sim.com_landing import ComLanding
from jumpgen.sim.push import Push
from jumpgen.wholebody.dynamic.setup import build_setup

pytestmark = pytest.mark.slow  # one plan (5 s), six simulations (1 + 5 x 3 s)

STROKE_M = 0.084342  # the dynamic method's calibrated No Swing (docs/robots.md)
#: After the touchdown (2.18 s) and its impact: the pushes start here [s].
PUSH_AT_S = 2.6


@pytest.fixture(scope="module")
def cfg() -> JumpgenConfig:
    """The plan without its own landing (the controller's references from the measured
    touchdown, `ComLanding`; the last test adds a planned one), simulated without a landing:
    the jump's reference numbers (``landing_cfg`` turns the simulated landing on)."""
    cfg = with_value(default_config(), "wholebody.method", "dynamic")
    cfg = with_value(cfg, "landing.planned", False)
    cfg = with_value(cfg, "sim.landing", "none")
    return with_value(cfg, "slip.stroke_amplitude_m", STROKE_M)


@pytest.fixture(scope="module")
def planned(robot: Robot, cfg: JumpgenConfig) -> PlannedJump:
    return plan_jump(robot, cfg, parse_scenario("no-swing"))


def _simulate(
    robot: Robot, planned: PlannedJump, cfg: JumpgenConfig, push: Push | None = None
) -> SimResult:
    return simulate(
        robot, planned.trajectory, cfg, push=push, feedforward_nm=planned.dynamics.joint_torques_nm
    )


@pytest.fixture(scope="module")
def landing_cfg(cfg: JumpgenConfig) -> JumpgenConfig:
    return with_value(cfg, "sim.landing", "controlled")


@pytest.fixture(scope="module")
def landed(robot: Robot, planned: PlannedJump, landing_cfg: JumpgenConfig) -> SimResult:
    return _simulate(robot, planned, landing_cfg)


def test_the_no_swing_lands_and_stands_still(landed: SimResult, robot: Robot) -> None:
    assert landed.status is SimStatus.LANDED, landed.reason
    lm = landed.landing
    assert lm is not None
    assert lm.touchdown_velocity_mps < -1.5  # it fell from the flight
    assert 0.0 < lm.time_to_standstill_s < 3.0
    # the last second is the standstill: COM speed below 0.05 m/s on the table itself
    t = landed.table["t"]
    last = t >= t[-1] - 1.0 + 1e-9
    speed = np.hypot(landed.table["com_vx"][last], landed.table["com_vz"][last])
    assert speed.max() < 0.05
    assert lm.max_base_pitch_rad < 0.6
    # the controller's torques stayed within the robot's limits, the actuators unsaturated
    assert max(lm.torque_share.values()) <= 1.0 + 1e-9
    assert lm.saturated_share == 0.0
    assert lm.peak_force_bw > 2.0


def test_the_jump_is_measured_as_without_a_landing(
    robot: Robot,
    planned: PlannedJump,
    cfg: JumpgenConfig,
    landing_cfg: JumpgenConfig,
    landed: SimResult,
) -> None:
    """The landing does not move the jump's numbers: they end at the apex + its margin."""
    plain = _simulate(robot, planned, cfg)
    assert plain.status is SimStatus.JUMPED
    assert landed.metrics.to_dict() | {"status": "jumped"} == plain.metrics.to_dict()
    assert landed.jump_end_index == plain.jump_end_index == len(plain.table["t"]) - 1
    for key, column in plain.table.items():
        assert np.array_equal(landed.jump_table[key], column, equal_nan=True), key
    # a calibration's probe (``jump_only``) with the landing on: the same rows, stopped there
    probe = simulate(
        robot,
        planned.trajectory,
        landing_cfg,
        feedforward_nm=planned.dynamics.joint_torques_nm,
        jump_only=True,
    )
    assert probe.status is SimStatus.JUMPED and probe.landing is None
    assert probe.metrics.to_dict() == plain.metrics.to_dict()
    for key, column in plain.table.items():
        assert np.array_equal(probe.table[key], column, equal_nan=True), key


def test_pushed_up_after_the_touchdown_it_bounces(
    robot: Robot, planned: PlannedJump, landing_cfg: JumpgenConfig
) -> None:
    up = Push(PUSH_AT_S, 0.1, (0.0, 0.0, 1200.0))  # twice its weight for 0.1 s
    run = _simulate(robot, planned, landing_cfg, up)
    assert run.status is SimStatus.BOUNCED, run.reason
    t_off = float(run.reason.split("t = ")[1].split(" s")[0])
    assert PUSH_AT_S < t_off < PUSH_AT_S + 0.1


def test_pushed_backward_it_falls(
    robot: Robot, planned: PlannedJump, landing_cfg: JumpgenConfig
) -> None:
    back = Push(PUSH_AT_S, 0.2, (-400.0, 0.0, 0.0))  # 80 N·s backward
    run = _simulate(robot, planned, landing_cfg, back)
    assert run.status is SimStatus.FELL, run.reason
    assert run.landing is not None and math.isnan(run.landing.time_to_standstill_s)


def test_with_a_heavier_torso_in_the_simulation_only_it_still_lands(
    planned: PlannedJump, landing_cfg: JumpgenConfig
) -> None:
    """The torso 10 % heavier in MuJoCo (mass and inertia), the plan and controller nominal."""
    heavier = load_robot()  # its own models: the session's robot stays nominal
    torso = mujoco.mj_name2id(heavier.mj_model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    nominal = float(heavier.mj_model.body_mass[torso])
    heavier.mj_model.body_mass[torso] *= 1.1
    heavier.mj_model.body_inertia[torso] *= 1.1
    run = _simulate(heavier, planned, landing_cfg)
    assert heavier.mj_model.body_mass[torso] == pytest.approx(1.1 * nominal)
    assert run.status is SimStatus.LANDED, run.reason
    assert run.landing is not None and max(run.landing.torque_share.values()) <= 1.0 + 1e-9


def test_a_planned_landing_is_followed_from_the_measured_touchdown(
    robot: Robot, planned: PlannedJump, landing_cfg: JumpgenConfig, landed: SimResult
) -> None:
    """A plan whose touchdown is 15 ms late and 3 cm off: retimed and corrected, it lands."""
    setup = build_setup(robot, landing_cfg, robot.contact_friction)
    stance = setup.q0[BASE_NQ:]
    lm = landed.landing
    assert lm is not None
    drop = ComLanding(
        lm.touchdown_time_s + 0.015,
        np.array([0.07, 0.95]),
        np.array([0.0, -2.0]),
        np.array([0.07, 0.90]),
        6.0,
    )
    plan = _Plan(drop, stance)
    run = simulate(
        robot,
        planned.trajectory,
        landing_cfg,
        feedforward_nm=planned.dynamics.joint_torques_nm,
        planned_landing=plan,
    )
    assert run.status is SimStatus.LANDED, run.reason
    assert plan.calls > 100  # the controller read the plan every period


class _Sampled(NamedTuple):
    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


class _Plan:
    """A planned landing (`PlannedLanding`): a COM spring-damper, L_y 0, the stance posture."""

    def __init__(self, drop: ComLanding, stance: np.ndarray) -> None:
        self.drop, self.stance, self.calls = drop, stance, 0

    @property
    def t_touchdown_s(self) -> float:
        return self.drop.t0_s

    def com(self, ts: np.ndarray) -> _Sampled:
        self.calls += 1
        rows = [self.drop.at(float(t)) for t in ts]
        return _Sampled(*(np.array([r[i] for r in rows]) for i in range(3)))

    def momentum(self, ts: np.ndarray) -> _Sampled:
        zero = np.zeros(len(ts))
        return _Sampled(zero, zero, zero)

    def posture(self, ts: np.ndarray) -> _Sampled:
        pos = np.tile(self.stance, (len(ts), 1))
        return _Sampled(pos, 0.0 * pos, 0.0 * pos)
