"""`ComLanding`: the landing COM's critically damped spring-damper from the touchdown."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ComLanding:
    """A critically damped spring-damper from the touchdown to rest at ``target``.

    ``e(t) = (e₀ + (v₀ + ω e₀) t) e^{−ωt}`` per axis, ``e = p − target``: its peak
    deceleration is ``2 ω |v₀|`` at the touchdown (for ``e₀ = 0``), its deepest excursion
    ``|v₀| / (ω e)`` at ``t = 1/ω``.

    Attributes:
        t0_s: Touchdown time [s].
        pos0_m: COM (x, z) at the touchdown [m].
        vel0_mps: COM (x, z) velocity at the touchdown [m/s].
        target_m: COM (x, z) at rest [m].
        omega_rad_s: Natural frequency [rad/s].
    """

    t0_s: float
    pos0_m: FloatArray
    vel0_mps: FloatArray
    target_m: FloatArray
    omega_rad_s: float

    def at(self, t_s: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """COM (x, z) position [m], velocity [m/s] and acceleration [m/s²] at ``t_s``."""
        w, tau = self.omega_rad_s, max(0.0, t_s - self.t0_s)
        e0 = self.pos0_m - self.target_m
        b = self.vel0_mps + w * e0
        decay = math.exp(-w * tau)
        pos = self.target_m + (e0 + b * tau) * decay
        vel = (b - w * (e0 + b * tau)) * decay
        acc = (-2.0 * w * b + w * w * (e0 + b * tau)) * decay
        return pos, vel, acc
