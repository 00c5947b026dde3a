"""The resolved joint rates do not jump where the foot rule enters the tiptoe phase."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.planning.scenarios import Scenario


@pytest.mark.parametrize("scenario", list(Scenario))
def test_joint_rates_continuous_at_the_tiptoe_start(
    jumps: dict[Scenario, PlannedJump], scenario: Scenario
) -> None:
    """One-step change of every pitch-role rate at the tiptoe start < 0.1 rad/s (at 1 kHz).

    Without the rate blend of the foot rule the knee rate jumped by ≈ 1.2 rad/s there: the
    free-rising foot was asked to stop rotating from one step to the next.
    """
    tr = jumps[scenario].trajectory
    k = int(np.argmax(tr.phase == "tiptoe"))
    assert tr.phase[k] == "tiptoe" and tr.phase[k - 1] != "tiptoe"
    jump = np.abs(tr.state_rate[k, 3:] - tr.state_rate[k - 1, 3:])
    assert np.all(jump < 0.1), jump


@pytest.mark.parametrize("scenario", [Scenario.NO_SWING, Scenario.ADD_SWING])
def test_foot_rule_switches_once_per_mode(
    jumps: dict[Scenario, PlannedJump], scenario: Scenario
) -> None:
    """flat → ankle_limit → free → tiptoe, each entered once (no chatter at the lowest point),
    and no pitch-role rate changes by more than 0.2 rad/s in one step on the ground."""
    tr = jumps[scenario].trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))
    modes = tr.foot_mode[:n]
    entered = [modes[0]] + [m for a, m in itertools.pairwise(modes) if m != a]
    assert entered == ["flat", "ankle_limit", "free", "tiptoe"]
    assert np.abs(np.diff(tr.state_rate[:n, 3:], axis=0)).max() < 0.2
