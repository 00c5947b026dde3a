"""Joints following their own references: the arm swing, the held joints, the posture."""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms


class JointTask(AccelerationTask):
    """``q̈_j = a_ref + k_d (v_ref − v_j) + k_p (q_ref − q_j)`` for a set of joints [rad/s²].

    One class for the arm swing (the shoulder and elbow joints of both arms following the arm
    references), the non-pitch joints held at the stance, the posture regulariser toward the
    stance and the flight's return to it; ``name`` says which.

    Args:
        name: The task's name.
        q_idx: The joints' indices in ``q``.
        v_idx: Their indices in ``v``.
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name = "joints"

    def __init__(
        self,
        name: str,
        q_idx: np.ndarray,
        v_idx: np.ndarray,
        cost: float,
        frequency_rad_s: float,
    ) -> None:
        self.name = name  # type: ignore[misc]
        super().__init__(cost, frequency_rad_s)
        # index arrays, not lists: numpy converts a list at every indexing
        self._q_idx, self._v_idx = np.asarray(q_idx, dtype=int), np.asarray(v_idx, dtype=int)
        n = len(self._v_idx)
        self._pos, self._vel, self._acc = np.zeros(n), np.zeros(n), np.zeros(n)
        self._rows: dict[int, np.ndarray] = {}

    @property
    def v_idx(self) -> np.ndarray:
        """The joints' indices in ``v``."""
        return self._v_idx

    @property
    def dim(self) -> int:
        """Number of joints."""
        return len(self._v_idx)

    def set_target(
        self, pos_rad: np.ndarray, vel_rad_s: np.ndarray, acc_rad_s2: np.ndarray
    ) -> None:
        """The joints' reference angles [rad], rates [rad/s] and accelerations [rad/s²]."""
        self._pos, self._vel, self._acc = pos_rad, vel_rad_s, acc_rad_s2

    def stance_target(self, q0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The target holding the joints at their values in ``q0`` (at rest)."""
        n = self.dim
        return q0[self._q_idx], np.zeros(n), np.zeros(n)

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """Selector rows of the joints (the same at every step with as many unknowns)."""
        n_x = terms.layout.n_x
        if n_x not in self._rows:
            rows = np.zeros((self.dim, terms.layout.nv))
            rows[np.arange(self.dim), self._v_idx] = 1.0
            self._rows[n_x] = acceleration_rows(terms, rows)
        return self._rows[n_x]

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Joint errors [rad] and the commanded accelerations."""
        err = terms.q[self._q_idx] - self._pos
        verr = terms.v[self._v_idx] - self._vel
        return AccelerationError(err, self._acc - self.kd * verr - self.kp * err)
