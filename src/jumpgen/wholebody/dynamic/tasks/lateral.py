"""No lateral motion: the base's y position, roll and yaw held at the stance's (zero)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms

#: Rows of a (linear, angular) 6-vector: base y, roll (about x), yaw (about z).
_ROWS = slice(1, 6, 2)  # a view, not a copy


class BaseLateralTask(AccelerationTask):
    """``(ÿ, ω̇_x, ω̇_z)_base = −k_d (velocity) − k_p (y, roll, yaw)`` [m/s², rad/s²].

    Args:
        base_frame: Pinocchio frame id of the free flyer.
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name: ClassVar[str] = "lateral"

    def __init__(self, base_frame: int, cost: float, frequency_rad_s: float) -> None:
        super().__init__(cost, frequency_rad_s)
        self._frame = base_frame

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The base frame's y, roll and yaw rows (world axes)."""
        return acceleration_rows(terms, terms.frame_jacobian(self._frame)[_ROWS])

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """(y [m], roll, yaw [rad]) and the commanded accelerations less the drift."""
        pose = terms.data.oMf[self._frame]
        rot = pin.log3(pose.rotation)
        err = np.array((pose.translation[1], rot[0], rot[2]))
        vel = terms.frame_velocity(self._frame)[_ROWS]
        drift = terms.frame_drift(self._frame)[_ROWS]
        return AccelerationError(err, -self.kd * vel - self.kp * err - drift)
