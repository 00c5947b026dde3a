"""Closed contact points do not accelerate: ``J_c q̈ + J̇_c q̇ = 0`` (plus a drift correction).

The constrained point is each closed sphere's centre, so its lowest point (where the force
acts, `StepTerms.force_jacobian`) stays on the floor and at rest; on the tiptoe the foot
pivots about the toe sphere's centre, as the kinematic method's toe task holds it. The Euler
integration lets a held point drift by a few µm per step; a critically damped correction of
time constant ``time_constant_s`` toward where the point was closed removes it (Baumgarte).
"""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.dynamic.terms import StepTerms


class ContactAcceleration:
    """``J_c q̈ = −J̇_c q̇ − 2/τ ṗ_c − (p_c − p_c,0)/τ²`` per closed point.

    Args:
        time_constant_s: Time constant τ of the drift correction [s].
    """

    def __init__(self, time_constant_s: float) -> None:
        self._kp, self._kd = 1.0 / time_constant_s**2, 2.0 / time_constant_s
        self._anchor: dict[int, np.ndarray] = {}

    def set_target(self, closed: tuple[int, ...], positions: np.ndarray) -> None:
        """Anchor newly closed points where they are (``positions``, (n_c, 3)); forget opened."""
        self._anchor = {
            p: self._anchor.get(p, positions[i].copy()) for i, p in enumerate(closed)
        }

    def compute_equalities(self, terms: StepTerms) -> Equality:
        """Three rows per closed point."""
        lay = terms.layout
        A = np.zeros((3 * lay.n_contacts, lay.n_x))
        A[:, lay.acc] = terms.contact_jacobian
        vel = terms.contact_jacobian @ terms.v
        anchor = np.concatenate([self._anchor[p] for p in terms.closed]) if terms.closed else vel
        pos = terms.contact_position.reshape(-1)
        b = -terms.contact_drift - self._kd * vel - self._kp * (pos - anchor)
        return Equality(A, b)
