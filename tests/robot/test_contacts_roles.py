"""Robot facts computed once: contact spheres, per-role joints, velocity limits and ranges."""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.robot import ROLES, Robot, load_robot


def test_spheres_are_centred_on_their_sites_in_spec_order(any_robot: Robot) -> None:
    m = any_robot.mj_model
    data = mujoco.MjData(m)
    data.qpos[:] = any_robot.stance_qpos(0.0, -0.3)
    mujoco.mj_kinematics(m, data)
    assert [(s.name, s.side) for s in any_robot.foot.points] == [
        ("toe", "left"),
        ("toe", "right"),
        ("heel", "left"),
        ("heel", "right"),
    ]
    for s in any_robot.foot.points:
        assert s.site == getattr(any_robot.spec.sites[s.name], s.side)
        assert m.geom_type[s.geom_id] == mujoco.mjtGeom.mjGEOM_SPHERE
        np.testing.assert_allclose(data.geom_xpos[s.geom_id], data.site_xpos[s.site_id], atol=1e-12)
        assert s.radius_m == pytest.approx(m.geom_size[s.geom_id, 0], abs=1e-12)
    # The stance puts the lowest sphere on the floor: its bottom at z = 0.
    bottoms = [data.geom_xpos[s.geom_id][2] - s.radius_m for s in any_robot.foot.points]
    assert min(bottoms) == pytest.approx(0.0, abs=1e-9)


def test_a_site_without_its_sphere_is_one_line(tmp_path: Path) -> None:
    src = Path(load_robot().spec.spec_path).parent
    shutil.copytree(src, tmp_path / "r")
    mjcf = tmp_path / "r" / "wathlete.xml"
    text = mjcf.read_text()
    line = '<geom name="l_toe" class="contact" pos="0.16 0 -0.0463"/>'
    assert line in text
    mjcf.write_text(text.replace(line, ""))
    with pytest.raises(RobotSpecError) as err:
        load_robot(tmp_path / "r" / "robot.toml")
    assert "'l_toe' has no colliding sphere" in str(err.value) and "\n" not in str(err.value)


def test_role_facts_of_the_compact_robot(compact_robot: Robot) -> None:
    r = compact_robot
    assert r.role_joint_names["trunk"] == ("torso_pitch",)
    assert r.role_joint_names["elbow"] == ("left_elbow", "right_elbow")
    by_role = dict(zip(ROLES, r.role_velocity_limits_rad_s, strict=True))
    assert by_role["elbow"] == 20.0 and by_role["knee"] == 12.0  # tests/data/compact/robot.toml
    for k, role in enumerate(ROLES):
        idx = [r.joint_index(n) for n in r.role_joint_names[role]]
        lo, hi = r.role_ranges_rad[k]
        assert lo == max(r.joint_ranges_rad[idx, 0]) and hi == min(r.joint_ranges_rad[idx, 1])
        assert r.role_velocity_limits_rad_s[k] == min(r.velocity_limits_rad_s[idx])
