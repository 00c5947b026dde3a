"""The whole-body step of §II-F: tasks and limits assembled into one KKT system, once.

When the hard rows (toe, L_y), the COM rows and the secondary rows (arm, foot pitch) can all
be met, the prioritised solution of Eqs. 6-10 (the reference oracle in
``tests/wholebody/prioritised_oracle.py``) is the rate vector of minimum joint-rate norm
``‖θ̇‖`` that meets every row (with ``wholebody.joint_weights`` the weighted norm
``θ̇ᵀ W θ̇``, the weight matrix the paper names as future work). That is one
equality-constrained least-norm problem, solved with one KKT system::

    [ W   Jᵀ ] [ṡ]   [0]
    [ J  -D  ] [λ] = [ṙ]

with ``W = diag(0, 0, 0, w_shoulder, …, w_ankle)`` (base rates are not penalised; the joint
weights are 1 by default), ``J = J_v T`` the task Jacobian (every task's rows against the full
velocity, stacked in `GROUND_TASKS` order, mapped to ṡ by the velocity map ``T``), ``ṙ``
the commanded task rates and ``D`` the damping of each row by the task's `Level`
(`RowDamping`): 0 for the hard rows, ``λ²_COM`` on the COM rows (damped least
squares near a singularity, knee straight) and ``λ²_sec > λ²_COM`` on the secondary rows, so
near a singularity the COM keeps precedence over the arm and foot, as in the paper.

`KKTSolver` allocates the matrix and ``J_v`` once and hands every task views of its rows
(`TaskBlock`); a step is the tasks writing their rows in place, one product ``J_v T``, one
LAPACK solve and, only when a limit is crossed, the bounded solve (`KKTSolver.solve_bounded`).
The step runs at every sample, so it calls the tasks' and limits' bound methods from lists
made once and looks at a task's weight only when its error container is a new one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack
from scipy.optimize import lsq_linear

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import BASE, JOINT_PART, N_STATE
from jumpgen.wholebody.limits import Limit
from jumpgen.wholebody.tasks import (
    GROUND_TASKS,
    Level,
    Task,
    TaskBlock,
    TaskError,
    TaskSetup,
    level_rows,
    row_slices,
)

#: ``λ²_sec = SECONDARY_DAMPING_RATIO · λ²_COM + SECONDARY_DAMPING_FLOOR``: the secondary
#: rows give way before the COM rows near a singularity.
SECONDARY_DAMPING_RATIO = 10.0
#: Keeps the secondary rows damped (and the KKT matrix regular when two of them coincide)
#: when ``wholebody.damping`` is 0 [-].
SECONDARY_DAMPING_FLOOR = 1e-9
#: Damping added to a fading row at weight 1/2: a rate error of 1 (task unit/s) then weighs
#: as much as 1 rad/s of joint rate.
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


@dataclass(frozen=True)
class RowDamping:
    """Damping ``λ²`` of the task rows by priority level (hard rows: 0).

    Attributes:
        com: On the COM rows [m²/rad²].
        secondary: On the secondary rows (arm, foot pitch) [-].
    """

    com: float
    secondary: float

    @classmethod
    def from_com(cls, com: float) -> RowDamping:
        """The damping of the resolution for ``λ²_COM = com`` (``wholebody.damping``)."""
        return cls(com, SECONDARY_DAMPING_RATIO * com + SECONDARY_DAMPING_FLOOR)

    def of(self, level: Level) -> float:
        """``λ²`` of the rows at ``level``."""
        if level is Level.HARD:
            return 0.0
        return self.com if level is Level.COM else self.secondary

    @property
    def bounded_com(self) -> float:
        """``λ²`` of the COM rows in a bounded step (at least `BOUNDED_MIN_DAMPING`)."""
        return max(self.com, BOUNDED_MIN_DAMPING)


class StepSolution(NamedTuple):
    """Rates of one step and the roles held at a bound.

    Attributes:
        rates: ṡ, shape (9,).
        bounded: Whether the bounded problem was solved (a limit was crossed).
        active: Roles (0-5: shoulder, elbow, trunk, hip, knee, ankle) held at a bound.
    """

    rates: np.ndarray
    bounded: bool = False
    active: tuple[int, ...] = ()


#: A `StepSolution` from a tuple of its fields (`_make`: cheaper than the constructor).
_step_solution = StepSolution._make


class KKTSolver:
    """The KKT system of the ground step, assembled once from tasks and limits.

    Args:
        setup: What the tasks are built from.
        damping: Row damping by level.
        joint_weights: ``W`` of the minimised ``θ̇ᵀ W θ̇`` per role (shoulder … ankle); all 1
            is the paper's minimum norm.
        task_types: The tasks, from the highest level down (default: `GROUND_TASKS`).
        limits: Limits on the role rates (empty: unbounded steps).

    Attributes:
        tasks: The tasks, in row order.
        errors: The last `TaskError` of every task (after `update`).
        task_jacobian: The stacked task rows against ṡ, (n_rows, 9) (a view into the matrix).
        velocity_jacobian: The stacked task rows against ``v``, ``J_v`` (n_rows, nv).
        rate_target: The stacked commanded task rates, (n_rows,) (a view).

    Raises:
        WholeBodyError: When the tasks are not listed by level or their hard rows do not match
            the base coordinates (Eq. 6 needs a square base block).
    """

    def __init__(
        self,
        setup: TaskSetup,
        damping: RowDamping,
        joint_weights: Sequence[float] = (1.0,) * 6,
        task_types: Sequence[type[Task]] = GROUND_TASKS,
        limits: Sequence[Limit] = (),
    ) -> None:
        _check_task_order(task_types)
        self.damping, self.joint_weights = damping, tuple(joint_weights)
        self._hard = level_rows(task_types, Level.HARD)
        rows = list(row_slices(task_types).values())
        n_rows = sum(t.dim for t in task_types)
        n = N_STATE
        # Fortran order: LAPACK's own layout, so dgesv copies K without transposing it
        K = np.zeros((n + n_rows, n + n_rows), order="F")
        K[JOINT_PART, JOINT_PART] = np.diag(self.joint_weights)
        self._K, self._rhs = K, np.zeros(n + n_rows)
        self.task_jacobian, self.rate_target = K[n:, :n], self._rhs[n:]
        # the transposed block and its source, as views made once (slicing costs per step)
        self._jacobian_block_t, self._task_jacobian_t = K[:n, n:], self.task_jacobian.T
        self.velocity_jacobian = J_v = np.zeros((n_rows, setup.problem.model.nv))
        self._mapped = np.zeros((n_rows, n))  # J_v T when the caller keeps no copy of it
        self._diag = [np.arange(n + r.start, n + r.stop) for r in rows]
        self._levels = [t.level for t in task_types]
        for diag, level in zip(self._diag, self._levels, strict=True):
            K[diag, diag] = -damping.of(level)
        self.tasks: list[Task] = [
            t.build(setup, TaskBlock(J_v[r], self.rate_target[r]))
            for t, r in zip(task_types, rows, strict=True)
        ]
        self._rows = rows
        self._constant_rows = [
            J_v[r].copy() if t.constant_jacobian else None
            for t, r in zip(task_types, rows, strict=True)
        ]
        self._dynamic = [(i, t) for i, t in enumerate(self.tasks) if not t.constant_jacobian]
        self._weights = [1.0] * len(task_types)
        self.errors: list[TaskError | None] = [None] * len(task_types)
        # bound methods, listed once: a step then runs no attribute look-ups per task
        self._compute_errors = [(i, t.compute_error) for i, t in enumerate(self.tasks)]
        self._compute_jacobians = [t.compute_jacobian for _, t in self._dynamic]
        self._limits = tuple(limits)
        self._limit_checks = [limit.is_satisfied for limit in self._limits]
        self._x = np.zeros(n + n_rows)

    def set_weight(self, i: int, weight: float) -> None:
        """Hold task ``i`` with ``weight`` in [0, 1]: 0 decouples its rows (target ignored).

        At 0 < w ≤ 1 the damping of its rows becomes ``λ²_level + (1 - w) / w · FADE_SCALE``:
        the rows fade out continuously as w → 0 (and are the level's rows at w = 1).
        """
        K, J_v, r, diag = self._K, self.velocity_jacobian, self._rows[i], self._diag[i]
        was_on = self._weights[i] > 0.0
        if weight <= 0.0:
            J_v[r] = 0.0
            K[diag, diag] = -1.0
        else:
            const = self._constant_rows[i]
            if not was_on and const is not None:
                J_v[r] = const
            w = min(max(weight, 1e-9), 1.0)
            K[diag, diag] = -(self.damping.of(self._levels[i]) + (1.0 - w) / w * FADE_SCALE)
        self._weights[i] = weight
        # a decoupled task's rows stay zero: its Jacobian is not computed
        self._compute_jacobians = [
            t.compute_jacobian for j, t in self._dynamic if self._weights[j] > 0.0
        ]

    def update(self, kin: SagittalKinematics, k: int, out: np.ndarray | None = None) -> None:
        """Write every task's rows and commanded rates at sample ``k`` and state ``kin``.

        Args:
            kin: The kinematics at the state of the step.
            k: The sample.
            out: Also receives the rows against ṡ (C-contiguous, (n_rows, 9)), e.g. the
                caller's record of the step (saves a copy of `task_jacobian`).
        """
        errors, weights = self.errors, self._weights
        for i, compute_error in self._compute_errors:
            err = compute_error(kin, k)
            if err is not errors[i]:  # a task returns a new container only on a change
                errors[i] = err
                if err.weight != weights[i]:
                    self.set_weight(i, err.weight)
        for compute_jacobian in self._compute_jacobians:
            compute_jacobian(kin)
        mapped = self._mapped if out is None else out  # `map_jacobian`, inline
        np.dot(self.velocity_jacobian, kin.velocity_map, out=mapped)
        self.task_jacobian[...] = mapped

    def map_jacobian(self, kin: SagittalKinematics) -> None:
        """``task_jacobian = J_v T``: the rows against ``v`` mapped to ṡ (done by `update`)."""
        # np.dot into a contiguous buffer: BLAS without matmul's ufunc overhead
        np.dot(self.velocity_jacobian, kin.velocity_map, out=self._mapped)
        self.task_jacobian[...] = self._mapped

    def solve(self) -> np.ndarray:
        """ṡ meeting the rows and targets of `task_jacobian` / `rate_target` (no limits).

        A decoupled row's target is ignored (its multiplier is 0 when its target is 0).

        Raises:
            WholeBodyError: When the KKT matrix is singular.
        """
        self._jacobian_block_t[...] = self._task_jacobian_t  # K is symmetric
        # LAPACK's dgesv directly: numpy's `solve` costs twice as much here
        _, _, x, info = lapack.dgesv(self._K, self._rhs)
        if info != 0:
            raise WholeBodyError(f"singular whole-body step (LAPACK dgesv info = {info})")
        self._x = x
        rates: np.ndarray = x[:N_STATE]
        return rates

    def step(self, kin: SagittalKinematics, k: int, out: np.ndarray | None = None) -> StepSolution:
        """Step ``k``: `update`, `solve`, then `solve_bounded` if a limit is crossed.

        Args:
            kin: The kinematics at the state of the step.
            k: The sample.
            out: Also receives the rows against ṡ; see `update`.
        """
        self.update(kin, k, out)
        rates = self.solve()
        if self._limit_checks:
            rl = rates.tolist()
            for is_satisfied in self._limit_checks:
                if not is_satisfied(kin, rl):
                    return self._solve_limited(kin)
        return _step_solution((rates, False, ()))

    def _solve_limited(self, kin: SagittalKinematics) -> StepSolution:
        """`solve_bounded` within the intersection of every limit's bounds at ``kin``."""
        bounds = [limit.compute_qp_inequalities(kin) for limit in self._limits]
        lo = bounds[0].lower
        hi = bounds[0].upper
        for b in bounds[1:]:
            lo, hi = np.maximum(lo, b.lower), np.minimum(hi, b.upper)
        return self.solve_bounded(lo, hi)

    def solve_bounded(self, lo: np.ndarray, hi: np.ndarray) -> StepSolution:
        """The problem of the last `solve` with the six role rates kept in ``[lo, hi]`` [rad/s].

        With the hard rows eliminated through the base rates (the 3×3 base block is invertible
        on the ground), it is a bounded linear least-squares problem in ``θ̇``: ``θ̇ᵀ W θ̇``
        plus each damped row's squared residual over its damping (at least
        `BOUNDED_MIN_DAMPING`). It is solved exactly by `scipy.optimize.lsq_linear`
        (bounded-variable least squares); the COM and secondary rows give way, the hard rows
        stay exact.
        """
        x = self._bounded_lsq(lo, hi)
        r = x[JOINT_PART]
        at = (r >= hi - ACTIVE_TOL) | (r <= lo + ACTIVE_TOL)
        return StepSolution(x, True, tuple(int(j) for j in np.nonzero(at)[0]))

    def _bounded_lsq(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Bounded least squares in θ̇ after eliminating the hard rows (see `solve_bounded`)."""
        n = N_STATE
        A, rhs = self._K[n:, :n], self._rhs[n:]
        damping = -np.diag(self._K[n:, n:])
        hard = np.arange(self._hard.start, self._hard.stop)
        soft = np.array([i for i in range(self._hard.stop, len(A)) if A[i].any()])
        B_inv = np.linalg.inv(A[hard, BASE])
        c0, C = B_inv @ rhs[hard], -B_inv @ A[hard, JOINT_PART]  # base rates = c0 + C θ̇
        w = 1.0 / np.sqrt(np.maximum(damping[soft], BOUNDED_MIN_DAMPING))[:, None]
        G = A[soft, BASE] @ C + A[soft, JOINT_PART]
        h = rhs[soft] - A[soft, BASE] @ c0
        lhs = np.vstack((np.diag(np.sqrt(self.joint_weights)), w * G))
        rhs_ls = np.concatenate((np.zeros(len(self.joint_weights)), w[:, 0] * h))
        res = lsq_linear(lhs, rhs_ls, (lo, hi), method="bvls")  # exact active set, small: fast
        if not res.success:
            raise WholeBodyError(f"bounded whole-body step failed: {res.message}")
        theta = np.clip(res.x, lo, hi)
        return np.concatenate((c0 + C @ theta, theta))


def _check_task_order(task_types: Sequence[type[Task]]) -> None:
    """Raise `WholeBodyError` unless the tasks are listed by level with 3 hard rows."""
    order = list(Level)
    ranks = [order.index(t.level) for t in task_types]
    if ranks != sorted(ranks):
        raise WholeBodyError("whole-body tasks must be listed from the highest level down")
    hard = level_rows(task_types, Level.HARD)
    if hard.stop - hard.start != BASE.stop - BASE.start:
        raise WholeBodyError(
            f"the hard task rows ({hard.stop - hard.start}) must match the base coordinates (3)"
        )
