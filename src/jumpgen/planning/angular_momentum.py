"""Centroidal angular momentum that keeps the ZMP at the toe on the tiptoe (§II-C, Eq. 3).

Convention: ``L`` is the angular momentum about the COM (centroidal, as Pinocchio), ``P = m ċ``.
The ground reaction ``F = Ṗ + m g ẑ`` acts at the ZMP ``Z``; its moment about the COM gives,
for the pitch axis,

    ``L̇_y = -(m g + Ṗ_z)(Z_x - C_x) + (Z_z - C_z) Ṗ_x``.

The paper's Eq. 3 is about the world origin (with the Z_y → Z_x typo corrected):
``L̇ᴼ_y = -(m g + Ṗ_z) Z_x + m g C_x + Z_z Ṗ_x``; the two agree since
``Lᴼ = L + C × P`` and ``d/dt (C × P) = C × Ṗ``.

Plan: on the tiptoe ``Z = (toe_x - margin, 0)`` and the COM x is held (``Ṗ_x = 0``), so
``L_y(t) = L_tip - m d (g (t - t_tip) + ż(t) - ż(t_tip))`` with ``d = Z_x - C_x``. The paper
gives only the tiptoe part; before it, two bridges from rest at t = 0 (our interpretation):

* `ZmpRampMomentum` (``tiptoe.momentum_profile = "zmp_ramp"``): the ZMP itself
  moves from under the COM to the toe by a C² smoothstep ``σ(t)`` over ``[0, t_tip]``, and
  ``L̇_y = -m (g + z̈) σ d`` is Eq. 3 all along, so the planned ZMP never leaves the segment
  between the COM and the toe, and ``L_y`` falls monotonically (while the floor pushes).
* `MomentumTrajectory` (``"quintic"``, the default): a quintic in ``L_y`` runs from
  ``(L, L̇, L̈) = 0`` at t = 0 to the tiptoe-side values at ``t_tip`` (``L̈ = -m z⃛ d``). ``L_tip`` is 0
  ("tiptoe_start") or chosen so that ``L(t_takeoff) = 0`` ("takeoff", no rotation in flight).
  The quintic ignores the ZMP on the way: on the built-in robot it swings ``L_y`` up to
  +4.4 kg·m²/s in the sinking and moves the ZMP 0.3 m outside the foot.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from jumpgen.planning.quintic import QuinticSegment, rest_to_rest
from jumpgen.planning.slip import SlipComTrajectory
from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray
from jumpgen.vocabulary import GRAVITY_M_S2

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


GAUSS_NODES = 48
"""Gauss-Legendre nodes of the ramp's momentum integral (exact to ~1e-12 on the SLIP)."""


class ZmpRampMomentum(ClampedTrajectory):
    """Planned centroidal ``L_y`` [kg·m²/s] whose ZMP moves from the COM to the toe, then stays.

    ``Z_x(t) = C_x + σ(t) d`` with ``σ`` the rest-to-rest quintic (smoothstep) from 0 to 1
    over ``[0, t_tiptoe]`` (1 after it), the COM x held; Eq. 3 then gives
    ``L̇_y = -m (g + z̈) σ d`` and ``L_y(t)`` is its integral from 0 (Gauss-Legendre during
    the ramp, the closed form of `MomentumTrajectory` after it). ``L_y``, ``L̇_y`` and
    ``L̈_y`` are continuous at ``t_tiptoe`` because ``σ' = σ'' = 0`` there.

    Args:
        mass_kg: Total mass [kg].
        com_z: Planned COM height (with jerk) [m].
        zmp_minus_com_x: ``d = Z_x - C_x`` on the tiptoe [m] (COM x held).
        t_tiptoe: Tiptoe start [s], in (0, t_takeoff): the end of the ramp.
    """

    def __init__(
        self, mass_kg: float, com_z: SlipComTrajectory, zmp_minus_com_x: float, t_tiptoe: float
    ) -> None:
        self._m, self._z, self._d, self._tt = mass_kg, com_z, zmp_minus_com_x, t_tiptoe
        self.t_start, self.t_end = 0.0, com_z.t_end
        self._sigma = rest_to_rest(0.0, t_tiptoe, 0.0, 1.0)  # 10s³ - 15s⁴ + 6s⁵
        self._nodes, self._weights = np.polynomial.legendre.leggauss(GAUSS_NODES)
        self._L_tip = float(self._ramp_integral(np.array([t_tiptoe]))[0])

    def zmp_share(self, t: FloatArray, order: int = 0) -> FloatArray:
        """``σ(t)``: how far the ZMP has moved from the COM to the toe (0 to 1).

        With `order` 1 or 2: its time derivative of that order [1/s, 1/s²].
        """
        f = (self._sigma.pos, self._sigma.vel, self._sigma.acc)[order]
        return np.asarray(f(np.asarray(t, dtype=float)))

    def _force_per_mass(self, t: FloatArray) -> FloatArray:
        return GRAVITY_M_S2 + np.asarray(self._z.acc(t))

    def _ramp_integral(self, t: FloatArray) -> FloatArray:
        end = np.clip(t, 0.0, self._tt)
        half = 0.5 * end
        nodes = half[:, None] * (self._nodes[None, :] + 1.0)
        f = self.zmp_share(nodes) * self._force_per_mass(nodes.ravel()).reshape(nodes.shape)
        return -self._m * self._d * half * (f @ self._weights)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        if order == 1:
            return -self._m * self._d * self.zmp_share(t) * self._force_per_mass(t)
        if order == 2:
            dsigma = self.zmp_share(t, 1) * self._force_per_mass(t)
            return -self._m * self._d * (dsigma + self.zmp_share(t) * self._z.jerk(t))
        after = t > self._tt
        out = np.full(t.shape, self._L_tip)
        if not np.all(after):
            out[~after] = self._ramp_integral(t[~after])
        if not np.any(after):
            return out
        dv = self._z.vel(t[after]) - self._z.vel(self._tt)
        out[after] = self._L_tip - self._m * self._d * (GRAVITY_M_S2 * (t[after] - self._tt) + dv)
        return out
