"""A robot without a trunk pitch joint: the method does without it, and says where it cannot.

The built-in robot with its waist pitch joint removed from the MJCF (its torso then rigid
with the pelvis) plans and jumps with five roles; the plan moves no joint it does not have,
the trunk's power is absent (not zero), and a spec that leaves out a role the method needs
is rejected with one line saying why.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from jumpgen.config import default_config, with_value
from jumpgen.errors import RobotSpecError
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import BUILTIN_SPEC, ROLES, Robot, load_robot


def _without_trunk(folder: Path) -> Path:
    xml = (BUILTIN_SPEC.parent / "wathlete.xml").read_text(encoding="utf-8")
    xml, joints = re.subn(r'\s*<joint name="waist_pitch"[^>]*/>', "", xml)
    xml, servos = re.subn(r'\s*<position name="waist_pitch"[^>]*/>', "", xml)
    assert joints == servos == 1
    (folder / "wathlete.xml").write_text(xml, encoding="utf-8")
    spec = BUILTIN_SPEC.read_text(encoding="utf-8")
    spec = "\n".join(line for line in spec.splitlines() if not line.startswith("trunk ="))
    (folder / "robot.toml").write_text(spec + "\n", encoding="utf-8")
    return folder / "robot.toml"


@pytest.fixture(scope="module")
def no_trunk(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    return load_robot(_without_trunk(tmp_path_factory.mktemp("no-trunk")))


def test_the_role_is_absent(no_trunk: Robot) -> None:
    trunk = ROLES.index("trunk")
    assert no_trunk.dof == 21 and "waist_pitch" not in no_trunk.joint_names
    assert no_trunk.role_indices[trunk] == () and no_trunk.role_joint_names["trunk"] == ()
    assert not no_trunk.role_matrix[:, trunk].any()
    assert no_trunk.role_matrix.sum() == 10  # five roles, both sides


def test_plan_without_a_trunk(no_trunk: Robot) -> None:
    """The COM is still tracked; the reduced trunk coordinate never moves."""
    planned = plan_jump(no_trunk, default_config(), parse_scenario("no-swing"))
    traj = planned.trajectory
    assert traj.residuals.com_max_m < 1e-3
    assert np.all(traj.state[:, 3 + ROLES.index("trunk")] == 0.0)
    assert traj.takeoff_time_s > 0


@pytest.mark.slow
def test_simulated_without_a_trunk(no_trunk: Robot) -> None:
    # the jump without a trunk joint is tested, not the landing: the jump-only verification
    cfg = with_value(default_config(), "sim.landing", "none")
    run = run_scenario(no_trunk, cfg, parse_scenario("no-swing"))
    assert run.sim.jumped, run.sim.reason
    assert run.sim.metrics.jump_height_m > 0.05
    assert np.isnan(run.sim.metrics.peak_power_w["trunk"])  # no joint: no power, not 0 W
    assert run.sim.metrics.peak_power_w["knee"] > 0


@pytest.mark.parametrize("role", ["shoulder", "elbow", "hip", "knee", "ankle"])
def test_a_needed_role_left_out_says_why(tmp_path: Path, role: str) -> None:
    spec = _without_trunk(tmp_path)
    text = spec.read_text(encoding="utf-8")
    text = "\n".join(line for line in text.splitlines() if not line.startswith(f"{role} = {{"))
    spec.write_text(text, encoding="utf-8")
    with pytest.raises(RobotSpecError) as err:
        load_robot(spec)
    msg = str(err.value)
    assert f"cannot do without the {role} pitch" in msg and "only trunk may be left out" in msg
    assert "\n" not in msg
