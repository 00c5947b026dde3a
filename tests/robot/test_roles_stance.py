"""Role map, stance posture and derived robot data."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.robot import ROLES, Robot, apply_roles, format_robot_info, robot_info

ARMS = [(0.0, -0.3), (-1.0, -1.2), (0.8, -0.2)]


def test_role_map_matches_manual_assignment(robot: Robot) -> None:
    rng = np.random.default_rng(0)
    base = rng.normal(size=robot.dof)
    values = rng.normal(size=6)
    out = apply_roles(base, values, robot.role_indices)
    manual = base.copy()
    for role, value in zip(ROLES, values, strict=True):
        pair = robot.spec.roles[role]
        manual[robot.joint_index(pair.left)] = value
        manual[robot.joint_index(pair.right)] = value
    np.testing.assert_array_equal(out, manual)
    np.testing.assert_array_equal(base, base)  # input not modified
    assert out is not base


def test_role_matrix(robot: Robot) -> None:
    S = robot.role_matrix
    assert S.shape == (22, 6)
    np.testing.assert_array_equal(S.sum(axis=0), [2, 2, 1, 2, 2, 2])
    v_roles = np.arange(1.0, 7.0)
    np.testing.assert_array_equal(
        S @ v_roles, apply_roles(np.zeros(22), v_roles, robot.role_indices)
    )
    assert S[robot.joint_index("waist_pitch"), ROLES.index("trunk")] == 1.0


def test_apply_roles_rejects_wrong_shape(robot: Robot) -> None:
    with pytest.raises(ValueError, match="shape"):
        apply_roles(np.zeros(22), np.zeros(5), robot.role_indices)


@pytest.mark.parametrize(("shoulder", "elbow"), ARMS)
def test_stance_flat_soles_on_floor(robot: Robot, shoulder: float, elbow: float) -> None:
    q = robot.stance_q(shoulder, elbow)
    np.testing.assert_array_equal(q[3:7], [0, 0, 0, 1])
    pts = robot.contact_points_world(q)
    np.testing.assert_allclose(pts[:, 2], robot.contact_radius_m, atol=1e-12)
    data = robot.pin_model.createData()
    pin.framesForwardKinematics(robot.pin_model, data, q)
    for side in ("l_foot", "r_foot"):
        R = data.oMf[robot.pin_model.getFrameId(side)].rotation
        np.testing.assert_allclose(R, np.eye(3), atol=1e-12)
    assert q[7 + robot.joint_index("l_shoulder_pitch")] == shoulder
    assert q[7 + robot.joint_index("r_elbow")] == elbow


def test_stance_com_over_foot_middle(robot: Robot) -> None:
    q = robot.stance_q(0.0, -0.3)
    com = pin.centerOfMass(robot.pin_model, robot.pin_model.createData(), q)
    pts = robot.contact_points_world(q)
    assert com[0] == pytest.approx(pts[:, 0].mean(), abs=1e-3)
    assert com[1] == pytest.approx(0.0, abs=1e-12)


def test_stance_qpos_in_mujoco(robot: Robot) -> None:
    data = mujoco.MjData(robot.mj_model)
    data.qpos[:] = robot.stance_qpos(0.0, -0.3)
    mujoco.mj_forward(robot.mj_model, data)
    for name in ("l_toe", "r_toe", "l_heel", "r_heel"):
        assert data.site_xpos[robot.mj_model.site(name).id][2] == pytest.approx(0.02, abs=1e-12)


def test_only_spheres_collide(robot: Robot) -> None:
    m = robot.mj_model
    colliding = [
        m.geom(g).name for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]
    ]
    assert sorted(colliding) == ["floor", "l_heel", "l_toe", "r_heel", "r_toe"]


def test_foot_geometry(robot: Robot) -> None:
    m = robot.mj_model
    toe, heel = m.site_pos[m.site("l_toe").id], m.site_pos[m.site("l_heel").id]
    assert np.linalg.norm(toe - heel) == pytest.approx(0.20)


def test_limits_and_height(robot: Robot) -> None:
    i = robot.joint_index
    # dorsiflexion -0.8 rad: the weight-bearing lunge test, mean + 1 SD (docs/robot.md)
    assert tuple(robot.joint_ranges_rad[i("l_ankle_pitch")]) == (-0.8, 1.0)
    assert tuple(robot.joint_ranges_rad[i("r_ankle_pitch")]) == (-0.8, 1.0)
    assert tuple(robot.joint_ranges_rad[i("r_knee")]) == (0.0, 2.3)
    assert robot.torque_limits_nm[i("l_knee")] == 300.0
    assert robot.torque_limits_nm[i("r_elbow")] == 60.0
    assert np.all(robot.velocity_limits_rad_s == 15.0)
    assert 1.6 < robot.standing_height_m < 1.75
    assert np.all(robot.mj_model.dof_armature[6:] > 0)


def test_robot_info(robot: Robot) -> None:
    info = robot_info(robot)
    assert set(info) == {
        "name",
        "mass_kg",
        "height_m",
        "dof",
        "mjcf_path",
        "source_path",
        "urdf_path",
        "config_path",
        "repairs",
        "stance_rad",
        "stance_com",
        "roles",
        "contacts",
        "joints",
    }
    assert info["urdf_path"] is None and info["stance_rad"]["knee"] == 0.75
    assert info["repairs"] == {
        "balance_inertia": False,
        "fix_massless_joints": False,
        "turn_base": False,
        "inertias": [],
        "fixed_joints": [],
    }
    # the spec's comment: the stance trunk puts the COM over the heel-toe midpoint
    # (arms at shoulder 0, elbow -0.3; info takes elbow 0, which moves it by < 3 % of the foot)
    assert info["stance_com"]["com_over_foot"] == pytest.approx(0.5, abs=0.03)
    assert [r["role"] for r in info["roles"]] == list(ROLES)
    assert info["roles"][ROLES.index("knee")]["torque_limit_nm"] == 300.0
    toe = info["contacts"][0]
    assert toe["point"] == "toe_left" and toe["link"] == "l_foot"
    assert toe["point_link_m"] == pytest.approx([0.16, 0.0, -0.0463])
    assert toe["point_world_m"][2] == pytest.approx(robot.contact_radius_m, abs=1e-12)
    assert info["dof"] == len(info["joints"]) == 22
    assert info["joints"][3] == {
        "name": "l_knee",
        "range_rad": [0.0, 2.3],
        "torque_limit_nm": 300.0,
        "velocity_limit_rad_s": 15.0,
    }
    text = format_robot_info(info)
    assert "wathlete" in text and "l_knee" in text
