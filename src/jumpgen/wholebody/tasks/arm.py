"""Eq. 9: the arm joints (shoulder, elbow) follow their references in the COM null space."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import ELBOW, SHOULDER
from jumpgen.wholebody.tasks.task import Level, Task, TaskBlock, TaskError, TaskJacobian


class ArmTask(Task):
    """Shoulder and elbow pitch rates [rad/s]: planned rates plus feedback on the angle error.

    Two selector rows. No Swing and Add Swing hold the initial keyframe here (Add Swing adds
    the arm motion afterwards, `jumpgen.wholebody.trajectory_assembly`).

    Args:
        v_index: ``v`` indices of the left shoulder and elbow joints.
        gain_1_s: Feedback gain (``wholebody.arm_gain_1_s``) [1/s].
        cost: Weight of the rows (see `Task`).
        level: Priority level (the paper's: secondary, Eq. 9).
    """

    name: ClassVar[str] = "arm"
    dim: ClassVar[int] = 2
    constant_jacobian: ClassVar[bool] = True

    def __init__(
        self,
        v_index: tuple[int, int],
        gain_1_s: float,
        cost: float = 1.0,
        level: Level = Level.SECONDARY,
    ) -> None:
        super().__init__(level, cost, gain_1_s)
        self._v_index = v_index
        self._reference: Sequence[float] = (0.0, 0.0)
        self._rate: Sequence[float] = (0.0, 0.0)

    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` from now on (its constant selector rows at once)."""
        self._jacobian = TaskJacobian(block.jacobian)
        self._jacobian.rows[:] = 0.0
        self._jacobian.rows[[0, 1], list(self._v_index)] = 1.0
        self._error = TaskError(np.zeros(self.dim), block.rate_target)
        self._target = block.rate_target

    def set_target(self, arm_rad: Sequence[float], arm_rate_rad_s: Sequence[float]) -> None:
        """The planned (shoulder, elbow) [rad] and their rates [rad/s] of this step."""
        self._reference, self._rate = arm_rad, arm_rate_rad_s

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """The selector rows of the (left) shoulder and elbow rates (constant)."""
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics) -> TaskError:
        """Arm angle errors [rad] and the commanded arm rates [rad/s]."""
        s = kin.state_list
        sh, el = s[SHOULDER], s[ELBOW]
        (rs, re), (vs, ve), g = self._reference, self._rate, self.gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = sh - rs, el - re
        target[0], target[1] = (vs + g * rs) - g * sh, (ve + g * re) - g * el
        return self._error
