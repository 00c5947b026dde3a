"""The `Task` base class: one group of rows of the whole-body step (pink's ``Task`` shape).

A task owns rows of the constraint block of the KKT system (`jumpgen.wholebody.kkt`): its
Jacobian against Pinocchio's full velocity ``v`` (as in pink) and its commanded rate. The
solver maps all rows to the reduced rates ṡ at once (``J_v T``, `SagittalKinematics`).
`KKTSolver` hands each task views into its preallocated buffers once (`Task.attach`), so
`compute_jacobian` and `compute_error` write in place and return small containers over those
views: a step allocates nothing, whatever the number of tasks; the views are valid until the
next call.
"""

from __future__ import annotations

import abc
import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.kinematics import SagittalKinematics


class Level(enum.Enum):
    """Priority level of a task: which damping ``λ²`` its rows get in the KKT system.

    Tasks are listed from the highest level down (`jumpgen.wholebody.tasks.GROUND_TASKS`); a
    task's level is an argument of its constructor.
    """

    #: Met exactly (λ² = 0); eliminated through the base rates (Eq. 6).
    HARD = "hard"
    #: The COM rows: damped least squares near a singularity (``RowDamping.com``).
    COM = "com"
    #: In the null space of the COM task: damped more (``RowDamping.secondary``).
    SECONDARY = "secondary"


@dataclass(frozen=True, slots=True)
class TaskBlock:
    """A task's rows in the KKT system (views; written in place).

    Attributes:
        jacobian: Its rows against the full velocity ``v``, (dim, nv).
        rate_target: Its commanded task rates, (dim,).
    """

    jacobian: np.ndarray
    rate_target: np.ndarray


@dataclass(frozen=True, slots=True)
class TaskJacobian:
    """Rows of a task against Pinocchio's full velocity.

    Attributes:
        rows: ``J_v`` with task rate ``= J_v @ v``, (dim, nv).
    """

    rows: np.ndarray


@dataclass(frozen=True, slots=True)
class TaskError:
    """Error and commanded rate of a task at one step.

    A task may return the same container (over its buffers) at every step while its weight
    stays: the solver looks at the weight of a new container only.

    Attributes:
        error: Task value minus its reference, (dim,) in the task's units; empty when the
            task has no position of its own (angular momentum).
        rate_target: Commanded task rate: reference rate ``- gain · error``, (dim,).
        weight: 1: rows held; 0: rows off (decoupled); in between: fading (``FADE_SCALE``).
    """

    error: np.ndarray
    rate_target: np.ndarray
    weight: float = 1.0


class Task(abc.ABC):
    """Rows of the whole-body step: a Jacobian against ``v`` and a commanded rate (pink's shape).

    A task is built with its priority, cost and gain; the ground stepper gives it its target
    at every step (the subclass's ``set_target``, from the reference samples). `KKTSolver`
    attaches its rows once (`attach`); then `compute_jacobian` and `compute_error` write
    them in place. A task whose Jacobian does not depend on the state sets
    ``constant_jacobian``: the solver writes it once. A task without an error term, whose
    commanded rate is its target as `set_target` writes it, sets ``error_free``: the solver
    then calls `compute_error` once, not at every step.

    Args:
        level: Priority level: which damping ``λ²`` its rows get (`Level`).
        cost: Weight of its rows: their damping is divided by it (1: the level's own; the
            hard rows are exact whatever the cost) [-].
        gain_1_s: Feedback gain on the task's error [1/s] (0 for a task without a position).

    Attributes:
        name: Key of the task's rows in `jumpgen.wholebody.tasks.TASK_ROWS`.
        dim: Number of rows.
        constant_jacobian: Whether `compute_jacobian` is the same at every state.
        error_free: Whether `compute_error` returns the same empty error at every step.
        level: As given.
        cost: As given.
        gain_1_s: As given.
    """

    name: ClassVar[str]
    dim: ClassVar[int]
    constant_jacobian: ClassVar[bool] = False
    error_free: ClassVar[bool] = False

    def __init__(self, level: Level, cost: float = 1.0, gain_1_s: float = 0.0) -> None:
        if not cost > 0.0:
            raise WholeBodyError(f"task {self.name}: cost must be > 0, got {cost}")
        self.level, self.cost, self.gain_1_s = level, cost, gain_1_s

    @abc.abstractmethod
    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` (the task's rows in the KKT system) from now on."""

    @abc.abstractmethod
    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """Write the rows against ``v`` at ``kin.state`` into the task's block; return them."""

    @abc.abstractmethod
    def compute_error(self, kin: SagittalKinematics) -> TaskError:
        """Write the commanded rate (at the current target) into the block; return the error."""


def row_slices(tasks: Sequence[Task] | Sequence[type[Task]]) -> dict[str, slice]:
    """Rows of each task (by name) when the tasks (or task types) are stacked in this order."""
    out, start = {}, 0
    for task in tasks:
        out[task.name] = slice(start, start + task.dim)
        start += task.dim
    return out


def level_rows(tasks: Sequence[Task], level: Level) -> slice:
    """The rows of the tasks at ``level`` (contiguous: tasks are listed by level)."""
    rows = [r for t, r in zip(tasks, row_slices(tasks).values(), strict=True) if t.level is level]
    return slice(rows[0].start, rows[-1].stop) if rows else slice(0, 0)
