"""Eq. 7: the centre of mass follows the planned SLIP trajectory, x and z."""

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


class ComTask(Task):
    """COM velocity (x, z) [m/s]: planned velocity plus feedback on the position error.

    Rows x, z of `pin.jacobianCenterOfMass`; target ``ṗ_G,ref + com_gain ·
    (p_G,ref − p_G)``. Damped (``Level.COM``) so the COM gives way near a singularity
    (knee straight).

    Args:
        block: The task's rows in the KKT system.
        com_world: Planned COM (x, z) per sample [m], (n, 2).
        com_vel_world: Planned COM velocity (x, z) per sample [m/s], (n, 2).
        gain_1_s: Position feedback gain (``wholebody.com_gain_1_s``) [1/s].
    """

    name: ClassVar[str] = "com"
    dim: ClassVar[int] = 2
    level: ClassVar[Level] = Level.COM

    def __init__(
        self, block: TaskBlock, com_world: np.ndarray, com_vel_world: np.ndarray, gain_1_s: float
    ) -> None:
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(self.dim), block.rate_target)
        self._reference = com_world.tolist()
        self._gain_1_s = gain_1_s
        self._feedforward = (com_vel_world + gain_1_s * com_world).tolist()

    @classmethod
    def build(cls, setup: TaskSetup, block: TaskBlock) -> Self:
        """The COM task of ``setup`` (its sampled COM, ``wholebody.com_gain_1_s``)."""
        return cls(block, setup.refs.com, setup.refs.com_vel, setup.cfg.wholebody.com_gain_1_s)

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """COM velocity (x, z) rows against ``v`` (`SagittalKinematics.com_jacobian_xz`)."""
        self._rows[:] = kin.com_jacobian_xz
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics, k: int) -> TaskError:
        """COM position error [m] and the commanded COM velocity [m/s] at sample ``k``."""
        x, _, z = kin.com_world.tolist()  # plain floats: cheaper than numpy at this size
        (rx, rz), (fx, fz), g = self._reference[k], self._feedforward[k], self._gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = x - rx, z - rz
        target[0], target[1] = fx - g * x, fz - g * z
        return self._error
