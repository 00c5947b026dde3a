"""Joint velocity and range kept by acceleration bounds that can still brake in time.

After a step of semi-implicit Euler (``v⁺ = v + q̈ Δt``, ``q⁺ = q + v⁺ Δt``) a joint must be able
to stop before its range end with its braking acceleration ``b``: ``v⁺² ≤ 2 b (q_max − q⁺)``,
which for ``v⁺ ≥ 0`` is ``v⁺ ≤ −b Δt + √((b Δt)² + 2 b (q_max − q))`` (and the mirror toward
``q_min``); and ``|v⁺| ≤ v_max``. Both bound q̈ linearly (two rows per joint). A joint kept so
needs at most ``b`` to honour the next step's bound, so the bound is viable while the torque
limit leaves ``b`` (``braking_torque_share`` of the torque over the joint's inertia).
"""

from __future__ import annotations

import numpy as np

from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

#: A range end farther than this is treated as this far (an unlimited joint: no range bound) [rad].
_ROOM_CAP_RAD = 1e6


class JointBraking:
    """Bounds on each joint's q̈ from its range, velocity limit and braking acceleration.

    Args:
        range_rad: Per joint (MJCF order), (lower, upper) [rad], (n, 2).
        velocity_limit_rad_s: Per joint, its velocity limit [rad/s], (n,).
        braking_rad_s2: Per joint, the braking acceleration ``b`` [rad/s²], (n,).
        dt_s: The step [s].
    """

    def __init__(
        self,
        range_rad: np.ndarray,
        velocity_limit_rad_s: np.ndarray,
        braking_rad_s2: np.ndarray,
        dt_s: float,
    ) -> None:
        self._lo, self._hi = range_rad[:, 0].copy(), range_rad[:, 1].copy()
        self._vmax = np.asarray(velocity_limit_rad_s, dtype=float)
        self._b = np.asarray(braking_rad_s2, dtype=float)
        self._dt = dt_s
        # the bounds' constants: b Δt, (b Δt)², 2 b
        self._bdt = self._b * dt_s
        self._bdt2, self._2b = self._bdt**2, 2 * self._b
        # the same constants for both directions at once (toward the upper end, then the lower)
        self._both = tuple(np.tile(c, 2) for c in (self._vmax, self._bdt, self._bdt2, self._2b))
        self._G: dict[int, np.ndarray] = {}

    def acceleration_bounds(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) joint accelerations [rad/s²] at joint angles ``q`` and rates ``v``."""
        dt, bdt, bdt2, b2 = self._dt, self._bdt, self._bdt2, self._2b
        room_up = np.maximum(np.minimum(self._hi - q, _ROOM_CAP_RAD), 0.0)
        room_down = np.maximum(np.minimum(q - self._lo, _ROOM_CAP_RAD), 0.0)
        v_up = np.minimum(self._vmax, np.sqrt(bdt2 + b2 * room_up) - bdt)
        v_down = np.minimum(self._vmax, np.sqrt(bdt2 + b2 * room_down) - bdt)
        return (-v_down - v) / dt, (v_up - v) / dt

    def row_bounds(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``(upper, −lower)`` of `acceleration_bounds` stacked [rad/s²], (2n,).

        Both directions in one pass: the room toward each end, the speed that can still
        brake there, then ``(v_up − v) / Δt`` and ``(v_down + v) / Δt`` (the negated lower
        bound, the same numbers).
        """
        vmax, bdt, bdt2, b2 = self._both
        room = np.concatenate((self._hi - q, q - self._lo))
        np.minimum(room, _ROOM_CAP_RAD, out=room)
        np.maximum(room, 0.0, out=room)
        speed = np.minimum(vmax, np.sqrt(bdt2 + b2 * room) - bdt)
        return np.asarray((speed + np.concatenate((-v, v))) / self._dt)

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """``q̈_j ≤ upper_j`` and ``−q̈_j ≤ −lower_j`` per joint."""
        lay = terms.layout
        return Constraint(
            self._rows(lay.n_x), self.row_bounds(terms.q[BASE_NQ:], terms.v[BASE_NV:])
        )

    def _rows(self, n_x: int) -> np.ndarray:
        """The rows' matrix (the same at every step with ``n_x`` unknowns; built once)."""
        if n_x not in self._G:
            n = len(self._b)
            G = np.zeros((2 * n, n_x))
            G[np.arange(n), BASE_NV + np.arange(n)] = 1.0
            G[n + np.arange(n), BASE_NV + np.arange(n)] = -1.0
            self._G[n_x] = G
        return self._G[n_x]
