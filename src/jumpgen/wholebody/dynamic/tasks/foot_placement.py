"""The feet placed under the COM for the landing: each foot's point at its stance offset."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from jumpgen.vocabulary import GRAVITY_M_S2
from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms

#: The x and z rows of a position.
_XZ = [0, 2]


class FootPlacementTask(AccelerationTask):
    """``(p̈_f − c̈)_xz = −k_d (ṗ_f − ċ) − k_p ((p_f − c) − d_f)`` per foot [m/s²].

    In flight, before a planned landing: each foot's point (its tiptoe pivot) goes to where it
    is relative to the COM in the stance (``d_f``), so the feet touch down under the COM at
    the stance's height below it, whatever the body's pitch (the angular momentum of the
    take-off turns it in flight).

    Args:
        frames: One Pinocchio frame per foot (the tiptoe pivot).
        offsets_m: Each frame's position minus the COM in the stance, world (3,) [m].
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
        capture_gain: Share of the capture offset ``v_x / ω`` (``ω = √(g / h)``, ``h`` the
            stance COM height over the feet) the feet go ahead of their stance offset
            (``landing.capture_gain``; 0: the stance offset).
    """

    name: ClassVar[str] = "foot_placement"

    def __init__(
        self,
        frames: Sequence[int],
        offsets_m: Sequence[np.ndarray],
        cost: float,
        frequency_rad_s: float,
        capture_gain: float = 0.0,
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._frames = tuple(frames)
        self._offsets = np.array([np.asarray(d, dtype=float)[_XZ] for d in offsets_m])
        height = -float(np.mean(self._offsets[:, 1]))  # the stance COM height over the feet
        #: The capture offset's share per COM x speed [s]: ``gain / ω``, ``ω = √(g / h)``.
        self._capture_s = capture_gain / np.sqrt(GRAVITY_M_S2 / height) if capture_gain else 0.0

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """Each foot's linear x, z rows less the COM's."""
        com = terms.com_jacobian[_XZ]
        rows = [terms.frame_jacobian(f)[_XZ] - com for f in self._frames]
        return acceleration_rows(terms, np.vstack(rows))

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Offset errors [m] (x, z per foot) and the commanded relative accelerations."""
        com, vcom, acom = terms.com[_XZ], terms.com_velocity[_XZ], terms.com_drift[_XZ]
        err, cmd = [], []
        # ahead by the share of the capture offset (v_x constant in the ballistic flight)
        shift = np.array([self._capture_s * float(vcom[0]), 0.0])
        for f, d in zip(self._frames, self._offsets, strict=True):
            e = np.asarray(terms.data.oMf[f].translation)[_XZ] - com - d - shift
            rate = terms.frame_velocity(f)[_XZ] - vcom
            drift = terms.frame_drift(f)[_XZ] - acom
            err.append(e)
            cmd.append(-self.kd * rate - self.kp * e - drift)
        return AccelerationError(np.concatenate(err), np.concatenate(cmd))
