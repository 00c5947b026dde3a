"""Robot spec validation: every problem is one clear RobotSpecError naming the culprit."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.robot import BUILTIN_SPEC, ROLES, load_spec
from unprivileged import unprivileged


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
        (("knee = 0.75", ""), "stance.knee"),
        (("{ default = 15.0 }", "{ default = 15.0, l_kne = 3.0 }"), "l_kne"),
        (("{ default = 15.0 }", "{ default = -1.0 }"), "velocity_rad_s.default"),
        (('knee = { left = "l_knee"', 'knee = { left = "root"'), "names joint 'root'"),
        # unknown tables and keys are rejected, with the known ones listed
        (("[limits]", "[limit]"), "unknown table [limit]; known keys and tables: name, mjcf"),
        (("[limits]", "[velocity]"), "unknown table [velocity]"),
        (('name = "wathlete"', 'name = "wathlete"\ncolour = "red"'), "unknown key colour"),
        (("velocity_rad_s =", "velocity ="), "unknown key limits.velocity; known: velocity_rad_s"),
        (("knee = 0.75", "knee = 0.75\nknees = 0.75"), "unknown key stance.knees; known: trunk"),
        (
            (
                'knee = { left = "l_knee", right = "r_knee" }',
                'knee = { left = "l_knee", right = "r_knee", mid = "x" }',
            ),
            "unknown key roles.knee.mid; known: left, right",
        ),
        (
            (
                'heel = { left = "l_heel", right = "r_heel" }',
                'heel = { left = "l_heel", rigth = "r_heel" }',
            ),
            "unknown key sites.heel.rigth",
        ),
        (("[limits]", "[[limits]]"), "limits must be a table"),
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


@pytest.mark.parametrize(
    ("xml", "needles"),
    [
        ("<mujoco><worldbody><body></mujoco>", ["XML parse error", "XML_ERROR_MISMATCHED_ELEMENT"]),
        ("<mujoco><worldbody><bdoy/></worldbody></mujoco>", ["unrecognized element", "'bdoy'"]),
    ],
)
def test_mjcf_does_not_compile(tmp_path: Path, xml: str, needles: list[str]) -> None:
    """MuJoCo's message spans two lines; the error keeps both parts on one line."""
    path = copy_spec(tmp_path)
    (tmp_path / "wathlete.xml").write_text(xml)
    with pytest.raises(RobotSpecError, match="does not compile") as err:
        load_spec(path)
    message = str(err.value)
    assert "\n" not in message and str(tmp_path / "wathlete.xml") in message
    for needle in needles:
        assert needle in message


def test_spec_not_utf8(tmp_path: Path) -> None:
    path = copy_spec(tmp_path)
    path.write_bytes(bytes(range(128, 256)))
    with pytest.raises(RobotSpecError, match="not a UTF-8 text file") as err:
        load_spec(path)
    assert "\n" not in str(err.value)


def test_spec_is_a_folder(tmp_path: Path) -> None:
    with pytest.raises(RobotSpecError, match="is a folder, not a robot spec"):
        load_spec(tmp_path)


def test_mjcf_is_a_folder(tmp_path: Path) -> None:
    path = copy_spec(tmp_path, ('mjcf = "wathlete.xml"', 'mjcf = "."'))
    with pytest.raises(RobotSpecError, match="is a folder, not an MJCF") as err:
        load_spec(path)
    assert "\n" not in str(err.value)


def test_spec_symlink_loop(tmp_path: Path) -> None:
    (tmp_path / "a.toml").symlink_to(tmp_path / "b.toml")
    (tmp_path / "b.toml").symlink_to(tmp_path / "a.toml")
    with pytest.raises(RobotSpecError, match=r"a\.toml") as err:
        load_spec(tmp_path / "a.toml")
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    ("locked", "needle"),
    [
        ("robot.toml", "robot.toml: cannot be read"),
        ("wathlete.xml", "wathlete.xml cannot be read"),
    ],
)
def test_unreadable_file(shared_dir: Path, locked: str, needle: str) -> None:
    path = copy_spec(shared_dir)
    (shared_dir / locked).chmod(0o000)
    with unprivileged(), pytest.raises(RobotSpecError) as err:
        load_spec(path)
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_spec_in_an_unreadable_folder(shared_dir: Path) -> None:
    """`Path.is_file` itself raises PermissionError here (not only the read)."""
    folder = shared_dir / "locked"
    folder.mkdir()
    path = copy_spec(folder)
    folder.chmod(0o000)
    with unprivileged(), pytest.raises(RobotSpecError) as err:
        load_spec(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)
