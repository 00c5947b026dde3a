"""Robot spec validation: every problem is one clear RobotSpecError naming the culprit."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.robot import BUILTIN_SPEC, ROLES, load_spec


def copy_spec(tmp_path: Path, edit: tuple[str, str] | None = None) -> Path:
    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path / "wathlete.xml")
    text = BUILTIN_SPEC.read_text(encoding="utf-8")
    if edit is not None:
        assert edit[0] in text
        text = text.replace(edit[0], edit[1])
    path = tmp_path / "robot.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_builtin_spec() -> None:
    spec = load_spec()
    assert spec.name == "wathlete"
    assert tuple(spec.roles) == ROLES
    assert spec.roles["trunk"].left == spec.roles["trunk"].right == "waist_pitch"
    assert spec.sites["toe"].left == "l_toe"
    assert spec.velocity_limit("l_knee") == 15.0
    st = spec.stance
    assert st["hip"] + st["knee"] + st["ankle"] == pytest.approx(0.0, abs=1e-12)


def test_copy_loads(tmp_path: Path) -> None:
    assert load_spec(copy_spec(tmp_path)).mjcf_path == tmp_path / "wathlete.xml"


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (
            ('knee = { left = "l_knee"', 'knee = { left = "foo"'),
            "roles.knee.left names joint 'foo'",
        ),
        (('toe = { left = "l_toe"', 'toe = { left = "l_tip"'), "sites.toe.left names site 'l_tip'"),
        (('elbow = { left = "l_elbow", right = "r_elbow" }\n', ""), "roles.elbow"),
        (("[stance]", "[stance"), "not valid TOML"),
        (('mjcf = "wathlete.xml"', 'mjcf = "nope.xml"'), "nope.xml"),
        (("knee = 0.75", "knee = 0.8"), "flat soles"),
        (("knee = 0.75", ""), "stance.knee"),
        (("{ default = 15.0 }", "{ default = 15.0, l_kne = 3.0 }"), "l_kne"),
        (("{ default = 15.0 }", "{ default = -1.0 }"), "velocity_rad_s.default"),
        (('knee = { left = "l_knee"', 'knee = { left = "root"'), "names joint 'root'"),
    ],
)
def test_spec_errors(tmp_path: Path, edit: tuple[str, str], needle: str) -> None:
    path = copy_spec(tmp_path, edit)
    with pytest.raises(RobotSpecError) as err:
        load_spec(path)
    message = str(err.value)
    assert needle in message
    assert str(path) in message
    assert "\n" not in message


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RobotSpecError, match=r"missing\.toml: file not found"):
        load_spec(tmp_path / "missing.toml")


def test_mjcf_does_not_compile(tmp_path: Path) -> None:
    path = copy_spec(tmp_path)
    (tmp_path / "wathlete.xml").write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(RobotSpecError, match="does not compile"):
        load_spec(path)
