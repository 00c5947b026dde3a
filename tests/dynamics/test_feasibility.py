"""Feasibility checks of a plan's inverse dynamics, on synthetic dynamics with known answers."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jumpgen.config.params import FeasibilityParams
from jumpgen.dynamics.contact_dynamics import PlannedDynamics
from jumpgen.dynamics.feasibility import (
    TrunkTiltBound,
    check_dynamics,
    cop_outside_m,
    tilt_violation,
)
from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.robot import Robot
from jumpgen.vocabulary import ViolationKind

N = 100
T = np.arange(N) * 0.001
TOE_X, HEEL_X = 0.14, -0.06


def _dynamics(
    cop_x: np.ndarray,
    fz: np.ndarray,
    heels: np.ndarray,
    tau: np.ndarray,
    error: np.ndarray | None = None,
) -> PlannedDynamics:
    loaded = np.column_stack((np.ones(N, bool), np.ones(N, bool), heels, heels))
    points = np.zeros((N, 4, 3))
    points[:, :2, 0], points[:, 2:, 0] = TOE_X, HEEL_X
    wrench = np.zeros((N, 6))
    wrench[:, 2] = fz
    return PlannedDynamics(
        t=T,
        point_names=("l_toe", "r_toe", "l_heel", "r_heel"),
        loaded=loaded,
        contact_points_world_m=points,
        contact_forces_world_n=np.zeros((N, 4, 3)),
        required_wrench=wrench,
        wrench_error=np.zeros((N, 6)) if error is None else error,
        cop_x_m=cop_x,
        joint_torques_nm=tau,
        base_residual=np.zeros((N, 6)),
        raised_points=np.array([False, False, True, True]),
        friction=np.full(4, 1.0),
        forces_from_plan=False,
    )


def test_a_feasible_plan() -> None:
    dyn = _dynamics(np.full(N, 0.04), np.full(N, 600.0), np.ones(N, bool), np.full((N, 2), 10.0))
    report = check_dynamics(dyn, ("a", "b"), np.array([100.0, 20.0]), FeasibilityParams())
    assert report.feasible and report.torque_ratio_max == pytest.approx(0.5)
    assert report.cop_margin_min_m == pytest.approx(0.10)  # 0.04 is 10 cm from both ends


def test_pull_cop_and_torque_are_found_where_they_happen() -> None:
    cop = np.full(N, 0.04)
    cop[20:30] = TOE_X - 0.01  # heels down, 1 cm from the toe: inside, but within the margin
    fz = np.full(N, 600.0)
    fz[80:85] = -50.0  # the floor would have to pull
    tau = np.full((N, 2), 10.0)
    tau[60:62, 1] = 30.0
    dyn = _dynamics(cop, fz, np.ones(N, bool), tau)
    report = check_dynamics(dyn, ("a", "b"), np.array([100.0, 20.0]), FeasibilityParams())
    kinds = {(v.kind, v.where): v for v in report.violations}
    assert set(kinds) == {("cop", "contacts"), ("pull", "contacts"), ("torque", "b")}
    assert kinds["cop", "contacts"].time_s == pytest.approx(0.020)
    assert kinds["cop", "contacts"].duration_s == pytest.approx(0.010)
    assert kinds["cop", "contacts"].worst == pytest.approx(0.01)  # 1 cm into the 2 cm margin
    assert kinds["pull", "contacts"].worst == -50.0 and kinds["pull", "contacts"].time_s == 0.08
    assert kinds["torque", "b"].worst == 30.0 and kinds["torque", "b"].limit == 20.0
    assert report.cop_margin_min_m == pytest.approx(0.01)


def test_on_the_toes_the_cop_must_be_at_the_toe() -> None:
    heels = np.zeros(N, bool)
    cop = np.full(N, TOE_X)
    cop[50:] = TOE_X - 0.01  # 1 cm behind the toe line with the heels up: cannot be done
    dyn = _dynamics(cop, np.full(N, 600.0), heels, np.zeros((N, 1)))
    out = cop_outside_m(dyn, 0.02)
    assert np.all(out[:50] <= 1e-12) and out[50:] == pytest.approx(0.01)
    report = check_dynamics(dyn, ("a",), np.array([1.0]), FeasibilityParams())
    assert [v.kind for v in report.violations] == ["cop"]
    assert np.isnan(report.cop_margin_min_m)


def test_a_wrench_error_with_a_good_cop_is_friction() -> None:
    error = np.zeros((N, 6))
    error[10:15, 0] = 40.0
    dyn = _dynamics(np.full(N, 0.04), np.full(N, 600.0), np.ones(N, bool), np.zeros((N, 1)), error)
    report = check_dynamics(dyn, ("a",), np.array([1.0]), FeasibilityParams())
    assert [(v.kind, v.time_s, v.worst) for v in report.violations] == [("friction", 0.01, 40.0)]


def _with_forces(dyn: PlannedDynamics, forces: np.ndarray) -> PlannedDynamics:
    return dataclasses.replace(dyn, contact_forces_world_n=forces, forces_from_plan=True)


def test_a_plans_own_force_outside_its_pyramid_is_friction() -> None:
    """μ = 1: a toe pressed sideways harder than down leaves the pyramid (the wrench is met)."""
    dyn = _dynamics(np.full(N, 0.04), np.full(N, 600.0), np.ones(N, bool), np.zeros((N, 1)))
    forces = np.zeros((N, 4, 3))
    forces[:, :, 2] = 150.0
    forces[40:44, 0, 1], forces[40:44, 1, 1] = 170.0, -170.0  # |f_y| 20 N above μ f_z
    report = check_dynamics(_with_forces(dyn, forces), ("a",), np.array([1.0]), FeasibilityParams())
    assert [(v.kind, v.time_s, v.duration_s) for v in report.violations] == [
        ("friction", pytest.approx(0.040), pytest.approx(0.004))
    ]
    assert report.violations[0].worst == pytest.approx(20.0)


def test_a_plans_own_pulling_force_is_a_pull() -> None:
    """The sum pushes (600 N) but one heel pulls: the floor cannot do that."""
    dyn = _dynamics(np.full(N, 0.04), np.full(N, 600.0), np.ones(N, bool), np.zeros((N, 1)))
    forces = np.zeros((N, 4, 3))
    forces[:, :, 2] = 150.0
    forces[70:73, 2, 2], forces[70:73, 0, 2] = -5.0, 305.0
    report = check_dynamics(_with_forces(dyn, forces), ("a",), np.array([1.0]), FeasibilityParams())
    assert [(v.kind, v.time_s, v.worst) for v in report.violations] == [
        ("pull", pytest.approx(0.070), -5.0)
    ]


def test_a_centre_of_pressure_a_hair_off_the_toe_line_is_met() -> None:
    """0.1 mm behind the toe under 1000 N is a 0.1 N·m moment: within the wrench tolerance."""
    cop = np.full(N, TOE_X - 1e-4)
    dyn = _dynamics(cop, np.full(N, 1000.0), np.zeros(N, bool), np.zeros((N, 1)))
    assert check_dynamics(dyn, ("a",), np.array([1.0]), FeasibilityParams()).feasible


def test_flight_power_and_clearance_are_reported_from_the_plan(
    robot: Robot, no_swing: PlannedJump
) -> None:
    """Recomputed here from the plan's torques, rates and contact heights (independent loop)."""
    import pinocchio as pin

    planned = no_swing
    traj, dyn = planned.trajectory, planned.dynamics
    flight = np.asarray(traj.phase) == "flight"
    k_to = int(np.flatnonzero(~flight)[-1])
    power = np.abs(dyn.joint_torques_nm * traj.v[:, 6:])
    found = {(v.kind, v.where): v for v in planned.feasibility.violations}
    for j, name in enumerate(robot.joint_names):
        mirror = {"l_": "r_", "r_": "l_"}.get(name[:2], "") + name[2:]
        cols = [j] + ([robot.joint_names.index(mirror)] if mirror in robot.joint_names else [])
        cap = max(float(power[:k_to, c].max()) for c in cols)  # ground, without take-off
        over = float(power[flight, j].max()) > cap * (1 + 1e-6) + 1.0  # 1 W: noise of a held joint
        assert over == (("flight_power", name) in found)
        if over:
            assert found["flight_power", name].limit == pytest.approx(cap, rel=1e-12)
    # contact heights from Pinocchio's frames (sphere centre minus the radius)
    model, data = robot.pin_model, robot.pin_model.createData()
    vz = traj.takeoff_com_velocity_mps[1]
    airborne = np.flatnonzero(flight & (traj.t <= traj.takeoff_time_s + 2 * vz / 9.81))
    frames = [robot.site_frame_ids[s.name][0 if s.side == "left" else 1] for s in robot.foot.points]

    def heights(k: int) -> np.ndarray:
        pin.framesForwardKinematics(model, data, traj.q[k])
        return np.array([data.oMf[f].translation[2] for f in frames])

    z0 = heights(k_to)
    lowest = np.min([heights(int(k)) - z0 for k in airborne], axis=0)
    for i, s in enumerate(robot.foot.points):
        assert (lowest[i] < -1e-4) == (("clearance", s.site) in found)


def test_the_plans_violations_are_typed_and_saved_as_plain_strings(
    no_swing: PlannedJump,
) -> None:
    """Each kind is a `ViolationKind`; plan.json gets its plain string (``where`` stays a str)."""
    violations = no_swing.feasibility.violations
    assert violations, "the No Swing plan of the built-in robot has violations to type"
    for v in violations:
        assert isinstance(v.kind, ViolationKind) and type(v.where) is str
        saved = v.to_dict()
        assert type(saved["kind"]) is str and saved["kind"] == v.kind.value
        assert list(saved) == ["kind", "where", "time_s", "duration_s", "worst", "limit"]


def test_range_and_velocity_are_checked_over_the_whole_trajectory(
    robot: Robot, no_swing: PlannedJump
) -> None:
    """A knee pushed past its range and an ankle rate past its limit, found where they are.

    Checked against the trajectory residuals' own range and speed checks
    (`jumpgen.wholebody.violations`, a separate implementation) on the same samples.
    """
    from jumpgen.dynamics.feasibility import JointLimits
    from jumpgen.wholebody.violations import find_limit_violations, find_speed_violations

    traj, dyn = no_swing.trajectory, no_swing.dynamics
    limits = JointLimits(robot.joint_ranges_rad, robot.velocity_limits_rad_s)
    knee, ankle = robot.joint_index("l_knee"), robot.joint_index("r_ankle_pitch")
    q, v = traj.q.copy(), traj.v.copy()
    hi = robot.joint_ranges_rad[knee, 1]
    q[300:310, 7 + knee] = hi + np.linspace(1e-3, 1e-2, 10)  # out for 10 samples, worst +0.01 rad
    v[500:503, 6 + ankle] = -(robot.velocity_limits_rad_s[ankle] + 0.5)
    broken = dataclasses.replace(traj, q=q, v=v)
    report = check_dynamics(
        dyn, robot.joint_names, robot.torque_limits_nm, FeasibilityParams(), broken, (), limits
    )
    found = {(v.kind, v.where): v for v in report.violations}
    rng = found[ViolationKind.RANGE, "l_knee"]
    assert rng.time_s == traj.t[300] and rng.duration_s == pytest.approx(10 * 1e-3)
    assert rng.worst == pytest.approx(hi + 1e-2) and rng.limit == hi
    fast = found[ViolationKind.VELOCITY, "r_ankle_pitch"]
    assert fast.time_s == traj.t[500] and fast.duration_s == pytest.approx(3e-3)
    assert fast.worst == pytest.approx(robot.velocity_limits_rad_s[ankle] + 0.5)
    # the same joints as the residuals' checks, at the same first time and worst value
    ours = {w for (k, w) in found if k in (ViolationKind.RANGE, ViolationKind.VELOCITY)}
    theirs_q = find_limit_violations(
        robot.pin_model, traj.t, q, robot.joint_names, traj.joint_q_idx
    )
    v_idx = tuple(i - 1 for i in traj.joint_q_idx)
    theirs_v = find_speed_violations(
        traj.t, v, robot.joint_names, v_idx, robot.velocity_limits_rad_s
    )
    assert ours == {x.joint for x in theirs_q} | {x.joint for x in theirs_v}
    for x in theirs_q:
        assert found[ViolationKind.RANGE, x.joint].worst == pytest.approx(x.value_rad, abs=1e-12)
        assert found[ViolationKind.RANGE, x.joint].time_s == x.time_s
    # the unbroken plan: range and velocity as its residuals say
    kinds = {v.kind for v in no_swing.feasibility.violations}
    res = traj.residuals
    assert (ViolationKind.RANGE in kinds) == bool(res.joint_limit_violations)
    assert (ViolationKind.VELOCITY in kinds) == bool(res.joint_speed_violations)


@pytest.mark.parametrize(("fz_n", "pulls"), [(-4e-13, False), (-1e-3, True)])
def test_a_vertical_force_of_rounding_size_is_no_pull(fz_n: float, pulls: bool) -> None:
    """The built-in robot at mass ×0.8 planned −4e-13 N at two samples: a zero, not a pull."""
    fz = np.full(N, 600.0)
    fz[40:42] = fz_n
    dyn = _dynamics(np.full(N, 0.04), fz, np.ones(N, bool), np.zeros((N, 1)))
    report = check_dynamics(dyn, ("a",), np.array([1.0]), FeasibilityParams())
    assert any(v.kind is ViolationKind.PULL for v in report.violations) is pulls


def test_a_trunk_tilted_beyond_the_fall_bound_is_a_tilt_violation() -> None:
    """Found where the tilt exceeds the bound, its worst value and the bound as the limit."""
    dyn = _dynamics(np.full(N, 0.04), np.full(N, 600.0), np.ones(N, bool), np.zeros((N, 1)))
    tilt = np.linspace(0.5, 1.2, N)  # 0.5 + 0.7 k / 99: beyond 1.0 from k = 71
    bound = TrunkTiltBound(tilt, 1.0)
    feas = check_dynamics(dyn, ("knee",), np.array([100.0]), FeasibilityParams(), tilt=bound)
    (v,) = feas.violations
    assert v.kind is ViolationKind.TILT and v.where == "trunk"
    assert v.time_s == pytest.approx(T[71])
    assert v.duration_s == pytest.approx(29 * 0.001)
    assert (v.worst, v.limit) == (pytest.approx(1.2), 1.0)
    assert tilt_violation(T, TrunkTiltBound(tilt, 1.2)) is None  # at the bound: within
    assert check_dynamics(dyn, ("knee",), np.array([100.0]), FeasibilityParams()).feasible
