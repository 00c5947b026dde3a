"""The trunk held upright on the ground: the trunk link's world pitch at its stance pitch.

Off by default (``dynamic.trunk_weight = 0``: the task is not built). On a robot whose waist
torque is small against the upper body it carries (the G1: 35 N·m), a trunk that leans into
the push cannot be held back when the floor pushes at two to three times the weight: the
waist saturates and the upper body falls forward into the flight (docs/robots.md).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.tasks.foot_pitch import relative_pitch
from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms

#: Index of the angular y component in a (linear, angular) 6-vector.
_PITCH = 4


class TrunkPitchTask(AccelerationTask):
    """``α_y,trunk = −k_d ω_y − k_p φ − drift`` [rad/s²], ``φ`` the pitch from the stance.

    Args:
        frame: Pinocchio frame id of the trunk link (the trunk role joint's child body).
        reference_rotation: The frame's world rotation in the stance (pitch 0 there).
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name: ClassVar[str] = "trunk_pitch"

    def __init__(
        self, frame: int, reference_rotation: np.ndarray, cost: float, frequency_rad_s: float
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._frame, self._R0 = frame, reference_rotation

    @property
    def frame(self) -> int:
        """The trunk link's Pinocchio frame id."""
        return self._frame

    def pitch(self, terms: StepTerms) -> float:
        """The trunk's pitch from the stance [rad] (forward > 0)."""
        return relative_pitch(terms.frame_rotation(self._frame), self._R0)

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The trunk frame's angular y row."""
        return acceleration_rows(terms, terms.frame_jacobian(self._frame)[[_PITCH]])

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Pitch error [rad] and the commanded pitch acceleration less the drift."""
        err = np.array([self.pitch(terms)])
        rate = terms.frame_velocity(self._frame)[[_PITCH]]
        drift = terms.frame_drift(self._frame)[[_PITCH]]
        return AccelerationError(err, -self.kd * rate - self.kp * err - drift)
