"""The plan's inverse dynamics in trajectory.csv, checked from the file with MuJoCo alone.

Independent of the planner's code: the velocities and accelerations are finite differences of
the written configurations (MuJoCo's `mj_differentiatePos`, the accelerations centred as the
planner's), the torques come from MuJoCo's `mj_inverse` minus the transposed contact
Jacobians times the written forces, and the COM from MuJoCo's subtree COM.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from jumpgen.cli.main import main
from jumpgen.results import BASE_COLUMNS, read_csv
from jumpgen.robot import Robot

SITES = ("l_toe", "r_toe", "l_heel", "r_heel")


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("plan") / "no_swing"
    assert main(["plan", "--scenario", "no-swing", "--out", str(out)]) == 0
    return out


def _inverse(robot: Robot, cols: dict[str, np.ndarray]):  # type: ignore[no-untyped-def]
    m = robot.mj_model
    t = cols["t"]
    dt = float(t[1] - t[0])
    qpos = np.column_stack([cols[c] for c in BASE_COLUMNS] + [cols[j] for j in robot.joint_names])
    n = len(t)
    qvel = np.zeros((n, m.nv))
    for k in range(n - 1):
        mujoco.mj_differentiatePos(m, qvel[k], dt, qpos[k], qpos[k + 1])
    qacc = np.gradient(qvel, dt, axis=0)
    model = mujoco.MjModel.from_xml_path(str(robot.spec.mjcf_path))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    data = mujoco.MjData(model)
    tau = np.zeros((n, model.nv))
    com = np.zeros((n, 3))
    for k in range(n):
        data.qpos[:], data.qvel[:], data.qacc[:] = qpos[k], qvel[k], qacc[k]
        mujoco.mj_inverse(model, data)
        tau[k] = data.qfrc_inverse
        for s in SITES:
            sid = model.site(s).id
            point = data.site_xpos[sid] - [0.0, 0.0, robot.contact_radius_m]
            jac = np.zeros((3, model.nv))
            mujoco.mj_jac(model, data, jac, None, point, int(model.site_bodyid[sid]))
            tau[k] -= jac.T @ np.array([cols[f"grf:{s}_x"][k], 0.0, cols[f"grf:{s}_z"][k]])
        com[k] = data.subtree_com[1]
    return t, tau, com


def test_torques_and_forces_agree_with_mujoco(robot: Robot, planned: Path) -> None:
    cols = read_csv(planned / "trajectory.csv")
    plan = json.loads((planned / "plan.json").read_text())
    t, tau, com = _inverse(robot, cols)
    takeoff = plan["takeoff_time_s"]
    # Inside the ground phase, away from its two ends (the finite differences there span
    # the start and the take-off).
    inside = (t > 0.01) & (t < takeoff - 0.01)
    planned_tau = np.column_stack([cols[f"tau:{j}"] for j in robot.joint_names])
    scale = np.abs(planned_tau[inside]).max()
    assert scale > 50.0  # the knees and hips carry the body: a real test
    np.testing.assert_allclose(tau[inside, 6:], planned_tau[inside], atol=0.02 * scale)
    # Where the floor can realise the motion (the COM shift, feet flat), the forces do: the
    # free flyer needs nothing else, and the vertical forces carry m (a_z + g).
    shift = (t > 0.01) & (t < plan["config"]["tiptoe"]["com_shift_s"] - 0.01)
    assert np.abs(tau[shift, :6]).max() < 2.0
    dt = float(t[1] - t[0])
    a_z = np.gradient(np.gradient(com[:, 2], dt), dt)
    f_z = sum(cols[f"grf:{s}_z"] for s in SITES)
    mg = robot.mass_kg * 9.81
    np.testing.assert_allclose(f_z[shift], robot.mass_kg * (a_z[shift] + 9.81), atol=0.005 * mg)
    assert np.all(f_z >= -1e-9)  # the floor never pulls in the written forces
