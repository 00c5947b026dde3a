"""``[model] mass_scale``: the robot's masses and inertias scaled alike in both models.

Against the nominal built-in robot: the total mass is the nominal one times the scale, each
body's mass and rotational inertia too (in MuJoCo and in Pinocchio), the COM does not move,
the centroidal momentum matrix is the nominal one times the scale, and the spec (which the
results' robot files folder keeps) says the scale.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.results.robot_files import copy_robot_files
from jumpgen.robot import Robot, load_robot, load_spec
from jumpgen.robot.model import BASE_NQ
from mass_variant import scaled_spec

SCALE = 1.2


@pytest.fixture(scope="module")
def scaled(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    return load_robot(scaled_spec(tmp_path_factory.mktemp("heavy"), SCALE))


def test_the_spec_says_its_scale(scaled: Robot) -> None:
    assert scaled.spec.mass_scale == SCALE
    assert load_spec().mass_scale == 1.0
    assert "mass_scale = 1.2" in scaled.spec.spec_path.read_text(encoding="utf-8")
    assert scaled.spec.spec_path in scaled.spec.files  # the results' robot files carry it


def test_masses_and_inertias_scale_in_both_models(robot: Robot, scaled: Robot) -> None:
    assert scaled.mass_kg == pytest.approx(SCALE * robot.mass_kg, rel=1e-12)
    assert np.allclose(scaled.mj_model.body_mass, SCALE * robot.mj_model.body_mass, rtol=1e-12)
    assert np.allclose(
        scaled.mj_model.body_inertia, SCALE * robot.mj_model.body_inertia, rtol=1e-12
    )
    assert np.allclose(scaled.mj_model.body_ipos, robot.mj_model.body_ipos, atol=0.0)
    # MuJoCo's derived constants are recompiled: the subtree masses scale too
    assert np.allclose(
        scaled.mj_model.body_subtreemass, SCALE * robot.mj_model.body_subtreemass, rtol=1e-12
    )
    for a, b in zip(robot.pin_model.inertias, scaled.pin_model.inertias, strict=True):
        assert b.mass == pytest.approx(SCALE * a.mass, rel=1e-12, abs=0.0)
        assert np.allclose(b.lever, a.lever, rtol=0.0, atol=1e-15)
        assert np.allclose(b.inertia, SCALE * a.inertia, rtol=1e-12, atol=1e-15)


def test_com_unchanged_and_momentum_scaled(robot: Robot, scaled: Robot) -> None:
    rng = np.random.default_rng(3)
    lo, hi = robot.joint_ranges_rad.T
    for _ in range(3):
        q = pin.neutral(robot.pin_model)
        q[BASE_NQ:] = rng.uniform(lo, hi)
        data_n, data_s = robot.pin_model.createData(), scaled.pin_model.createData()
        com_n = pin.centerOfMass(robot.pin_model, data_n, q)
        com_s = pin.centerOfMass(scaled.pin_model, data_s, q)
        assert np.allclose(com_s, com_n, atol=1e-12)
        A_n = pin.computeCentroidalMap(robot.pin_model, data_n, q)
        A_s = pin.computeCentroidalMap(scaled.pin_model, data_s, q)
        assert np.allclose(A_s, SCALE * A_n, rtol=1e-12, atol=1e-12)
        # MuJoCo's scaled model has the same COM
        mj = mujoco.MjData(scaled.mj_model)
        mj.qpos[:3], mj.qpos[3:7], mj.qpos[7:] = q[:3], (1, 0, 0, 0), q[BASE_NQ:]
        mujoco.mj_forward(scaled.mj_model, mj)
        assert np.allclose(mj.subtree_com[0], com_n, atol=1e-9)


@pytest.mark.parametrize(
    ("value", "needle"),
    [
        ("0.4", "model.mass_scale = 0.4 is outside [0.5, 2]"),
        ("2.5", "model.mass_scale = 2.5 is outside [0.5, 2]"),
        ('"big"', "model.mass_scale = 'big' is not a finite number"),
        ("nan", "model.mass_scale = nan is not a finite number"),
    ],
)
def test_a_bad_scale_is_one_line(tmp_path: Path, value: str, needle: str) -> None:
    with pytest.raises(RobotSpecError) as err:
        load_spec(scaled_spec(tmp_path, value))
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_an_unknown_model_key_is_rejected(tmp_path: Path) -> None:
    path = scaled_spec(tmp_path, "1.0\nmass = 2")
    with pytest.raises(RobotSpecError, match=r"unknown key model\.mass; known: mass_scale"):
        load_spec(path)


def test_the_results_copy_keeps_the_scale(scaled: Robot, tmp_path: Path) -> None:
    copy = copy_robot_files(scaled.spec, tmp_path)
    assert copy.mass_scale == SCALE
    assert load_robot(copy.spec_path).mass_kg == pytest.approx(scaled.mass_kg, rel=1e-12)
