"""Joint velocity and range kept by acceleration bounds that can still brake in time.

After a step of semi-implicit Euler (``v⁺ = v + q̈ Δt``, ``q⁺ = q + v⁺ Δt``) a joint must be able
to stop before its range end with its braking acceleration ``b``: ``v⁺² ≤ 2 b (q_max − q⁺)``,
which for ``v⁺ ≥ 0`` is ``v⁺ ≤ −b Δt + √((b Δt)² + 2 b (q_max − q))`` (and the mirror toward
``q_min``); and ``|v⁺| ≤ v_max``. Both bound q̈ linearly (two rows per joint). A joint kept so
needs at most ``b`` to honour the next step's bound, so the bound is viable while the torque
limit leaves ``b`` (``braking_torque_share`` of the torque over the joint's inertia).

The inertia a joint brakes depends on what the floor holds: a free foot's ankle turns the foot,
a flat foot's ankle turns the body over it. ``b`` may therefore differ per set of closed contact
points (`braking_of_contacts`); a set it does not name uses the joint's own ``b``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

#: A range end farther than this is treated as this far (an unlimited joint: no range bound) [rad].
_ROOM_CAP_RAD = 1e6

BrakingOfContacts = Callable[[tuple[int, ...]], np.ndarray]
"""Per joint, the braking acceleration [rad/s²] while the given contact points are closed."""


@dataclass(frozen=True)
class _Rates:
    """The bounds' constants of one braking acceleration ``b``, both directions stacked.

    Attributes:
        b: Per joint, ``b`` [rad/s²], (n,).
        vmax: ``v_max`` twice (toward the upper end, then the lower) [rad/s], (2n,).
        bdt: ``b Δt`` twice [rad/s], (2n,).
        bdt2: ``(b Δt)²`` twice [rad²/s²], (2n,).
        b2: ``2 b`` twice [rad/s²], (2n,).
    """

    b: np.ndarray
    vmax: np.ndarray
    bdt: np.ndarray
    bdt2: np.ndarray
    b2: np.ndarray

    @classmethod
    def of(cls, b: np.ndarray, vmax: np.ndarray, dt_s: float) -> _Rates:
        """The constants of ``b`` with the velocity limits ``vmax`` and the step ``dt_s``."""
        b = np.asarray(b, dtype=float)
        bdt = b * dt_s
        return cls(b, np.tile(vmax, 2), np.tile(bdt, 2), np.tile(bdt**2, 2), np.tile(2 * b, 2))


class JointBraking:
    """Bounds on each joint's q̈ from its range, velocity limit and braking acceleration.

    Args:
        range_rad: Per joint (MJCF order), (lower, upper) [rad], (n, 2).
        velocity_limit_rad_s: Per joint, its velocity limit [rad/s], (n,).
        braking_rad_s2: Per joint, the braking acceleration ``b`` [rad/s²], (n,): in flight,
            and on the ground where ``braking_of_contacts`` is None.
        dt_s: The step [s].
        braking_of_contacts: Per set of closed contact points (indices into the robot's
            points), ``b`` on the ground [rad/s²]; asked once per set.
    """

    def __init__(
        self,
        range_rad: np.ndarray,
        velocity_limit_rad_s: np.ndarray,
        braking_rad_s2: np.ndarray,
        dt_s: float,
        braking_of_contacts: BrakingOfContacts | None = None,
    ) -> None:
        self._lo, self._hi = range_rad[:, 0].copy(), range_rad[:, 1].copy()
        self._vmax = np.asarray(velocity_limit_rad_s, dtype=float)
        self._dt = dt_s
        self._own = _Rates.of(braking_rad_s2, self._vmax, dt_s)
        self._of_contacts = braking_of_contacts
        self._rates: dict[tuple[int, ...], _Rates] = {(): self._own}
        self._G: dict[int, np.ndarray] = {}

    def braking_rad_s2(self, closed: tuple[int, ...] = ()) -> np.ndarray:
        """Per joint, ``b`` [rad/s²] while the points ``closed`` are closed (``()``: flight)."""
        return self._rates_of(closed).b

    def _rates_of(self, closed: tuple[int, ...]) -> _Rates:
        rates = self._rates.get(closed)
        if rates is None:
            of = self._of_contacts
            rates = self._own if of is None else _Rates.of(of(closed), self._vmax, self._dt)
            self._rates[closed] = rates
        return rates

    def acceleration_bounds(
        self, q: np.ndarray, v: np.ndarray, closed: tuple[int, ...] = ()
    ) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) joint accelerations [rad/s²] at joint angles ``q`` and rates ``v``."""
        h = self.row_bounds(q, v, closed)
        n = len(self._lo)
        return -h[n:], h[:n]

    def row_bounds(self, q: np.ndarray, v: np.ndarray, closed: tuple[int, ...] = ()) -> np.ndarray:
        """``(upper, −lower)`` of `acceleration_bounds` stacked [rad/s²], (2n,).

        Both directions in one pass: the room toward each end, the speed that can still
        brake there, then ``(v_up − v) / Δt`` and ``(v_down + v) / Δt`` (the negated lower
        bound).
        """
        r = self._rates_of(closed)
        room = np.concatenate((self._hi - q, q - self._lo))
        np.minimum(room, _ROOM_CAP_RAD, out=room)
        np.maximum(room, 0.0, out=room)
        speed = np.minimum(r.vmax, np.sqrt(r.bdt2 + r.b2 * room) - r.bdt)
        return np.asarray((speed + np.concatenate((-v, v))) / self._dt)

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """``q̈_j ≤ upper_j`` and ``−q̈_j ≤ −lower_j`` per joint, with the closed points' ``b``."""
        lay = terms.layout
        return Constraint(
            self._rows(lay.n_x),
            self.row_bounds(terms.q[BASE_NQ:], terms.v[BASE_NV:], tuple(terms.closed)),
        )

    def _rows(self, n_x: int) -> np.ndarray:
        """The rows' matrix (the same at every step with ``n_x`` unknowns; built once)."""
        if n_x not in self._G:
            n = len(self._lo)
            G = np.zeros((2 * n, n_x))
            G[np.arange(n), BASE_NV + np.arange(n)] = 1.0
            G[n + np.arange(n), BASE_NV + np.arange(n)] = -1.0
            self._G[n_x] = G
        return self._G[n_x]
