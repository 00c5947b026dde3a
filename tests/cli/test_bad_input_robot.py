"""Bad robot models, specs and files where a spec, configuration or model is expected.

Each `Case` runs the real `jumpgen` command in a sandbox (the harness: `badinput`) and must
exit 2 after one line naming the bad input, with every file of the sandbox as it was. Joint
ranges: a pitch-role joint without one (MJCF ``limited="false"`` or no ``range``, URDF
``continuous``) is refused at load, naming the joint and the spec key that gives it one
(``limits.range_rad``); a joint outside the roles may have none and is shown as unlimited.
A bad ``MUJOCO_GL`` is refused only where a command renders (child processes: MuJoCo reads it
when first imported).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from badinput import COMPACT, G1_CONFIG_LINE, G1_SPEC, Case, check_case, file_edit, spec_edit

from jumpgen.cli.main import main
from jumpgen.robot import load_robot
from jumpgen.robot.packages import installed_package_roots, resolve_package_url

PLAN = "plan --scenario no-swing"
KNEE = 'name="left_knee" type="hinge" axis="0 1 0" limited="true" range="0 2.3"'
WAIST = 'name="waist_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.8 0.8"'
G1_URDF = "package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf"
G1_KNEE = '<joint name="left_knee_joint" type="revolute">'
G1_KNEE_LIMIT = '<limit lower="-0.087267" upper="2.8798" effort="139" velocity="20"/>'


def mjcf_edit(old: str, new: str) -> Callable[[Path], None]:
    """The sandbox robot's MJCF (``my/compact.xml``) with one edit."""
    return file_edit("my/compact.xml", old, new)


def g1_urdf_edit(old: str, new: str, extra_spec: str = "") -> Callable[[Path], None]:
    """The G1's URDF copied to ``g1/g1.urdf`` with one edit, its spec in ``g1/robot.toml``.

    The copy's meshes still resolve through the installed example-robot-data package.
    """

    def setup(s: Path) -> None:
        urdf = resolve_package_url(G1_URDF, list(installed_package_roots()), "test")
        text = urdf.read_text(encoding="utf-8")
        assert old in text
        (s / "g1").mkdir()
        (s / "g1" / "g1.urdf").write_text(text.replace(old, new, 1), encoding="utf-8")
        spec = G1_SPEC.read_text(encoding="utf-8").replace(G1_CONFIG_LINE, "")
        spec = spec.replace(G1_URDF, "g1.urdf") + extra_spec
        (s / "g1" / "robot.toml").write_text(spec, encoding="utf-8")

    return setup


CONTINUOUS_KNEE = g1_urdf_edit(G1_KNEE, G1_KNEE.replace("revolute", "continuous"))
INVERTED_KNEE = g1_urdf_edit(
    G1_KNEE_LIMIT, '<limit lower="2.8798" upper="-0.087267" effort="139" velocity="20"/>'
)


RANGE_NEEDLE = "limits.range_rad = { left_knee = [lower, upper] }"
CASES = [
    # a pitch-role joint without a range: refused at load, before any planning
    Case(
        "mjcf-role-joint-limited-false",
        "robot info --robot my/robot.toml",
        RANGE_NEEDLE,
        mjcf_edit(KNEE, KNEE.replace('limited="true"', 'limited="false"')),
    ),
    Case(
        "mjcf-role-joint-no-range-plan",
        f"{PLAN} --robot my/robot.toml --out o",
        RANGE_NEEDLE,
        mjcf_edit(KNEE, 'name="left_knee" type="hinge" axis="0 1 0"'),
    ),
    Case(
        "mjcf-role-joint-no-range-run",
        "run --scenario no-swing --no-report --robot my/robot.toml --out res",
        "joint 'left_knee' (the knee pitch) has no range",
        mjcf_edit(KNEE, 'name="left_knee" type="hinge" axis="0 1 0"'),
    ),
    Case(
        "spec-range-inverted",
        "robot info --robot my/robot.toml",
        "limits.range_rad.left_knee = [2, 1]: the lower limit must be below the upper",
        spec_edit("[limits]\n", "[limits]\nrange_rad = { left_knee = [2.0, 1.0] }\n"),
    ),
    Case(
        "spec-range-unknown-joint",
        "robot info --robot my/robot.toml",
        "limits.range_rad.left_kne names joint 'left_kne'",
        spec_edit("[limits]\n", "[limits]\nrange_rad = { left_kne = [0.0, 1.0] }\n"),
    ),
    Case(
        "spec-range-not-a-pair",
        "robot info --robot my/robot.toml",
        "limits.range_rad.left_knee = [0.5]: give [lower, upper] [rad]",
        spec_edit("[limits]\n", "[limits]\nrange_rad = { left_knee = [0.5] }\n"),
    ),
    # a maker's URDF: a continuous knee, inverted limits
    Case(
        "urdf-continuous-knee",
        "robot info --robot g1/robot.toml",
        "joint 'left_knee_joint' (the knee pitch) has no range (it is continuous in the URDF "
        "g1.urdf); the method plans every pitch joint within its range: give one in the spec, "
        "limits.range_rad = { left_knee_joint = [lower, upper] }",
        CONTINUOUS_KNEE,
    ),
    Case(
        "urdf-continuous-knee-init",
        "robot init g1/g1.urdf --out g1/draft.toml",
        "joint 'left_knee_joint' of",
        CONTINUOUS_KNEE,
    ),
    Case(
        "urdf-inverted-limits",
        "robot info --robot g1/robot.toml",
        'joint \'left_knee_joint\' has <limit lower="2.8798" upper="-0.087267"> (rad): the '
        "lower limit is above the upper",
        INVERTED_KNEE,
    ),
    Case(
        "urdf-inverted-limits-init",
        "robot init g1/g1.urdf --out g1/draft.toml",
        'joint \'left_knee_joint\' has <limit lower="2.8798" upper="-0.087267">',
        INVERTED_KNEE,
    ),
    # what is at a path where a spec, a configuration, a model or results are expected
    Case("spec-is-a-folder", "robot info --robot u", "is a folder, not a robot spec (TOML) file"),
    Case(
        "spec-is-a-device",
        "robot info --robot /dev/zero",
        "/dev/zero: is a character device, not a robot spec (TOML) file",
    ),
    Case(
        "config-is-a-device",
        f"{PLAN} --config /dev/zero --out o",
        "--config = '/dev/zero': is a character device, not a TOML file",
    ),
    Case("config-is-a-folder-named", f"{PLAN} --config u --out o", "'u': is a folder, not a TOML"),
    Case(
        "mjcf-is-a-folder",
        "robot info --robot my/robot.toml",
        "is a folder, not an MJCF (XML) file",
        spec_edit('mjcf = "compact.xml"', 'mjcf = "."'),
    ),
    Case("init-model-is-a-folder", "robot init u --out r.toml", "MODEL u: is a folder, not a URDF"),
    Case(
        "init-model-is-a-device",
        "robot init /dev/zero --out r.toml",
        "MODEL /dev/zero: is a character device, not a URDF or MJCF file",
    ),
    Case("report-on-a-file", "report u/thesis.txt", "u/thesis.txt: is a file, not a folder"),
    Case("report-on-a-device", "report /dev/zero", "is a character device, not a folder"),
    # paths that are not UTF-8 (MuJoCo opens files by UTF-8 names)
    Case(
        "spec-path-not-utf8",
        ("robot", "info", "--robot", "m\udcff/robot.toml"),
        "m\\xff/robot.toml: the path is not valid UTF-8",
        lambda s: shutil.copytree(s / "my", s / "m\udcff"),
    ),
    Case(
        "init-model-path-not-utf8",
        ("robot", "init", "m\udcff/compact.xml", "--out", "r.toml"),
        "robot init: MODEL",
        lambda s: shutil.copytree(s / "my", s / "m\udcff"),
    ),
    Case(
        "report-path-not-utf8",
        ("report", "r\udcff"),
        "the path is not valid UTF-8",
        lambda s: shutil.copytree(s / "res", s / "r\udcff"),
    ),
    # MUJOCO_GL: refused where a command renders, before any work
    Case(
        "gl-bogus-run",
        "run --scenario no-swing --out o",
        "MUJOCO_GL = 'bogus': not a MuJoCo rendering backend; allowed: egl, osmesa, glfw",
        child=True,
        env=(("MUJOCO_GL", "bogus"),),
    ),
    # a mass variant outside its bounds: refused at load, one line naming the key
    Case(
        "spec-mass-scale-out-of-bounds",
        "robot info --robot my/robot.toml",
        "model.mass_scale = 3 is outside [0.5, 2]",
        spec_edit('name = "compact"', 'name = "compact"\nmodel = { mass_scale = 3.0 }'),
    ),
    Case(
        "gl-bogus-report",
        "report res",
        "MUJOCO_GL = 'bogus'",
        child=True,
        env=(("MUJOCO_GL", "bogus"),),
    ),
    Case(
        "gl-bogus-reproduce",
        "reproduce --out o",
        "allowed: egl, osmesa, glfw",
        child=True,
        env=(("MUJOCO_GL", "bogus"),),
    ),
]
SLOW = {c.name for c in CASES if c.name.startswith("urdf-") or c.child}


@pytest.mark.parametrize(
    "case",
    [pytest.param(c, marks=pytest.mark.slow) if c.name in SLOW else c for c in CASES],
    ids=[c.name for c in CASES],
)
def test_bad_robot_input_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)


def test_a_joint_outside_the_roles_may_be_unlimited(
    sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``robot info`` shows it as unlimited (null in JSON): both models agree it has no bound."""
    mjcf_edit(WAIST, 'name="waist_yaw" type="hinge" axis="0 0 1"')(sandbox)
    capsys.readouterr()
    assert main(["robot", "info", "--robot", "my/robot.toml", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    joints = {j["name"]: j["range_rad"] for j in info["joints"]}
    assert joints["waist_yaw"] is None
    assert joints["left_knee"] == [0.0, 2.3]
    assert main(["robot", "info", "--robot", "my/robot.toml"]) == 0
    table = capsys.readouterr().out
    assert next(line for line in table.splitlines() if line.startswith("waist_yaw")).split()[1] == (
        "unlimited"
    )
    robot = load_robot(sandbox / "my" / "robot.toml")
    i = robot.joint_index("waist_yaw")
    assert robot.mj_model.jnt_limited[i + 1] == 0
    assert np.isneginf(robot.pin_model.lowerPositionLimit[7 + i])
    assert np.isposinf(robot.pin_model.upperPositionLimit[7 + i])


def test_the_spec_range_is_what_both_models_use(sandbox: Path) -> None:
    """``limits.range_rad`` gives an unlimited knee its range in MuJoCo and in Pinocchio."""
    mjcf_edit(KNEE, 'name="left_knee" type="hinge" axis="0 1 0"')(sandbox)
    spec_edit("[limits]\n", "[limits]\nrange_rad = { left_knee = [0.0, 2.3] }\n")(sandbox)
    robot = load_robot(sandbox / "my" / "robot.toml")
    # the unedited compact robot (not the built-in one of `res`: its ankle range differs,
    # -0.8 against -0.6 rad, docs/robot.md)
    reference = load_robot(COMPACT / "robot.toml")
    i = robot.joint_index("left_knee")
    assert robot.mj_model.jnt_limited[i + 1] == 1
    assert list(robot.mj_model.jnt_range[i + 1]) == [0.0, 2.3]
    assert list(robot.pin_model.lowerPositionLimit[7:]) == list(robot.joint_ranges_rad[:, 0])
    assert list(robot.pin_model.upperPositionLimit[7:]) == list(robot.joint_ranges_rad[:, 1])
    np.testing.assert_array_equal(robot.joint_ranges_rad, reference.joint_ranges_rad)
    np.testing.assert_array_equal(robot.role_ranges_rad, reference.role_ranges_rad)


@pytest.mark.slow
def test_a_continuous_knee_with_a_spec_range_is_the_g1_itself(sandbox: Path) -> None:
    """Pinocchio sees a continuous joint as one angle (not cos/sin) once it is given a range.

    The G1 with its knee made continuous and the URDF's own knee range given in the spec has
    the very ranges, masses and stance of the G1 as it comes.
    """
    g1_urdf_edit(
        G1_KNEE,
        G1_KNEE.replace("revolute", "continuous"),
        "\n[limits]\nrange_rad = { left_knee_joint = [-0.087267, 2.8798] }\n",
    )(sandbox)
    robot = load_robot(sandbox / "g1" / "robot.toml")
    g1 = load_robot(G1_SPEC)
    assert robot.pin_model.nq == g1.pin_model.nq
    np.testing.assert_array_equal(robot.joint_ranges_rad, g1.joint_ranges_rad)
    assert robot.mass_kg == g1.mass_kg
    assert dict(robot.spec.stance) == dict(g1.spec.stance)


@pytest.mark.slow
def test_a_bad_mujoco_gl_is_not_fatal_where_nothing_renders(sandbox: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "jumpgen.cli.main", "robot", "info"],
        capture_output=True,
        text=True,
        env={**os.environ, "MUJOCO_GL": "bogus"},
        timeout=60,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("robot wathlete: 22 joints")
