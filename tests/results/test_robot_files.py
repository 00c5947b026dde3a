"""The robot files travel with the results: copied, loadable, and used by the report."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from jumpgen.cli.main import main
from jumpgen.report.load import load_results
from jumpgen.results.robot_files import copy_robot_files, saved_spec_path
from jumpgen.robot import load_robot, load_spec

COMPACT = Path(__file__).resolve().parents[1] / "data" / "compact"
VISUAL = """  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
"""


def _split_robot(root: Path) -> Path:
    """The compact robot with its spec apart from its MJCF and part of the MJCF included."""
    (root / "spec").mkdir(parents=True)
    (root / "model" / "parts").mkdir(parents=True)
    spec_text = (COMPACT / "robot.toml").read_text(encoding="utf-8")
    assert 'mjcf = "compact.xml"' in spec_text
    spec = root / "spec" / "robot.toml"
    spec.write_text(spec_text.replace('mjcf = "compact.xml"', 'mjcf = "../model/compact.xml"'))
    xml = (COMPACT / "compact.xml").read_text(encoding="utf-8")
    assert VISUAL in xml
    (root / "model" / "compact.xml").write_text(
        xml.replace(VISUAL, '  <include file="parts/visual.xml"/>\n')
    )
    (root / "model" / "parts" / "visual.xml").write_text(
        f"<mujocoinclude>\n{VISUAL}</mujocoinclude>\n"
    )
    return spec


def test_copy_loads_to_the_same_robot(tmp_path: Path) -> None:
    spec_path = _split_robot(tmp_path / "src")
    original = load_robot(spec_path)
    copied_spec = copy_robot_files(original.spec, tmp_path / "res")
    assert copied_spec.spec_path == saved_spec_path(tmp_path / "res")
    assert (tmp_path / "res" / "robot" / "parts" / "visual.xml").is_file()
    text = copied_spec.spec_path.read_text()
    assert 'mjcf = "compact.xml"' in text and "# Robot spec of the second test robot" in text
    copy = load_robot(copied_spec.spec_path)
    assert copy.name == original.name == "compact"
    assert copy.joint_names == original.joint_names
    np.testing.assert_array_equal(copy.mj_model.body_mass, original.mj_model.body_mass)
    np.testing.assert_array_equal(copy.mj_model.body_inertia, original.mj_model.body_inertia)
    assert dict(copy.spec.stance) == dict(original.spec.stance)


@pytest.mark.slow
def test_a_moved_results_folder_is_redrawn_on_its_own_robot(tmp_path: Path) -> None:
    spec_path = _split_robot(tmp_path / "src")
    out = tmp_path / "first" / "res"
    argv = ["run", "--scenario", "no-swing", "--robot", str(spec_path), "--no-report"]
    assert main([*argv, "--out", str(out)]) == 0
    moved = Path(shutil.move(out, tmp_path / "elsewhere"))
    shutil.rmtree(tmp_path / "src")  # the robot is gone from where it was
    res = load_results(moved)
    assert res.spec.name == "compact" and res.spec.spec_path == saved_spec_path(moved)
    assert main(["report", str(moved)]) == 0
    assert (moved / "report.html").is_file() and (moved / "frames" / "no_swing_strip.png").is_file()
    assert load_spec(saved_spec_path(moved)).roles["knee"].left == "left_knee"
