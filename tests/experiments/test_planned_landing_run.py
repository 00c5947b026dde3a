"""A scenario run hands the plan's landing to the simulation's landing controller.

The built-in robot's dynamic No Swing at its calibrated stroke, with the landing planned
(``landing.planned``) and simulated in closed loop (``sim.landing = "controlled"``): the
controller follows the planned landing from the measured touchdown, and the robot lands.
"""

from __future__ import annotations

import dataclasses

import pytest

from jumpgen.config import load_config
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.sim import SimStatus

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def builtin() -> Robot:
    return load_robot(None)


def test_the_planned_landing_is_the_controllers_reference_and_the_robot_lands(
    builtin: Robot,
) -> None:
    cfg = load_config(None)
    cfg = dataclasses.replace(
        cfg,
        wholebody=dataclasses.replace(cfg.wholebody, method="dynamic"),
        slip=dataclasses.replace(cfg.slip, stroke_amplitude_m=0.084342),
        landing=dataclasses.replace(cfg.landing, planned=True),
        sim=dataclasses.replace(cfg.sim, landing="controlled"),
    )
    run = run_scenario(builtin, cfg, Scenario.NO_SWING)
    ref = run.planned.trajectory.landing_reference
    assert ref is not None and run.planned.feasibility.feasible
    assert run.sim.status is SimStatus.LANDED, run.sim.reason
    landing = run.sim.landing
    assert landing is not None
    # the measured touchdown within 10 ms of the planned one; the COM comes to rest where the
    # plan puts it: 2.0 mm of drift, where the controller's own references from the measured
    # touchdown (landing.planned = false) drift 19.1 mm on the same run
    assert abs(landing.touchdown_time_s - ref.t_touchdown_s) < 0.01
    assert abs(landing.com_drift_m) < 0.01
