"""Before a closed point opens on the ground, its normal force's upper bound ramps to zero.

The phase plan opens the heels at the tiptoe start while the toes stay down. A rigid contact
that opens from one step to the next lets its force step to zero (57 N → 0 on the built-in
robot, the toes taking the rest at once), which the simulated foot cannot follow. As TSID's
``removeRigidContact(name, transition_duration)`` does, the point's largest normal force
``f_max`` ramps from the force it carried when the transition started, ``f_0``, to zero over
``transition_s`` before it opens: ``f_z ≤ f_0 (t_open − t) / transition_s``. The centre of
pressure's margin inside the heel-toe support (`CentreOfPressure`) shrinks by the same factor,
so that the centre of pressure may travel onto the toes as the heels unload.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint


class ContactTransition:
    """One row per unloading point: ``f_z ≤ f_0 (t_open − t) / transition_s``.

    Args:
        transition_s: Duration of the ramp [s] (0: no transition, the force may step).
        opening_s: Per robot contact point (index), when it opens while the foot stays on
            the ground [s]; the points absent open only at the take-off (no ramp).
    """

    def __init__(self, transition_s: float, opening_s: Mapping[int, float]) -> None:
        self._duration = transition_s
        self._opening = dict(opening_s)
        self._start_force: dict[int, float] = {}

    def remaining(self, point: int, t_s: float) -> float:
        """The share of its starting force a point may still carry at ``t_s`` (1: no ramp yet)."""
        t_open = self._opening.get(point)
        if t_open is None or self._duration <= 0.0:
            return 1.0
        return min(max((t_open - t_s) / self._duration, 0.0), 1.0)  # clipped to [0, 1]

    def start(self, point: int, force_n: float) -> None:
        """Record the normal force ``force_n`` [N] of ``point`` when its ramp starts (once)."""
        self._start_force.setdefault(point, max(force_n, 0.0))

    def unloading(self, terms: StepTerms, t_s: float) -> list[int]:
        """The closed points (robot indices) inside their ramp at ``t_s``."""
        return [p for p in terms.closed if self.remaining(p, t_s) < 1.0]

    def compute_qp_inequalities(self, terms: StepTerms, t_s: float) -> Constraint:
        """One row ``f_z ≤ f_max`` per unloading closed point whose ramp has started."""
        lay = terms.layout
        rows, bounds = [], []
        for i, p in enumerate(terms.closed):
            share = self.remaining(p, t_s)
            if share >= 1.0 or p not in self._start_force:
                continue
            row = np.zeros(lay.n_x)
            row[lay.force(i).start + 2] = 1.0
            rows.append(row)
            bounds.append(self._start_force[p] * share)
        if not rows:
            return Constraint(np.zeros((0, lay.n_x)), np.zeros(0))
        return Constraint(np.array(rows), np.array(bounds))
