"""One quintic polynomial segment with position, velocity and acceleration boundary values."""

from __future__ import annotations

import numpy as np

from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray


class QuinticSegment(ClampedTrajectory):
    """Quintic ``p(t)`` on ``[t0, t1]`` meeting position, velocity and acceleration at both ends.

    With ``τ = t - t0``, ``T = t1 - t0``, ``h = p1 - p0`` the closed-form coefficients are
    ``c0 = p0``, ``c1 = v0``, ``c2 = a0/2``,
    ``c3 = (20h - (8v1 + 12v0)T - (3a0 - a1)T²) / (2T³)``,
    ``c4 = (-30h + (14v1 + 16v0)T + (3a0 - 2a1)T²) / (2T⁴)``,
    ``c5 = (12h - 6(v1 + v0)T + (a1 - a0)T²) / (2T⁵)``.

    Args:
        t0: Start time [s].
        t1: End time [s], > t0.
        p0: Start position.
        v0: Start velocity [unit/s].
        a0: Start acceleration [unit/s²].
        p1: End position.
        v1: End velocity [unit/s].
        a1: End acceleration [unit/s²].

    Raises:
        ValueError: If ``t1 <= t0``.
    """

    def __init__(
        self, t0: float, t1: float, p0: float, v0: float, a0: float, p1: float, v1: float, a1: float
    ) -> None:
        if not t1 > t0:
            raise ValueError(f"quintic segment needs t1 > t0, got t0={t0}, t1={t1}")
        self.t_start, self.t_end = float(t0), float(t1)
        T, h = t1 - t0, p1 - p0
        self.coeffs = np.array(
            [
                p0,
                v0,
                a0 / 2.0,
                (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T**2) / (2 * T**3),
                (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T**2) / (2 * T**4),
                (12 * h - 6 * (v1 + v0) * T + (a1 - a0) * T**2) / (2 * T**5),
            ],
            dtype=float,
        )

    def derivative_coeffs(self, order: int) -> FloatArray:
        """Coefficients (ascending powers of ``τ``) of derivative ``order`` of the polynomial."""
        c = self.coeffs
        for _ in range(order):
            c = c[1:] * np.arange(1, c.size)
        return c

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        tau = t - self.t_start
        return np.asarray(np.polynomial.polynomial.polyval(tau, self.derivative_coeffs(order)))

    def jerk(self, t: float) -> float:
        """Third derivative at ``t`` inside the domain [unit/s³]."""
        tau = float(np.clip(t, self.t_start, self.t_end)) - self.t_start
        return float(np.polynomial.polynomial.polyval(tau, self.derivative_coeffs(3)))


def rest_to_rest(t0: float, t1: float, p0: float, p1: float) -> QuinticSegment:
    """Quintic from ``p0`` at ``t0`` to ``p1`` at ``t1`` with zero velocity and acceleration."""
    return QuinticSegment(t0, t1, p0, 0.0, 0.0, p1, 0.0, 0.0)
