"""Makers' MJCFs as they come: no free joint, no contact sites, their own actuators.

The G1's MJCF is written here by MuJoCo from the maker's URDF, without jumpgen's additions,
the way MuJoCo Menagerie's models start; the MJCF route (Pinocchio's MJCF parser, MuJoCo's
conversion) must give the same robot as the URDF route (Pinocchio's URDF parser): three
parsers, one body. The built-in robot, loaded as a maker's MJCF with ``[contacts]`` in place
of its sites, must be the built-in robot.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.errors import RobotSpecError
from jumpgen.robot import BUILTIN_SPEC, Robot, load_robot
from jumpgen.robot.model import BASE_NQ
from jumpgen.robot.model_import import full_precision_xml
from jumpgen.robot.packages import installed_package_roots

G1_SPEC = Path(__file__).resolve().parents[2] / "robots" / "g1" / "robot.toml"
G1_CONFIG_LINE = 'config = "../../configs/g1.toml"\n'  # relative: not valid in a copy
G1_PACKAGE = "package://example-robot-data/robots/g1_description/"


pytestmark = pytest.mark.usefixtures("model_cache")


def _write_g1_mjcf(folder: Path) -> Path:
    """MuJoCo's plain MJCF of the G1 URDF (meshes beside it): no free joint, sites, actuators."""
    share = installed_package_roots()[0] / "example-robot-data" / "robots" / "g1_description"
    shutil.copytree(share / "meshes", folder / "assets")
    text = (share / "urdf" / "g1_29dof_rev_1_0.urdf").read_text(encoding="utf-8")
    text = text.replace(G1_PACKAGE + "meshes/", "")
    head = text.index(">", text.index("<robot")) + 1
    compiler = '<compiler meshdir="assets" discardvisual="false" fusestatic="false"/>'
    urdf = folder / "g1.urdf"
    urdf.write_text(text[:head] + f"<mujoco>{compiler}</mujoco>" + text[head:], encoding="utf-8")
    spec = mujoco.MjSpec.from_file(str(urdf))
    urdf.unlink()
    mjcf = folder / "g1.xml"
    mjcf.write_text(full_precision_xml(spec), encoding="utf-8")
    return mjcf


def _g1_mjcf_spec(folder: Path, extra: str = "", xml_edit: tuple[str, str] | None = None) -> Path:
    mjcf = _write_g1_mjcf(folder)
    if xml_edit is not None:
        text = mjcf.read_text(encoding="utf-8")
        assert xml_edit[0] in text
        mjcf.write_text(text.replace(*xml_edit), encoding="utf-8")
    urdf = f'urdf = "{G1_PACKAGE}urdf/g1_29dof_rev_1_0.urdf"'
    text = G1_SPEC.read_text(encoding="utf-8").replace(G1_CONFIG_LINE, "")
    assert urdf in text
    text = text.replace(urdf, 'mjcf = "g1.xml"') + extra
    path = folder / "robot.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def g1_urdf() -> Robot:
    return load_robot(G1_SPEC)


@pytest.fixture(scope="module")
def g1_mjcf(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    return load_robot(_g1_mjcf_spec(tmp_path_factory.mktemp("g1mjcf")))


def test_the_mjcf_route_is_the_urdf_route(g1_mjcf: Robot, g1_urdf: Robot) -> None:
    """Mass, COM and centroidal momentum matrix agree at random configurations (1e-9)."""
    assert g1_mjcf.spec.source_path is not None and g1_mjcf.spec.urdf_path is None
    assert g1_mjcf.joint_names == g1_urdf.joint_names
    assert g1_mjcf.mass_kg == pytest.approx(g1_urdf.mass_kg, abs=1e-9)
    rng = np.random.default_rng(3)
    a, b = g1_mjcf.pin_model.createData(), g1_urdf.pin_model.createData()
    for _ in range(5):
        q = pin.neutral(g1_urdf.pin_model)
        q[:3] = rng.uniform(-0.5, 0.5, 3)
        q[BASE_NQ:] = rng.uniform(*g1_urdf.joint_ranges_rad.T)
        com_a = pin.centerOfMass(g1_mjcf.pin_model, a, q)
        com_b = pin.centerOfMass(g1_urdf.pin_model, b, q)
        assert np.abs(com_a - com_b).max() < 1e-9
        A = pin.computeCentroidalMap(g1_mjcf.pin_model, a, q)
        B = pin.computeCentroidalMap(g1_urdf.pin_model, b, q)
        assert np.abs(A - B).max() < 1e-9
        assert np.abs(g1_mjcf.contact_points_world(q) - g1_urdf.contact_points_world(q)).max() < (
            1e-9
        )


def test_the_mjcf_route_keeps_the_limits(g1_mjcf: Robot, g1_urdf: Robot) -> None:
    """Torque (the MJCF's actuatorfrcrange) and range as the URDF; velocity: the spec's."""
    assert np.array_equal(g1_mjcf.torque_limits_nm, g1_urdf.torque_limits_nm)
    assert np.allclose(g1_mjcf.joint_ranges_rad, g1_urdf.joint_ranges_rad, atol=1e-12)
    assert np.all(g1_mjcf.velocity_limits_rad_s == 15.0)  # an MJCF carries none
    assert g1_mjcf.spec.stance["ankle"] == pytest.approx(g1_urdf.spec.stance["ankle"], abs=1e-9)
    # the free joint was added (the plain MJCF has none), and the servos
    assert g1_mjcf.mj_model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert g1_mjcf.mj_model.nu == g1_mjcf.dof


def test_a_motor_gives_the_torque_limit(tmp_path: Path) -> None:
    """Menagerie style: no actuatorfrcrange, a motor with ctrlrange and gear on the joint."""
    motors = (
        '<actuator><motor joint="left_knee_joint" ctrlrange="-1 1" gear="120"/>'
        '<motor joint="right_knee_joint" ctrlrange="-2 2" gear="50"/></actuator>'
    )
    spec = _g1_mjcf_spec(tmp_path, xml_edit=("</mujoco>", motors + "</mujoco>"))
    mjcf = spec.parent / "g1.xml"
    text = mjcf.read_text(encoding="utf-8")
    for side in ("left", "right"):  # drop the knees' own limits: the motor's must be used
        start = text.index(f'name="{side}_knee_joint"')
        end = text.index("/>", start)
        chunk = text[start:end]
        cut = chunk[chunk.index("actuatorfrcrange") :].split('"', 2)
        text = text[:start] + chunk.replace('actuatorfrcrange="' + cut[1] + '"', "") + text[end:]
    mjcf.write_text(text, encoding="utf-8")
    robot = load_robot(spec)
    assert robot.torque_limits_nm[robot.joint_index("left_knee_joint")] == 120.0
    assert robot.torque_limits_nm[robot.joint_index("right_knee_joint")] == 100.0


def test_no_torque_limit_names_the_key(tmp_path: Path) -> None:
    spec = _g1_mjcf_spec(tmp_path)
    mjcf = spec.parent / "g1.xml"
    text = mjcf.read_text(encoding="utf-8")
    start = text.index('name="left_knee_joint"')
    end = text.index("/>", start)
    chunk = text[start:end]
    attr = chunk[chunk.index("actuatorfrcrange") :].split('"', 2)
    mjcf.write_text(
        text[:start] + chunk.replace(f'actuatorfrcrange="{attr[1]}"', "") + text[end:],
        encoding="utf-8",
    )
    with pytest.raises(RobotSpecError) as err:
        load_robot(spec)
    msg = str(err.value)
    assert "limits.torque_nm.left_knee_joint" in msg and "\n" not in msg


def test_torque_override(tmp_path: Path) -> None:
    """``limits.torque_nm`` sets the servo's force range the simulation uses."""
    robot = load_robot(
        _g1_mjcf_spec(tmp_path, "[limits]\ntorque_nm = { left_knee_joint = 99.5 }\n")
    )
    k = robot.joint_index("left_knee_joint")
    assert robot.torque_limits_nm[k] == 99.5
    act = [
        a for a in range(robot.mj_model.nu) if robot.mj_model.actuator(a).name == "left_knee_joint"
    ]
    assert robot.mj_model.actuator_forcerange[act[0]].tolist() == [-99.5, 99.5]
    assert robot.torque_limits_nm[robot.joint_index("right_knee_joint")] == 139.0


def test_torque_override_on_a_jumpgen_mjcf(tmp_path: Path) -> None:
    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path)
    text = BUILTIN_SPEC.read_text(encoding="utf-8") + "torque_nm = { l_knee = 250.0 }\n"
    (tmp_path / "robot.toml").write_text(text, encoding="utf-8")
    robot = load_robot(tmp_path / "robot.toml")
    assert robot.torque_limits_nm[robot.joint_index("l_knee")] == 250.0
    a = robot.mj_model.actuator("l_knee").id
    assert robot.mj_model.actuator_forcerange[a].tolist() == [-250.0, 250.0]


def _builtin_as_maker_mjcf(folder: Path) -> Path:
    text = BUILTIN_SPEC.read_text(encoding="utf-8")
    start, end = text.index("[sites]"), text.index("[stance]")
    contacts = (
        "[contacts]\nradius_m = 0.02\n"
        'toe = { left = "l_foot", right = "r_foot", point_m = [0.16, 0.0, -0.0463] }\n'
        'heel = { left = "l_foot", right = "r_foot", point_m = [-0.04, 0.0, -0.0463] }\n'
    )
    text = text[:start] + contacts + text[end:]
    text = text.replace('mjcf = "wathlete.xml"', f'mjcf = "{BUILTIN_SPEC.parent / "wathlete.xml"}"')
    (folder / "robot.toml").write_text(text, encoding="utf-8")
    return folder / "robot.toml"


def test_builtin_robot_as_a_makers_mjcf(tmp_path: Path, robot: Robot) -> None:
    """Points in the foot link instead of sites: the same contacts, stance, limits, dynamics."""
    maker = load_robot(_builtin_as_maker_mjcf(tmp_path))
    assert maker.joint_names == robot.joint_names
    assert maker.mass_kg == pytest.approx(robot.mass_kg, abs=1e-12)
    assert np.array_equal(maker.torque_limits_nm, robot.torque_limits_nm)
    q = robot.stance_q(0.0, -0.3)
    assert np.abs(maker.stance_q(0.0, -0.3) - q).max() < 1e-12
    assert np.abs(maker.contact_points_world(q) - robot.contact_points_world(q)).max() < 1e-12
    a = pin.computeCentroidalMap(maker.pin_model, maker.pin_model.createData(), q)
    b = pin.computeCentroidalMap(robot.pin_model, robot.pin_model.createData(), q)
    assert np.abs(a - b).max() < 1e-12
    assert maker.mj_model.ngeom == robot.mj_model.ngeom + 4  # its spheres stay, not colliding
    floors = [g for g in range(maker.mj_model.ngeom) if maker.mj_model.geom_bodyid[g] == 0]
    assert len(floors) == 1  # the maker's floor is kept, not doubled


def test_contact_point_outside_the_foot(tmp_path: Path) -> None:
    path = _builtin_as_maker_mjcf(tmp_path)
    text = path.read_text(encoding="utf-8").replace("[0.16, 0.0, -0.0463]", "[160.0, 0.0, -46.3]")
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RobotSpecError) as err:
        load_robot(path)
    msg = str(err.value)
    assert "contacts.toe.left point" in msg and "outside link 'l_foot'" in msg and "\n" not in msg


def test_soles_not_flat_is_caught(tmp_path: Path) -> None:
    """An MJCF spec's stance is checked flat on the model (no angle rule)."""
    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path)
    text = BUILTIN_SPEC.read_text(encoding="utf-8").replace("knee = 0.75", "knee = 0.8")
    (tmp_path / "robot.toml").write_text(text, encoding="utf-8")
    with pytest.raises(
        RobotSpecError, match=r"left foot.s tiptoe points are -0\.0[0-9]+ m above its raised points"
    ):
        load_robot(tmp_path / "robot.toml")
    flat = text.replace("ankle = -0.40", 'ankle = "flat"')
    (tmp_path / "robot.toml").write_text(flat, encoding="utf-8")
    assert load_robot(tmp_path / "robot.toml").spec.stance["ankle"] == pytest.approx(-0.45)


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (("[contacts]", "[sites]\n[contacts]"), "give exactly one of [sites]"),
        (('left = "l_foot"', 'left = "l_fot"'), "names link 'l_fot'"),
    ],
)
def test_bad_maker_mjcf_specs(tmp_path: Path, edit: tuple[str, str], needle: str) -> None:
    path = _builtin_as_maker_mjcf(tmp_path)
    path.write_text(path.read_text(encoding="utf-8").replace(*edit, 1), encoding="utf-8")
    with pytest.raises(RobotSpecError) as err:
        load_robot(path)
    assert needle in str(err.value) and "\n" not in str(err.value)
