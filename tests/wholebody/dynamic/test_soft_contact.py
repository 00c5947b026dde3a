"""MuJoCo's soft contact law in the dynamic plan (`SoftContactAcceleration`, issue 24).

The law's numbers are checked against MuJoCo's own constraint rows: at a state with every
contact sphere in the floor (three depths: inside the impedance's ramp, past its width, and
a light touch) and a random velocity, ``mj_forward`` gives per pyramid edge ``efc_KBIP``,
``efc_R``, ``efc_D``, ``efc_aref``; the plan's rows (the code the stepper runs, on Pinocchio's
terms of the same state) must give the same numbers to 1e-9: the normal law's ``a_ref`` is the
mean of the four edges' and its ``R_n`` a quarter of the edges' common ``R``; the tangential
law's reference is the edges' half difference over μ.

A plan and its MuJoCo run (built-in robot, No Swing, soft) check that the plan's spheres sink
as deep as MuJoCo's settled ones and the tracking bounds of issue 24.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.experiments.scenario_run import ScenarioRun, scenario_tracking
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.sim.run import simulate
from jumpgen.wholebody.dynamic.constraints.soft_contact import SoftContactAcceleration
from jumpgen.wholebody.dynamic.setup import contact_rows
from jumpgen.wholebody.dynamic.terms import DynamicModel
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY

TOL = 1e-9


def soft_config() -> JumpgenConfig:
    """The defaults with ``dynamic.contact_model = "soft"``."""
    base = JumpgenConfig()
    return dataclasses.replace(
        base, dynamic=dataclasses.replace(base.dynamic, contact_model="soft")
    )


@pytest.mark.parametrize("depth_m", [0.0004, 0.0015, 0.00005])
def test_law_matches_mujoco_rows(any_robot: Robot, depth_m: float) -> None:
    robot = any_robot
    rows = contact_rows(robot, soft_config())
    assert isinstance(rows, SoftContactAcceleration)
    q = robot.stance_q(0.0, 0.0)
    q[2] -= depth_m
    v = np.random.default_rng(7).normal(0.0, 0.05, robot.pin_model.nv)
    m, d = robot.mj_model, mujoco.MjData(robot.mj_model)
    d.qpos[:], d.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
    mujoco.mj_forward(m, d)
    closed = tuple(range(len(robot.foot.points)))
    terms = DynamicModel(robot).evaluate(q, v, closed)
    eq = rows.compute_equalities(terms)
    lay = terms.layout
    assert d.ncon >= len(closed)
    for i, point in enumerate(robot.foot.points):
        (c,) = [
            c for c in range(d.ncon) if point.geom_id in (d.contact[c].geom1, d.contact[c].geom2)
        ]
        edges = np.flatnonzero(d.efc_id == c)
        assert len(edges) == 4
        assert np.all(d.efc_type[edges] == mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL)
        par, dist = rows.parameters[i], rows.distance(terms, i)
        assert dist == pytest.approx(d.efc_pos[edges[0]], abs=TOL)
        imp, imp_p = par.impedance(dist)
        kbip = np.array([par.stiffness, par.damping, imp, imp_p])
        np.testing.assert_allclose(d.efc_KBIP[edges], np.tile(kbip, (4, 1)), rtol=TOL, atol=TOL)
        np.testing.assert_allclose(d.efc_R[edges], par.row_regularisers(dist), rtol=TOL)
        np.testing.assert_allclose(d.efc_D[edges], 1.0 / par.row_regularisers(dist), rtol=TOL)
        force = lay.force(i)
        # normal law: the edges' mean reference, a quarter of their R
        assert eq.b[3 * i + 2] == pytest.approx(np.mean(d.efc_aref[edges]), abs=TOL)
        assert eq.A[3 * i + 2, force.start + 2] == pytest.approx(d.efc_R[edges[0]] / 4, rel=TOL)
        # tangential law along MuJoCo's tangents t1, t2: (aref_+ − aref_−) / (2 μ)
        frame = d.contact[c].frame.reshape(3, 3)
        mu = d.contact[c].friction[0]
        for k, t in enumerate(frame[1:]):
            ref = (d.efc_aref[edges[2 * k]] - d.efc_aref[edges[2 * k + 1]]) / (2 * mu)
            assert t @ np.append(eq.b[3 * i : 3 * i + 2], 0.0) == pytest.approx(ref, abs=TOL)
        r_t = eq.A[3 * i, force.start]
        assert r_t == pytest.approx(d.efc_R[edges[0]] / (2 * mu * mu), rel=TOL)
        assert eq.A[3 * i + 1, force.start + 1] == r_t


# --- plan + simulation (built-in robot, No Swing, module scope, slow) ---------------------
# The built-in robot, not the compact one: the compact robot's ankle reaches its −0.6 rad
# range at the heel-off (1.43 s), where its soft plan's toes leave the floor and the plan
# takes off falling (docs/simulation.md); the built-in robot's range is −0.80 rad.

#: The issue's bounds on the tracking (summary.json ``tracking``).
TAKEOFF_TOL_S, COM_TOL_M, AIRBORNE_TOL_S, SATURATION_TOL = 0.010, 0.020, 0.002, 0.01


@pytest.fixture(scope="module")
def soft_plan(robot: Robot) -> PlannedJump:
    return plan_jump(robot, _dynamic(soft_config()), Scenario.NO_SWING)


@pytest.fixture(scope="module")
def soft_run(robot: Robot, soft_plan: PlannedJump) -> ScenarioRun:
    cfg = _dynamic(soft_config())
    sim = simulate(
        robot, soft_plan.trajectory, cfg, feedforward_nm=soft_plan.dynamics.joint_torques_nm
    )
    return ScenarioRun(Scenario.NO_SWING, cfg, soft_plan, sim)


def _dynamic(cfg: JumpgenConfig) -> JumpgenConfig:
    return dataclasses.replace(cfg, wholebody=dataclasses.replace(cfg.wholebody, method="dynamic"))


@pytest.mark.slow
def test_plan_sinks_as_mujoco_settles(robot: Robot, soft_run: ScenarioRun) -> None:
    """Standing before the motion, the plan's spheres sit as deep as MuJoCo's settled ones."""
    traj, table = soft_run.planned.trajectory, soft_run.sim.table
    k = int(np.argmin(np.abs(traj.t - 0.2)))
    j = int(np.argmin(np.abs(table["t"] - 0.2)))
    planned = robot.contact_points_world(traj.q[k])[:, 2]
    simulated = np.array([table[f"pos:{p.site}_z"][j] for p in robot.foot.points])
    sink = robot.contact_radius_m - simulated
    assert np.all(sink > 0.5e-3)  # a real sink (a rigid plan has none)
    np.testing.assert_allclose(planned, simulated, atol=5e-5)


@pytest.mark.slow
def test_soft_plan_tracks(soft_run: ScenarioRun) -> None:
    assert soft_run.planned.feasibility.feasible
    t = scenario_tracking(soft_run)
    assert abs(t.takeoff_time_error_s) <= TAKEOFF_TOL_S
    assert t.com_error_max_m <= COM_TOL_M
    assert t.airborne_longest_s <= AIRBORNE_TOL_S
    assert t.saturation_share < SATURATION_TOL
    assert abs(t.takeoff_velocity_error) <= 0.08  # measured −6.2 % (rigid: +16.7 %)


@pytest.mark.slow
def test_soft_plan_takeoff_velocity_within_five_percent(soft_run: ScenarioRun) -> None:
    """With the leg servos' damping sampled (`sim.servo_damping`) the toes no longer bounce."""
    assert abs(scenario_tracking(soft_run).takeoff_velocity_error) <= 0.05


def test_law_regularisers_are_those_of_the_rows(robot: Robot) -> None:
    """`law_regularisers` (the stepper's) against `row_regularisers` read by the laws."""
    rows = contact_rows(robot, soft_config())
    assert isinstance(rows, SoftContactAcceleration)
    par = rows.parameters[0]
    for dist in np.linspace(-0.003, par.margin_m, 13):
        imp, _ = par.impedance(dist)
        efc_r = par.row_regularisers(dist, imp)
        expected = (par.normal_from_rows(efc_r), par.tangential_from_rows(efc_r))
        assert par.law_regularisers(dist, imp) == expected


def test_a_point_above_the_floor_has_no_force(robot: Robot) -> None:
    """Raised above the margin: f = 0 rows for that point, the law for the others."""
    rows = contact_rows(robot, soft_config())
    assert isinstance(rows, SoftContactAcceleration)
    q = robot.stance_q(0.0, 0.0)
    q[2] -= 0.0005
    v = np.random.default_rng(3).normal(0.0, 0.05, robot.pin_model.nv)
    model = DynamicModel(robot)
    closed = tuple(range(len(robot.foot.points)))
    sunk = rows.compute_equalities(model.evaluate(q, v, closed))
    q[2] += 0.01  # every point 9.5 mm up
    up = model.evaluate(q, v, closed)
    eq, lay = rows.compute_equalities(up), up.layout
    np.testing.assert_array_equal(eq.A[:, lay.acc], 0.0)
    np.testing.assert_array_equal(eq.A[:, lay.forces], np.eye(3 * len(closed)))
    np.testing.assert_array_equal(eq.b, 0.0)
    assert np.abs(sunk.A[:, lay.acc]).max() > 0.1 and np.abs(sunk.b).max() > 0.0


@pytest.mark.slow
def test_the_simulated_feet_carry_the_planned_load(robot: Robot, soft_run: ScenarioRun) -> None:
    """Per contact point, MuJoCo's normal force follows the plan's up to 5 ms before take-off.

    With the damping integrated implicitly (``sim.servo_damping = "implicit"``) the heels
    unloaded and the toes hopped (largest errors 90 and 647 N at the calibrated stroke,
    docs/simulation.md "Servo damping"); sampled they stay within 20–36 N.
    """
    traj, table = soft_run.planned.trajectory, soft_run.sim.table
    planned = traj.extras[PLAN_FORCES_KEY][:, :, 2]
    t_plan = traj.t - traj.t[0]
    window = (t_plan >= 0.5) & (t_plan <= traj.takeoff_time_s - traj.t[0] - 0.005)
    rows = np.searchsorted(table["t"], t_plan[window] - 1e-9)
    tiptoe = np.asarray(traj.phase)[window].astype(str) == "tiptoe"
    assert tiptoe.sum() > 50
    for k, point in enumerate(robot.foot.points):
        simulated = table[f"grf:{point.site}_z"][rows]
        assert np.abs(simulated - planned[window, k]).max() < 50.0, point.site
        if robot.foot.stays_on_tiptoe[k]:
            assert simulated[tiptoe].min() > 100.0, point.site  # no hop on the tiptoe
