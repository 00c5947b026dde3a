"""Joint-range check of a joint trajectory."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.result import LimitViolation


def find_limit_violations(
    model: pin.Model,
    t: np.ndarray,
    q: np.ndarray,
    names: tuple[str, ...],
    q_idx: tuple[int, ...],
    tol_rad: float = 1e-9,
) -> tuple[LimitViolation, ...]:
    """Every joint that leaves its range: first time out and the farthest value reached.

    Args:
        model: Pinocchio model (its position limits are the MJCF ranges).
        t: Times [s], (n,).
        q: Configurations, (n, nq).
        names: Joint names.
        q_idx: Their ``q`` indices.
        tol_rad: Tolerance before a value counts as outside [rad].
    """
    out = []
    for name, i in zip(names, q_idx, strict=True):
        lo, hi = float(model.lowerPositionLimit[i]), float(model.upperPositionLimit[i])
        x = q[:, i]
        excess = np.maximum(lo - x, x - hi)
        bad = np.nonzero(excess > tol_rad)[0]
        if bad.size:
            worst = int(bad[np.argmax(excess[bad])])
            out.append(LimitViolation(name, float(t[bad[0]]), float(x[worst]), (lo, hi)))
    return tuple(out)
