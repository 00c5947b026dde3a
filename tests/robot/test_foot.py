"""The foot model: named contact points in spec order, their tiptoe sets and the pivot frame."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from four_point_foot import CORNER_Y_M, POINT_NAMES, TIPTOE_NAMES
from jumpgen.robot import FootContact, FootModel, Robot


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
