"""The landing of the built-in robot's mass variants, dynamic method, in physics (issue 25).

Every scenario with the planned landing (``[landing] planned``) and the closed-loop landing
controller (``[sim] landing = "controlled"``), at the nominal robot's calibrated strokes (no
calibration on the variants): the robot with its mass × 0.8 and × 1.2 (a spec variant,
``[model] mass_scale``: planned and simulated on the variant), and the nominal plan simulated
with the torso 10 % heavier in MuJoCo only. Each run is simulated through its landing to the
1 s standstill (or its fall); the runs are shared by the tests of this module.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import pytest

from jumpgen.config import JumpgenConfig, default_config, with_value
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.experiments.scenario_run import ScenarioRun, run_scenario
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.trunk import trunk_tilts_rad
from jumpgen.sim import SimResult, SimStatus, simulate
from jumpgen.vocabulary import ViolationKind
from mass_variant import scaled_spec

pytestmark = pytest.mark.slow  # nine plans (5-10 s) and simulations to standstill (3-10 s)

#: The dynamic method's calibrated strokes of the nominal robot (docs/robots.md) [m].
STROKES_M = {"no-swing": 0.084342, "add-swing": 0.081366, "arm-swing": 0.081818}
#: The strokes `jumpgen run --calibrate` finds for the robot with its mass x 1.2 (the knee
#: target not reached: the largest stroke whose plan is feasible, docs/simulation.md) [m].
HEAVIER_CALIBRATED_M = {"add-swing": 0.05924170296922932, "arm-swing": 0.049375}


def landing_cfg(scenario: str, stroke_m: float | None = None) -> JumpgenConfig:
    cfg = with_value(default_config(), "wholebody.method", "dynamic")
    cfg = with_value(cfg, "landing.planned", True)
    cfg = with_value(cfg, "sim.landing", "controlled")
    stroke = STROKES_M[scenario] if stroke_m is None else stroke_m
    return with_value(cfg, "slip.stroke_amplitude_m", stroke)


@pytest.fixture(scope="module")
def variant_run(
    tmp_path_factory: pytest.TempPathFactory,
) -> Callable[..., ScenarioRun]:
    """The run of a scenario on the robot with its mass × a scale, made once per module.

    Called as ``run(scale, scenario[, stroke_m])``: the nominal robot's stroke unless given.
    """
    robots: dict[float, Robot] = {}
    runs: dict[tuple[float, str, float | None], ScenarioRun] = {}

    def run(scale: float, scenario: str, stroke_m: float | None = None) -> ScenarioRun:
        if scale not in robots:
            robots[scale] = load_robot(scaled_spec(tmp_path_factory.mktemp("mass"), scale))
        if (scale, scenario, stroke_m) not in runs:
            runs[scale, scenario, stroke_m] = run_scenario(
                robots[scale], landing_cfg(scenario, stroke_m), parse_scenario(scenario)
            )
        return runs[scale, scenario, stroke_m]

    return run


def assert_landed(sim: SimResult) -> None:
    """Landed and stood still, the actuators unsaturated and within the torque limits."""
    assert sim.status is SimStatus.LANDED, sim.reason
    lm = sim.landing
    assert lm is not None
    assert lm.touchdown_velocity_mps < -1.5  # it came down from a flight
    assert 0.0 < lm.time_to_standstill_s < 3.0
    assert max(lm.torque_share.values()) <= 1.0 + 1e-9
    assert lm.saturated_share == 0.0
    assert abs(lm.com_drift_m) < 0.05


@pytest.mark.parametrize(
    ("scale", "scenario"),
    [
        (0.8, "no-swing"),
        (0.8, "add-swing"),
        (0.8, "arm-swing"),
        (1.2, "no-swing"),
    ],
)
def test_the_mass_variant_lands(
    variant_run: Callable[..., ScenarioRun], scale: float, scenario: str
) -> None:
    run = variant_run(scale, scenario)
    assert run.planned.trajectory.landing is not None, run.planned.trajectory.landing_failure
    assert_landed(run.sim)


@pytest.mark.parametrize(
    ("scenario", "says"), [("add-swing", "tilt violation"), ("arm-swing", "no landing")]
)
def test_the_heavier_variant_at_the_nominal_stroke_keeps_its_trunk_up_and_says_it_cannot_land(
    variant_run: Callable[..., ScenarioRun], robot: Robot, scenario: str, says: str
) -> None:
    """Mass x 1.2 at the nominal robot's strokes: the plan holds the trunk below the fall bound.

    Without the plan's tilt bound these plans pitched the trunk (base pitch + waist) to 1.01-1.03
    rad before or at their take-off, past ``sim.fall_tilt_rad`` = 1.0, with every plan check
    passed, and the simulation fell at 1.77-1.78 s, before any landing. With the bound
    (`jumpgen.wholebody.dynamic.constraints.TrunkTilt`, measured 2026-12-22) the trunk stays at
    0.959 / 0.953 rad up to the take-off and the simulation flies past its apex; neither can
    land, and the plan says so: the Add Swing's planned landing tips over (its ``tilt`` check,
    with torque and CoP violations, reports it), the Arm Swing's cannot be planned (the plan
    ends in flight, ``landing_failure``). The simulation falls (trunk tilt) at 2.089 s in its
    flight / 2.145 s after its touchdown. Calibrated on the variant they land (below).
    """
    run = variant_run(1.2, scenario)
    traj = run.planned.trajectory
    bound = run.cfg.sim.fall_tilt_rad - run.cfg.dynamic.tilt_margin_rad
    tilt = trunk_tilts_rad(robot, traj.q)  # the variant's kinematics are the nominal robot's
    before = traj.t <= traj.takeoff_time_s
    assert 0.9 < tilt[before].max() <= bound
    kinds = {v.kind for v in run.planned.feasibility.violations}
    if says == "tilt violation":
        assert traj.landing is not None and ViolationKind.TILT in kinds
        (v,) = [v for v in run.planned.feasibility.violations if v.kind is ViolationKind.TILT]
        assert v.time_s > traj.takeoff_time_s and v.limit == run.cfg.sim.fall_tilt_rad
    else:
        assert traj.landing is None and traj.landing_failure is not None
        assert "landing at t =" in traj.landing_failure
        assert tilt.max() <= bound  # the plan up to the end of its flight
    # the simulation flies past its apex before it falls (without the bound: before take-off)
    assert run.sim.status is SimStatus.FELL and "trunk tilt" in run.sim.reason
    assert run.sim.apex_index is not None and run.sim.jump_complete


@pytest.mark.parametrize("scenario", list(HEAVIER_CALIBRATED_M))
def test_the_heavier_variant_lands_at_its_own_calibrated_stroke(
    variant_run: Callable[..., ScenarioRun], scenario: str
) -> None:
    """Mass x 1.2 at the stroke its calibration finds: the plan feasible, the landing too."""
    run = variant_run(1.2, scenario, HEAVIER_CALIBRATED_M[scenario])
    assert run.planned.feasibility.feasible, run.planned.feasibility.to_dict()
    assert run.planned.trajectory.landing is not None, run.planned.trajectory.landing_failure
    assert_landed(run.sim)


@pytest.fixture(scope="module")
def heavier_torso() -> Robot:
    """The built-in robot with its torso 10 % heavier (mass and inertia) in MuJoCo only."""
    heavier = load_robot()  # its own models: the session's robot stays nominal
    torso = mujoco.mj_name2id(heavier.mj_model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    heavier.mj_model.body_mass[torso] *= 1.1
    heavier.mj_model.body_inertia[torso] *= 1.1
    return heavier


@pytest.mark.parametrize("scenario", list(STROKES_M))
def test_the_nominal_plan_lands_with_a_heavier_torso(
    robot: Robot, heavier_torso: Robot, scenario: str
) -> None:
    """Planned (and its landing controlled) on the nominal model, simulated on the heavier."""
    cfg = landing_cfg(scenario)
    planned = plan_jump(robot, cfg, parse_scenario(scenario))
    assert planned.trajectory.landing is not None, planned.trajectory.landing_failure
    sim = simulate(
        heavier_torso,
        planned.trajectory,
        cfg,
        feedforward_nm=planned.dynamics.joint_torques_nm,
        planned_landing=planned.trajectory.landing_reference,
    )
    assert heavier_torso.mass_kg == robot.mass_kg  # Pinocchio's model (the controller's) nominal
    torso = mujoco.mj_name2id(robot.mj_model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    assert heavier_torso.mj_model.body_mass[torso] == pytest.approx(
        1.1 * robot.mj_model.body_mass[torso]
    )
    assert_landed(sim)


def test_the_variants_are_the_robot_scaled(
    variant_run: Callable[..., ScenarioRun], robot: Robot
) -> None:
    """The runs were made on the scaled robots: planned weight and mass follow the scale."""
    for scale in (0.8, 1.2):
        run = variant_run(scale, "no-swing")
        assert run.sim.landing is not None
        assert run.planned.trajectory.landing is not None
        body_weight = run.planned.trajectory.landing.body_weight_n
        assert body_weight == pytest.approx(scale * robot.mass_kg * 9.81, rel=1e-3)
