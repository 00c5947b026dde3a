"""The dynamic plan against its MuJoCo execution, and the heels' contact transition.

One No Swing plan of the built-in robot with ``wholebody.method = "dynamic"`` and a 30 ms
contact transition (module scope) is simulated with the position servos and the plan's
feed-forward torques. The take-off time must agree within the issue's 10 ms; the take-off
velocity's 5 % is not reached yet (docs/simulation.md, "Plan against simulation": MuJoCo's soft
toe contact stores a few millimetres that it releases at take-off), which the strict xfail
records. The heels' planned force must stay under its ramp and unload without a step; the same
plan without the transition steps (the check can fail). The built-in robot, not the compact
one: the compact robot's ankle reaches its −0.6 rad range in the sinking (1.43 s), where its
planned forces step by up to 900 N for another reason than the contact switch.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.experiments.scenario_run import ScenarioRun, scenario_tracking
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.sim.run import simulate
from jumpgen.sim.tracking import Tracking
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY

pytestmark = pytest.mark.slow

TRANSITION_S = 0.03
#: The largest change of a heel's planned normal force from one 1 ms sample to the next [N].
HEEL_STEP_MAX_N = 8.0


def _config(transition_s: float) -> JumpgenConfig:
    """The dynamic method with rigid contacts (the soft default: test_soft_contact.py).

    The take-off is tested, simulated without a landing (``sim.landing = "none"``): with
    rigid contacts the landing controller's QP cannot meet its contact and friction
    constraints after this plan's touchdown and raises `WholeBodyError`.
    """
    base = JumpgenConfig()
    return dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        sim=dataclasses.replace(base.sim, landing="none"),
        dynamic=dataclasses.replace(
            base.dynamic, contact_transition_s=transition_s, contact_model="rigid"
        ),
    )


@pytest.fixture(scope="module")
def ramped(robot: Robot) -> PlannedJump:
    return plan_jump(robot, _config(TRANSITION_S), Scenario.NO_SWING)


@pytest.fixture(scope="module")
def executed(robot: Robot, ramped: PlannedJump) -> Tracking:
    cfg = _config(TRANSITION_S)
    sim = simulate(robot, ramped.trajectory, cfg, feedforward_nm=ramped.dynamics.joint_torques_nm)
    return scenario_tracking(ScenarioRun(Scenario.NO_SWING, cfg, ramped, sim))


def _heels(robot: Robot) -> np.ndarray:
    return np.flatnonzero(~robot.foot.stays_on_tiptoe)


def _heel_force(robot: Robot, plan: PlannedJump) -> np.ndarray:
    """(n, n_heels) the planned vertical force on each heel point [N]."""
    return np.asarray(plan.trajectory.extras[PLAN_FORCES_KEY][:, _heels(robot), 2])


def test_the_takeoff_time_agrees(executed: Tracking) -> None:
    assert abs(executed.takeoff_time_error_s) <= 0.010
    assert executed.com_error_max_m <= 0.020
    assert executed.airborne_longest_s <= 0.002


@pytest.mark.xfail(strict=True, reason="MuJoCo's soft toe contact releases at take-off")
def test_the_takeoff_velocity_agrees(executed: Tracking) -> None:
    assert abs(executed.takeoff_velocity_error) <= 0.05


def test_the_heels_unload_under_their_ramp(robot: Robot, ramped: PlannedJump) -> None:
    plan = ramped.trajectory
    t_open = ramped.references.phase_plan.t_tiptoe
    f = _heel_force(robot, ramped)
    k0 = int(np.searchsorted(plan.t, t_open - TRANSITION_S - 1e-9))
    start = f[k0 - 1]  # the force when the ramp starts (the step before its first)
    assert np.all(start > 20.0)  # the heels carry load up to the ramp: a real unloading
    window = (plan.t >= t_open - TRANSITION_S) & (plan.t < t_open)
    bound = start[None, :] * ((t_open - plan.t[window]) / TRANSITION_S)[:, None]
    assert np.all(f[window] <= bound + 1e-6)
    assert np.all(f[plan.t >= t_open + 1e-9] == 0.0)
    assert float(np.max(np.abs(np.diff(f, axis=0)))) <= HEEL_STEP_MAX_N


def test_without_the_transition_the_heel_force_steps(robot: Robot) -> None:
    plan = plan_jump(robot, _config(0.0), Scenario.NO_SWING)
    f = _heel_force(robot, plan)
    assert float(np.max(np.abs(np.diff(f, axis=0)))) > 2 * HEEL_STEP_MAX_N
