"""The tasks of the whole-body ground step (§II-F), one per file, and the list of them.

To add a task: write its `Task` subclass in a new file (constructor with its level, cost and
gain; `attach`, `set_target`, `compute_jacobian`, `compute_error`), add it to `GROUND_TASKS`
and build and feed it in `jumpgen.wholebody.ground_phase` (`ground_tasks`, `GroundStepper`).
The KKT system, the row names (`TASK_ROWS`) and the recorded task Jacobians follow from the
list.
"""

from __future__ import annotations

from jumpgen.wholebody.tasks.angular_momentum import AngularMomentumTask
from jumpgen.wholebody.tasks.arm import ArmTask
from jumpgen.wholebody.tasks.com import ComTask
from jumpgen.wholebody.tasks.foot_pitch import FootPitchError, FootPitchTask, FootPlan
from jumpgen.wholebody.tasks.task import (
    Level,
    Task,
    TaskBlock,
    TaskError,
    TaskJacobian,
    level_rows,
    row_slices,
)
from jumpgen.wholebody.tasks.toe import ToeTask

#: The tasks of the ground step in row order, from the highest priority level down (one line
#: per task). The hard rows (toe, angular momentum) must make the 3×3 base block invertible
#: (Eq. 6).
GROUND_TASKS: tuple[type[Task], ...] = (
    ToeTask,
    AngularMomentumTask,
    ComTask,
    ArmTask,
    FootPitchTask,
)
#: Rows of each ground task in the stacked task Jacobian, by task name.
TASK_ROWS = row_slices(GROUND_TASKS)
#: Number of task rows of the ground step.
N_ROWS = sum(t.dim for t in GROUND_TASKS)
#: The hard rows of the ground step (toe, angular momentum: met exactly, eliminated through the
#: base rates, Eq. 6); `jumpgen.wholebody.ground_phase.ground_tasks` builds them at `Level.HARD`.
HARD_ROWS = slice(TASK_ROWS[ToeTask.name].start, TASK_ROWS[AngularMomentumTask.name].stop)

__all__ = [
    "GROUND_TASKS",
    "HARD_ROWS",
    "N_ROWS",
    "TASK_ROWS",
    "AngularMomentumTask",
    "ArmTask",
    "ComTask",
    "FootPitchError",
    "FootPitchTask",
    "FootPlan",
    "Level",
    "Task",
    "TaskBlock",
    "TaskError",
    "TaskJacobian",
    "ToeTask",
    "level_rows",
    "row_slices",
]
