"""The foot model: named contact points in spec order, their tiptoe sets and the pivot frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from four_point_foot import CORNER_Y_M, POINT_NAMES, TIPTOE_NAMES
from jumpgen.errors import RobotSpecError
from jumpgen.robot import BUILTIN_SPEC, FootContact, FootModel, Robot, load_robot


def _point(name: str, side: str, stays: bool, k: int) -> FootContact:
    return FootContact(name, side, f"{side[0]}_{name}", k, 10 + k, 0.02, stays)


def test_order_names_and_tiptoe_sets() -> None:
    points = tuple(
        _point(n, s, n == "ball", 2 * i + j)
        for i, n in enumerate(("ball", "heel", "arch"))
        for j, s in enumerate(("left", "right"))
    )
    foot = FootModel(points)
    assert len(foot) == 6 and foot.names == ("ball", "heel", "arch")
    assert foot.tiptoe_names == ("ball",) and foot.raised_names == ("heel", "arch")
    assert foot.sites == ("l_ball", "r_ball", "l_heel", "r_heel", "l_arch", "r_arch")
    assert foot.stays_on_tiptoe.tolist() == [True, True, False, False, False, False]
    assert [p.site for p in foot.of_side("right")] == ["r_ball", "r_heel", "r_arch"]
    assert foot.index("arch", "right") == 5 and foot.index("ball", "left") == 0
    assert foot.side_mask("left").tolist() == [True, False] * 3
    assert foot.raised_sites == ("l_heel", "r_heel", "l_arch", "r_arch")
    assert foot.mask(frozenset({"heel", "arch"})).tolist() == [
        False,
        False,
        True,
        True,
        True,
        True,
    ]
    assert foot.radius_m == 0.02
    with pytest.raises(KeyError, match="no contact point 'toe' on the left foot"):
        foot.index("toe", "left")


def test_the_built_in_robot_has_a_toe_and_a_heel(robot: Robot) -> None:
    foot = robot.foot
    assert foot.names == ("toe", "heel") and foot.tiptoe_names == ("toe",)
    assert foot.sites == ("l_toe", "r_toe", "l_heel", "r_heel")
    # one tiptoe point per foot: the pivot is the toe site's own frame
    assert robot.pivot_frame_ids == robot.site_frame_ids["toe"]
    assert robot.point_frame_ids == (*robot.site_frame_ids["toe"], *robot.site_frame_ids["heel"])


def test_four_points_per_foot_have_their_mean_as_the_pivot(
    robot: Robot, four_point_robot: Robot
) -> None:
    foot = four_point_robot.foot
    assert foot.names == POINT_NAMES and foot.tiptoe_names == TIPTOE_NAMES
    assert [p.side for p in foot.points] == ["left", "right"] * 4
    q = four_point_robot.stance_q(0.0, -0.3)
    pts = four_point_robot.contact_points_world(q)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        front = [foot.index(n, side) for n in TIPTOE_NAMES]
        # the corners straddle the foot's centre line by ±CORNER_Y_M
        assert sorted(pts[front, 1] - pts[front, 1].mean()) == pytest.approx(
            [-CORNER_Y_M, CORNER_Y_M], abs=1e-12
        )
        data = four_point_robot.pin_model.createData()
        pin.framesForwardKinematics(four_point_robot.pin_model, data, q)
        pivot = data.oMf[four_point_robot.pivot_frame_ids[0 if side == "left" else 1]]
        np.testing.assert_allclose(pivot.translation, pts[front].mean(axis=0), atol=1e-12)
        line = four_point_robot.foot_line_world(q, side)
        np.testing.assert_allclose(line.pivot_world_m, pivot.translation, atol=1e-15)
        assert sign * line.pivot_world_m[1] > 0
    # the pivot and the back points' mean are the two-point robot's toe and heel sites
    two = robot.foot_line_world(robot.stance_q(0.0, -0.3), "left")
    four = four_point_robot.foot_line_world(q, "left")
    np.testing.assert_allclose(four.pivot_world_m, two.pivot_world_m, atol=1e-12)
    np.testing.assert_allclose(four.raised_world_m, two.raised_world_m, atol=1e-12)


def test_tiptoe_points_on_two_links_are_one_line(tmp_path: Path) -> None:
    """The pivot (the mean of a foot's tiptoe points) must move with one link."""
    text = (BUILTIN_SPEC.parent / "wathlete.xml").read_text(encoding="utf-8")
    for side in "lr":
        joint = f'<joint name="{side}_ankle_pitch" type="hinge"'
        assert joint in text
        ball = (
            f'<geom name="{side}_ball" class="contact" pos="0 0 0"/>'
            f'<site name="{side}_ball" pos="0 0 0" size="0.005"/>'
        )
        text = text.replace(joint, ball + joint)
    (tmp_path / "wathlete.xml").write_text(text, encoding="utf-8")
    spec = BUILTIN_SPEC.read_text(encoding="utf-8").replace(
        "[sites]\n", '[sites]\nball = { left = "l_ball", right = "r_ball", on_tiptoe = true }\n'
    )
    (tmp_path / "robot.toml").write_text(spec, encoding="utf-8")
    with pytest.raises(RobotSpecError) as err:
        load_robot(tmp_path / "robot.toml")
    msg = str(err.value)
    assert "the left foot's points with on_tiptoe = true (l_ball, l_toe) are on different " in msg
    assert "\n" not in msg
