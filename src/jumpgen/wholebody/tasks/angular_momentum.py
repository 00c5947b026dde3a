"""Eq. 4: the centroidal angular momentum ``L_y`` follows the planned one."""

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


class AngularMomentumTask(Task):
    """Centroidal angular momentum ``L_y`` [kg·m²/s], equal to the planned one.

    The angular (y) row of `pin.computeCentroidalMap` (about the COM, consistent with the
    planner's ``L_y``). ``L_y`` is itself a rate (no position to feed back), so
    the error is empty and the target is the reference.

    Args:
        block: The task's rows in the KKT system.
        reference: Planned ``L_y`` per sample [kg·m²/s], (n,).
    """

    name: ClassVar[str] = "angular_momentum"
    dim: ClassVar[int] = 1
    level: ClassVar[Level] = Level.HARD

    def __init__(self, block: TaskBlock, reference: np.ndarray) -> None:
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(0), block.rate_target)
        self._reference = reference.tolist()

    @classmethod
    def build(cls, setup: TaskSetup, block: TaskBlock) -> Self:
        """The momentum task of ``setup`` (its sampled ``L_y``)."""
        return cls(block, setup.refs.L_y)

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """``L_y`` row against ``v`` (`SagittalKinematics.angular_momentum_y_row`)."""
        self._rows[:] = kin.angular_momentum_y_row
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics, k: int) -> TaskError:
        """The planned ``L_y`` at sample ``k`` as the target (no error term)."""
        self._target[0] = self._reference[k]
        return self._error
