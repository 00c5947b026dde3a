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
    scale = [np.sqrt(2.0 * row.cost) for row in rows]
    J = np.vstack([w * row.J for w, row in zip(scale, rows, strict=True)])
    r = np.concatenate([w * row.r for w, row in zip(scale, rows, strict=True)])
    H = J.T @ J
    H[np.diag_indices(n_x)] += 2.0 * regularisation
    return H, -(J.T @ r)


def null_space(eq: Equality, n_x: int) -> tuple[np.ndarray, np.ndarray]:
    """``(x_0, Z)``: the minimum-norm solution of ``A x = b`` and an orthonormal basis of ``ker A``.

    A QR factorisation of ``Aᵀ`` with column pivoting (LAPACK ``dgeqp3``, called directly: the
    wrapper's checks cost more than the factorisation at this size) reveals the rank: the
    dependent rows are left out (`RANK_TOL`).
    """
    m = len(eq.b)
    if m == 0:
        return np.zeros(n_x), np.eye(n_x)
    qr, perm, tau, _, _ = _GEQP3(np.array(eq.A.T, order="F"))
    perm = perm - 1  # LAPACK's pivots count from 1
    d = np.abs(np.diag(qr[:m, :m]))
    rank = int(np.sum(d > RANK_TOL * d[0]))
    full = np.zeros((n_x, n_x), order="F")
    full[:, :m] = qr
    Q, _, _ = _ORGQR(full, tau)
    # Aᵀ P = Q R: the first `rank` pivoted rows of A span its row space; Rᵀ y = b_P
    y, _ = _TRTRS(qr[:rank, :rank], eq.b[perm[:rank]], trans=1)
    return Q[:, :rank] @ y, Q[:, rank:]


def _solve_reduced(
    H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, n_soft: int
) -> np.ndarray | None:
    """DAQP on ``y``; the last ``n_soft`` rows of ``G`` get slacks ``σ ≥ 0`` (`SLACK_WEIGHT`)."""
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
    y, _, exitflag, _ = daqp.solve(
        H,
        g,
        G,
        h,
        np.full(len(h), -INFINITY),
        primal_tol=PRIMAL_TOL,
        dual_tol=DUAL_TOL,
        iter_limit=ITERATION_LIMIT,
    )
    return np.asarray(y)[:n] if exitflag == 1 else None


def solve_step(
    rows: Sequence[CostRows],
    eq: Equality,
    tiers: Sequence[Constraint],
    regularisation: np.ndarray,
) -> StepSolution:
    """Solve one step; while infeasible, the inequality ``tiers`` turn soft from the last.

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
    n_x = len(regularisation)
    H, g = cost_matrices(rows, n_x, regularisation)
    x0, Z = null_space(eq, n_x)
    Hy = Z.T @ H @ Z
    Hy = 0.5 * (Hy + Hy.T)
    gy = Z.T @ (H @ x0 + g)
    c = Constraint.stack(list(tiers))
    Gy, hy = c.G @ Z, c.h - c.G @ x0
    for kept in range(len(tiers), 0, -1):
        n_soft = sum(len(t.h) for t in tiers[kept:])
        y = _solve_reduced(Hy, gy, Gy, hy, n_soft)
        if y is not None:
            x = x0 + Z @ y
            res = float(np.max(np.abs(eq.A @ x - eq.b), initial=0.0))
            return StepSolution(x, kept, res)
    raise WholeBodyError("dynamic step: the contact and friction constraints cannot be met")
