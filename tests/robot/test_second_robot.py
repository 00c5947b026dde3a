"""A second robot (tests/data/compact: 1.55 m, 48 kg, other joint names, 12 rad/s limits)
goes through the whole pipeline from its spec alone."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import default_config
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


def test_spec_masses_and_limits(compact_robot: Robot) -> None:
    r = compact_robot
    assert r.name == "compact" and r.dof == 22
    assert r.mass_kg == pytest.approx(48.0, abs=1e-9)
    assert float(np.sum(r.mj_model.body_mass)) == pytest.approx(48.0, abs=1e-9)
    limits = dict(zip(r.joint_names, r.velocity_limits_rad_s, strict=True))
    assert limits["left_elbow"] == limits["right_elbow"] == 20.0
    assert limits["left_knee"] == limits["torso_pitch"] == 12.0


def test_stance_com_over_foot_middle(compact_robot: Robot) -> None:
    q = compact_robot.stance_q(0.0, -0.3)
    com = pin.centerOfMass(compact_robot.pin_model, compact_robot.pin_model.createData(), q)
    pts = compact_robot.contact_points_world(q)
    assert com[0] == pytest.approx(pts[:, 0].mean(), abs=1e-3)


def test_arm_swing_plans_and_jumps_within_its_own_limits(compact_robot: Robot) -> None:
    """Default configuration: the plan meets its references, respects the robot's 12 rad/s
    limits (not the built-in robot's 15), and the simulated robot jumps."""
    run = run_scenario(compact_robot, default_config(), Scenario.ARM_SWING)
    res = run.planned.trajectory.residuals
    assert res.com_max_m < 1e-3 and res.toe_drift_max_m < 1e-4 and res.feasible
    tr = run.planned.trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))
    legs = np.abs(tr.state_rate[:n, 5:])  # trunk, hip, knee, ankle
    assert legs.max() <= 12.0 + 1e-9 and res.limits_active_s > 0  # the limit shaped the plan
    # its jump is measured whole; the default controlled landing does not hold it: the
    # paper's plan touches down at 2.18 s and the trunk tilts past the fall bound 64 ms later
    assert run.sim.reached_apex and run.sim.landing is not None
    assert run.sim.status.value == "fell" and run.sim.reason.startswith("trunk tilt"), (
        run.sim.reason
    )
    assert run.sim.metrics.jump_height_m > 0.1
