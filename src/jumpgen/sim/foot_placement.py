"""`FootPlacementTask`: in flight, each foot's points under the COM as at the stance (x)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.tasks import AccelerationTask
from jumpgen.wholebody.dynamic.tasks.task import AccelerationError, acceleration_rows
from jumpgen.wholebody.dynamic.terms import StepTerms


class FootPlacementTask(AccelerationTask):
    """``ẍ_foot − ẍ_G = k_p (d_ref − d) + k_d (−ḋ)`` per foot, ``d = x_foot − x_G`` [m/s²].

    ``x_foot`` is the mean x of a foot's contact points (world), ``x_G`` the COM's; the
    reference ``d_ref`` is the stance's, so the feet touch down where the COM stands over them
    (the landing's flight, `jumpgen.sim.landing_control`).

    Args:
        feet: Per foot, the Pinocchio frame ids of its contact points.
        offsets_m: Per foot, ``d`` at the stance [m].
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name: ClassVar[str] = "foot_placement"

    def __init__(
        self,
        feet: tuple[tuple[int, ...], ...],
        offsets_m: np.ndarray,
        cost: float,
        frequency_rad_s: float,
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._feet, self._offsets = feet, np.asarray(offsets_m, dtype=float)

    def _foot(
        self, terms: StepTerms, frames: tuple[int, ...]
    ) -> tuple[np.ndarray, float, float, float]:
        """A foot's mean x Jacobian row, its x, x velocity and x drift."""
        rows = [terms.frame_jacobian(f)[0] for f in frames]
        x = [float(terms.data.oMf[f].translation[0]) for f in frames]
        v = [float(terms.frame_velocity(f)[0]) for f in frames]
        d = [float(terms.frame_drift(f)[0]) for f in frames]
        return np.mean(rows, axis=0), float(np.mean(x)), float(np.mean(v)), float(np.mean(d))

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """Each foot's x rows less the COM's."""
        rows = np.array([self._foot(terms, f)[0] for f in self._feet])
        return acceleration_rows(terms, rows - terms.com_jacobian[0])

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Each foot's offset from the COM less the stance's [m], and the commanded rows."""
        feet = [self._foot(terms, f) for f in self._feet]
        d = np.array([x for _, x, _, _ in feet]) - terms.com[0]
        d_rate = np.array([v for _, _, v, _ in feet]) - terms.com_velocity[0]
        drift = np.array([a for _, _, _, a in feet]) - terms.com_drift[0]
        err = d - self._offsets
        return AccelerationError(err, -self.kp * err - self.kd * d_rate - drift)
