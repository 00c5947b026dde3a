"""Eq. 7: the centre of mass follows the planned SLIP trajectory, x and z."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.tasks.task import Level, Task, TaskBlock, TaskError, TaskJacobian


class ComTask(Task):
    """COM velocity (x, z) [m/s]: planned velocity plus feedback on the position error.

    Rows x, z of `pin.jacobianCenterOfMass`; target ``ṗ_G,ref + com_gain ·
    (p_G,ref − p_G)`` (the reference from `set_target`). Damped (``Level.COM``) so the COM
    gives way near a singularity (knee straight).

    Args:
        gain_1_s: Position feedback gain (``wholebody.com_gain_1_s``) [1/s].
        cost: Weight of the rows (see `Task`).
        level: Priority level (the paper's: the COM level, Eq. 7).
    """

    name: ClassVar[str] = "com"
    dim: ClassVar[int] = 2

    def __init__(self, gain_1_s: float, cost: float = 1.0, level: Level = Level.COM) -> None:
        super().__init__(level, cost, gain_1_s)
        self._reference: Sequence[float] = (0.0, 0.0)
        self._velocity: Sequence[float] = (0.0, 0.0)

    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` from now on."""
        self._rows, self._target = block.jacobian, block.rate_target
        self._jacobian = TaskJacobian(block.jacobian)
        self._error = TaskError(np.zeros(self.dim), block.rate_target)

    def set_target(self, com_world: Sequence[float], com_vel_world: Sequence[float]) -> None:
        """The planned COM (x, z) [m] and its velocity (x, z) [m/s] of this step."""
        self._reference, self._velocity = com_world, com_vel_world

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """COM velocity (x, z) rows against ``v`` (`SagittalKinematics.com_jacobian_xz`)."""
        self._rows[:] = kin.com_jacobian_xz
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics) -> TaskError:
        """COM position error [m] and the commanded COM velocity [m/s]."""
        x, _, z = kin.com_world.tolist()  # plain floats: cheaper than numpy at this size
        (rx, rz), (vx, vz), g = self._reference, self._velocity, self.gain_1_s
        err, target = self._error.error, self._target
        err[0], err[1] = x - rx, z - rz
        # (vx + g rx) - g x, not vx + g (rx - x): the feed-forward first, as it always was
        target[0], target[1] = (vx + g * rx) - g * x, (vz + g * rz) - g * z
        return self._error
