"""The pitch roles of a humanoid found from its kinematic tree and its joints' world axes.

No joint name is read (makers name joints ``LKneePitch``, ``leg_left_4_joint``, ``l_knee``):
at the zero posture of MuJoCo's model of the maker's file,

* the **feet** are the lowest bodies on each side (the robot's left is +y), the **pelvis** the
  deepest body both feet hang from; a **leg** is the chain of hinges from the pelvis to a foot;
* the **hands** are, per side, the ends of the longest hinge chains outside the legs; the
  **chest** is the deepest body both hands hang from, an **arm** the chain below it;
* a **pitch joint** rotates about the lateral axis: ``|axis · y| >= PITCH_AXIS_MIN`` with its
  axis in the world frame (not in the joint frame);
* per leg, the pitch joints are hip, knee and ankle from the pelvis down (more than three:
  the first, the one nearest half-way down, the last); per arm, the shoulder is the first
  near the arm's root, the elbow the next one away from both ends (`SHOULDER_REACH`); the
  trunk is the first pitch joint between the pelvis and the chest (none: the robot lacks
  the role).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.errors import RobotSpecError
from jumpgen.robot.checks import PITCH_AXIS_MIN, geom_box_corners
from jumpgen.vocabulary import Role

FloatArray = npt.NDArray[np.float64]

SIDE_MARGIN_M = 0.02
"""A hand lies at least this far to its side of the pelvis (|y|) [m]; the head does not."""
SHOULDER_REACH = 0.25
"""The shoulder pitch lies within this fraction of the arm's length (its first joint to the
far end of the hand's geometry, straight) from its first joint; the elbow is the next pitch
joint between this fraction and 1 − it from the shoulder (Talos' arm_left_4, its elbow, is
not a shoulder; a wrist at the hand is not an elbow)."""


@dataclass(frozen=True)
class TreeRoles:
    """The roles found in the tree: per role, the (left, right) joint ids.

    Attributes:
        joints: Role -> (left, right) MuJoCo joint ids (one id twice for the trunk).
        problems: Role -> why it was not found (one line), for the roles not in `joints`
            (the trunk's absence is no problem: the robot lacks it).
    """

    joints: dict[str, tuple[int, int]]
    problems: dict[str, str]


def axis_y(data: mujoco.MjData, joint: int) -> float:
    """``|axis · y|`` of a joint's world axis."""
    return abs(float(data.xaxis[joint, 1]))


def axis_text(data: mujoco.MjData, joint: int) -> str:
    """A joint's world axis, e.g. ``axis [+0.00, +0.00, +1.00]``."""
    return "axis [" + ", ".join(f"{v:+.2f}" for v in data.xaxis[joint]) + "]"


def _path(model: mujoco.MjModel, body: int) -> list[int]:
    """Bodies from the world's child down to `body`."""
    out = []
    while body > 0:
        out.append(body)
        body = int(model.body_parentid[body])
    return out[::-1]


def _common(paths: Sequence[list[int]]) -> int:
    """The deepest body on every path (0, the world, when none)."""
    common = 0
    for bodies in zip(*paths, strict=False):
        if len(set(bodies)) != 1:
            break
        common = bodies[0]
    return common


def _hinges_below(model: mujoco.MjModel, top: int, path: list[int]) -> list[int]:
    """Hinge joint ids of the path's bodies below `top` (`top` excluded), root first."""
    start = path.index(top) + 1 if top in path else 0
    return [
        j
        for b in path[start:]
        for j in range(int(model.body_jntadr[b]), int(model.body_jntadr[b] + model.body_jntnum[b]))
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    ]


def _lowest_z(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """Per body, the lowest point of its geoms at the posture of `data` [m] (inf: none)."""
    low = np.full(model.nbody, np.inf)
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if b == 0:
            continue
        R = data.geom_xmat[g].reshape(3, 3)
        z = float(np.min((data.geom_xpos[g] + geom_box_corners(model, g) @ R.T)[:, 2]))
        low[b] = min(low[b], z)
    return low


def _feet(model: mujoco.MjModel, data: mujoco.MjData, centre_y: float) -> tuple[int, int]:
    low = _lowest_z(model, data)
    feet = []
    for sign in (1.0, -1.0):
        side = [b for b in range(1, model.nbody) if sign * (data.xpos[b, 1] - centre_y) > 0]
        if not side or not np.isfinite(min(low[b] for b in side)):
            raise RobotSpecError(
                "robot init: no body with geometry on the robot's "
                f"{'left (+y)' if sign > 0 else 'right (-y)'} to stand on"
            )
        feet.append(min(side, key=lambda b: low[b]))
    return feet[0], feet[1]


def _pitch(data: mujoco.MjData, joints: list[int]) -> list[int]:
    return [j for j in joints if axis_y(data, j) >= PITCH_AXIS_MIN]


def _chain_text(model: mujoco.MjModel, data: mujoco.MjData, joints: list[int]) -> str:
    return ", ".join(f"{model.joint(j).name} {axis_text(data, j)}" for j in joints) or "none"


def _leg_roles(
    model: mujoco.MjModel, data: mujoco.MjData, pelvis: int, foot: int
) -> tuple[int, int, int]:
    chain = _hinges_below(model, pelvis, _path(model, foot))
    pitch = _pitch(data, chain)
    if len(pitch) < 3:
        raise RobotSpecError(
            f"robot init: the leg to {model.body(foot).name!r} has {len(pitch)} joint(s) about "
            f"the lateral axis y (hip, knee and ankle need three); its joints: "
            f"{_chain_text(model, data, chain)}; name them with --role hip=... knee=... ankle=..."
        )
    hip, ankle = pitch[0], pitch[-1]
    middle = 0.5 * (data.xanchor[hip, 2] + data.xanchor[ankle, 2])
    knee = min(pitch[1:-1], key=lambda j: abs(float(data.xanchor[j, 2]) - middle))
    return hip, knee, ankle


def _hands(
    model: mujoco.MjModel, data: mujoco.MjData, legs: set[int], centre_y: float
) -> tuple[int, int]:
    """Per side, the end body of the longest hinge chain outside the legs."""
    children = set(int(p) for p in model.body_parentid[1:])
    hands = []
    for sign in (1.0, -1.0):
        leaves = [
            b
            for b in range(1, model.nbody)
            if b not in children
            and b not in legs
            and sign * (data.xpos[b, 1] - centre_y) > SIDE_MARGIN_M
        ]
        if not leaves:
            raise RobotSpecError(
                f"robot init: no arm on the robot's {'left' if sign > 0 else 'right'} "
                "(no body outside the legs at its side); name the arm roles with --role"
            )
        hands.append(max(leaves, key=lambda b: len(_hinges_below(model, 0, _path(model, b)))))
    return hands[0], hands[1]


def _reach_m(model: mujoco.MjModel, data: mujoco.MjData, hand: int, start: FloatArray) -> float:
    """How far the hand reaches from `start`: its geometry's farthest corner (else origin)."""
    far = float(np.linalg.norm(data.xpos[hand] - start))
    for g in range(model.ngeom):
        if int(model.geom_bodyid[g]) == hand:
            R = data.geom_xmat[g].reshape(3, 3)
            corners = data.geom_xpos[g] + geom_box_corners(model, g) @ R.T
            far = max(far, float(np.max(np.linalg.norm(corners - start, axis=1))))
    return far


def _shoulder_elbow(
    model: mujoco.MjModel, data: mujoco.MjData, chain: list[int], hand: int
) -> tuple[int, int] | None:
    """The arm's shoulder and elbow pitch joints (`SHOULDER_REACH`), or None."""
    start = data.xanchor[chain[0]]
    length = _reach_m(model, data, hand, start)
    pitch = _pitch(data, chain)
    shoulders = [
        j for j in pitch if np.linalg.norm(data.xanchor[j] - start) <= SHOULDER_REACH * length
    ]
    if not shoulders:
        return None
    shoulder = shoulders[0]
    at = data.xanchor[shoulder]
    elbows = [
        j
        for j in pitch[pitch.index(shoulder) + 1 :]
        if SHOULDER_REACH * length
        <= np.linalg.norm(data.xanchor[j] - at)
        <= (1 - SHOULDER_REACH) * length
    ]
    if not elbows:
        return None
    return shoulder, elbows[0]


def _subtree(model: mujoco.MjModel, top: int) -> set[int]:
    out = {top}
    for b in range(top + 1, model.nbody):  # MuJoCo numbers a body after its parent
        if int(model.body_parentid[b]) in out:
            out.add(b)
    return out


def _legs(
    model: mujoco.MjModel, data: mujoco.MjData, centre_y: float, found: TreeRoles
) -> tuple[int, set[int]]:
    """Hip, knee and ankle into `found`; returns the pelvis and the legs' bodies."""
    feet = _feet(model, data, centre_y)
    foot_paths = [_path(model, f) for f in feet]
    pelvis = _common(foot_paths)
    legs = set().union(*(_subtree(model, p[p.index(pelvis) + 1]) for p in foot_paths))
    try:
        left, right = (_leg_roles(model, data, pelvis, f) for f in feet)
    except RobotSpecError as exc:
        for role in (Role.HIP, Role.KNEE, Role.ANKLE):
            found.problems[role] = str(exc)
        return pelvis, legs
    pairs = zip(left, right, strict=True)
    for role, pair in zip((Role.HIP, Role.KNEE, Role.ANKLE), pairs, strict=True):
        found.joints[role] = pair
    return pelvis, legs


def _arms(
    model: mujoco.MjModel, data: mujoco.MjData, legs: set[int], centre_y: float, found: TreeRoles
) -> int | None:
    """Shoulder and elbow into `found`; returns the chest (None without arms)."""
    try:
        hands = _hands(model, data, legs, centre_y)
    except RobotSpecError as exc:
        found.problems[Role.SHOULDER] = found.problems[Role.ELBOW] = str(exc)
        return None
    hand_paths = [_path(model, h) for h in hands]
    chest = _common(hand_paths)
    arms = []
    for hand, path in zip(hands, hand_paths, strict=True):
        chain = _hinges_below(model, chest, path)
        pair = _shoulder_elbow(model, data, chain, hand) if chain else None
        if pair is None:
            found.problems[Role.SHOULDER] = found.problems[Role.ELBOW] = (
                f"robot init: the arm to {model.body(hand).name!r} has no joint about the "
                "lateral axis y at the shoulder and another half-way to the hand at the zero "
                f"posture (a shoulder and an elbow pitch); its joints: "
                f"{_chain_text(model, data, chain)}; name them with --role shoulder=JOINT "
                "--role elbow=JOINT (joints about y)"
            )
            return chest
        arms.append(pair)
    found.joints[Role.SHOULDER] = (arms[0][0], arms[1][0])
    found.joints[Role.ELBOW] = (arms[0][1], arms[1][1])
    return chest


def tree_roles(model: mujoco.MjModel, data: mujoco.MjData) -> TreeRoles:
    """The pitch roles of a humanoid from its tree and world axes (see the module text).

    Args:
        model: MuJoCo's model of the maker's file (free base, zero posture).
        data: Its data after ``mj_kinematics`` at the zero posture.

    Returns:
        The roles found, and for each other required role why not (legs with fewer than
        three pitch joints, arms with fewer than two: the chain's joints and world axes).

    Raises:
        RobotSpecError: No body to stand on at one side.
    """
    found = TreeRoles({}, {})
    base = int(model.body_rootid[1]) if model.nbody > 1 else 0
    centre_y = float(data.xpos[base, 1])
    pelvis, legs = _legs(model, data, centre_y, found)
    chest = _arms(model, data, legs, centre_y, found)
    if chest is not None:
        paths = [_path(model, pelvis), _path(model, chest)]
        top = _common(paths)
        spine = _pitch(data, [j for p in paths for j in _hinges_below(model, top, p)])
        if spine:
            found.joints[Role.TRUNK] = (spine[0], spine[0])
    return found


__all__ = ["PITCH_AXIS_MIN", "TreeRoles", "axis_text", "axis_y", "tree_roles"]
