"""Left = right: each pitch role's two joints move together."""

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


class SymmetryTask(AccelerationTask):
    """``q̈_L − q̈_R = −k_d (v_L − v_R) − k_p (q_L − q_R)`` per two-sided role [rad/s²].

    Args:
        pairs_q: (left, right) ``q`` indices per role with two joints.
        pairs_v: The same in ``v``.
        cost: See `AccelerationTask`.
        frequency_rad_s: See `AccelerationTask`.
    """

    name: ClassVar[str] = "symmetry"

    def __init__(
        self,
        pairs_q: Sequence[tuple[int, int]],
        pairs_v: Sequence[tuple[int, int]],
        cost: float,
        frequency_rad_s: float,
    ) -> None:
        super().__init__(cost, frequency_rad_s)
        self._q = np.array(pairs_q, dtype=int).reshape(-1, 2)
        self._v = np.array(pairs_v, dtype=int).reshape(-1, 2)
        self._rows: dict[int, np.ndarray] = {}

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """``e_L − e_R`` rows (the same at every step with as many unknowns; built once)."""
        n_x = terms.layout.n_x
        if n_x not in self._rows:
            n = len(self._v)
            rows = np.zeros((n, terms.layout.nv))
            rows[np.arange(n), self._v[:, 0]] = 1.0
            rows[np.arange(n), self._v[:, 1]] = -1.0
            self._rows[n_x] = acceleration_rows(terms, rows)
        return self._rows[n_x]

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """Left minus right angles [rad] and the commanded difference of accelerations."""
        err = terms.q[self._q[:, 0]] - terms.q[self._q[:, 1]]
        verr = terms.v[self._v[:, 0]] - terms.v[self._v[:, 1]]
        return AccelerationError(err, -self.kd * verr - self.kp * err)
