"""Closed contact points do not move: ``J_c q̈ + J̇_c q̇ = 0``, discretised for the integrator.

The constrained point is each closed sphere's centre, so its lowest point (where the force
acts, `StepTerms.force_jacobian`) stays on the floor and at rest; on the tiptoe the foot
pivots about the toe sphere's centre, as the kinematic method's toe task holds it.

The continuous condition is imposed on the step the integrator takes: with semi-implicit
Euler (``v⁺ = v + q̈ Δt``, then ``q⁺ = q ⊕ v⁺ Δt``) the point moves by
``Δp = Δt J v⁺ + ½ Δt² J̇ v⁺ + O(Δt³)``, so ``Δp = −e Δt / τ`` (``e`` the point's offset from
where it closed, τ a time constant that removes the rounding left) is the row
``J q̈ = −J v / Δt − ½ J̇ v − e / (τ Δt)``. For a point at rest (``J v = 0``, ``e = 0``) that is
``J q̈ = −½ J̇ q̇``: the continuous ``J q̈ = −J̇ q̇`` to first order in Δt (the other half is the
velocity the previous step's rounding left, which ``J v / Δt`` takes out).
"""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.dynamic.terms import StepTerms


class ContactAcceleration:
    """Three rows per closed point: its sphere centre stays where it closed.

    Args:
        dt_s: The integration step Δt [s].
        time_constant_s: Time constant τ of the offset correction [s].
    """

    def __init__(self, dt_s: float, time_constant_s: float) -> None:
        self._dt, self._tau = dt_s, time_constant_s
        self._anchor: dict[int, np.ndarray] = {}

    def set_target(self, closed: tuple[int, ...], positions: np.ndarray) -> None:
        """Anchor newly closed points where they are (``positions``, (n_c, 3)); forget opened."""
        self._anchor = {p: self._anchor.get(p, positions[i].copy()) for i, p in enumerate(closed)}

    def compute_equalities(self, terms: StepTerms) -> Equality:
        """Three rows per closed point."""
        lay, dt = terms.layout, self._dt
        A = np.zeros((3 * lay.n_contacts, lay.n_x))
        A[:, lay.acc] = terms.contact_jacobian
        vel = terms.contact_jacobian @ terms.v
        pos = terms.contact_position.reshape(-1)
        anchor = np.concatenate([self._anchor[p] for p in terms.closed]) if terms.closed else pos
        b = -vel / dt - 0.5 * terms.contact_drift - (pos - anchor) / (self._tau * dt)
        return Equality(A, b)
