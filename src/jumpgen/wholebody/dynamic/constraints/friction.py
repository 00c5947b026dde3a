"""Each contact force unilateral and inside its linearised friction pyramid (MJCF friction)."""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint


class FrictionPyramid:
    """``|f_x| ≤ μ f_z``, ``|f_y| ≤ μ f_z``, ``f_z ≥ 0`` per closed point (world axes, floor z up).

    Args:
        friction: Friction coefficient of every contact point of the robot (its order), as
            `jumpgen.dynamics.contact_dynamics.contact_points` reads the MJCF.
    """

    #: Rows of one point against (f_x, f_y, f_z), for μ = 1 in the f_z column scaled below.
    _EDGES = np.array(
        [[1.0, 0.0, -1.0], [-1.0, 0.0, -1.0], [0.0, 1.0, -1.0], [0.0, -1.0, -1.0], [0.0, 0.0, -1.0]]
    )

    def __init__(self, friction: np.ndarray) -> None:
        self._mu = np.asarray(friction, dtype=float)
        self._rows: dict[tuple[int, ...], Constraint] = {}

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """Five rows per closed point (four pyramid faces, the unilateral bound).

        They depend only on which points are closed: built once per contact set.
        """
        rows_of = self._rows.get(terms.closed)
        if rows_of is None:
            lay = terms.layout
            G = np.zeros((5 * lay.n_contacts, lay.n_x))
            for i, point in enumerate(terms.closed):
                rows = self._EDGES.copy()
                rows[:4, 2] *= self._mu[point]
                G[5 * i : 5 * i + 5, lay.force(i)] = rows
            rows_of = self._rows[terms.closed] = Constraint(G, np.zeros(len(G)))
        return rows_of
