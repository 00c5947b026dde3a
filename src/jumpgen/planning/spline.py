"""Piecewise quintic splines through keyframes (position, velocity, acceleration)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.interpolate import BPoly, PPoly

from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray


class PiecewiseQuintic(ClampedTrajectory):
    """C² spline of quintic segments, one between each pair of consecutive keyframes.

    Args:
        times: Strictly increasing keyframe times [s] (at least two).
        pos: Positions at the keyframes.
        vel: Velocities at the keyframes (default zero) [unit/s].
        acc: Accelerations at the keyframes (default zero) [unit/s²].

    Raises:
        ValueError: On mismatched lengths, fewer than two keyframes or non-increasing times.
    """

    def __init__(
        self,
        times: Sequence[float],
        pos: Sequence[float],
        vel: Sequence[float] | None = None,
        acc: Sequence[float] | None = None,
    ) -> None:
        n = len(times)
        v = list(vel) if vel is not None else [0.0] * n
        a = list(acc) if acc is not None else [0.0] * n
        if n < 2 or len(pos) != n or len(v) != n or len(a) != n:
            raise ValueError("need >= 2 keyframes and equal lengths of times, pos, vel, acc")
        if np.any(np.diff(np.asarray(times, dtype=float)) <= 0):
            raise ValueError(f"keyframe times must be strictly increasing, got {list(times)}")
        self.knots = np.asarray(times, dtype=float)
        # scipy's Bernstein-basis Hermite interpolant: quintic on each segment, C² at the knots
        derivs = [[p, vi, ai] for p, vi, ai in zip(pos, v, a, strict=True)]
        p0 = PPoly.from_bernstein_basis(BPoly.from_derivatives(self.knots, derivs))
        self._polys = (p0, p0.derivative(1), p0.derivative(2))  # power basis: fast to evaluate
        self.t_start, self.t_end = float(times[0]), float(times[-1])

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        return np.asarray(self._polys[order](t))
