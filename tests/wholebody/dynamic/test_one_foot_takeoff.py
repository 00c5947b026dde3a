"""The plan takes off when a toe leaves the floor: it never pushes on one foot.

On main (b725cd1) the G1's Add Swing plan ends its push on the left toe alone: its toes carry
unequal loads on the tiptoe (10 N apart at 1.78 s), the lighter right toe rises out of the
soft floor first, and the plan pushed on for 1-5 steps with the left toe at 222-235 N, the
left knee at -42 to -55 N·m against the right's -2 to +1 (both -26 N·m just before), its
power 430-444 W against 200-220 W (the No Swing at its calibrated 0.063738 m: 7 steps). The
simulation follows only as far as its own left toe stays down, which steps with the stroke:
the knee search's 209 W at 0.058105 m to 337 W at 0.059099 m. The stepper now takes off at
the first step after the lowest point where a toe that the phase plan keeps down to the
take-off carries no force.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from jumpgen.config import load_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY

pytestmark = pytest.mark.slow
ROOT = Path(__file__).parents[3]
STROKE_M = 0.059099
"""The stroke at which main's G1 Add Swing plan pushed three steps on the left toe alone [m]."""


@pytest.fixture(scope="module")
def g1() -> Robot:
    return load_robot(ROOT / "robots" / "g1" / "robot.toml")


@pytest.fixture(scope="module")
def plan(g1: Robot) -> PlannedJump:
    cfg = load_config(ROOT / "configs" / "g1.toml")
    # the take-off of issue 24's plan, without a landing (``landing.planned = false``): with
    # one (the default) configs/g1.toml's tiptoe takes off without the turn, another push
    cfg = dataclasses.replace(
        cfg,
        wholebody=dataclasses.replace(cfg.wholebody, method="dynamic"),
        slip=dataclasses.replace(cfg.slip, stroke_amplitude_m=STROKE_M),
        landing=dataclasses.replace(cfg.landing, planned=False),
    )
    return plan_jump(g1, cfg, Scenario.ADD_SWING)


def _toes(g1: Robot) -> list[int]:
    names = [g1.pin_model.frames[f].name for f in g1.point_frame_ids]
    toes = [i for i, n in enumerate(names) if "toe" in n]
    assert len(toes) == 2
    return toes


def test_both_toes_push_to_the_takeoff(g1: Robot, plan: PlannedJump) -> None:
    tr = plan.trajectory
    fz = np.asarray(tr.extras[PLAN_FORCES_KEY])[:, :, 2]
    on_tiptoe = (tr.t > plan.references.phase_plan.t_tiptoe + 0.005) & (tr.t < tr.takeoff_time_s)
    on_ground = fz.sum(axis=1) > 1.0
    assert on_ground[on_tiptoe].all()
    last = np.flatnonzero(on_ground)[-1]
    toes = _toes(g1)
    assert fz[on_tiptoe][:, toes].min() > 50.0  # both toes push on the tiptoe
    assert fz[last, toes].min() > 50.0  # and still at the last ground step
    assert not on_ground[last + 1 :].any()  # no contact after it


def test_the_knees_share_the_push_to_the_takeoff(plan: PlannedJump) -> None:
    """The planned left and right knee torques differ by under 10 % of their peak on the tiptoe.

    On main they differed by 52 N·m (-54.7 against -2.5 N·m) at the last ground steps.
    """
    tr = plan.trajectory
    tau = np.asarray(tr.extras["joint_torques_nm"])
    names = list(tr.joint_names)
    left, right = names.index("left_knee_joint"), names.index("right_knee_joint")
    fz = np.asarray(tr.extras[PLAN_FORCES_KEY])[:, :, 2].sum(axis=1)
    push = (tr.t > plan.references.phase_plan.t_tiptoe + 0.005) & (fz > 1.0)
    l, r = tau[push, left], tau[push, right]
    peak = max(np.abs(l).max(), np.abs(r).max())
    assert peak > 20.0  # the knees push
    assert np.abs(l - r).max() <= 0.1 * peak
