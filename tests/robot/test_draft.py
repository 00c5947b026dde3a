"""``jumpgen robot init``: specs drafted from the model alone, checked against hand-written ones.

The G1 (a maker's URDF), the built-in robot and the compact test robot (jumpgen MJCFs with
sites) each have a spec written by hand; the draft must find the same roles, the same toe
and heel points (the G1's collision spheres, the others' contact sites), a stance whose COM
stands over the middle of the foot with flat soles, and load as written.
"""

from __future__ import annotations

import json
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.cli.main import main
from jumpgen.errors import OutputDirError, RobotSpecError
from jumpgen.results.outfile import check_out_file, write_text_file
from jumpgen.robot import BUILTIN_SPEC, ROLES, load_robot
from jumpgen.robot.draft import Draft, draft_file_text, draft_spec
from jumpgen.robot.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
G1_SPEC = ROOT / "robots" / "g1" / "robot.toml"
G1_URL = "package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf"
COMPACT = ROOT / "tests" / "data" / "compact"


pytestmark = pytest.mark.usefixtures("model_cache")


@pytest.fixture(scope="module")
def g1_draft(tmp_path_factory: pytest.TempPathFactory) -> tuple[Draft, Path]:
    out = tmp_path_factory.mktemp("g1") / "robot.toml"
    return draft_spec(G1_URL, out), out


def _check_against(draft: Draft, hand: Path) -> None:
    spec = load_spec(hand)
    assert [(r.role, r.left, r.right) for r in draft.roles] == [
        (role, spec.roles[role].left, spec.roles[role].right) for role in ROLES
    ]
    robot = load_robot(hand)
    model = robot.mj_model
    for sphere in robot.foot.points:
        if sphere.side != "left":
            continue
        drafted = draft.feet.toe_m if sphere.name == "toe" else draft.feet.heel_m
        assert model.body(int(model.site_bodyid[sphere.site_id])).name == draft.feet.left
        assert drafted == pytest.approx(model.site_pos[sphere.site_id], abs=1e-6)
    assert draft.feet.radius_m == pytest.approx(robot.contact_radius_m, abs=1e-12)


def _check_stance(draft: Draft, out: Path) -> None:
    """The written draft loads; soles flat; the COM over the middle of the foot."""
    out.write_text(draft.text, encoding="utf-8")
    robot = load_robot(out)
    q = robot.stance_q(0.0, 0.0)
    pts = robot.contact_points_world(q)
    assert pts[:, 2] == pytest.approx(np.full(4, robot.contact_radius_m), abs=1e-9)
    com = pin.centerOfMass(robot.pin_model, robot.pin_model.createData(), q)
    middle = 0.5 * (pts[:2, 0].mean() + pts[2:, 0].mean())
    assert com[0] == pytest.approx(middle, abs=1e-6)
    assert draft.com_over_foot == pytest.approx(0.5, abs=1e-6)
    assert robot.spec.stance["knee"] == pytest.approx(0.75)


def test_g1_draft_is_the_hand_written_spec(g1_draft: tuple[Draft, Path]) -> None:
    draft, out = g1_draft
    _check_against(draft, G1_SPEC)
    assert f'urdf = "{G1_URL}"' in draft.text  # inside the wheel: named by package
    _check_stance(draft, out)


@pytest.mark.parametrize(
    ("model", "hand"),
    [
        (BUILTIN_SPEC.parent / "wathlete.xml", BUILTIN_SPEC),
        (COMPACT / "compact.xml", COMPACT / "robot.toml"),
    ],
    ids=["builtin", "compact"],
)
def test_mjcf_drafts_find_the_sites(tmp_path: Path, model: Path, hand: Path) -> None:
    draft = draft_spec(model, tmp_path / "robot.toml")
    _check_against(draft, hand)
    _check_stance(draft, tmp_path / "robot.toml")


def test_roles_come_from_the_tree_not_the_names(tmp_path: Path) -> None:
    # a renamed knee is still the knee (the leg's middle joint about y) ...
    xml = (BUILTIN_SPEC.parent / "wathlete.xml").read_text(encoding="utf-8")
    renamed = xml.replace('"l_knee"', '"l_j4"')
    (tmp_path / "w.xml").write_text(renamed, encoding="utf-8")
    draft = draft_spec(tmp_path / "w.xml", tmp_path / "robot.toml")
    knee = next(r for r in draft.roles if r.role == "knee")
    assert (knee.left, knee.right) == ("l_j4", "r_knee")
    # ... and a knee turned to rotate about x leaves the leg two pitch joints: one line
    # naming the leg's joints and their world axes
    knee_line = '<joint name="l_knee" type="hinge" axis="0 1 0"'
    assert knee_line in xml
    (tmp_path / "x.xml").write_text(
        xml.replace(knee_line, '<joint name="l_knee" type="hinge" axis="1 0 0"'), encoding="utf-8"
    )
    with pytest.raises(RobotSpecError, match=r"has 2 joint\(s\) about the lateral axis y") as err:
        draft_spec(tmp_path / "x.xml", tmp_path / "robot.toml")
    assert "l_knee axis [+1.00, +0.00, +0.00]" in str(err.value)
    assert "\n" not in str(err.value)


def test_write_never_replaces_without_force(g1_draft: tuple[Draft, Path], tmp_path: Path) -> None:
    draft, _ = g1_draft
    out = tmp_path / "mine.toml"
    out.write_text("# my own spec\n", encoding="utf-8")
    with pytest.raises(OutputDirError, match="never replaced unless --force"):
        check_out_file(out)
    assert out.read_text(encoding="utf-8") == "# my own spec\n"
    write_text_file(check_out_file(out, force=True), draft_file_text(draft, out))
    assert out.read_text(encoding="utf-8") == draft_file_text(draft, out)
    assert 'config = "mine.config.toml"' in out.read_text(encoding="utf-8")
    assert [p.name for p in tmp_path.iterdir()] == ["mine.toml"]  # no temporary left


def test_cli_init_writes_a_spec_that_loads(tmp_path: Path) -> None:
    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path / "w.xml")
    out = tmp_path / "specs" / "w.toml"
    out.parent.mkdir()
    assert main(["robot", "init", str(tmp_path / "w.xml"), "--out", str(out)]) == 0
    assert 'mjcf = "../w.xml"' in out.read_text(encoding="utf-8")  # relative to the spec
    assert load_robot(out).dof == 22
    # the spec names its configuration, written beside it: the built-in robot is the
    # paper's 60 kg one, so the experiment scaled to it is the defaults
    assert load_spec(out).config_path == out.parent / "w.config.toml"
    saved = tomllib.loads((out.parent / "w.config.toml").read_text(encoding="utf-8"))
    assert saved["slip"]["stiffness_n_per_m"] == 5600.0
    assert saved["calibration"]["knee_power_target_w"] == 400.0
    assert saved["arm"]["elbow_keyframes_rad"] == [-0.3, -0.05, -2.1]


def test_g1_draft_names_its_mass_scaled_config(g1_draft: tuple[Draft, Path]) -> None:
    """configs/g1.toml's hand-scaled numbers (3112 N/m, 222 W), and the G1's elbow, which
    flexes positive (range [-1.0472, 2.0944] rad), gets the keyframes negated and inside."""
    draft, _ = g1_draft
    hand = tomllib.loads((G1_SPEC.parents[2] / "configs" / "g1.toml").read_text("utf-8"))
    assert draft.config.stiffness_n_per_m == hand["slip"]["stiffness_n_per_m"]
    assert draft.config.knee_power_target_w == hand["calibration"]["knee_power_target_w"]
    assert draft.config.elbow_keyframes_rad == (0.3, 0.05, round(2.0944 - 0.05, 4))
    assert draft.config.shoulder_keyframes_rad == (0.0, 0.6, -1.8)


def test_cli_init_bad_knee(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["robot", "init", G1_URL, "--out", str(tmp_path / "x.toml"), "--knee", "3"])
    err = capsys.readouterr().err
    assert code == 2 and "--knee = 3 rad; allowed: 0 to 2 rad" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "x.toml").exists()


def test_balanced_hip_needs_a_flat_ankle(g1_draft: tuple[Draft, Path], tmp_path: Path) -> None:
    draft, _ = g1_draft
    assert 'hip = "com_over_foot"' in draft.text and 'ankle = "flat"' in draft.text
    out = tmp_path / "robot.toml"
    out.write_text(draft.text.replace('ankle = "flat"', "ankle = -0.4"), encoding="utf-8")
    with pytest.raises(RobotSpecError, match=r'needs stance\.ankle = "flat"'):
        load_spec(out)


def test_a_robots_own_config_is_used_without_config(tmp_path: Path) -> None:
    """robots/g1 names configs/g1.toml: ``plan`` without ``--config`` uses it, and says so."""
    out = tmp_path / "plan"
    argv = ["plan", "--robot", str(G1_SPEC), "--scenario", "no-swing", "--out", str(out)]
    assert main(argv) == 0
    saved = json.loads((out / "plan.json").read_text(encoding="utf-8"))["config"]
    assert saved["slip"]["stiffness_n_per_m"] == 3112.0
    assert saved["calibration"]["knee_power_target_w"] == 222.0
    assert "config" not in tomllib.loads((out / "robot" / "robot.toml").read_text("utf-8"))


def test_config_key_of_an_mjcf_spec_is_not_copied(tmp_path: Path) -> None:
    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path)
    (tmp_path / "mine.toml").write_text("[slip]\nstiffness_n_per_m = 6000.0\n", encoding="utf-8")
    text = BUILTIN_SPEC.read_text(encoding="utf-8").replace(
        'mjcf = "wathlete.xml"', 'mjcf = "wathlete.xml"\nconfig = "mine.toml"'
    )
    (tmp_path / "robot.toml").write_text(text, encoding="utf-8")
    assert load_spec(tmp_path / "robot.toml").config_path == tmp_path / "mine.toml"
    out = tmp_path / "plan"
    argv = ["plan", "--robot", str(tmp_path / "robot.toml"), "--scenario", "no-swing"]
    assert main([*argv, "--out", str(out)]) == 0
    plan = json.loads((out / "plan.json").read_text(encoding="utf-8"))
    assert plan["config"]["slip"]["stiffness_n_per_m"] == 6000.0
    assert load_spec(out / "robot" / "robot.toml").config_path is None
