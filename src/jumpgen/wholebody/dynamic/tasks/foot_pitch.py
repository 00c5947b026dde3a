"""The foot posture rule on the tiptoe: both feet follow the planned foot pitch (heel up > 0)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms

#: Index of the angular y component in a (linear, angular) 6-vector.
_PITCH = 4


def relative_pitch(rotation: np.ndarray, reference: np.ndarray) -> float:
    """Pitch about world +y [rad] of ``rotation`` relative to ``reference`` (both world)."""
    R = rotation @ reference.T
    return float(np.arctan2(R[0, 2], R[0, 0]))


class FootPitchTask(AccelerationTask):
    """``α_y,foot = φ̈_ref + k_d (φ̇_ref − ω_y) + k_p (φ_ref − φ) − drift`` per foot [rad/s²].

    Args:
        frames: Pinocchio frame ids on each foot (one per foot: the foot's rotation).
        reference_rotations: Each frame's rotation in the stance (pitch 0 there).
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name: ClassVar[str] = "foot_pitch"

    def __init__(
        self,
        frames: Sequence[int],
        reference_rotations: Sequence[np.ndarray],
        cost: float,
        frequency_rad_s: float,
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._frames, self._R0 = tuple(frames), tuple(reference_rotations)
        self._pitch = self._rate = self._acc = 0.0

    def set_target(self, pitch_rad: float, rate_rad_s: float, acc_rad_s2: float) -> None:
        """The planned foot pitch [rad], its rate [rad/s] and acceleration [rad/s²]."""
        self._pitch, self._rate, self._acc = pitch_rad, rate_rad_s, acc_rad_s2

    def pitches(self, terms: StepTerms) -> np.ndarray:
        """Each foot's pitch from the stance [rad]."""
        return np.array(
            [
                relative_pitch(terms.frame_rotation(f), R0)
                for f, R0 in zip(self._frames, self._R0, strict=True)
            ]
        )

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The angular y row of each foot frame."""
        return acceleration_rows(
            terms, np.array([terms.frame_jacobian(f)[_PITCH] for f in self._frames])
        )

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Pitch errors [rad] and the commanded pitch accelerations less the drift."""
        err = self.pitches(terms) - self._pitch
        rate = np.array([terms.frame_velocity(f)[_PITCH] for f in self._frames])
        drift = np.array([terms.frame_drift(f)[_PITCH] for f in self._frames])
        cmd = self._acc - self.kd * (rate - self._rate) - self.kp * err - drift
        return AccelerationError(err, cmd)
