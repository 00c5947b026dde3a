"""Centroidal angular momentum that keeps the ZMP at the toe on the tiptoe (§II-C, Eq. 3).

Convention: ``L`` is the angular momentum about the COM (centroidal, as Pinocchio), ``P = m ċ``.
The ground reaction ``F = Ṗ + m g ẑ`` acts at the ZMP ``Z``; its moment about the COM gives,
for the pitch axis,

    ``L̇_y = -(m g + Ṗ_z)(Z_x - C_x) + (Z_z - C_z) Ṗ_x``.

The paper's Eq. 3 is about the world origin (with the Z_y → Z_x typo corrected):
``L̇ᴼ_y = -(m g + Ṗ_z) Z_x + m g C_x + Z_z Ṗ_x``; the two agree since
``Lᴼ = L + C × P`` and ``d/dt (C × P) = C × Ṗ``.

Plan: on the tiptoe ``Z = (toe_x - margin, 0)`` and the COM x is held (``Ṗ_x = 0``), so
``L_y(t) = L_tip - m d (g (t - t_tip) + ż(t) - ż(t_tip))`` with ``d = Z_x - C_x``. Before the
tiptoe a quintic runs from ``(L, L̇, L̈) = 0`` at t = 0 to the tiptoe-side values at ``t_tip``
(``L̈ = -m z⃛ d``). ``L_tip`` is 0 ("tiptoe_start") or chosen so that ``L(t_takeoff) = 0``
("takeoff", no rotation in flight).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from jumpgen.planning.quintic import QuinticSegment
from jumpgen.planning.slip import GRAVITY_M_S2, SlipComTrajectory
from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray

Anchor = Literal["tiptoe_start", "takeoff"]


def zmp_x_from_momentum(
    mass_kg: float,
    c_x: FloatArray,
    c_z: FloatArray,
    a_x: FloatArray,
    a_z: FloatArray,
    dL_y: FloatArray,
    zmp_z: float = 0.0,
) -> FloatArray:
    """ZMP x [m] from the centroidal ``L̇_y`` [kg·m²/s²] and the COM motion (inverse of Eq. 3).

    ``Z_x = C_x + ((Z_z - C_z) Ṗ_x - L̇_y) / (m g + Ṗ_z)``.
    """
    fz = mass_kg * (GRAVITY_M_S2 + np.asarray(a_z))
    num = (zmp_z - np.asarray(c_z)) * mass_kg * np.asarray(a_x) - np.asarray(dL_y)
    return np.asarray(np.asarray(c_x) + num / fz)


class MomentumTrajectory(ClampedTrajectory):
    """Planned centroidal ``L_y`` [kg·m²/s] on ``[0, t_takeoff]``.

    Args:
        mass_kg: Total mass [kg].
        com_z: Planned COM height (with jerk) [m].
        zmp_minus_com_x: ``d = Z_x - C_x`` on the tiptoe [m] (COM x held there).
        t_tiptoe: Tiptoe start [s], in (0, t_takeoff).
        anchor: Where ``L_y`` is zero besides t = 0: "tiptoe_start" or "takeoff".
    """

    def __init__(
        self,
        mass_kg: float,
        com_z: SlipComTrajectory,
        zmp_minus_com_x: float,
        t_tiptoe: float,
        anchor: Anchor = "tiptoe_start",
    ) -> None:
        self._m, self._z, self._d, self._tt = mass_kg, com_z, zmp_minus_com_x, t_tiptoe
        self.t_start, self.t_end = 0.0, com_z.t_end
        self._L_tip = 0.0
        if anchor == "takeoff":
            self._L_tip = -float(self._tiptoe_integral(np.array([self.t_end]))[0])
        dL = -self._m * self._d * (GRAVITY_M_S2 + com_z.acc(t_tiptoe))
        ddL = -self._m * self._d * float(com_z.jerk(np.array([t_tiptoe]))[0])
        self.before = QuinticSegment(0.0, t_tiptoe, 0.0, 0.0, 0.0, self._L_tip, dL, ddL)

    def _tiptoe_integral(self, t: FloatArray) -> FloatArray:
        dv = self._z.vel(t) - self._z.vel(self._tt)
        return -self._m * self._d * (GRAVITY_M_S2 * (t - self._tt) + dv)

    def _tiptoe(self, t: FloatArray, order: int) -> FloatArray:
        if order == 0:
            return self._L_tip + self._tiptoe_integral(t)
        deriv = self._z.acc(t) if order == 1 else self._z.jerk(t)
        return -self._m * self._d * ((GRAVITY_M_S2 if order == 1 else 0.0) + deriv)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        out = self.before._eval(t, order)
        tip = t >= self._tt
        if np.any(tip):
            out[tip] = self._tiptoe(t[tip], order)
        return out
