"""Fast single-solve form of the resolution of §II-F, used at every step.

When the primary rows (toe, L_y, COM) and the secondary rows (arm, foot pitch) can all be met,
the prioritised solution of Eqs. 6-10 (`jumpgen.wholebody.solver.solve_rates`) is the rate
vector of minimum joint-rate norm ``‖θ̇‖`` that meets every row (with
``wholebody.joint_weights`` the weighted norm ``θ̇ᵀ W θ̇``, the weight matrix the paper
names as future work). That is one equality-constrained
least-norm problem, solved with one KKT system::

    [ W   Aᵀ ] [ṡ]   [0]
    [ A  -D  ] [λ] = [b]

with ``W = diag(0, 0, 0, w_shoulder, …, w_ankle)`` (base rates are not penalised; the joint
weights are 1 by default) and ``D`` the damping of
each row: 0 for the hard toe and angular-momentum rows, ``λ²_COM`` on the COM rows (damped
least squares near a singularity, knee straight) and ``λ²_sec > λ²_COM`` on the secondary rows,
so near a singularity the COM keeps precedence over the arm and foot, as in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import lapack
from scipy.optimize import lsq_linear

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.sagittal import N_STATE

#: Rows: toe x, toe z, L_y, COM x, COM z, shoulder, elbow, foot pitch.
N_ROWS = 8
#: Row of the foot-pitch task in the constraint block.
FOOT_ROW = 7
#: Damping of the foot row at weight 1/2: a pitch-rate error of 1 rad/s then weighs as much
#: as 1 rad/s of joint rate.
FADE_SCALE = 1.0
#: A rate counts as over its bound beyond this [rad/s].
BOUND_TOL = 1e-9
#: A rate this close to a bound counts as held there [rad/s].
ACTIVE_TOL = 1e-7
#: Smallest damping of the soft rows in the bounded problem. There the COM rows cannot all be
#: met anyway; with their own λ² = 1e-6 the active set alternated between vertices from one
#: step to the next (per-step rate jumps up to 30 rad/s), with 1e-4 (a COM velocity error of
#: 1 cm/s weighs as much as 1 rad/s of joint rate) the rates stay smooth (jumps ≤ 1.4 rad/s).
BOUNDED_MIN_DAMPING = 1e-4


@dataclass
class KKTSolver:
    """Pre-assembled KKT system; only the Jacobian block and the targets change per step.

    Args:
        damping_com: ``λ²`` on the COM rows [m²/rad²].
        damping_secondary: ``λ²`` on the arm and foot rows [-].
        arm_cols: Reduced-state columns of the shoulder and elbow roles.
        foot_row: Foot pitch rate against ṡ (Eq. 10: base pitch + hip + knee + ankle), (9,).
        joint_weights: ``W`` of the minimised ``θ̇ᵀ W θ̇`` per role (shoulder … ankle); all 1
            is the paper's minimum norm.
    """

    damping_com: float
    damping_secondary: float
    arm_cols: tuple[int, int] = (3, 4)
    foot_row: np.ndarray = field(default_factory=lambda: np.array([0, 0, 1, 0, 0, 0, 1, 1, 1.0]))
    joint_weights: tuple[float, ...] = (1.0,) * 6
    K: np.ndarray = field(init=False)
    rhs: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n = N_STATE + N_ROWS
        K = np.zeros((n, n))
        K[np.arange(3, N_STATE), np.arange(3, N_STATE)] = self.joint_weights
        rows = N_STATE + np.arange(N_ROWS)
        K[rows, rows] = -np.array([0, 0, 0] + [self.damping_com] * 2 + [self.damping_secondary] * 3)
        for r, c in zip((5, 6), self.arm_cols, strict=True):
            K[N_STATE + r, c] = K[c, N_STATE + r] = 1.0
        self.K, self.rhs = K, np.zeros(n)
        self.set_foot_active(True)

    def set_foot_active(self, active: bool) -> None:
        """Switch the foot-pitch row on (task held) or off (foot free, row decoupled)."""
        r = N_STATE + FOOT_ROW
        row = self.foot_row if active else np.zeros(N_STATE)
        self.K[r, :N_STATE] = row
        self.K[:N_STATE, r] = row
        self.K[r, r] = -self.damping_secondary if active else -1.0

    def set_foot_weight(self, weight: float) -> None:
        """Hold the (active) foot row with ``weight`` in (0, 1].

        Its damping becomes ``λ²_sec + (1 - w) / w · FADE_SCALE``: the row fades out
        continuously as w → 0 (and is `λ²_sec`, the hard secondary row, at w = 1).
        """
        w = min(max(weight, 1e-9), 1.0)
        self.K[N_STATE + FOOT_ROW, N_STATE + FOOT_ROW] = -(
            self.damping_secondary + (1.0 - w) / w * FADE_SCALE
        )

    def solve(self, M: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Return ṡ for primary rows ``M`` (5, 9) and all targets ``b`` (8,).

        An inactive foot row's target is ignored (its multiplier is 0 when its target is 0).
        """
        K = self.K
        K[N_STATE : N_STATE + 5, :N_STATE] = M
        K[:N_STATE, N_STATE : N_STATE + 5] = M.T
        self.rhs[N_STATE:] = b
        x, info = _solve(K, self.rhs)
        if info != 0:
            raise WholeBodyError(f"singular whole-body step (LAPACK dgesv info = {info})")
        return x[:N_STATE]

    def solve_bounded(
        self, M: np.ndarray, b: np.ndarray, lo: np.ndarray, hi: np.ndarray
    ) -> BoundedSolution:
        """`solve` with the six role rates kept in ``[lo, hi]`` [rad/s].

        When the unbounded solution is within the bounds it is returned as is (one LAPACK
        call). Otherwise the same problem, with the hard toe and angular-momentum rows
        eliminated through the base rates (the 3×3 base block is invertible on the ground),
        is a bounded linear least-squares problem in ``θ̇``: ``θ̇ᵀ W θ̇`` plus each damped row's
        squared residual over its damping (at least `BOUNDED_MIN_DAMPING`). It is solved
        exactly by `scipy.optimize.lsq_linear` (bounded-variable least squares); the COM and
        secondary rows give way, the toe and angular momentum stay exact.
        """
        x = self.solve(M, b)
        r = x[3:N_STATE]
        if np.all(r <= hi + BOUND_TOL) and np.all(r >= lo - BOUND_TOL):
            return BoundedSolution(x, ())
        return self.resolve_bounded(lo, hi)

    def resolve_bounded(self, lo: np.ndarray, hi: np.ndarray) -> BoundedSolution:
        """The bounded problem of `solve_bounded` for the rows and targets of the last `solve`.

        For callers that have checked the unbounded solution themselves.
        """
        x = self._bounded_lsq(lo, hi)
        r = x[3:N_STATE]
        at = (r >= hi - ACTIVE_TOL) | (r <= lo + ACTIVE_TOL)
        return BoundedSolution(x, tuple(int(j) for j in np.nonzero(at)[0]))

    def _bounded_lsq(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Bounded least squares in θ̇ after eliminating the hard rows (see `solve_bounded`)."""
        n = N_STATE
        A, rhs = self.K[n:, :n], self.rhs[n:]
        damping = -np.diag(self.K[n:, n:])
        hard = np.arange(3)
        soft = np.array([i for i in range(3, N_ROWS) if A[i].any()])
        B_inv = np.linalg.inv(A[hard, :3])
        c0, C = B_inv @ rhs[hard], -B_inv @ A[hard, 3:]  # base rates = c0 + C θ̇
        w = 1.0 / np.sqrt(np.maximum(damping[soft], BOUNDED_MIN_DAMPING))[:, None]
        G = A[soft, :3] @ C + A[soft, 3:]
        h = rhs[soft] - A[soft, :3] @ c0
        lhs = np.vstack((np.diag(np.sqrt(self.joint_weights)), w * G))
        rhs_ls = np.concatenate((np.zeros(N_STATE - 3), w[:, 0] * h))
        res = lsq_linear(lhs, rhs_ls, (lo, hi), method="bvls")  # exact active set, small: fast
        if not res.success:
            raise WholeBodyError(f"bounded whole-body step failed: {res.message}")
        theta = np.clip(res.x, lo, hi)
        return np.concatenate((c0 + C @ theta, theta))


@dataclass(frozen=True)
class BoundedSolution:
    """Result of `KKTSolver.solve_bounded`.

    Attributes:
        rates: ṡ, shape (9,).
        active: Roles (0-5: shoulder, elbow, trunk, hip, knee, ankle) held at a bound.
    """

    rates: np.ndarray
    active: tuple[int, ...]


def _solve(K: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, int]:
    """LU solve with LAPACK's dgesv directly (numpy's `solve` costs twice as much here)."""
    _, _, x, info = lapack.dgesv(K, rhs)
    return x, int(info)
