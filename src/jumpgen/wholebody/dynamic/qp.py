"""The QP of one dynamic step: weighted tasks, hard equalities and limits, solved by DAQP.

``min Σ_i c_i ‖J_i x − r_i‖² + ε ‖x‖²``  s.t.  ``A x = b`` (equation of motion, contacts),
``G x ≤ h`` (friction, torque, braking). DAQP takes the equalities as they are (its rows of
sense `EQUALITY`, held in its working set from the start; dependent rows, such as a toe and a
heel of one rigid foot both held along the foot's line, are left out by its factorisation) and
the inequalities as one-sided rows. When the limits contradict each other (a joint that cannot
brake in time within its torque), the step is solved again with the lower tiers of
`solve_step`'s ``tiers`` soft (the braking rows first: each row may be crossed by a slack that
costs `SLACK_WEIGHT` per unit squared), and the step records how many tiers held hard.

`StepQP` keeps the arrays of each problem shape (the stacked cost rows, the stacked rows and
bounds handed to DAQP, their senses) from step to step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import daqp
import numpy as np

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.limits.limit import Constraint

#: DAQP's tolerances (as the kinematic method's limited step, `jumpgen.wholebody.kkt`).
PRIMAL_TOL = 1e-9
DUAL_TOL = 1e-9
#: DAQP's "infinite" lower bound of a one-sided row.
INFINITY = 1e30
#: DAQP's sense of an equality row (``ACTIVE | IMMUTABLE``; 0 is an inequality).
EQUALITY = 5
#: DAQP's iteration limit (a soft step has one slack per row of its soft tiers).
ITERATION_LIMIT = 20000
#: Weight of a soft row's squared slack (in its unit: rad/s² for braking, N·m for torque).
SLACK_WEIGHT = 1e4


class CostRows(NamedTuple):
    """One task's rows in the least-squares cost (a named tuple: nine of them per step).

    Attributes:
        J: Rows against ``x``, (dim, n_x).
        r: Their commanded values, (dim,).
        cost: Weight of ``‖J x − r‖²``.
    """

    J: np.ndarray
    r: np.ndarray
    cost: float


class StepSolution(NamedTuple):
    """The solution of one step (a named tuple: one per step).

    Attributes:
        x: The unknowns ``[q̈, f]``.
        tiers_kept: How many of the inequality tiers were hard (all: every limit met).
        equality_residual: ``max |A x − b|`` (the hard equalities' accuracy).
        slack: ``h − G x`` of every inequality row, the tiers' rows in order (≤ 0: crossed;
            near 0: active).
    """

    x: np.ndarray
    tiers_kept: int
    equality_residual: float
    slack: np.ndarray


def cost_matrices(
    rows: Sequence[CostRows], n_x: int, regularisation: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``(H, g)`` of ``½ xᵀ H x + gᵀ x`` (twice the weighted squares, the constant dropped)."""
    n_rows = sum(len(row.r) for row in rows)
    J, r = np.empty((n_rows, n_x)), np.empty(n_rows)
    return _cost_matrices(rows, regularisation, J, r, _row_weights(rows, n_rows))


def _cost_matrices(
    rows: Sequence[CostRows],
    regularisation: np.ndarray,
    J: np.ndarray,
    r: np.ndarray,
    w: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """`cost_matrices` with the stacked weighted rows written into ``J`` and ``r`` (reused).

    The rows are stacked, then scaled by their ``w = √(2 c)`` (`_row_weights`) in one
    product (the same products as task by task).
    """
    np.concatenate([row.J for row in rows], out=J)
    np.concatenate([row.r for row in rows], out=r)
    np.multiply(J, w[:, None], out=J)
    np.multiply(r, w, out=r)
    H = J.T @ J
    H.flat[:: len(regularisation) + 1] += 2.0 * regularisation
    return H, -(J.T @ r)


def _row_weights(rows: Sequence[CostRows], n_rows: int) -> np.ndarray:
    """Per stacked row, its task's ``√(2 c)``, (n_rows,)."""
    w = np.empty(n_rows)
    i = 0
    for row in rows:
        d = len(row.r)
        w[i : i + d] = math.sqrt(2.0 * row.cost)
        i += d
    return w


@dataclass(frozen=True)
class _Workspace:
    """The arrays of one problem shape, reused by every step of that shape.

    ``A``, ``upper`` and ``lower`` hold the equality rows first, then the inequality rows of
    every tier in order; ``lower`` of an inequality row is −`INFINITY`, fixed at creation.
    """

    J: np.ndarray
    r: np.ndarray
    A: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    sense: np.ndarray


def _workspace(n_x: int, n_rows: int, m_eq: int, m_ineq: int) -> _Workspace:
    m = m_eq + m_ineq
    sense = np.zeros(m, dtype=np.intc)
    sense[:m_eq] = EQUALITY
    lower = np.full(m, -INFINITY)
    return _Workspace(
        J=np.empty((n_rows, n_x)),
        r=np.empty(n_rows),
        A=np.empty((m, n_x)),
        upper=np.empty(m),
        lower=lower,
        sense=sense,
    )


def _daqp(
    H: np.ndarray,
    g: np.ndarray,
    A: np.ndarray,
    upper: np.ndarray,
    lower: np.ndarray,
    sense: np.ndarray,
) -> np.ndarray | None:
    """DAQP's solution, or None when it finds none (infeasible, or its iteration limit)."""
    x, _, exitflag, _ = daqp.solve(
        H,
        g,
        A,
        upper,
        lower,
        sense,
        primal_tol=PRIMAL_TOL,
        dual_tol=DUAL_TOL,
        iter_limit=ITERATION_LIMIT,
    )
    return np.asarray(x) if exitflag == 1 else None


def _solve_soft(
    H: np.ndarray, g: np.ndarray, space: _Workspace, m_eq: int, n_soft: int
) -> np.ndarray | None:
    """The problem of ``space`` with slacks ``σ ≥ 0`` on its last ``n_soft`` rows.

    Each slack costs `SLACK_WEIGHT` per unit squared; the equalities stay rows of ``space``.
    """
    n, m = len(g), len(space.upper)
    Hs = np.block(
        [[H, np.zeros((n, n_soft))], [np.zeros((n_soft, n)), SLACK_WEIGHT * np.eye(n_soft)]]
    )
    slack = np.zeros((m, n_soft))
    slack[m - n_soft :] = -np.eye(n_soft)
    A = np.vstack(
        (np.hstack((space.A, slack)), np.hstack((np.zeros((n_soft, n)), -np.eye(n_soft))))
    )
    y = _daqp(
        Hs,
        np.concatenate((g, np.zeros(n_soft))),
        A,
        np.concatenate((space.upper, np.zeros(n_soft))),
        np.concatenate((space.lower, np.full(n_soft, -INFINITY))),
        np.concatenate((space.sense, np.zeros(n_soft, dtype=np.intc))),
    )
    return None if y is None else y[:n]


class StepQP:
    """The step's QP (`solve_step`) with its arrays allocated once per problem shape.

    A resolution has a few shapes (the contact sets of its phases, the flight); each gets its
    buffers for the stacked cost rows and the rows handed to DAQP the first time it is met.
    """

    def __init__(self) -> None:
        self._spaces: dict[tuple[int, ...], _Workspace] = {}
        self._weights: dict[tuple[tuple[int, float], ...], np.ndarray] = {}

    def solve(
        self,
        rows: Sequence[CostRows],
        eq: Equality,
        tiers: Sequence[Constraint],
        regularisation: np.ndarray,
    ) -> StepSolution:
        """Solve one step: see `solve_step`."""
        n_x, m_eq = len(regularisation), len(eq.b)
        sizes = [len(t.h) for t in tiers]
        tasks = tuple((len(row.r), row.cost) for row in rows)
        key = (n_x, sum(d for d, _ in tasks), m_eq, sum(sizes))
        space = self._spaces.get(key)
        if space is None:
            space = self._spaces[key] = _workspace(*key)
        w = self._weights.get(tasks)
        if w is None:
            w = self._weights[tasks] = _row_weights(rows, len(space.r))
        H, g = _cost_matrices(rows, regularisation, space.J, space.r, w)
        A, upper = space.A, space.upper
        A[:m_eq] = eq.A
        upper[:m_eq] = space.lower[:m_eq] = eq.b
        np.concatenate([t.G for t in tiers], out=A[m_eq:])
        np.concatenate([t.h for t in tiers], out=upper[m_eq:])
        x = _daqp(H, g, A, upper, space.lower, space.sense)
        kept = len(tiers)
        while x is None and kept > 1:  # infeasible: the lowest hard tier turns soft
            kept -= 1
            x = _solve_soft(H, g, space, m_eq, sum(sizes[kept:]))
        if x is None:
            raise WholeBodyError("dynamic step: the contact and friction constraints cannot be met")
        values = A @ x
        res = float(np.abs(values[:m_eq] - eq.b).max()) if m_eq else 0.0
        return StepSolution(x, kept, res, upper[m_eq:] - values[m_eq:])


def solve_step(
    rows: Sequence[CostRows],
    eq: Equality,
    tiers: Sequence[Constraint],
    regularisation: np.ndarray,
) -> StepSolution:
    """Solve one step; while infeasible, the inequality ``tiers`` turn soft from the last.

    One call allocates its arrays; a resolution steps with one `StepQP`, which keeps them.

    Args:
        rows: The tasks' cost rows.
        eq: The hard equalities.
        tiers: Inequalities, most important first (e.g. friction, torque, braking); the
            first is always hard, a later one soft (slacks weighted by `SLACK_WEIGHT`) when
            the hard ones cannot all be met.
        regularisation: ``ε`` per unknown, (n_x,).

    Raises:
        WholeBodyError: Not even the equalities and the first tier can be met.
    """
    return StepQP().solve(rows, eq, tiers, regularisation)
