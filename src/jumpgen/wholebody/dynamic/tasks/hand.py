"""The arm swing as a hand task: each hand's position relative to its shoulder, trunk frame.

The paper writes the arm swing as shoulder and elbow pitch splines (§II-D). On an arm whose
sagittal motion is not one shoulder joint and one elbow joint, the same swing is the path of
the hand: the hand's position relative to the shoulder, in the frame of the body the arm
hangs from (the trunk), that the splines produce on the robot's own arm (forward kinematics
of the reference joint angles, every other joint at the stance). The task tracks it with the
hand point's Jacobian, which reaches every joint between the trunk and the hand; its lateral
(y) row holds the hand's stance offset from the shoulder. docs/method.md, "The arm task".

With ``d = p_hand − p_shoulder`` (world), the trunk's rotation ``R``, angular velocity ``ω``
and acceleration ``α``: ``r = Rᵀ d``, ``ṙ = Rᵀ (ḋ − ω × d)``,
``r̈ = Rᵀ (d̈ − α × d − 2 ω × ḋ + ω × (ω × d))``, and ``∂ṙ/∂q̇ = Rᵀ (J_hand − J_shoulder +
[d]× J_ω,trunk)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pinocchio as pin

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms


@dataclass(frozen=True)
class ArmPoints:
    """Where one arm's shoulder and hand points sit.

    Attributes:
        trunk_frame: Pinocchio frame (of the joint) of the body the arm hangs from.
        shoulder_offset_m: The shoulder point (the first arm joint's origin) in that
            frame [m], (3,).
        hand_frame: Pinocchio frame (of the joint) of the elbow.
        hand_offset_m: The hand point in the elbow's frame [m], (3,).
        arm_joints: Pinocchio joint ids from the shoulder to the elbow (the arm's chain).
    """

    trunk_frame: int
    shoulder_offset_m: np.ndarray
    hand_frame: int
    hand_offset_m: np.ndarray
    arm_joints: tuple[int, ...]


@dataclass(frozen=True)
class PointMotion:
    """A point's position [m], velocity [m/s] and classical acceleration [m/s²] (world)."""

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


@dataclass(frozen=True)
class HandMotion:
    """The hand relative to the shoulder in the trunk frame: ``r`` [m], ``ṙ``, ``r̈``."""

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


def _joint_frame(model: pin.Model, joint_id: int) -> int:
    return next(
        i
        for i, f in enumerate(model.frames)
        if f.parentJoint == joint_id and f.type == pin.FrameType.JOINT
    )


def arm_points(model: pin.Model, q0: np.ndarray, elbow: str, other_elbow: str) -> ArmPoints:
    """The points of the arm of joint ``elbow`` (its chain: the joints the other arm lacks).

    The hand point is the centre of mass of everything the elbow carries (forearm and hand)
    at the stance ``q0``, fixed in the elbow's frame: a point every robot has, on the arm's
    end, that moves with the elbow's child body.

    Raises:
        WholeBodyError: The two elbows share their whole chain (no arm of its own).
    """
    e, e2 = model.getJointId(elbow), model.getJointId(other_elbow)
    shared = set(model.supports[e2])
    chain = tuple(j for j in model.supports[e] if j not in shared)
    if not chain:
        raise WholeBodyError(f"hand task: the joint {elbow!r} has no arm chain of its own")
    trunk = int(model.parents[chain[0]])
    data = model.createData()
    pin.forwardKinematics(model, data, q0)
    carried = [j for j in model.subtrees[e]]
    mass = sum(model.inertias[j].mass for j in carried)
    com = sum(model.inertias[j].mass * data.oMi[j].act(model.inertias[j].lever) for j in carried)
    hand = data.oMi[e].actInv(np.asarray(com) / mass)
    return ArmPoints(
        trunk_frame=_joint_frame(model, trunk),
        shoulder_offset_m=np.array(model.jointPlacements[chain[0]].translation),
        hand_frame=_joint_frame(model, e),
        hand_offset_m=np.asarray(hand),
        arm_joints=chain,
    )


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a × b`` of two 3-vectors (``np.cross`` costs 50 µs a call at this size)."""
    return np.array(
        (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    )


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def point_motion(model: pin.Model, data: pin.Data, frame: int, offset: np.ndarray) -> PointMotion:
    """The motion of the point ``offset`` (frame axes) fixed on ``frame``, from ``data``.

    ``data`` holds a `pin.forwardKinematics` at ``(q, v, a)`` and the frame placements.
    """
    M = data.oMf[frame]
    r = M.rotation @ offset
    vel = pin.getFrameVelocity(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
    acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
    w, alpha = np.asarray(vel.angular), np.asarray(acc.angular)
    return PointMotion(
        pos=M.translation + r,
        vel=vel.linear + _cross(w, r),
        acc=acc.linear + _cross(alpha, r) + _cross(w, _cross(w, r)),
    )


def point_jacobian(terms: StepTerms, frame: int, offset: np.ndarray) -> np.ndarray:
    """The linear Jacobian of the point ``offset`` fixed on ``frame`` (world axes), (3, nv)."""
    J = terms.frame_jacobian(frame)
    r = terms.frame_rotation(frame) @ offset
    return np.asarray(J[:3] - _skew(r) @ J[3:])


def hand_motion(model: pin.Model, data: pin.Data, arm: ArmPoints) -> HandMotion:
    """The hand relative to the shoulder in the trunk frame, from ``data`` (`point_motion`)."""
    h = point_motion(model, data, arm.hand_frame, arm.hand_offset_m)
    s = point_motion(model, data, arm.trunk_frame, arm.shoulder_offset_m)
    R = data.oMf[arm.trunk_frame].rotation
    vel = pin.getFrameVelocity(model, data, arm.trunk_frame, pin.LOCAL_WORLD_ALIGNED)
    acc = pin.getFrameClassicalAcceleration(model, data, arm.trunk_frame, pin.LOCAL_WORLD_ALIGNED)
    w, alpha = np.asarray(vel.angular), np.asarray(acc.angular)
    d, dd, ddd = h.pos - s.pos, h.vel - s.vel, h.acc - s.acc
    return HandMotion(
        pos=R.T @ d,
        vel=R.T @ (dd - _cross(w, d)),
        acc=R.T @ (ddd - _cross(alpha, d) - 2.0 * _cross(w, dd) + _cross(w, _cross(w, d))),
    )


def hand_jacobian(terms: StepTerms, arm: ArmPoints) -> np.ndarray:
    """``∂ṙ/∂q̇`` of `hand_motion` at ``terms``, (3, nv)."""
    data = terms.data
    d = (
        point_motion(terms.model, data, arm.hand_frame, arm.hand_offset_m).pos
        - point_motion(terms.model, data, arm.trunk_frame, arm.shoulder_offset_m).pos
    )
    R = terms.frame_rotation(arm.trunk_frame)
    J_w = terms.frame_jacobian(arm.trunk_frame)[3:]
    J_h = point_jacobian(terms, arm.hand_frame, arm.hand_offset_m)
    J_s = point_jacobian(terms, arm.trunk_frame, arm.shoulder_offset_m)
    return np.asarray(R.T @ (J_h - J_s + _skew(d) @ J_w))


class HandTask(AccelerationTask):
    """``r̈ = r̈_ref + k_d (ṙ_ref − ṙ) + k_p (r_ref − r)`` per hand (x, y, z, trunk axes) [m/s²].

    Its target is the arm joints' references, as `JointTask`'s: the hand references are
    their forward kinematics on the stance configuration (`hand_motion` of a reference
    configuration in which only those joints move).

    Args:
        model: The robot's Pinocchio model.
        arms: Each arm's points.
        q0: The stance configuration (every joint the references do not set).
        q_idx: The reference joints' indices in ``q`` (the arm roles' joints).
        v_idx: Their indices in ``v``.
        cost: The weight of the arm task per (rad/s²)² (`dynamic.arm_weight`, as the joint
            task's): the rows [m/s²] are weighted by ``cost / L²``, ``L`` the arms' mean
            shoulder-hand distance at ``q0``, so a hand error of ``L δ`` costs as a joint
            error of ``δ`` does.
        frequency_rad_s: See `AccelerationTask`.

    Attributes:
        arm_length_m: ``L`` [m].
    """

    name: ClassVar[str] = "hand"

    def __init__(
        self,
        model: pin.Model,
        arms: Sequence[ArmPoints],
        q0: np.ndarray,
        q_idx: Sequence[int],
        v_idx: Sequence[int],
        cost: float,
        frequency_rad_s: float,
    ) -> None:
        self._model, self._data = model, model.createData()
        self.arms = tuple(arms)
        self._q0 = np.array(q0, dtype=float)
        self._q_idx, self._v_idx = list(q_idx), list(v_idx)
        n = 3 * len(self.arms)
        self._ref = HandMotion(np.zeros(n), np.zeros(n), np.zeros(n))
        self.arm_length_m = self._arm_length(q0)
        super().__init__(cost / self.arm_length_m**2, frequency_rad_s)

    def _arm_length(self, q0: np.ndarray) -> float:
        """The arms' mean shoulder-hand distance at ``q0`` [m]."""
        pin.forwardKinematics(self._model, self._data, q0)
        pin.updateFramePlacements(self._model, self._data)
        dist = [np.linalg.norm(hand_motion(self._model, self._data, a).pos) for a in self.arms]
        return float(np.mean(dist))

    def reference(
        self, pos_rad: np.ndarray, vel_rad_s: np.ndarray, acc_rad_s2: np.ndarray
    ) -> HandMotion:
        """The hands' motion (arms stacked) when the reference joints move so, the rest still."""
        model, data = self._model, self._data
        q = self._q0.copy()
        q[self._q_idx] = pos_rad
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[self._v_idx], a[self._v_idx] = vel_rad_s, acc_rad_s2
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        parts = [hand_motion(model, data, arm) for arm in self.arms]
        return HandMotion(
            np.concatenate([p.pos for p in parts]),
            np.concatenate([p.vel for p in parts]),
            np.concatenate([p.acc for p in parts]),
        )

    def set_target(
        self, pos_rad: np.ndarray, vel_rad_s: np.ndarray, acc_rad_s2: np.ndarray
    ) -> None:
        """The arm joints' reference angles [rad], rates [rad/s], accelerations [rad/s²]."""
        self._ref = self.reference(pos_rad, vel_rad_s, acc_rad_s2)

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """Each hand's rows (x, y, z in its trunk's axes)."""
        return acceleration_rows(terms, np.vstack([hand_jacobian(terms, a) for a in self.arms]))

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """The hands' position error [m] and the commanded ``J q̈`` (less the drift)."""
        now = [hand_motion(terms.model, terms.data, arm) for arm in self.arms]
        pos = np.concatenate([m.pos for m in now])
        vel = np.concatenate([m.vel for m in now])
        drift = np.concatenate([m.acc for m in now])  # terms' data: q̈ = 0
        err, ref = pos - self._ref.pos, self._ref
        cmd = ref.acc - self.kd * (vel - ref.vel) - self.kp * err - drift
        return AccelerationError(err, cmd)
