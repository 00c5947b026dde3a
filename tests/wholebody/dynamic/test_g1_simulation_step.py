"""The G1's dynamic plan tracks in MuJoCo once the physics step resolves its light feet.

configs/g1.toml sets ``sim.timestep_s = 0.00005``. At the default 0.5 ms the simulation of the
same plan rocks the feet (toe to heel) until they leave the floor: without the trunk task at
the sinking start (the ankle servo's velocity error reverses its torque within 10 ms), with
it during the forward COM shift (a 1 ms "take-off" at 0.9 s, 886 ms before the plan's). At
0.1 ms the ground phase tracks the plan, but the ankle servo saturates on the tiptoe: MuJoCo's
constraint solver computes the toe's force from the explicit dynamics while ``implicitfast``
integrates the servo damping implicitly, and on the G1's light foot (h kv / I = 4.5 about the
ankle pitch at 0.1 ms) the integrated toe rises out of the floor and chatters (docs/simulation.md,
"The servo damping the contact solver does not see"). This plan (stroke 0.05 m) at 0.1 / 0.05
/ 0.025 ms: the ankle servo saturated on 1.17 / 0.17 / 0.00 % of the ground samples, COM error
11.0 / 11.2 / 8.7 mm, take-off +2 / +1 / +2 ms. At 0.05 ms (h kv / I = 2.3) the plan tracks
within the issue's bounds, its servos saturated on well under 1 % of the samples (at 0.025 ms,
h kv / I = 1.1, on none). The plan is the same in every run;
only the verification's step differs.
"""

from __future__ import annotations

import dataclasses

import pytest

from jumpgen.experiments.scenario_run import ScenarioRun, run_scenario, scenario_tracking
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.sim.run import simulate
from jumpgen.sim.tracking import Tracking

from .conftest import g1_dynamic_config

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def fine(g1: Robot) -> ScenarioRun:
    return run_scenario(g1, g1_dynamic_config(), Scenario.NO_SWING)


def test_the_g1_config_names_the_fine_step() -> None:
    assert g1_dynamic_config().sim.timestep_s == pytest.approx(5e-5)


def test_at_the_fine_step_the_g1_ground_phase_tracks_its_plan(fine: ScenarioRun) -> None:
    track: Tracking = scenario_tracking(fine)
    assert track.com_error_max_m <= 0.020, track.to_dict()
    assert track.airborne_before_takeoff_s <= 0.002, track.to_dict()
    assert abs(track.takeoff_time_error_s) <= 0.010, track.to_dict()
    assert abs(track.takeoff_velocity_error) <= 0.05, track.to_dict()
    assert track.saturation_share < 0.01, track.to_dict()  # the 1 %


def _at_step(fine: ScenarioRun, g1: Robot, timestep_s: float) -> Tracking:
    """The tracking of the same plan simulated at ``timestep_s``."""
    cfg = fine.cfg
    step_cfg = dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, timestep_s=timestep_s))
    torques = fine.planned.dynamics.joint_torques_nm
    sim = simulate(g1, fine.planned.trajectory, step_cfg, feedforward_nm=torques)
    return scenario_tracking(dataclasses.replace(fine, cfg=step_cfg, sim=sim))


def test_at_the_former_step_the_same_plan_saturates_the_ankle_servo(
    fine: ScenarioRun, g1: Robot
) -> None:
    track = _at_step(fine, g1, 1e-4)
    assert track.saturation_joint.endswith("ankle_pitch_joint"), track.to_dict()
    assert track.saturation_share > 0.005, track.to_dict()
    assert abs(track.takeoff_time_error_s) <= 0.010, track.to_dict()  # it still jumps


def test_at_the_default_step_the_same_plan_leaves_the_floor_in_the_com_shift(
    fine: ScenarioRun, g1: Robot
) -> None:
    track = _at_step(fine, g1, 5e-4)
    assert track.takeoff_time_error_s < -0.5, track.to_dict()  # off the floor at 0.9 s
