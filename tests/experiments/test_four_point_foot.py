"""The built-in robot described with four contact points per foot, planned and simulated.

The variant (`four_point_foot`) has the toe and heel spheres split into the sole's corners,
±2 cm across the foot: eight points, none named toe or heel. Its plan must hold the contact
forces the motion needs, point by point: at every ground sample the planned forces of the
eight points sum to ``m (a_G + g)``, with ``a_G`` the COM acceleration Pinocchio computes from
the planned ``q, v, a`` (`pinocchio.centerOfMass`, not the centroidal momentum rate the
inverse dynamics uses). The files carry one column per point and per site, and the
simulation loads all eight spheres while standing.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from four_point_foot import POINT_NAMES, TIPTOE_NAMES
from jumpgen.config import default_config, with_value
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.experiments.scenario_run import ScenarioRun, run_scenario, write_scenario
from jumpgen.planning.scenarios import Scenario
from jumpgen.planning.slip import GRAVITY_M_S2
from jumpgen.results.schema import SIM_CSV, TRAJECTORY_CSV, point_force_column
from jumpgen.robot import Robot

FORCE_SUM_TOL_N = 2.0
"""The planned forces meet ``m (a_G + g)`` to this [N]: the feasibility check's wrench
tolerance (``feasibility.wrench_tolerance_n``; NNLS and finite-difference accelerations)."""
IDENTITY_TOL_N = 1e-6
"""Σ f + the reported force error equals m (a_G + g) to this [N] (rounding)."""
STANCE_LOAD_N = 20.0
"""Each sphere carries at least this much while standing (the robot's weight is ~589 N) [N]."""


@pytest.fixture(scope="module")
def run(four_point_robot: Robot) -> ScenarioRun:
    # the jump on eight spheres is tested, not the landing: with the default controlled landing
    # the paper's uncalibrated Arm Swing falls 1.6 s after its touchdown (COM at 0.460 m at
    # 3.801 s), so the jump-only verification keeps the run to the jump
    cfg = with_value(default_config(), "sim.landing", "none")
    return run_scenario(four_point_robot, cfg, Scenario.ARM_SWING)


@pytest.fixture(scope="module")
def written(run: ScenarioRun, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_scenario(tmp_path_factory.mktemp("four-point-run"), run)


def _header(path: Path) -> list[str]:
    with path.open(encoding="utf-8") as fh:
        return next(csv.reader(fh))


def test_the_foot_model_has_eight_named_points(four_point_robot: Robot) -> None:
    foot = four_point_robot.foot
    assert foot.names == POINT_NAMES and foot.tiptoe_names == TIPTOE_NAMES
    assert [(p.name, p.side) for p in foot.points] == [
        (n, s) for n in POINT_NAMES for s in ("left", "right")
    ]
    assert len({p.geom_id for p in foot.points}) == 8


@pytest.mark.slow
def test_planned_forces_sum_to_m_times_com_acceleration_plus_g(
    four_point_robot: Robot, run: ScenarioRun
) -> None:
    """Σ f = m (a_G + g) wherever the floor can provide the motion's wrench.

    Where it cannot (the plan's reported ``cop``/``friction``/``pull`` violations: the centre
    of pressure the tiptoe asks for lies beyond the front points, and the take-off sample),
    the forces fall short by exactly the reported wrench error.
    """
    dyn, traj = run.planned.dynamics, run.planned.trajectory
    assert dyn.contact_forces_world_n.shape[1] == 8
    model = four_point_robot.pin_model
    data = model.createData()
    ground = np.flatnonzero(dyn.loaded.any(axis=1))
    assert ground.size > 1000
    gravity = np.array([0.0, 0.0, GRAVITY_M_S2])
    off = np.empty(ground.size)
    for i, k in enumerate(ground):
        pin.centerOfMass(model, data, traj.q[k], traj.v[k], traj.a[k])
        expected = four_point_robot.mass_kg * (data.acom[0] + gravity)
        total = dyn.contact_forces_world_n[k].sum(axis=0)
        off[i] = np.abs(total - expected).max()
        # the shortfall is the reported one (a_G from Pinocchio's COM, not the momentum rate)
        assert np.abs(total + dyn.wrench_error[k, :3] - expected).max() < IDENTITY_TOL_N
    met = np.linalg.norm(dyn.wrench_error[ground], axis=1) < FORCE_SUM_TOL_N
    assert off[met].max() < FORCE_SUM_TOL_N, off[met].max()
    assert met.mean() > 0.8  # measured: 1579 of 1860 ground samples
    contact_kinds = {"cop", "friction", "pull"}
    windows = [v for v in run.planned.feasibility.violations if v.kind in contact_kinds]
    t_unmet = traj.t[ground[~met]]
    inside = np.zeros(t_unmet.size, dtype=bool)
    for v in windows:
        inside |= (t_unmet >= v.time_s - 1e-9) & (t_unmet <= v.time_s + v.duration_s + 1e-9)
    assert inside.all(), t_unmet[~inside]
    # every point carries load somewhere in the plan; the front ones are the tiptoe's
    assert np.all(dyn.contact_forces_world_n[ground, :, 2].max(axis=0) > STANCE_LOAD_N)
    assert dyn.raised_points.tolist() == [False] * 4 + [True] * 4


@pytest.mark.slow
def test_the_plan_is_the_two_point_robots(robot: Robot, run: ScenarioRun) -> None:
    """The pivot of the four-point foot is the toe site: the joint motion is unchanged."""
    two_point = plan_jump(robot, default_config(), Scenario.ARM_SWING)
    assert np.abs(run.planned.trajectory.q - two_point.trajectory.q).max() < 1e-9


@pytest.mark.slow
def test_files_carry_one_column_per_point_and_site(four_point_robot: Robot, written: Path) -> None:
    sites = four_point_robot.foot.sites
    sim = _header(written / SIM_CSV.file_name)
    assert sim == SIM_CSV.header(four_point_robot.joint_names, sites, POINT_NAMES)
    assert [c for c in sim if c.startswith("grf_")] == [point_force_column(n) for n in POINT_NAMES]
    assert sum(c.startswith("grf:") for c in sim) == 16  # x and z of each of the 8 spheres
    traj = _header(written / TRAJECTORY_CSV.file_name)
    assert traj == TRAJECTORY_CSV.header(four_point_robot.joint_names, sites)


@pytest.mark.slow
def test_the_simulation_loads_all_eight_spheres(four_point_robot: Robot, run: ScenarioRun) -> None:
    table = run.sim.table
    standing = table["t"] < 0.1
    assert standing.sum() > 10
    for site in four_point_robot.foot.sites:
        assert table[f"grf:{site}_z"][standing].min() > STANCE_LOAD_N, site
    total = sum(table[point_force_column(n)] for n in POINT_NAMES)
    weight = four_point_robot.mass_kg * GRAVITY_M_S2
    assert abs(float(np.median(total[standing])) - weight) < 0.02 * weight
    assert run.sim.status.value == "jumped"
