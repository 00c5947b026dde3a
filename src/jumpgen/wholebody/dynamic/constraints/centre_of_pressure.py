"""With a foot's heel and toe down, its centre of pressure stays a margin inside them.

The plan's own check (`jumpgen.dynamics.feasibility`, ``feasibility.cop_margin_m``) asks the
centre of pressure to stay that far inside the heel-toe support while the heels are down; on
point contacts it is ``Σ f_z,i x_i / Σ f_z,i``, so ``x_rear + m ≤ x_cop ≤ x_front − m`` is the
pair of linear rows ``Σ f_z,i (x_rear + m − x_i) ≤ 0`` and ``Σ f_z,i (x_i − x_front + m) ≤ 0``
over the closed points of both feet (they stand side by side).
"""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint


class CentreOfPressure:
    """Two rows on the vertical forces when the closed points span a support in x.

    Args:
        margin_m: The margin inside the rearmost and foremost closed points [m].
    """

    def __init__(self, margin_m: float) -> None:
        self._margin = margin_m
        self._fz_columns: dict[int, np.ndarray] = {}

    def compute_qp_inequalities(
        self,
        terms: StepTerms,
        margin_share: float = 1.0,
        touching: np.ndarray | None = None,
    ) -> Constraint:
        """The rows, or none when the closed points do not span more than twice the margin.

        Args:
            terms: The step's terms.
            margin_share: The share of the margin kept (below 1 while a heel unloads,
                `ContactTransition`) [-].
            touching: The closed points (rows of ``terms.closed``) that can carry force, the
                support (None: all of them). On the landing a heel still above the floor
                carries none (MuJoCo's soft law): toes first, the support is their line.
        """
        lay = terms.layout
        if lay.n_contacts == 0:
            return Constraint(np.zeros((0, lay.n_x)), np.zeros(0))
        x = terms.contact_position[:, 0]
        xs = x.tolist() if touching is None else x[touching].tolist()
        if not xs:
            return Constraint(np.zeros((0, lay.n_x)), np.zeros(0))
        rear, front = min(xs), max(xs)  # a few points: Python's min and max
        if front - rear <= 2.0 * self._margin:
            return Constraint(np.zeros((0, lay.n_x)), np.zeros(0))
        margin = self._margin * margin_share
        G = np.zeros((2, lay.n_x))
        z = self._fz_columns.get(lay.n_contacts)
        if z is None:  # each point's f_z column
            z = self._fz_columns[lay.n_contacts] = (
                lay.forces.start + 2 + 3 * np.arange(lay.n_contacts)
            )
        G[0, z] = rear + margin - x
        G[1, z] = x - front + margin
        return Constraint(G, np.zeros(2))
