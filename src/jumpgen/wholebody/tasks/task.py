"""The `Task` base class: one group of rows of the whole-body step (pink's ``Task`` shape).

A task owns rows of the constraint block of the KKT system (`jumpgen.wholebody.kkt`): its
Jacobian against Pinocchio's full velocity ``v`` (as in pink) and its commanded rate. The
solver maps all rows to the reduced rates ṡ at once (``J_v T``, `SagittalKinematics`).
`KKTSolver` hands each task views into its preallocated buffers once (`TaskBlock`), so
`compute_jacobian` and `compute_error` write in place and return small containers over those
views: a step allocates nothing, whatever the number of tasks; the views are valid until the
next call.
"""

from __future__ import annotations

import abc
import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Self

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples


class Level(enum.Enum):
    """Priority level of a task: which damping ``λ²`` its rows get in the KKT system.

    Tasks are listed from the highest level down (`jumpgen.wholebody.tasks.GROUND_TASKS`).
    """

    #: Met exactly (λ² = 0); eliminated through the base rates (Eq. 6).
    HARD = "hard"
    #: The COM rows: damped least squares near a singularity (``RowDamping.com``).
    COM = "com"
    #: In the null space of the COM task: damped more (``RowDamping.secondary``).
    SECONDARY = "secondary"


@dataclass(frozen=True)
class TaskSetup:
    """What a task is built from.

    Attributes:
        problem: The static problem (robot facts, initial state).
        cfg: Configuration (gains, foot rule).
        refs: The references on the output time grid.
    """

    problem: WholeBodyProblem
    cfg: JumpgenConfig
    refs: ReferenceSamples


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
    """Rows of the whole-body step: a Jacobian against ``v`` and a commanded rate.

    Subclasses set the class attributes and implement `build`, `compute_jacobian` and
    `compute_error`. A task whose Jacobian does not depend on the state sets
    ``constant_jacobian``: the solver writes it once.

    Attributes:
        name: Key of the task's rows in `jumpgen.wholebody.tasks.TASK_ROWS`.
        dim: Number of rows.
        level: Priority level (its damping).
        constant_jacobian: Whether `compute_jacobian` is the same at every state.
    """

    name: ClassVar[str]
    dim: ClassVar[int]
    level: ClassVar[Level]
    constant_jacobian: ClassVar[bool] = False

    @classmethod
    @abc.abstractmethod
    def build(cls, setup: TaskSetup, block: TaskBlock) -> Self:
        """The task of ``setup``, writing into ``block``."""

    @abc.abstractmethod
    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """Write the rows against ``v`` at ``kin.state`` into the task's block; return them."""

    @abc.abstractmethod
    def compute_error(self, kin: SagittalKinematics, k: int) -> TaskError:
        """Write the commanded rate at sample ``k`` into the block; return it with the error."""


def row_slices(task_types: Sequence[type[Task]]) -> dict[str, slice]:
    """Rows of each task (by name) when the tasks are stacked in the order given."""
    out, start = {}, 0
    for task_type in task_types:
        out[task_type.name] = slice(start, start + task_type.dim)
        start += task_type.dim
    return out


def level_rows(task_types: Sequence[type[Task]], level: Level) -> slice:
    """The rows of the tasks at ``level`` (contiguous: tasks are listed by level)."""
    rows = [
        r
        for t, r in zip(task_types, row_slices(task_types).values(), strict=True)
        if t.level is level
    ]
    return slice(rows[0].start, rows[-1].stop) if rows else slice(0, 0)
