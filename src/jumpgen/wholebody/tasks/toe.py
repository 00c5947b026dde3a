"""Eq. 5: the (left) toe stays where it stood, x and z (the right one follows by symmetry)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.tasks.task import Level, Task, TaskBlock, TaskError, TaskJacobian

#: Rows x and z of a 3-vector or of a 6-row (linear first) frame Jacobian.
_XZ = slice(0, 3, 2)


class ToeTask(Task):
    """Toe-site velocity (x, z) [m/s]: zero, plus feedback to the target toe position.

    Rows x, z of `pin.computeFrameJacobian` (LOCAL_WORLD_ALIGNED); target
    ``toe_gain · (p_toe,target − p_toe)`` so the integration does not drift (the target is
    the initial toe position, `set_target`).

    Args:
        gain_1_s: Position feedback gain (``wholebody.toe_gain_1_s``) [1/s].
        cost: Weight of the rows (see `Task`).
        level: Priority level (the paper's: hard, Eq. 6).
    """

    name: ClassVar[str] = "toe"
    dim: ClassVar[int] = 2

    def __init__(self, gain_1_s: float, cost: float = 1.0, level: Level = Level.HARD) -> None:
        super().__init__(level, cost, gain_1_s)
        self._toe_world = [0.0, 0.0]
        self._feedforward = [0.0, 0.0]

    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` from now on."""
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(self.dim), block.rate_target)

    def set_target(self, toe_world: np.ndarray) -> None:
        """Hold the toe at ``toe_world`` (x, z) [m]."""
        self._toe_world = [float(x) for x in toe_world]
        self._feedforward = (self.gain_1_s * np.asarray(toe_world, dtype=float)).tolist()

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """Toe velocity (x, z) rows against ``v``."""
        self._rows[:] = kin.toe_jacobian[_XZ]
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics) -> TaskError:
        """Toe displacement from its target [m] and the feedback rate [m/s]."""
        x, _, z = kin.toe_world.tolist()  # plain floats: cheaper than numpy at this size
        (x0, z0), (fx, fz), g = self._toe_world, self._feedforward, self.gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = x - x0, z - z0
        target[0], target[1] = fx - g * x, fz - g * z
        return self._error
