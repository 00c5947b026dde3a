"""Eq. 4: the centroidal angular momentum ``L_y`` follows the planned one."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.tasks.task import Level, Task, TaskBlock, TaskError, TaskJacobian


class AngularMomentumTask(Task):
    """Centroidal angular momentum ``L_y`` [kg·m²/s], equal to the planned one.

    The angular (y) row of `pin.computeCentroidalMap` (about the COM, consistent with the
    planner's ``L_y``). ``L_y`` is itself a rate (no position to feed back, no gain), so
    the error is empty and the commanded rate is the target (`set_target`).

    Args:
        cost: Weight of the row (see `Task`).
        level: Priority level (the paper's: hard, Eq. 6).
    """

    name: ClassVar[str] = "angular_momentum"
    dim: ClassVar[int] = 1
    error_free: ClassVar[bool] = True

    def __init__(self, cost: float = 1.0, level: Level = Level.HARD) -> None:
        super().__init__(level, cost)

    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` from now on."""
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(0), block.rate_target)

    def set_target(self, L_y: float) -> None:
        """The planned ``L_y`` of this step [kg·m²/s]."""
        self._target[0] = L_y

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """``L_y`` row against ``v`` (`SagittalKinematics.angular_momentum_y_row`)."""
        self._rows[:] = kin.angular_momentum_y_row
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics) -> TaskError:
        """The planned ``L_y`` as the commanded rate (no error term)."""
        return self._error
