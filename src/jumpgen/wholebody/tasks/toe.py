"""Eq. 5: the (left) toe stays where it stood, x and z (the right one follows by symmetry)."""

from __future__ import annotations

from typing import ClassVar, Self

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.tasks.task import (
    Level,
    Task,
    TaskBlock,
    TaskError,
    TaskJacobian,
    TaskSetup,
)

#: Rows x and z of a 3-vector or of a 6-row (linear first) frame Jacobian.
_XZ = slice(0, 3, 2)


class ToeTask(Task):
    """Toe-site velocity (x, z) [m/s]: zero, plus feedback to the initial toe position.

    Rows x, z of `pin.computeFrameJacobian` (LOCAL_WORLD_ALIGNED); target
    ``toe_gain · (p_toe,0 − p_toe)`` so the integration does not drift.

    Args:
        block: The task's rows in the KKT system.
        toe0_world: Initial toe-site position (x, z) [m].
        gain_1_s: Position feedback gain (``wholebody.toe_gain_1_s``) [1/s].
    """

    name: ClassVar[str] = "toe"
    dim: ClassVar[int] = 2
    level: ClassVar[Level] = Level.HARD

    def __init__(self, block: TaskBlock, toe0_world: np.ndarray, gain_1_s: float) -> None:
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(self.dim), block.rate_target)
        self._toe0_world = [float(x) for x in toe0_world]
        self._gain_1_s = gain_1_s
        self._feedforward = (gain_1_s * np.asarray(toe0_world, dtype=float)).tolist()

    @classmethod
    def build(cls, setup: TaskSetup, block: TaskBlock) -> Self:
        """The toe task of ``setup`` (initial toe of the problem, ``wholebody.toe_gain_1_s``)."""
        return cls(block, setup.problem.toe0_world, setup.cfg.wholebody.toe_gain_1_s)

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """Toe velocity (x, z) rows against ``v``."""
        self._rows[:] = kin.toe_jacobian[_XZ]
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics, k: int) -> TaskError:
        """Toe displacement from its initial position [m] and the feedback rate [m/s]."""
        x, _, z = kin.toe_world.tolist()  # plain floats: cheaper than numpy at this size
        (x0, z0), (fx, fz), g = self._toe0_world, self._feedforward, self._gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = x - x0, z - z0
        target[0], target[1] = fx - g * x, fz - g * z
        return self._error
