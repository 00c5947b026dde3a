"""A settled state kept by its caller (`SettledStates`): the next run is the one it would be."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jumpgen.config.params import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.sim import SimResult, simulate
from jumpgen.sim.settled import SettledStates
from sim.conftest import CROUCH, EXTENDED
from sim.trajectories import squat_jump_trajectory


def _same_run(a: SimResult, b: SimResult) -> None:
    """Bit for bit: every recorded column, the status, the take-off and apex rows."""
    assert (a.status, a.reason, a.takeoff_index, a.apex_index) == (
        b.status,
        b.reason,
        b.takeoff_index,
        b.apex_index,
    )
    assert a.table.keys() == b.table.keys()
    for name in a.table:
        assert np.array_equal(a.table[name], b.table[name], equal_nan=True), name
    assert a.metrics.jump_height_m == b.metrics.jump_height_m
    assert a.metrics.peak_power_w == b.metrics.peak_power_w


@pytest.mark.parametrize("damping", ["implicit", "sampled"])
def test_a_kept_settled_state_gives_the_run_of_a_fresh_settling(
    robot: Robot, cfg: JumpgenConfig, squat_jump: SimResult, damping: str
) -> None:
    """The second run starts from the kept state and records what a fresh settling records."""
    cfg = dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, servo_damping=damping))
    traj = squat_jump_trajectory(robot, CROUCH, EXTENDED)
    fresh = squat_jump if damping == "implicit" else simulate(robot, traj, cfg)
    kept = SettledStates()
    first = simulate(robot, traj, cfg, settled=kept)
    second = simulate(robot, traj, cfg, settled=kept)
    assert (len(kept.states), kept.reused) == (1, 1)
    _same_run(first, fresh)
    _same_run(second, fresh)


def test_other_settling_inputs_settle_again(robot: Robot, cfg: JumpgenConfig) -> None:
    """Another settling time or another first pose is another state, never the kept one."""
    kept = SettledStates()
    traj = squat_jump_trajectory(robot, CROUCH, EXTENDED)
    simulate(robot, traj, cfg, settled=kept)
    longer = dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, settle_s=0.6))
    simulate(robot, traj, longer, settled=kept)
    deeper = squat_jump_trajectory(robot, {**CROUCH, "knee": 1.25}, EXTENDED)
    simulate(robot, deeper, cfg, settled=kept)
    assert (len(kept.states), kept.reused) == (3, 0)
