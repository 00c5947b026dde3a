"""Fast single-solve form of the resolution of §II-F, used at every step.

When the primary rows (toe, L_y, COM) and the secondary rows (arm, foot pitch) can all be met,
the prioritised solution of Eqs. 6-10 (`jumpgen.wholebody.solver.solve_rates`) is the rate
vector of minimum joint-rate norm ``‖θ̇‖`` that meets every row. That is one equality-constrained
least-norm problem, solved with one KKT system::

    [ W   Aᵀ ] [ṡ]   [0]
    [ A  -D  ] [λ] = [b]

with ``W = diag(0, 0, 0, 1, …, 1)`` (base rates are not penalised) and ``D`` the damping of
each row: 0 for the hard toe and angular-momentum rows, ``λ²_COM`` on the COM rows (damped
least squares near a singularity, knee straight) and ``λ²_sec > λ²_COM`` on the secondary rows,
so near a singularity the COM keeps precedence over the arm and foot, as in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import lapack

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.sagittal import N_STATE

#: Rows: toe x, toe z, L_y, COM x, COM z, shoulder, elbow, foot pitch.
N_ROWS = 8
#: Row of the foot-pitch task in the constraint block.
FOOT_ROW = 7


@dataclass
class KKTSolver:
    """Pre-assembled KKT system; only the Jacobian block and the targets change per step.

    Args:
        damping_com: ``λ²`` on the COM rows [m²/rad²].
        damping_secondary: ``λ²`` on the arm and foot rows [-].
        arm_cols: Reduced-state columns of the shoulder and elbow roles.
        foot_row: Foot pitch rate against ṡ (Eq. 10: base pitch + hip + knee + ankle), (9,).
    """

    damping_com: float
    damping_secondary: float
    arm_cols: tuple[int, int] = (3, 4)
    foot_row: np.ndarray = field(default_factory=lambda: np.array([0, 0, 1, 0, 0, 0, 1, 1, 1.0]))
    K: np.ndarray = field(init=False)
    rhs: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n = N_STATE + N_ROWS
        K = np.zeros((n, n))
        K[np.arange(3, N_STATE), np.arange(3, N_STATE)] = 1.0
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


def _solve(K: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, int]:
    """LU solve with LAPACK's dgesv directly (numpy's `solve` costs twice as much here)."""
    _, _, x, info = lapack.dgesv(K, rhs)
    return x, int(info)
