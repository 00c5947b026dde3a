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
velocity, stacked in the tasks' order, `GROUND_TASKS`, mapped to ṡ by the velocity map ``T``),
``ṙ`` the commanded task rates and ``D`` the damping of each row by the task's `Level`
(`RowDamping`, divided by the task's cost): 0 for the hard rows, ``λ²_COM`` on the COM rows
(damped least squares near a singularity, knee straight) and ``λ²_sec > λ²_COM`` on the
secondary rows, so near a singularity the COM keeps precedence over the arm and foot, as in
the paper.

`KKTSolver` allocates the matrix and ``J_v`` once and hands every task views of its rows
(`TaskBlock`); a step is the tasks writing their rows in place, one product ``J_v T``, one
LAPACK solve and, only when a limit is crossed, one QP: the same problem with every limit's
rows ``G ṡ ≤ h`` (`KKTSolver.solve_constrained`, DAQP).
The step runs at every sample, so it calls the tasks' and limits' bound methods from lists
made once and looks at a task's weight only when its error container is a new one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import daqp
import numpy as np
from scipy.linalg import lapack

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import BASE, JOINT_PART, N_STATE
from jumpgen.wholebody.limits import Constraint, Limit
from jumpgen.wholebody.tasks import Level, Task, TaskBlock, TaskError, level_rows, row_slices

#: ``λ²_sec = SECONDARY_DAMPING_RATIO · λ²_COM + SECONDARY_DAMPING_FLOOR``: the secondary
#: rows give way before the COM rows near a singularity.
SECONDARY_DAMPING_RATIO = 10.0
#: Keeps the secondary rows damped (and the KKT matrix regular when two of them coincide)
#: when ``wholebody.damping`` is 0 [-].
SECONDARY_DAMPING_FLOOR = 1e-9
#: Damping added to a fading row at weight 1/2: a rate error of 1 (task unit/s) then weighs
#: as much as 1 rad/s of joint rate.
FADE_SCALE = 1.0
#: A limit row this close to its bound counts as held there (rad/s for the rate bounds).
ACTIVE_TOL = 1e-7
#: Smallest damping of the soft rows in the bounded problem. There the COM rows cannot all be
#: met anyway; with their own λ² = 1e-6 the active set alternated between vertices from one
#: step to the next (per-step rate jumps up to 30 rad/s), with 1e-4 (a COM velocity error of
#: 1 cm/s weighs as much as 1 rad/s of joint rate) the rates stay smooth (jumps ≤ 1.4 rad/s).
BOUNDED_MIN_DAMPING = 1e-4
#: DAQP's feasibility tolerance in the constrained step (``primal_tol``). At its default
#: (1e-6) a bound may be crossed by up to that much; at 1e-12 no bound of the limited steps
#: of `make run` and of the G1 run is crossed (measured: 0, against up to 4e-13 at the
#: default), and their rates agree with the exact bounded least squares used before (scipy
#: BVLS) to 2.5e-11 rad/s (benchmarks/bench_qp_solvers.py, docs/method.md).
QP_PRIMAL_TOL = 1e-12
#: DAQP's optimality tolerance in the constrained step (``dual_tol``).
QP_DUAL_TOL = 1e-12
#: What DAQP reads as an absent lower bound of a row.
QP_INFINITY = 1e30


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
        """``λ²`` of the COM rows in a constrained step (at least `BOUNDED_MIN_DAMPING`)."""
        return max(self.com, BOUNDED_MIN_DAMPING)


class StepSolution(NamedTuple):
    """Rates of one step and the roles held at a limit.

    Attributes:
        rates: ṡ, shape (9,).
        bounded: Whether the constrained QP was solved (a limit was crossed).
        active: Roles (0-5: shoulder, elbow, trunk, hip, knee, ankle) with a nonzero
            coefficient in a limit row that holds (for the rate bounds: the role at its bound).
    """

    rates: np.ndarray
    bounded: bool = False
    active: tuple[int, ...] = ()


#: A `StepSolution` from a tuple of its fields (`_make`: cheaper than the constructor).
_step_solution = StepSolution._make


class KKTSolver:
    """The KKT system of the ground step, assembled once from tasks and limits.

    Args:
        tasks: The tasks, from the highest level down (each attached to its rows here).
        nv: Size of Pinocchio's velocity ``v`` (the columns of the tasks' rows).
        damping: Row damping by level.
        joint_weights: ``W`` of the minimised ``θ̇ᵀ W θ̇`` per role (shoulder … ankle); all 1
            is the paper's minimum norm.
        limits: Limits of the step, each giving rows ``G ṡ ≤ h`` (empty: unconstrained steps).

    Attributes:
        tasks: The tasks, in row order.
        rows: Rows of each task by name.
        limits: The limits, as given.
        errors: The last `TaskError` of every task (after `update`; None for an `error_free`
            task: its error is never computed).
        task_jacobian: The stacked task rows against ṡ, (n_rows, 9) (a view into the matrix).
        velocity_jacobian: The stacked task rows against ``v``, ``J_v`` (n_rows, nv).
        rate_target: The stacked commanded task rates, (n_rows,) (a view).

    Raises:
        WholeBodyError: When the tasks are not listed by level or their hard rows do not match
            the base coordinates (Eq. 6 needs a square base block).
    """

    def __init__(
        self,
        tasks: Sequence[Task],
        nv: int,
        damping: RowDamping,
        joint_weights: Sequence[float] = (1.0,) * 6,
        limits: Sequence[Limit] = (),
    ) -> None:
        _check_task_order(tasks)
        self.damping, self.joint_weights = damping, tuple(joint_weights)
        self._hard = level_rows(tasks, Level.HARD)
        self.rows = row_slices(tasks)
        rows = list(self.rows.values())
        n_rows = sum(t.dim for t in tasks)
        n = N_STATE
        # Fortran order: LAPACK's own layout, so dgesv copies K without transposing it
        K = np.zeros((n + n_rows, n + n_rows), order="F")
        self._weight_matrix = np.diag(self.joint_weights)  # W, (6, 6)
        K[JOINT_PART, JOINT_PART] = self._weight_matrix
        self._K, self._rhs = K, np.zeros(n + n_rows)
        self.task_jacobian, self.rate_target = K[n:, :n], self._rhs[n:]
        # the transposed block and its source, as views made once (slicing costs per step)
        self._jacobian_block_t, self._task_jacobian_t = K[:n, n:], self.task_jacobian.T
        self.velocity_jacobian = J_v = np.zeros((n_rows, nv))
        self._mapped = np.zeros((n_rows, n))  # J_v T when the caller keeps no copy of it
        self._diag = [np.arange(n + r.start, n + r.stop) for r in rows]
        self._levels = [t.level for t in tasks]
        self._costs = [t.cost for t in tasks]
        for diag, level, cost in zip(self._diag, self._levels, self._costs, strict=True):
            K[diag, diag] = -damping.of(level) / cost
        self.tasks: list[Task] = list(tasks)
        for t, r in zip(self.tasks, rows, strict=True):
            t.attach(TaskBlock(J_v[r], self.rate_target[r]))
        self._rows = rows
        self._constant_rows = [
            J_v[r].copy() if t.constant_jacobian else None
            for t, r in zip(self.tasks, rows, strict=True)
        ]
        self._dynamic = [(i, t) for i, t in enumerate(self.tasks) if not t.constant_jacobian]
        self._weights = [1.0] * len(self.tasks)
        self.errors: list[TaskError | None] = [None] * len(self.tasks)
        # bound methods, listed once: a step then runs no attribute look-ups per task
        self._compute_errors = [
            (i, t.compute_error) for i, t in enumerate(self.tasks) if not t.error_free
        ]
        self._compute_jacobians = [t.compute_jacobian for _, t in self._dynamic]
        self.limits = tuple(limits)
        self._limit_checks = [limit.is_satisfied for limit in self.limits]

    def set_weight(self, i: int, weight: float) -> None:
        """Hold task ``i`` with ``weight`` in [0, 1]: 0 decouples its rows (target ignored).

        At 0 < w ≤ 1 the damping of its rows becomes ``(λ²_level + (1 - w) / w · FADE_SCALE) /
        cost``: the rows fade out continuously as w → 0 (and are the level's rows at w = 1).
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
            fade = (1.0 - w) / w * FADE_SCALE
            K[diag, diag] = -(self.damping.of(self._levels[i]) + fade) / self._costs[i]
        self._weights[i] = weight
        # a decoupled task's rows stay zero: its Jacobian is not computed
        self._compute_jacobians = [
            t.compute_jacobian for j, t in self._dynamic if self._weights[j] > 0.0
        ]

    def update(self, kin: SagittalKinematics, out: np.ndarray | None = None) -> None:
        """Write every task's rows and commanded rates (at its current target) at ``kin``.

        The rows against ``v`` are then mapped to ṡ: ``task_jacobian = J_v T``.

        Args:
            kin: The kinematics at the state of the step.
            out: Also receives the rows against ṡ (C-contiguous, (n_rows, 9)), e.g. the
                caller's record of the step (saves a copy of `task_jacobian`).
        """
        errors, weights = self.errors, self._weights
        for i, compute_error in self._compute_errors:
            err = compute_error(kin)
            if err is not errors[i]:  # a task returns a new container only on a change
                errors[i] = err
                if err.weight != weights[i]:
                    self.set_weight(i, err.weight)
        for compute_jacobian in self._compute_jacobians:
            compute_jacobian(kin)
        # np.dot into a contiguous buffer: BLAS without matmul's ufunc overhead
        mapped = self._mapped if out is None else out
        np.dot(self.velocity_jacobian, kin.velocity_map, out=mapped)
        self.task_jacobian[...] = mapped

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
        rates: np.ndarray = x[:N_STATE]
        return rates

    def step(self, kin: SagittalKinematics, out: np.ndarray | None = None) -> StepSolution:
        """One step at the tasks' targets: `update`, `solve`, `solve_constrained` if needed.

        The constrained QP runs only when the unconstrained rates break a limit.

        Args:
            kin: The kinematics at the state of the step.
            out: Also receives the rows against ṡ; see `update`.
        """
        self.update(kin, out)
        rates = self.solve()
        if self._limit_checks:
            rl = rates.tolist()
            for is_satisfied in self._limit_checks:
                if not is_satisfied(kin, rl):
                    return self._solve_limited(kin)
        return _step_solution((rates, False, ()))

    def _solve_limited(self, kin: SagittalKinematics) -> StepSolution:
        """`solve_constrained` within every limit's rows ``G ṡ ≤ h`` at ``kin``."""
        return self.solve_constrained(
            Constraint.stack([limit.compute_qp_inequalities(kin) for limit in self.limits])
        )

    def solve_constrained(self, constraint: Constraint) -> StepSolution:
        """The problem of the last `solve` with ``constraint.G @ ṡ ≤ constraint.h`` added.

        With the hard rows eliminated through the base rates (the 3×3 base block is invertible
        on the ground: ``ṡ_base = c0 + C θ̇``), it is a strictly convex QP in ``θ̇``:
        ``θ̇ᵀ W θ̇`` plus each damped row's squared residual over its damping (at least
        `BOUNDED_MIN_DAMPING`), subject to the constraint's rows mapped to ``θ̇``. DAQP (a
        dual active-set solver, `solve_reduced_qp`) solves it; the COM and secondary rows give
        way, the hard rows stay exact.

        Returns:
            The rates, with the roles of the rows that hold (within `ACTIVE_TOL`) as active.

        Raises:
            WholeBodyError: When the QP has no solution (the limits contradict each other).
        """
        qp = self.reduced_qp(constraint)
        theta = solve_reduced_qp(qp)
        x = np.concatenate((qp.base_offset + qp.base_map @ theta, theta))
        G = constraint.G
        held = G[G @ x >= constraint.h - ACTIVE_TOL][:, JOINT_PART]
        return StepSolution(x, True, tuple(int(j) for j in np.flatnonzero(held.any(axis=0))))

    def reduced_qp(self, constraint: Constraint) -> ReducedQP:
        """The QP of `solve_constrained` in θ̇, after the hard rows' elimination."""
        A, rhs, hard = self.task_jacobian, self.rate_target, self._hard
        damping = -self._K.diagonal()[N_STATE:]
        soft = hard.stop + np.flatnonzero(A[hard.stop :].any(axis=1))  # the rows switched on
        # the hard rows solved for the base rates: base = c0 + C θ̇ (LAPACK, as `solve`)
        _, _, x, info = lapack.dgesv(
            A[hard, BASE], np.column_stack((rhs[hard], A[hard, JOINT_PART]))
        )
        if info != 0:
            raise WholeBodyError(f"singular base block of the hard rows (dgesv info = {info})")
        c0, C = x[:, 0], -x[:, 1:]
        As = A[soft]
        w = 1.0 / np.sqrt(np.maximum(damping[soft], BOUNDED_MIN_DAMPING))
        M = w[:, None] * (As[:, BASE] @ C + As[:, JOINT_PART])  # weighted soft rows against θ̇
        m = w * (rhs[soft] - As[:, BASE] @ c0)
        G, h = constraint.G, constraint.h
        finite = np.isfinite(h)  # a row bounded by +inf never binds
        if not finite.all():
            G, h = G[finite], h[finite]
        return ReducedQP(
            M.T @ M + self._weight_matrix,
            -M.T @ m,
            G[:, BASE] @ C + G[:, JOINT_PART],
            h - G[:, BASE] @ c0,
            c0,
            C,
        )


@dataclass(frozen=True)
class ReducedQP:
    """A constrained step in the role rates: ``min ½ θ̇ᵀ H θ̇ + fᵀ θ̇`` s.t. ``G θ̇ ≤ h``.

    Attributes:
        H: Hessian ``Mᵀ M + W`` (M: the soft rows against θ̇, each over √damping), (6, 6).
        f: Linear term, (6,).
        G: The limits' rows against θ̇ (base columns eliminated), (m, 6).
        h: Their bounds, (m,).
        base_offset: ``c0`` of the base rates ``c0 + C θ̇`` (the hard rows solved), (3,).
        base_map: ``C``, (3, 6).
    """

    H: np.ndarray
    f: np.ndarray
    G: np.ndarray
    h: np.ndarray
    base_offset: np.ndarray
    base_map: np.ndarray


def solve_reduced_qp(qp: ReducedQP) -> np.ndarray:
    """θ̇ of ``qp`` by DAQP (`QP_PRIMAL_TOL`, `QP_DUAL_TOL`).

    Raises:
        WholeBodyError: When DAQP finds no optimum (the limits contradict each other).
    """
    theta, _, exitflag, _ = daqp.solve(
        qp.H,
        qp.f,
        qp.G,
        qp.h,
        np.full(len(qp.h), -QP_INFINITY),
        primal_tol=QP_PRIMAL_TOL,
        dual_tol=QP_DUAL_TOL,
    )
    if exitflag != 1:
        raise WholeBodyError(f"constrained whole-body step failed (DAQP exit flag {exitflag})")
    rates: np.ndarray = theta
    return rates


def _check_task_order(tasks: Sequence[Task]) -> None:
    """Raise `WholeBodyError` unless the tasks are listed by level with 3 hard rows."""
    order = list(Level)
    ranks = [order.index(t.level) for t in tasks]
    if ranks != sorted(ranks):
        raise WholeBodyError("whole-body tasks must be listed from the highest level down")
    hard = level_rows(tasks, Level.HARD)
    if hard.stop - hard.start != BASE.stop - BASE.start:
        raise WholeBodyError(
            f"the hard task rows ({hard.stop - hard.start}) must match the base coordinates (3)"
        )
