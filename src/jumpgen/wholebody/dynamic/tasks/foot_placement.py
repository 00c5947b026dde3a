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
_XZ = (0, 2)


class FootPlacementTask(AccelerationTask):
    """``(p̈_f − c̈)_a = −k_d (ṗ_f − ċ)_a − k_p ((p_f − c)_a − d_f)`` per foot and axis [m/s²].

    ``p_f`` is the mean position of a foot's frames (world), ``c`` the COM, ``a`` the world
    axes placed: each foot goes to where it is relative to the COM in the stance (``d_f``), so
    the feet touch down under the COM whatever the body's pitch (the angular momentum of the
    take-off turns it in flight). The planned landing's flight places each foot's tiptoe pivot
    in x and z (`jumpgen.wholebody.dynamic.setup`); the simulation's landing controller the
    mean of each foot's contact points in x (`jumpgen.sim.landing_control`).

    Args:
        feet: Per foot, its Pinocchio frames (their positions are averaged).
        offsets_m: Per foot, ``p_f − c`` in the stance on ``axes`` [m], (n_feet, len(axes)).
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
        capture_gain: Share of the capture offset ``v_x / ω`` (``ω = √(g / h)``, ``h`` the
            stance COM height over the feet) the feet go ahead of their stance offset in x
            (``landing.capture_gain``; 0: the stance offset; needs ``z`` among the axes).
        axes: The world axes placed (0: x, 2: z).
    """

    name: ClassVar[str] = "foot_placement"

    def __init__(
        self,
        feet: Sequence[Sequence[int]],
        offsets_m: np.ndarray,
        cost: float,
        frequency_rad_s: float,
        capture_gain: float = 0.0,
        axes: Sequence[int] = _XZ,
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._feet = tuple(tuple(f) for f in feet)
        self._axes = list(axes)
        self._offsets = np.asarray(offsets_m, dtype=float).reshape(len(self._feet), len(axes))
        shift = np.zeros(len(axes))
        if capture_gain:
            height = -float(np.mean(self._offsets[:, self._axes.index(2)]))  # COM over the feet
            #: The capture offset's share per COM x speed [s]: ``gain / ω``, ``ω = √(g / h)``.
            shift[self._axes.index(0)] = capture_gain / np.sqrt(GRAVITY_M_S2 / height)
        self._capture_s = shift

    def _foot(self, terms: StepTerms, frames: tuple[int, ...]) -> tuple[np.ndarray, ...]:
        """A foot's mean Jacobian rows, position, velocity and drift on the axes."""
        ax = self._axes
        rows = np.mean([terms.frame_jacobian(f)[ax] for f in frames], axis=0)
        pos = np.mean([np.asarray(terms.data.oMf[f].translation)[ax] for f in frames], axis=0)
        vel = np.mean([terms.frame_velocity(f)[ax] for f in frames], axis=0)
        drift = np.mean([terms.frame_drift(f)[ax] for f in frames], axis=0)
        return rows, pos, vel, drift

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """Each foot's rows on the axes less the COM's."""
        com = terms.com_jacobian[self._axes]
        rows = [self._foot(terms, f)[0] - com for f in self._feet]
        return acceleration_rows(terms, np.vstack(rows))

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Offset errors [m] (per foot, per axis) and the commanded relative accelerations."""
        ax = self._axes
        com, vcom, acom = terms.com[ax], terms.com_velocity[ax], terms.com_drift[ax]
        # ahead by the share of the capture offset (v_x constant in the ballistic flight)
        shift = self._capture_s * float(terms.com_velocity[0])
        err, cmd = [], []
        for frames, d in zip(self._feet, self._offsets, strict=True):
            _, pos, vel, drift = self._foot(terms, frames)
            e = pos - com - d - shift
            err.append(e)
            cmd.append(-self.kd * (vel - vcom) - self.kp * e - (drift - acom))
        return AccelerationError(np.concatenate(err), np.concatenate(cmd))
