"""Makers' files as they ship (issue 26): each failure of the issue's table, on a minimal URDF
with the same property or on the maker's file itself (example-robot-data).

The minimal URDF: a base with two children declared ``zeta`` (about y, COLLADA meshes
``visual/part.dae`` and ``collision/part.dae``) then ``alpha`` (about x, ``a/base_link.STL`` and
``b/base_link.STL``, two different files of one name), and a fixed ``tip_joint`` with a
``<limit>`` and a ``<mimic>``. Pinocchio orders sibling joints by name (``alpha`` first),
MuJoCo by the file (``zeta`` first): Talos' ``leg_left_1_joint`` / ``torso_1_joint``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import trimesh

from jumpgen.cli.main import main
from jumpgen.errors import ConfigError, RobotSpecError
from jumpgen.robot import BUILTIN_SPEC, load_robot
from jumpgen.robot.checks import check_same_dynamics
from jumpgen.robot.draft import draft_spec, mirrored_joint, parse_role_options
from jumpgen.robot.meshes import converted_mesh
from jumpgen.robot.model_import import ConversionRequest, converted_mjcf, maker_spec
from jumpgen.robot.packages import installed_package_roots, resolve_package_url
from jumpgen.robot.pinocchio_model import pinocchio_joint_names, pinocchio_model
from jumpgen.robot.spec import RobotSpec
from jumpgen.robot.urdf import NO_REPAIRS, Repairs, read_urdf, urdf_velocity_limits

ROBOTS = "package://example-robot-data/robots"
BOX = "0.01 0 0 0.01 0 0.01"  # ixx ixy ixz iyy iyz izz of a valid inertia [kg·m²]
LINK = """<link name="{name}"><inertial><origin xyz="0 0 -0.1"/><mass value="{mass}"/>
<inertia ixx="{i[0]}" ixy="{i[1]}" ixz="{i[2]}" iyy="{i[3]}" iyz="{i[4]}" izz="{i[5]}"/>
</inertial>{geoms}</link>"""
JOINT = """<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
<origin xyz="0 {y} -0.1"/><axis xyz="{axis}"/>
<limit lower="-1" upper="1" effort="10" velocity="{velocity}"/>{extra}</joint>"""


def _mesh(kind: str, name: str) -> str:
    return f'<{kind}><geometry><mesh filename="{name}"/></geometry></{kind}>'


def _write_meshes(folder: Path) -> None:
    """Two STL boxes of one name (0.1 and 0.2 m) and two COLLADA boxes of one name."""
    for sub, size in (("a", 0.1), ("b", 0.2)):
        (folder / sub).mkdir(parents=True, exist_ok=True)
        trimesh.creation.box((size, size, size)).export(folder / sub / "base_link.STL")
    for sub, size in (("visual", 0.3), ("collision", 0.05)):
        (folder / sub).mkdir(parents=True, exist_ok=True)
        trimesh.creation.box((size, 0.01, 0.01)).export(folder / sub / "part.dae")


def write_urdf(
    folder: Path,
    zeta_inertia: str = BOX,
    extension: str = "",
    massless_finger: bool = False,
) -> Path:
    """The minimal URDF of the module text in `folder` (meshes beside it)."""
    _write_meshes(folder)
    inertia = [float(v) for v in zeta_inertia.split()]
    box = [float(v) for v in BOX.split()]
    links = [
        LINK.format(name="base", mass=2.0, i=box, geoms=""),
        LINK.format(
            name="z_link",
            mass=1.0,
            i=inertia,
            geoms=_mesh("visual", "visual/part.dae") + _mesh("collision", "collision/part.dae"),
        ),
        LINK.format(
            name="a_link",
            mass=1.0,
            i=box,
            geoms=_mesh("visual", "a/base_link.STL") + _mesh("collision", "b/base_link.STL"),
        ),
        LINK.format(name="tip", mass=0.1, i=box, geoms=""),
    ]
    joints = [
        JOINT.format(
            name="zeta",
            kind="revolute",
            parent="base",
            child="z_link",
            y=0.1,
            axis="0 1 0",
            velocity=5.0,
            extra="",
        ),
        JOINT.format(
            name="alpha",
            kind="revolute",
            parent="base",
            child="a_link",
            y=-0.1,
            axis="1 0 0",
            velocity=6.0,
            extra="",
        ),
        JOINT.format(
            name="tip_joint",
            kind="fixed",
            parent="a_link",
            child="tip",
            y=0.0,
            axis="0 1 0",
            velocity=7.0,
            extra='<mimic joint="alpha" multiplier="1"/>',
        ),
    ]
    if massless_finger:
        links.append('<link name="finger"/>')
        joints.append(
            JOINT.format(
                name="finger_joint",
                kind="revolute",
                parent="tip",
                child="finger",
                y=0.0,
                axis="0 1 0",
                velocity=1.0,
                extra="",
            )
        )
    urdf = folder / "robot.urdf"
    urdf.write_text(f'<robot name="mini">{extension}{"".join(links)}{"".join(joints)}</robot>')
    return urdf


def _spec_of(urdf: Path, mjcf: Path, repairs: Repairs = NO_REPAIRS) -> RobotSpec:
    """A RobotSpec naming the two files (what `check_same_dynamics` reports)."""
    return RobotSpec(
        "mini", urdf.with_suffix(".toml"), mjcf, {}, {}, {}, 15.0, {}, urdf, repairs=repairs
    )


def _converted(urdf: Path, cache: Path, repairs: Repairs = NO_REPAIRS) -> mujoco.MjModel:
    req = ConversionRequest(urdf, (), (), 0.01, {}, repairs)
    mjcf = converted_mjcf(req, cache)
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    pin_model = pinocchio_model(urdf, repairs)
    check_same_dynamics(_spec_of(urdf, mjcf, repairs), pin_model, model)  # 1e-9 or raises
    return model


def _extent(model: mujoco.MjModel, mesh: str) -> np.ndarray:
    m = model.mesh(mesh)
    verts = model.mesh_vert[m.vertadr[0] : m.vertadr[0] + m.vertnum[0]]
    return np.ptp(verts, axis=0)


def test_meshes_keep_their_folders_and_collada_is_converted_once(tmp_path: Path) -> None:
    urdf = write_urdf(tmp_path / "model")
    cache = tmp_path / "cache"
    model = _converted(urdf, cache)
    files = {model.mesh(i).name: model.mesh(i) for i in range(model.nmesh)}
    assert model.nmesh == 4, files
    # MuJoCo turns each mesh to its principal axes: compare the sorted sides
    extents = sorted(sorted(_extent(model, model.mesh(i).name)) for i in range(model.nmesh))
    # the boxes written above, each its own file: 0.05 / 0.3 m (COLLADA), 0.1 / 0.2 m (STL)
    expected = [[0.01, 0.01, 0.05], [0.01, 0.01, 0.3], [0.1] * 3, [0.2] * 3]
    assert np.allclose(extents, expected, atol=1e-6)  # MuJoCo keeps vertices in float32
    converted = sorted((cache / "meshes").glob("*.stl"))
    assert len(converted) == 2
    stamps = [p.stat().st_mtime_ns for p in converted]
    assert converted_mesh(tmp_path / "model" / "visual" / "part.dae", cache / "meshes") in converted
    assert [p.stat().st_mtime_ns for p in converted] == stamps  # reused, not converted again


def test_joints_are_matched_by_name_not_order(tmp_path: Path) -> None:
    urdf = write_urdf(tmp_path / "model")
    plain = maker_spec(urdf, (), tmp_path / "plain").compile()
    assert [plain.joint(j).name for j in range(1, plain.njnt)] == ["zeta", "alpha"]  # the file
    assert pinocchio_joint_names(pinocchio_model(urdf)) == ("alpha", "zeta")  # by name
    model = _converted(urdf, tmp_path / "cache")
    assert [model.joint(j).name for j in range(1, model.njnt)] == ["alpha", "zeta"]
    assert [model.joint(int(model.actuator_trnid[a, 0])).name for a in range(model.nu)] == [
        "alpha",
        "zeta",
    ]


def test_fixed_joints_limit_and_mimic_are_ignored(tmp_path: Path) -> None:
    tree = read_urdf(write_urdf(tmp_path / "model"))
    assert urdf_velocity_limits(tree.root) == {"zeta": 5.0, "alpha": 6.0}  # not tip_joint
    assert not list(tree.root.iter("mimic"))


def test_package_url_with_three_slashes(tmp_path: Path) -> None:
    (tmp_path / "pkg" / "robots").mkdir(parents=True)
    (tmp_path / "pkg" / "robots" / "r.urdf").write_text("<robot/>")
    found = resolve_package_url("package:///pkg/robots/r.urdf", [tmp_path], "urdf")
    assert found == (tmp_path / "pkg" / "robots" / "r.urdf").resolve()
    # talos_full_v2 names most of its meshes package:///example-robot-data/...
    roots = installed_package_roots()
    urdf = resolve_package_url(f"{ROBOTS}/talos_data/robots/talos_full_v2.urdf", roots, "urdf")
    names = {m.get("filename", "") for m in read_urdf(urdf).root.iter("mesh")}
    assert sum(n.startswith("package:///") for n in names) > len(names) / 2
    assert all(resolve_package_url(n, roots, "mesh").is_file() for n in names)


@pytest.mark.parametrize(
    ("inertia", "what", "mean"),
    [
        # iCub's l_ankle_2: a point mass with rounding noise, eigenvalues -1.4e-20, 0, 1.4e-20
        ("0 0 1.35525e-20 0 0 0", "a negative principal moment", 1.0 * 1e-6),
        # romeo_small's RShoulderYawLink: 0.000662 + 0.000679 < 0.00657
        (
            "0.000662 0 0 0.000679 0 0.00657",
            "break A + B >= C",
            (0.000662 + 0.000679 + 0.00657) / 3,
        ),
    ],
    ids=["negative", "triangle"],
)
def test_invalid_inertia_one_line_or_repaired_alike(
    tmp_path: Path, inertia: str, what: str, mean: float
) -> None:
    urdf = write_urdf(tmp_path / "model", zeta_inertia=inertia)
    with pytest.raises(RobotSpecError, match="link 'z_link'") as err:
        read_urdf(urdf)
    message = str(err.value)
    assert what in message and "balance_inertia = true" in message and "\n" not in message
    repairs = Repairs(balance_inertia=True)
    model = _converted(urdf, tmp_path / "cache", repairs)  # mass, COM, momentum to 1e-9
    pin_model = pinocchio_model(urdf, repairs)
    # the repaired inertia in both: isotropic, the mean principal moment (a point mass on a
    # moving link: a 1 mm radius of gyration, 1 kg x 1e-6 m²)
    assert model.body_inertia[model.body("z_link").id] == pytest.approx([mean] * 3, rel=1e-12)
    joint = pin_model.getJointId("zeta")
    assert pin_model.inertias[joint].inertia == pytest.approx(mean * np.eye(3), rel=1e-12)
    assert pin.computeTotalMass(pin_model) == pytest.approx(4.1, abs=1e-12)


def test_urdf_balanceinertia_merges_with_jumpgens_compiler(tmp_path: Path) -> None:
    """romeo_small plus MuJoCo's own switch: no "repeated element: 'mujoco'"; both repaired."""
    extension = '<mujoco><compiler balanceinertia="true"/></mujoco>'
    urdf = write_urdf(
        tmp_path / "model", zeta_inertia="0.000662 0 0 0.000679 0 0.00657", extension=extension
    )
    tree = read_urdf(urdf)
    assert tree.balance_requested and [p.link for p in tree.repaired] == ["z_link"]
    _converted(urdf, tmp_path / "cache")  # both models read the repaired tree


def test_massless_moving_joint_one_line_or_fixed(tmp_path: Path) -> None:
    """Romeo's fingers: MuJoCo cannot simulate a moving body without mass."""
    urdf = write_urdf(tmp_path / "model", massless_finger=True)
    with pytest.raises(RobotSpecError, match="joint 'finger_joint' moves only massless links"):
        read_urdf(urdf)
    repairs = Repairs(fix_massless_joints=True)
    assert read_urdf(urdf, repairs).fixed_joints == ("finger_joint",)
    model = _converted(urdf, tmp_path / "cache", repairs)
    assert "finger_joint" not in [model.joint(j).name for j in range(model.njnt)]
    assert "finger_joint" not in pinocchio_joint_names(pinocchio_model(urdf, repairs))


def test_role_options() -> None:
    assert parse_role_options(["shoulder=arm_left_2_joint", "elbow.right=r_el"]) == {
        "shoulder": {"both": "arm_left_2_joint"},
        "elbow": {"right": "r_el"},
    }
    with pytest.raises(RobotSpecError, match="--role 'wrist=x'"):
        parse_role_options(["wrist=x"])
    joints = [
        "arm_left_2_joint",
        "arm_right_2_joint",
        "LShoulderPitch",
        "RShoulderPitch",
        "l_elbow",
        "r_elbow",
    ]
    assert mirrored_joint("arm_left_2_joint", joints) == "arm_right_2_joint"
    assert mirrored_joint("RShoulderPitch", joints) == "LShoulderPitch"
    assert mirrored_joint("l_elbow", joints) == "r_elbow"
    assert mirrored_joint("torso_2_joint", joints) is None


def test_a_role_not_about_y_is_an_error(tmp_path: Path) -> None:
    """Talos' arm_left_1 (a yaw) was taken as the shoulder pitch without a word."""
    model = BUILTIN_SPEC.parent / "wathlete.xml"
    with pytest.raises(
        RobotSpecError,
        match=r"'l_shoulder_roll' \(left\) rotates about axis "
        r"\[\+1\.00, \+0\.00, \+0\.00\]",
    ):
        draft_spec(
            model, tmp_path / "r.toml", role_options={"shoulder": {"both": "l_shoulder_roll"}}
        )
    text = BUILTIN_SPEC.read_text(encoding="utf-8")
    assert '"l_shoulder_pitch"' in text
    shutil.copy(model, tmp_path / "wathlete.xml")
    spec = tmp_path / "robot.toml"
    spec.write_text(text.replace('"l_shoulder_pitch"', '"l_shoulder_roll"'), encoding="utf-8")
    with pytest.raises(
        RobotSpecError,
        match=r"roles\.shoulder\.left names joint 'l_shoulder_roll', which rotates about axis",
    ):
        load_robot(spec)


@pytest.mark.slow
def test_named_role_is_used(tmp_path: Path) -> None:
    draft = draft_spec(
        BUILTIN_SPEC.parent / "wathlete.xml",
        tmp_path / "r.toml",
        role_options={"shoulder": {"both": "r_shoulder_pitch"}},
    )
    shoulder = next(r for r in draft.roles if r.role == "shoulder")
    assert (shoulder.left, shoulder.right) == ("l_shoulder_pitch", "r_shoulder_pitch")


@pytest.mark.parametrize(
    ("model", "message"),
    [
        ("icub_description/robots/icub_reduced.urdf", "a negative principal moment"),
        (
            "romeo_description/urdf/romeo_small.urdf",
            "link 'RShoulderYawLink': principal moments break A + B >= C",
        ),
        ("romeo_description/urdf/romeo.urdf", "moves only massless links"),
    ],
    ids=["icub", "romeo_small", "romeo"],
)
def test_makers_files_one_line_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], model: str, message: str
) -> None:
    assert installed_package_roots(), "example-robot-data (a test dependency) is not installed"
    out = tmp_path / "r.toml"
    assert main(["robot", "init", f"{ROBOTS}/{model}", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1 and not out.exists()


@pytest.mark.slow
def test_icub_repaired_and_turned(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """iCub's COLLADA meshes convert and its inertias repair; its base frame faces -x, and
    turned half a turn (--turn-base) it drafts and loads: its l_ joints on the left (+y)."""
    monkeypatch.setenv("JUMPGEN_CACHE", str(tmp_path / "cache"))
    icub = f"{ROBOTS}/icub_description/robots/icub_reduced.urdf"
    with pytest.raises(RobotSpecError, match="base frame faces -x"):
        draft_spec(icub, tmp_path / "r.toml", repairs=Repairs(balance_inertia=True))
    out = tmp_path / "icub.toml"
    repairs = Repairs(balance_inertia=True, turn_base=True)
    draft = draft_spec(icub, out, repairs=repairs)
    assert [(r.role, r.left) for r in draft.roles if r.role in ("hip", "knee", "ankle")] == [
        ("hip", "l_hip_pitch"),
        ("knee", "l_knee"),
        ("ankle", "l_ankle_pitch"),
    ]
    # the Y_UP COLLADA foot, turned z up: 14.6 cm from heel to toe, the toe ahead
    assert draft.feet.toe_m[0] - draft.feet.heel_m[0] == pytest.approx(0.146, abs=0.002)
    out.write_text(draft.text, encoding="utf-8")
    robot = load_robot(out)  # mass, COM and momentum against Pinocchio's (1e-9)
    raw = pin.buildModelFromUrdf(str(robot.spec.source_path), pin.JointModelFreeFlyer())
    assert robot.mass_kg == pytest.approx(pin.computeTotalMass(raw), abs=1e-12)
    assert len(robot.spec.repaired_inertias) == 10


@pytest.mark.slow
def test_talos_loads_as_shipped(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """talos_reduced: torso/ and gripper/ base_link.STL, its joints in Pinocchio's order
    (MuJoCo reads torso_1_joint first), its fixed fingertips' <limit> and <mimic> ignored,
    and its results copy loads (it failed after the whole plan)."""
    from jumpgen.results.robot_files import copy_robot_files

    monkeypatch.setenv("JUMPGEN_CACHE", str(tmp_path / "cache"))
    out = tmp_path / "talos.toml"
    talos = f"{ROBOTS}/talos_data/robots/talos_reduced.urdf"
    # Talos numbers its joints: the tree finds no joint about y at its shoulder ...
    with pytest.raises(RobotSpecError, match="has no joint about the lateral axis y at the") as e:
        draft_spec(talos, out)
    assert "arm_left_1_joint axis [+0.00, +0.00, +1.00]" in str(e.value)
    # ... and its shoulder roll named as the shoulder pitch is refused, naming its axis
    with pytest.raises(
        RobotSpecError,
        match=r"'arm_left_2_joint' \(left\) rotates about axis "
        r"\[\+1\.00, \+0\.00, \+0\.00\]",
    ):
        draft_spec(talos, out, role_options=parse_role_options(["shoulder=arm_left_2_joint"]))
    draft = draft_spec(
        talos,
        out,
        role_options=parse_role_options(["shoulder=arm_left_4_joint", "elbow=arm_left_7_joint"]),
        repairs=Repairs(balance_inertia=True),  # Talos' inertias are valid: nothing to repair
    )
    assert draft.text.endswith("[model]\nbalance_inertia = true\n")
    extra = "mass_scale = 1.1\n[limits]\nrange_rad = { leg_left_4_joint = [0.0, 2.5] }\n"
    out.write_text(draft.text + extra, encoding="utf-8")
    robot = load_robot(out)  # mass, COM and momentum checked against Pinocchio's (1e-9)
    urdf = pin.buildModelFromUrdf(str(robot.spec.source_path), pin.JointModelFreeFlyer())
    assert robot.joint_names == tuple(urdf.names[2:])
    assert robot.joint_names[0] == "leg_left_1_joint"
    assert robot.mass_kg == pytest.approx(1.1 * pin.computeTotalMass(urdf), abs=1e-12)
    assert robot.spec.repaired_inertias == ()
    fixed = [
        j.get("name")
        for j in read_urdf(robot.spec.source_path).root.findall("joint")
        if j.get("type") == "fixed" and j.find("limit") is not None
    ]
    assert "gripper_left_fingertip_1_joint" in fixed
    assert not set(fixed) & set(robot.spec.velocity_model_rad_s)
    stl = sorted(
        p.relative_to(robot.mjcf_path.parent) for p in robot.mjcf_path.parent.rglob("base_link.STL")
    )
    assert len(stl) >= 2 and len({p.parent for p in stl}) == len(stl)
    copy = copy_robot_files(robot.spec, tmp_path / "results")  # loads, or raises
    assert copy.velocity_rad_s["leg_left_4_joint"] == robot.spec.velocity_limit("leg_left_4_joint")
    assert copy.mass_scale == 1.1 and copy.repairs.balance_inertia
    assert dict(copy.range_rad) == {"leg_left_4_joint": (0.0, 2.5)}


def test_arm_keyframes_are_checked_against_both_sides(tmp_path: Path) -> None:
    """The G1 draft's keyframes were checked against the left joint's range only."""
    from jumpgen.config import JumpgenConfig
    from jumpgen.planning.arm import check_arm_keyframes
    from jumpgen.wholebody.body_model import planning_body

    shutil.copy(BUILTIN_SPEC.parent / "wathlete.xml", tmp_path / "wathlete.xml")
    text = BUILTIN_SPEC.read_text(encoding="utf-8")
    assert "[limits]\n" in text
    narrow = "[limits]\nrange_rad = { r_shoulder_pitch = [-1.5, 1.0] }\n"
    (tmp_path / "robot.toml").write_text(text.replace("[limits]\n", narrow), encoding="utf-8")
    cfg = JumpgenConfig()
    body = planning_body(load_robot(tmp_path / "robot.toml"), cfg)
    assert body.shoulder_range_rad == (-1.5, 1.0)  # the left allows [-3.1, 1.0]
    with pytest.raises(ConfigError, match=r"arm\.shoulder_keyframes_rad.*\[-1\.5, 1\]"):
        check_arm_keyframes(cfg.arm, body)  # the top keyframe -1.8 rad


def test_an_ascii_stl_is_converted(tmp_path: Path) -> None:
    """MuJoCo reads binary STL only (example-robot-data's simple humanoid ships ASCII ones)."""
    from jumpgen.robot.meshes import needs_conversion

    box = trimesh.creation.box((0.1, 0.2, 0.3))
    box.export(tmp_path / "binary.stl")
    (tmp_path / "ascii.stl").write_text(trimesh.exchange.stl.export_stl_ascii(box))
    assert not needs_conversion(tmp_path / "binary.stl")
    assert needs_conversion(tmp_path / "ascii.stl")
    converted = converted_mesh(tmp_path / "ascii.stl", tmp_path / "cache")
    assert not needs_conversion(converted)
    assert np.allclose(trimesh.load(converted).extents, (0.1, 0.2, 0.3))


def test_collada_unit_and_up_axis_are_applied(tmp_path: Path) -> None:
    """iCub's meshes are Y_UP (its feet were sideways without the turn); units in mm."""
    trimesh.creation.box((300.0, 10.0, 50.0)).export(tmp_path / "y_up.dae")
    text = (tmp_path / "y_up.dae").read_text(encoding="utf-8")
    assert "<up_axis>Y_UP</up_axis>" in text  # trimesh writes Y_UP
    text = text.replace("<up_axis>", '<unit meter="0.001" name="millimeter"/><up_axis>', 1)
    (tmp_path / "y_up.dae").write_text(text, encoding="utf-8")
    z_up = text.replace("<up_axis>Y_UP</up_axis>", "<up_axis>Z_UP</up_axis>")
    (tmp_path / "z_up.dae").write_text(z_up, encoding="utf-8")
    cache = tmp_path / "cache"
    y_mesh = trimesh.load(converted_mesh(tmp_path / "y_up.dae", cache))
    z_mesh = trimesh.load(converted_mesh(tmp_path / "z_up.dae", cache))
    assert np.allclose(z_mesh.extents, (0.3, 0.01, 0.05))  # in metres, as written
    assert np.allclose(y_mesh.extents, (0.3, 0.05, 0.01))  # its y up is z up
