"""Joint-range and joint-speed checks of a joint trajectory."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.trajectory import LimitViolation, SpeedViolation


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


def find_speed_violations(
    t: np.ndarray,
    v: np.ndarray,
    names: tuple[str, ...],
    v_idx: tuple[int, ...],
    limits_rad_s: np.ndarray,
    tol_rad_s: float = 1e-9,
) -> tuple[SpeedViolation, ...]:
    """Every joint whose rate exceeds its velocity limit: first time over and the worst rate.

    Args:
        t: Times [s], (n,).
        v: Velocities, (n, nv).
        names: Joint names.
        v_idx: Their ``v`` indices.
        limits_rad_s: Their velocity limits [rad/s], same order as ``names``.
        tol_rad_s: Tolerance before a rate counts as over its limit [rad/s].
    """
    out = []
    for name, i, lim in zip(names, v_idx, limits_rad_s, strict=True):
        rate = np.abs(v[:, i])
        bad = np.nonzero(rate > lim + tol_rad_s)[0]
        if bad.size:
            worst = int(bad[np.argmax(rate[bad])])
            out.append(SpeedViolation(name, float(t[bad[0]]), float(rate[worst]), float(lim)))
    return tuple(out)
