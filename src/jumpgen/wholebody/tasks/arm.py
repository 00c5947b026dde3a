"""Eq. 9: the arm joints (shoulder, elbow) follow their references in the COM null space."""

from __future__ import annotations

from typing import ClassVar, Self

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import ELBOW, SHOULDER
from jumpgen.wholebody.tasks.task import (
    Level,
    Task,
    TaskBlock,
    TaskError,
    TaskJacobian,
    TaskSetup,
)


class ArmTask(Task):
    """Shoulder and elbow pitch rates [rad/s]: planned rates plus feedback on the angle error.

    Two selector rows. No Swing and Add Swing hold the initial keyframe here (Add Swing adds
    the arm motion afterwards, `jumpgen.wholebody.trajectory_assembly`).

    Args:
        block: The task's rows in the KKT system.
        v_index: ``v`` indices of the left shoulder and elbow joints.
        arm_rad: Planned (shoulder, elbow) per sample [rad], (n, 2).
        arm_rate_rad_s: Their rates [rad/s], (n, 2).
        gain_1_s: Feedback gain (``wholebody.arm_gain_1_s``) [1/s].
    """

    name: ClassVar[str] = "arm"
    dim: ClassVar[int] = 2
    level: ClassVar[Level] = Level.SECONDARY
    constant_jacobian: ClassVar[bool] = True

    def __init__(
        self,
        block: TaskBlock,
        v_index: tuple[int, int],
        arm_rad: np.ndarray,
        arm_rate_rad_s: np.ndarray,
        gain_1_s: float,
    ) -> None:
        self._jacobian = TaskJacobian(block.jacobian)
        self._jacobian.rows[:] = 0.0
        self._jacobian.rows[[0, 1], list(v_index)] = 1.0
        self._error = TaskError(np.zeros(self.dim), block.rate_target)
        self._target = block.rate_target
        self._reference = arm_rad.tolist()
        self._gain_1_s = gain_1_s
        self._feedforward = (arm_rate_rad_s + gain_1_s * arm_rad).tolist()

    @classmethod
    def build(cls, setup: TaskSetup, block: TaskBlock) -> Self:
        """The arm task of ``setup`` (its sampled arm angles, ``wholebody.arm_gain_1_s``)."""
        smap, refs = setup.problem.smap, setup.refs
        v_index = (smap.role_v_index("shoulder"), smap.role_v_index("elbow"))
        return cls(block, v_index, refs.arm, refs.arm_vel, setup.cfg.wholebody.arm_gain_1_s)

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """The selector rows of the (left) shoulder and elbow rates (constant)."""
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics, k: int) -> TaskError:
        """Arm angle errors [rad] and the commanded arm rates [rad/s] at sample ``k``."""
        s = kin.state_list
        sh, el = s[SHOULDER], s[ELBOW]
        (rs, re), (fs, fe), g = self._reference[k], self._feedforward[k], self._gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = sh - rs, el - re
        target[0], target[1] = fs - g * sh, fe - g * el
        return self._error
