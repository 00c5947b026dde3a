"""A scenario run with the default landing, and a calibration's probe of the same jump.

The built-in robot's dynamic No Swing at its calibrated stroke with the defaults: the landing
planned (``landing.planned``) and simulated in closed loop (``sim.landing = "controlled"``).
The controller follows the planned landing from the measured touchdown, and the robot lands.
A calibration's probe at the same stroke (`run_scenario` with ``probe``: the plan up to the
touchdown, the simulation up to the jump's end) measures the same jump, number for number,
and `complete_run` makes it that run.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jumpgen.config import load_config
from jumpgen.experiments.scenario_run import ScenarioRun, complete_run, run_scenario
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.sim import SimStatus

pytestmark = pytest.mark.slow  # a probe (2 s) and the run with its landing (8 s)


@pytest.fixture(scope="module")
def probe(robot: Robot) -> ScenarioRun:
    cfg = load_config(None)  # the defaults: the landing planned and simulated
    cfg = dataclasses.replace(
        cfg,
        wholebody=dataclasses.replace(cfg.wholebody, method="dynamic"),
        slip=dataclasses.replace(cfg.slip, stroke_amplitude_m=0.084342),
    )
    return run_scenario(robot, cfg, Scenario.NO_SWING, probe=True)


@pytest.fixture(scope="module")
def kept(robot: Robot, probe: ScenarioRun) -> ScenarioRun:
    return complete_run(robot, probe)


def test_the_planned_landing_is_the_controllers_reference_and_the_robot_lands(
    kept: ScenarioRun,
) -> None:
    run = kept
    assert not run.probe
    ref = run.planned.trajectory.landing_reference
    assert ref is not None and run.planned.feasibility.feasible
    assert run.sim.status is SimStatus.LANDED, run.sim.reason
    assert run.sim.reached_apex
    landing = run.sim.landing
    assert landing is not None
    # the measured touchdown within 10 ms of the planned one; the COM comes to rest where the
    # plan puts it: 2.0 mm of drift, where the controller's own references from the measured
    # touchdown (landing.planned = false) drift 19.1 mm on the same run
    assert abs(landing.touchdown_time_s - ref.t_touchdown_s) < 0.01
    assert abs(landing.com_drift_m) < 0.01
    # still within a second of the touchdown, over a body-weight-scale impact, every torque
    # within its limit
    assert 0.0 < landing.time_to_standstill_s < 1.0
    assert landing.peak_force_bw > 2.0
    assert max(landing.torque_share.values()) <= 1.0 + 1e-9


def test_a_probe_measures_the_jump_of_the_run_with_its_landing(
    probe: ScenarioRun, kept: ScenarioRun
) -> None:
    """The probe's plan is the full plan's first steps, its simulation the run's first rows."""
    assert probe.probe and probe.sim.status is SimStatus.JUMPED and probe.sim.landing is None
    short, full = probe.planned.trajectory, kept.planned.trajectory
    assert short.landing_reference is None and full.landing_reference is not None
    n = len(short.t)
    touchdown = full.phase_plan.touchdown_s
    assert touchdown is not None and n < len(full.t)
    assert short.t[-1] < touchdown <= short.t[-1] + 1.5 * (short.t[1] - short.t[0])
    assert short.phase_plan.touchdown_s == touchdown  # the flight checked as the full plan's
    for name in ("q", "v", "a"):
        assert np.array_equal(getattr(short, name), getattr(full, name)[:n]), name
    dyn_short, dyn_full = probe.planned.dynamics, kept.planned.dynamics
    assert np.array_equal(dyn_short.joint_torques_nm, dyn_full.joint_torques_nm[:n])
    assert probe.planned.feasibility.feasible == kept.planned.feasibility.feasible
    # the jump's numbers: every one the same (knee power, jump height, take-off, ...)
    jump = probe.sim.metrics.to_dict()
    assert jump | {"status": "landed"} == kept.sim.metrics.to_dict()
    assert jump["peak_power_w"]["knee"] > 350.0 and jump["jump_height_m"] > 0.2
    end = probe.sim.jump_end_index
    assert end == kept.sim.jump_end_index == len(probe.sim.table["t"]) - 1
    for key, column in probe.sim.table.items():
        assert np.array_equal(kept.sim.jump_table[key], column, equal_nan=True), key


def test_a_run_that_is_no_probe_is_kept_as_it_is(robot: Robot, kept: ScenarioRun) -> None:
    assert complete_run(robot, kept) is kept
