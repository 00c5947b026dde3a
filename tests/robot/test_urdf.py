"""Makers' URDFs as they come: the Unitree G1 of the example-robot-data wheel.

The URDF route: Pinocchio loads the maker's file, MuJoCo its cached conversion; both must be
one model (mass, COM, centroidal momentum matrix), the spec's contact points and the URDF's
limits must arrive where the method uses them, and a bad spec is one line naming the field.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.robot import load_robot, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.robot.checks import check_same_dynamics
from jumpgen.robot.model import BASE_NQ, Robot
from jumpgen.robot.packages import installed_package_roots, resolve_package_url
from jumpgen.robot.spec import load_spec

G1_SPEC = Path(__file__).resolve().parents[2] / "robots" / "g1" / "robot.toml"
G1_CONFIG_LINE = 'config = "../../configs/g1.toml"\n'  # relative: not valid in a copy
G1_URL = "package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf"


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="module")
def g1(cache: Path) -> Robot:
    mp = pytest.MonkeyPatch()
    mp.setenv("JUMPGEN_CACHE", str(cache))
    try:
        return load_robot(G1_SPEC)
    finally:
        mp.undo()


def test_example_robot_data_found() -> None:
    roots = installed_package_roots()
    assert roots, "example-robot-data (a test dependency) is not installed"
    assert resolve_package_url(G1_URL, roots, "urdf").is_file()


def test_g1_as_the_maker_gives_it(g1: Robot) -> None:
    """Mass, joints and limits from the URDF itself (ROBOTS.md: 33.341 kg, knee 139 N·m)."""
    urdf = pin.buildModelFromUrdf(str(g1.spec.urdf_path), pin.JointModelFreeFlyer())
    assert g1.dof == 29
    assert g1.mass_kg == pytest.approx(pin.computeTotalMass(urdf), abs=1e-12)
    assert g1.mass_kg == pytest.approx(33.341, abs=1e-3)
    knee = g1.joint_index("left_knee_joint")
    assert g1.torque_limits_nm[knee] == pytest.approx(urdf.effortLimit[6 + knee])
    assert g1.velocity_limits_rad_s[knee] == pytest.approx(urdf.velocityLimit[6 + knee])
    assert g1.joint_ranges_rad[knee] == pytest.approx(
        [urdf.lowerPositionLimit[BASE_NQ + knee], urdf.upperPositionLimit[BASE_NQ + knee]]
    )


def test_mujoco_and_pinocchio_are_one_model(g1: Robot) -> None:
    """Centroidal momentum at random states: Pinocchio (URDF) vs MuJoCo's ``mj_subtreeVel``."""
    data, mj = g1.pin_model.createData(), mujoco.MjData(g1.mj_model)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = pin.neutral(g1.pin_model)
        q[BASE_NQ:] = rng.uniform(g1.joint_ranges_rad[:, 0], g1.joint_ranges_rad[:, 1])
        v = rng.normal(size=g1.pin_model.nv)
        h_pin = pin.computeCentroidalMomentum(g1.pin_model, data, q, v)
        mj.qpos[:], mj.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
        mujoco.mj_forward(g1.mj_model, mj)
        mujoco.mj_subtreeVel(g1.mj_model, mj)
        assert np.allclose(h_pin.linear, g1.mass_kg * mj.subtree_linvel[0], atol=1e-9)
        assert np.allclose(h_pin.angular, mj.subtree_angmom[0], atol=1e-9)


def test_contact_points_in_the_foot_frame(g1: Robot) -> None:
    """The toe and heel spheres sit at the spec's points of the foot link (y mirrored)."""
    data = g1.pin_model.createData()
    q = pin.neutral(g1.pin_model)
    pin.framesForwardKinematics(g1.pin_model, data, q)
    pts = g1.contact_points_world(q)
    for k, (link, x) in enumerate(
        [("left_ankle_roll_link", 0.12), ("right_ankle_roll_link", 0.12)]
    ):
        T = data.oMf[g1.pin_model.getFrameId(link)]
        assert T.actInv(pts[k]) == pytest.approx([x, 0.0, -0.03], abs=1e-12)
    assert g1.contact_radius_m == 0.005


def test_flat_stance_is_solved(g1: Robot) -> None:
    """``ankle = "flat"``: toe and heel at one height, the foot link level (its own frame)."""
    q = g1.stance_q(0.0, 0.0)
    pts = g1.contact_points_world(q)
    assert pts[:, 2] == pytest.approx(np.full(4, g1.contact_radius_m), abs=1e-9)
    data = g1.pin_model.createData()
    pin.framesForwardKinematics(g1.pin_model, data, q)
    for link in ("left_ankle_roll_link", "right_ankle_roll_link"):
        R = data.oMf[g1.pin_model.getFrameId(link)].rotation
        assert np.arctan2(R[0, 2], R[2, 2]) == pytest.approx(0.0, abs=1e-9)  # foot pitch


def test_conversion_is_cached(g1: Robot, cache: Path) -> None:
    assert g1.spec.mjcf_path.is_relative_to(cache)
    stamp = g1.spec.mjcf_path.stat().st_mtime_ns
    mp = pytest.MonkeyPatch()
    mp.setenv("JUMPGEN_CACHE", str(cache))
    try:
        assert load_spec(G1_SPEC).mjcf_path == g1.spec.mjcf_path
    finally:
        mp.undo()
    assert g1.spec.mjcf_path.stat().st_mtime_ns == stamp


def test_a_changed_model_is_caught(g1: Robot) -> None:
    """The agreement check fails when the MuJoCo side differs (one body 1 g heavier)."""
    mj = mujoco.MjModel.from_xml_path(str(g1.spec.mjcf_path))
    mj.body_mass[5] += 1e-3
    with pytest.raises(RobotSpecError, match="differs from Pinocchio"):
        check_same_dynamics(g1.spec, g1.pin_model, mj)


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    text = G1_SPEC.read_text(encoding="utf-8").replace(G1_CONFIG_LINE, "")
    assert old in text
    path = tmp_path / "robot.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        (
            'left = "left_ankle_roll_link", right = "right_ankle_roll_link", point_m = [0.12',
            'left = "left_foot", right = "right_ankle_roll_link", point_m = [0.12',
            "contacts.toe.left names link 'left_foot'",
        ),
        ("point_m = [0.12, 0.0, -0.03]", "point_m = [0.12, 0.0]", "contacts.toe.point_m"),
        (
            "package://example-robot-data/",
            "package://no-such-robots/",
            "no package root holds package 'no-such-robots'",
        ),
        (
            'name = "g1"',
            'name = "g1"\npackage_roots = ["nowhere"]',
            "package_roots entry 'nowhere'",
        ),
        ("radius_m = 0.005", "radius_m = -1", "contacts.radius_m"),
        ('ankle = "flat"', "ankle = 0.0", 'set stance.ankle = "flat"'),
    ],
)
def test_bad_urdf_specs(tmp_path: Path, old: str, new: str, needle: str) -> None:
    path = _edited(tmp_path, old, new)
    mp = pytest.MonkeyPatch()
    mp.setenv("JUMPGEN_CACHE", str(tmp_path / "cache"))
    try:
        with pytest.raises(RobotSpecError, match=None) as err:
            load_robot(path)
    finally:
        mp.undo()
    msg = str(err.value)
    assert needle in msg and "\n" not in msg
