"""The resolved joint rates do not jump where the foot rule enters the tiptoe phase."""

from __future__ import annotations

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
