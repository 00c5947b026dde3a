"""The leg pitch servos' damping applied from each step's velocity (``sim.servo_damping``)."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from jumpgen.config import default_config
from jumpgen.robot import Robot
from jumpgen.sim.run import servo_damping_sampled
from jumpgen.sim.setup import build_sim_model, damping_control, restore_implicit_damping


def _with(method: str, mode: str, contact: str = "soft"):  # type: ignore[no-untyped-def]
    cfg = default_config()
    return dataclasses.replace(
        cfg,
        wholebody=dataclasses.replace(cfg.wholebody, method=method),
        dynamic=dataclasses.replace(cfg.dynamic, contact_model=contact),
        sim=dataclasses.replace(cfg.sim, servo_damping=mode),
    )


def test_auto_samples_the_damping_for_a_soft_dynamic_plan_only() -> None:
    assert servo_damping_sampled(_with("dynamic", "auto"))
    assert not servo_damping_sampled(_with("dynamic", "auto", "rigid"))
    assert not servo_damping_sampled(_with("kinematic", "auto"))
    assert servo_damping_sampled(_with("kinematic", "sampled"))
    assert not servo_damping_sampled(_with("dynamic", "implicit"))


def test_sampled_damping_marks_the_leg_pitch_joints(robot: Robot) -> None:
    sm = build_sim_model(robot, default_config().sim, sampled_damping=True)
    marked = {n for n, s in zip(sm.joint_names, sm.sampled_damping, strict=True) if s}
    legs = {
        getattr(robot.spec.roles[r], side)
        for r in ("hip", "knee", "ankle")
        for side in ("left", "right")
    }
    assert marked == legs
    implicit = build_sim_model(robot, default_config().sim)
    assert not implicit.sampled_damping.any()


def test_sampled_servo_gives_the_same_force_law(robot: Robot) -> None:
    """``kp (ctrl - q) - kv q̇`` whether MuJoCo or the loop applies the damping term."""
    params = default_config().sim
    sampled = build_sim_model(robot, params, sampled_damping=True)
    implicit = build_sim_model(robot, params)
    offset = np.random.default_rng(3).uniform(-0.05, 0.05, implicit.model.nu)
    forces = []
    for sm in (sampled, implicit):
        data = mujoco.MjData(sm.model)
        data.qpos[:] = sm.model.qpos0
        data.qpos[sm.act_qpos] += offset
        data.qvel[sm.act_dof] = np.linspace(-1.0, 1.0, sm.model.nu)
        ctrl = data.qpos[sm.act_qpos] + 0.001
        data.ctrl[:] = damping_control(sm, ctrl, data.qvel)
        mujoco.mj_forward(sm.model, data)
        forces.append(data.actuator_force.copy())
    expected = np.clip(
        sampled.kp * 0.001 - sampled.kv * np.linspace(-1.0, 1.0, sampled.model.nu),
        sampled.model.actuator_forcerange[:, 0],
        sampled.model.actuator_forcerange[:, 1],
    )
    np.testing.assert_allclose(forces[0], expected, atol=1e-9)
    np.testing.assert_allclose(forces[1], expected, atol=1e-9)
    restore_implicit_damping(sampled)
    np.testing.assert_array_equal(sampled.model.actuator_biasprm, implicit.model.actuator_biasprm)


def test_unstable_sampled_damping_stays_implicit(robot: Robot) -> None:
    """At a 5 ms step the ankle's Δt kv / M (1.9 at 0.5 ms) passes 2: nothing is sampled."""
    params = dataclasses.replace(default_config().sim, timestep_s=0.005)
    sm = build_sim_model(robot, params, sampled_damping=True)
    assert not sm.sampled_damping.any()
    assert sm.model.actuator_biasprm[:, 2] == pytest.approx(-sm.kv)
