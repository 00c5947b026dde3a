"""The QP of one dynamic step: weighted tasks, hard equalities and limits, solved by DAQP.

``min Σ_i c_i ‖J_i x − r_i‖² + ε ‖x‖²``  s.t.  ``A x = b`` (equation of motion, contacts),
``G x ≤ h`` (friction, torque, braking). The equalities are eliminated first: a pivoted QR of ``Aᵀ``
gives a particular solution ``x_0`` and a basis ``Z`` of its null space (dependent rows, such
as a toe and a heel of one rigid foot both held along the foot's line, are dropped by the
rank), so DAQP solves the strictly convex ``min ½ yᵀ Zᵀ H Z y + …`` s.t. ``G Z y ≤ h − G x_0``
over ``y`` with inequalities only. When the limits contradict each other (a joint that cannot
brake in time within its torque), the step is solved again with the lower tiers of
`solve_step`'s ``tiers`` soft (the braking rows first: each row may be crossed by a slack that
costs `SLACK_WEIGHT` per unit squared), and the step records how many tiers held hard.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import daqp
import numpy as np
from scipy.linalg import lapack

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.limits.limit import Constraint

#: DAQP's tolerances (as the kinematic method's limited step, `jumpgen.wholebody.kkt`).
PRIMAL_TOL = 1e-9
DUAL_TOL = 1e-9
#: Relative singular value below which an equality row is dependent.
RANK_TOL = 1e-10
#: DAQP's "infinite" lower bound of a one-sided row.
INFINITY = 1e30
_GEQP3, _ORGQR, _TRTRS = lapack.dgeqp3, lapack.dorgqr, lapack.dtrtrs
#: DAQP's iteration limit (a soft step has one slack per row of its soft tiers).
ITERATION_LIMIT = 20000
#: Weight of a soft row's squared slack (in its unit: rad/s² for braking, N·m for torque).
SLACK_WEIGHT = 1e4


@dataclass(frozen=True)
class CostRows:
    """One task's rows in the least-squares cost.

    Attributes:
        J: Rows against ``x``, (dim, n_x).
        r: Their commanded values, (dim,).
        cost: Weight of ``‖J x − r‖²``.
    """

    J: np.ndarray
    r: np.ndarray
    cost: float


@dataclass(frozen=True)
class StepSolution:
    """The solution of one step.

    Attributes:
        x: The unknowns ``[q̈, f]``.
        tiers_kept: How many of the inequality tiers were hard (all: every limit met).
        equality_residual: ``max |A x − b|`` (the hard equalities' accuracy).
    """

    x: np.ndarray
    tiers_kept: int
    equality_residual: float


def cost_matrices(
    rows: Sequence[CostRows], n_x: int, regularisation: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``(H, g)`` of ``½ xᵀ H x + gᵀ x`` (twice the weighted squares, the constant dropped)."""
    n_rows = sum(len(row.r) for row in rows)
    return _cost_matrices(rows, regularisation, np.empty((n_rows, n_x)), np.empty(n_rows))


def _cost_matrices(
    rows: Sequence[CostRows], regularisation: np.ndarray, J: np.ndarray, r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`cost_matrices` with the stacked weighted rows written into ``J`` and ``r`` (reused)."""
    i = 0
    for row in rows:
        w, d = np.sqrt(2.0 * row.cost), len(row.r)
        np.multiply(row.J, w, out=J[i : i + d])
        np.multiply(row.r, w, out=r[i : i + d])
        i += d
    H = J.T @ J
    H.flat[:: len(regularisation) + 1] += 2.0 * regularisation
    return H, -(J.T @ r)


def null_space(eq: Equality, n_x: int) -> tuple[np.ndarray, np.ndarray]:
    """``(x_0, Z)``: the minimum-norm solution of ``A x = b`` and an orthonormal basis of ``ker A``.

    A QR factorisation of ``Aᵀ`` with column pivoting (LAPACK ``dgeqp3``, called directly: the
    wrapper's checks cost more than the factorisation at this size) reveals the rank: the
    dependent rows are left out (`RANK_TOL`).
    """
    return _null_space(eq, np.empty((n_x, n_x), order="F"))


def _null_space(eq: Equality, full: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`null_space` factorising in ``full`` ((n_x, n_x), Fortran order, overwritten: Q)."""
    m, n_x = len(eq.b), len(full)
    if m == 0:
        return np.zeros(n_x), np.eye(n_x)
    full[:, :m] = eq.A.T
    # in place: the first m columns of a Fortran array are one contiguous block
    qr, perm, tau, _, _ = _GEQP3(full[:, :m], overwrite_a=1)
    d = np.abs(qr.diagonal())
    rank = int(np.count_nonzero(d > RANK_TOL * d[0]))
    # Aᵀ P = Q R: the first `rank` pivoted rows of A span its row space; Rᵀ y = b_P
    y, _ = _TRTRS(qr[:rank, :rank], eq.b[perm[:rank] - 1], trans=1)  # pivots count from 1
    Q, _, _ = _ORGQR(full, tau, overwrite_a=1)
    return Q[:, :rank] @ y, Q[:, rank:]


def _solve_reduced(
    H: np.ndarray,
    g: np.ndarray,
    G: np.ndarray,
    h: np.ndarray,
    n_soft: int,
    lower: np.ndarray | None = None,
) -> np.ndarray | None:
    """DAQP on ``y``; the last ``n_soft`` rows of ``G`` get slacks ``σ ≥ 0`` (`SLACK_WEIGHT`).

    ``lower`` is DAQP's lower bound of the rows (−`INFINITY`, one per row of the hard problem;
    passed to reuse one array).
    """
    if len(h) == 0:
        return np.asarray(np.linalg.solve(H, -g))
    n = len(g)
    if n_soft:
        m = len(h)
        H = np.block(
            [[H, np.zeros((n, n_soft))], [np.zeros((n_soft, n)), SLACK_WEIGHT * np.eye(n_soft)]]
        )
        g = np.concatenate((g, np.zeros(n_soft)))
        slack = np.zeros((m, n_soft))
        slack[m - n_soft :] = -np.eye(n_soft)
        G = np.vstack((np.hstack((G, slack)), np.hstack((np.zeros((n_soft, n)), -np.eye(n_soft)))))
        h = np.concatenate((h, np.zeros(n_soft)))
        lower = None
    y, _, exitflag, _ = daqp.solve(
        H,
        g,
        G,
        h,
        np.full(len(h), -INFINITY) if lower is None else lower,
        primal_tol=PRIMAL_TOL,
        dual_tol=DUAL_TOL,
        iter_limit=ITERATION_LIMIT,
    )
    return np.asarray(y)[:n] if exitflag == 1 else None


@dataclass(frozen=True)
class _Workspace:
    """The arrays of one problem shape, reused by every step of that shape."""

    J: np.ndarray
    r: np.ndarray
    Q: np.ndarray
    G: np.ndarray
    h: np.ndarray
    lower: np.ndarray


class StepQP:
    """The step's QP (`solve_step`) with its arrays allocated once per problem shape.

    A resolution has a few shapes (the contact sets of its phases, the flight); each gets its
    buffers for the stacked cost rows, the factorisation and the stacked inequalities the
    first time it is met. The numbers are those of `solve_step`.
    """

    def __init__(self) -> None:
        self._spaces: dict[tuple[int, ...], _Workspace] = {}

    def _workspace(self, n_x: int, n_rows: int, m_ineq: int) -> _Workspace:
        key = (n_x, n_rows, m_ineq)
        space = self._spaces.get(key)
        if space is None:
            space = _Workspace(
                J=np.empty((n_rows, n_x)),
                r=np.empty(n_rows),
                Q=np.empty((n_x, n_x), order="F"),
                G=np.empty((m_ineq, n_x)),
                h=np.empty(m_ineq),
                lower=np.full(m_ineq, -INFINITY),
            )
            self._spaces[key] = space
        return space

    def solve(
        self,
        rows: Sequence[CostRows],
        eq: Equality,
        tiers: Sequence[Constraint],
        regularisation: np.ndarray,
    ) -> StepSolution:
        """Solve one step: see `solve_step`."""
        n_x = len(regularisation)
        space = self._workspace(n_x, sum(len(row.r) for row in rows), sum(len(t.h) for t in tiers))
        H, g = _cost_matrices(rows, regularisation, space.J, space.r)
        x0, Z = _null_space(eq, space.Q)
        Hy = Z.T @ H @ Z
        Hy = 0.5 * (Hy + Hy.T)
        gy = Z.T @ (H @ x0 + g)
        G, h = space.G, space.h
        np.concatenate([t.G for t in tiers], out=G)
        np.concatenate([t.h for t in tiers], out=h)
        Gy, hy = G @ Z, h - G @ x0
        for kept in range(len(tiers), 0, -1):
            n_soft = sum(len(t.h) for t in tiers[kept:])
            y = _solve_reduced(Hy, gy, Gy, hy, n_soft, space.lower)
            if y is not None:
                x = x0 + Z @ y
                res = float(np.max(np.abs(eq.A @ x - eq.b), initial=0.0))
                return StepSolution(x, kept, res)
        raise WholeBodyError("dynamic step: the contact and friction constraints cannot be met")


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
