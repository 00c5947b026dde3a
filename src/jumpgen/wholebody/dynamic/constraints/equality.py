"""`Equality`: linear equalities ``A x = b`` over the dynamic step's unknowns."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Equality:
    """Rows ``A x = b`` (the equality counterpart of `jumpgen.wholebody.limits.Constraint`).

    Attributes:
        A: Rows against the unknowns, (m, n_x).
        b: Their right-hand sides, (m,).
    """

    A: np.ndarray
    b: np.ndarray

    @classmethod
    def stack(cls, equalities: Sequence[Equality], n_x: int) -> Equality:
        """All rows of ``equalities`` in order (no rows: an empty (0, n_x) block)."""
        if not equalities:
            return cls(np.zeros((0, n_x)), np.zeros(0))
        return cls(
            np.concatenate([e.A for e in equalities]), np.concatenate([e.b for e in equalities])
        )
