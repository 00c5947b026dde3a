"""The resolved joint rates do not jump where the foot rule enters the tiptoe phase, and the
planned joint accelerations do not step anywhere on the ground (issue 11, item 3)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.config.io import with_value
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.trajectory import JointTrajectory

#: The strokes the default run calibrates to 400 W (docs/results.md) [m]: the knee works
#: hardest there (it leaves the ground at 13.5 (No Swing) and 13.7 (Arm Swing) of its 15 rad/s).
CALIBRATED_STROKE_M = {
    Scenario.NO_SWING: 0.055625,
    Scenario.ADD_SWING: 0.041619,
    Scenario.ARM_SWING: 0.056690,
}
#: The ankle-limit margin that puts the heel raise of the foot's ankle-limit rule where the
#: built-in robot's first dorsiflexion limit (-0.6 rad, margin 0.05) put it: -0.8 + 0.25 =
#: -0.55 rad [rad]. With the robot's -0.8 rad (docs/robot.md) the default sinking never reaches
#: the rule's threshold (-0.75 rad; the ankle's least is -0.62 to -0.71 rad), as the paper
#: assumes, so the rule's switching and its entry band are exercised with this margin.
ANKLE_LIMIT_RAISE_MARGIN_RAD = 0.25
#: The largest acceleration step allowed between consecutive 1 ms ground samples [rad/s²].
GROUND_STEP_RAD_S2 = 10.0
#: The take-off transition (the last ground samples) is checked with the flight
#: (tests/wholebody/test_flight.py) [s].
TAKEOFF_EXCLUDED_S = 0.020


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


@pytest.fixture(scope="module")
def ankle_limit_jumps(robot: Robot, cfg: JumpgenConfig) -> dict[Scenario, PlannedJump]:
    """The three scenarios with the ankle-limit heel raise reached in the sinking
    (`ANKLE_LIMIT_RAISE_MARGIN_RAD`)."""
    raised = with_value(cfg, "foot.ankle_threshold_margin_rad", ANKLE_LIMIT_RAISE_MARGIN_RAD)
    return {sc: plan_jump(robot, raised, sc) for sc in Scenario}


@pytest.mark.parametrize(
    ("ankle", "expected"),
    [("default", ["flat", "tiptoe"]), ("raised", ["flat", "ankle_limit", "free", "tiptoe"])],
)
@pytest.mark.parametrize("scenario", [Scenario.NO_SWING, Scenario.ADD_SWING])
def test_foot_rule_switches_once_per_mode(
    jumps: dict[Scenario, PlannedJump],
    ankle_limit_jumps: dict[Scenario, PlannedJump],
    scenario: Scenario,
    ankle: str,
    expected: list[str],
) -> None:
    """Each foot mode entered once (no chatter at the lowest point), and no pitch-role rate
    changes by more than 0.2 rad/s in one step on the ground.

    By default flat → tiptoe: the heels rise only by the tiptoe rule, as in the paper (the
    movable angle limit is not reached during sole contact; the built-in robot's ankle range,
    docs/robot.md). With the ankle-limit raise reached in the sinking, flat → ankle_limit →
    free → tiptoe.
    """
    tr = (jumps if ankle == "default" else ankle_limit_jumps)[scenario].trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))
    modes = tr.foot_mode[:n]
    entered = [modes[0]] + [m for a, m in itertools.pairwise(modes) if m != a]
    assert entered == expected
    assert np.abs(np.diff(tr.state_rate[:n, 3:], axis=0)).max() < 0.2


@pytest.fixture(scope="module")
def calibrated_jumps(robot: Robot, cfg: JumpgenConfig) -> dict[Scenario, PlannedJump]:
    """The three scenarios at their calibrated strokes."""
    return {
        sc: plan_jump(robot, with_value(cfg, "slip.stroke_amplitude_m", stroke), sc)
        for sc, stroke in CALIBRATED_STROKE_M.items()
    }


def _ground_acceleration_steps(tr: JointTrajectory, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Per ground sample and joint: |Δa| between consecutive samples of the trajectory's ``a``
    and of the second difference of ``q`` [rad/s² per sample], stance to take-off without
    its last `TAKEOFF_EXCLUDED_S`."""
    n = int(np.count_nonzero(tr.phase != "flight")) - round(TAKEOFF_EXCLUDED_S / dt)
    da = np.abs(np.diff(tr.a[:n, 6:], axis=0))
    q = tr.q[: n + 1, 7:]  # Δ²q at sample k needs q[k + 1]
    ddq = np.diff(q, 2, axis=0) / dt**2
    return da, np.abs(np.diff(ddq, axis=0))


@pytest.mark.parametrize("stroke", ["default", "calibrated", "ankle_limit"])
@pytest.mark.parametrize("scenario", list(Scenario), ids=lambda s: s.key)
def test_planned_accelerations_do_not_step_on_the_ground(
    jumps: dict[Scenario, PlannedJump],
    calibrated_jumps: dict[Scenario, PlannedJump],
    ankle_limit_jumps: dict[Scenario, PlannedJump],
    cfg: JumpgenConfig,
    scenario: Scenario,
    stroke: str,
) -> None:
    """No joint's planned acceleration changes by more than 10 rad/s² between consecutive
    1 ms samples on the ground (the stance to 20 ms before take-off), in the trajectory's
    ``a`` (central differences of ``v``) and in the second difference of ``q``.

    The bound (`GROUND_STEP_RAD_S2`) is the flight's default jerk limit
    (``wholebody.flight_jerk_limit_rad_s3`` = 10⁴ rad/s³, 10 rad/s² per sample), so ground
    and flight are held to the same smoothness. What a smooth motion of this plan gives
    (measured on these nine plans): at most 6.8 rad/s² per sample in ``a`` (6.8 in ``Δ²q``),
    where the planned quintics start with their largest jerk (the tiptoe transition from the
    flat foot, knee and ankle: 6.3-6.8 in the default and calibrated plans, 3.9-4.5 after the
    ankle-limit raise; the arm keyframes at the shoulder: 3.3-3.7) and while the heel raise of
    the ankle-limit rule ramps in over its entry band (`ANKLE_LIMIT_RAISE_MARGIN_RAD`: 2.7-5.4
    at the knee). Before the
    rounded entry band the knee acceleration stepped by 51-77 rad/s² per sample (65-150 in
    ``Δ²q``) where the ankle-limit rule switched on (flat → ankle_limit), and the ankle's by
    13 at the No Swing tiptoe start (the target started at zero acceleration while the free
    foot was accelerating).
    """
    plans = {"default": jumps, "calibrated": calibrated_jumps, "ankle_limit": ankle_limit_jumps}
    tr = plans[stroke][scenario].trajectory
    limit = GROUND_STEP_RAD_S2
    da, dddq = _ground_acceleration_steps(tr, 1.0 / cfg.wholebody.rate_hz)
    k, j = np.unravel_index(int(np.argmax(da)), da.shape)
    where = f"{tr.joint_names[j]} at {tr.t[k + 1]:.3f} s ({tr.foot_mode[k + 1]})"
    assert da.max() < limit, f"|Δa| {da.max():.1f} rad/s² per sample, {where}"
    assert dddq.max() < limit, f"|Δ(Δ²q)| {dddq.max():.1f} rad/s² per sample"
