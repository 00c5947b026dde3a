"""The G1's plan against the G1's own limits: what it breaks is named, by the URDF's numbers.

The paper's method scaled to the G1 (configs/g1.toml) does not stay within the G1's torque
limits (docs/robots.md). The plan must say so truthfully: its joint torques are checked here
by a second library (MuJoCo's inverse dynamics of the same motion and contact forces), every
joint over its URDF effort is named with that effort, and no range or velocity is broken.
"""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree as ET

import mujoco
import numpy as np
import pytest

from jumpgen.config import load_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import Robot, load_robot, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.robot.freejoint import quat_xyzw_to_matrix

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def g1() -> Robot:
    return load_robot(ROOT / "robots" / "g1" / "robot.toml")


@pytest.fixture(scope="module")
def plan(g1: Robot) -> PlannedJump:
    return plan_jump(g1, load_config(ROOT / "configs" / "g1.toml"), parse_scenario("no-swing"))


def _urdf_efforts(g1: Robot) -> dict[str, float]:
    assert g1.spec.urdf_path is not None
    out = {}
    for joint in ET.parse(g1.spec.urdf_path).getroot().iter("joint"):
        limit = joint.find("limit")
        if limit is not None and joint.get("type") == "revolute":
            out[joint.get("name", "")] = float(limit.get("effort", "nan"))
    return out


def _mj_torques(g1: Robot, plan: PlannedJump, k: int) -> np.ndarray:
    """MuJoCo's joint torques for sample k: M a + c − Σ Jᵀ f (no constraints, springs, dampers)."""
    model = mujoco.MjModel.from_xml_path(str(g1.mjcf_path))
    model.opt.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        | mujoco.mjtDisableBit.mjDSBL_SPRING
        | mujoco.mjtDisableBit.mjDSBL_DAMPER
    )
    data = mujoco.MjData(model)
    traj, dyn = plan.trajectory, plan.dynamics
    q, v, a = traj.q[k], traj.v[k], traj.a[k]
    data.qpos[:], data.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
    acc = a.copy()  # Pinocchio's local base acceleration -> MuJoCo's world linear one
    acc[:3] = quat_xyzw_to_matrix(q[3:7]) @ (a[:3] + np.cross(v[3:6], v[:3]))
    data.qacc[:] = acc
    mujoco.mj_inverse(model, data)
    tau = data.qfrc_inverse.copy()
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for p, site in enumerate(dyn.point_names):
        body = int(model.site_bodyid[model.site(site).id])
        mujoco.mj_jac(model, data, jacp, jacr, dyn.contact_points_world_m[k, p], body)
        tau -= jacp.T @ dyn.contact_forces_world_n[k, p]
    return tau[6:]


def test_planned_torques_by_mujoco(g1: Robot, plan: PlannedJump) -> None:
    """At the waist's worst sample and five seeded others, MuJoCo agrees to 1e-6 N·m."""
    tau = plan.dynamics.joint_torques_nm
    waist = g1.joint_index("waist_pitch_joint")
    ground = np.flatnonzero(plan.dynamics.loaded.any(axis=1))
    rng = np.random.default_rng(11)
    samples = [int(np.argmax(np.abs(tau[:, waist]))), *rng.choice(ground, 5, replace=False)]
    for k in samples:
        assert np.abs(_mj_torques(g1, plan, k) - tau[k]).max() < 1e-6


def test_every_broken_torque_limit_is_named(g1: Robot, plan: PlannedJump) -> None:
    efforts = _urdf_efforts(g1)
    worst = np.abs(plan.dynamics.joint_torques_nm).max(axis=0)
    named = {v.where: v for v in plan.feasibility.violations if v.kind == "torque"}
    for j, name in enumerate(g1.joint_names):
        assert g1.torque_limits_nm[j] == efforts[name]
        if worst[j] > efforts[name]:
            assert named[name].limit == efforts[name]
            assert named[name].worst == pytest.approx(worst[j], abs=1e-9)
        else:
            assert name not in named
    # what docs/robots.md reports: the waist pitch far over its 35 N·m
    assert named["waist_pitch_joint"].worst > 1.5 * 35.0
    assert not plan.feasibility.feasible


def test_range_and_velocity_respected(g1: Robot, plan: PlannedJump) -> None:
    res = plan.trajectory.residuals
    assert len(res.joint_limit_violations) == 0
    assert len(res.joint_speed_violations) == 0
    q = plan.trajectory.q[:, 7:]
    lo, hi = g1.joint_ranges_rad.T
    assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
    assert np.all(np.abs(plan.trajectory.v[:, 6:]) <= g1.velocity_limits_rad_s + 1e-9)
