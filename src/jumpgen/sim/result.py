"""`SimResult`: the outcome, the measurements and the recorded table of one simulation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from jumpgen.sim.landing_metrics import LandingMetrics
from jumpgen.sim.metrics import JumpMetrics
from jumpgen.sim.status import SimStatus

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SimResult:
    """One simulated motion.

    Attributes:
        status: What happened (`SimStatus`).
        reason: One line on why the status was given.
        metrics: The measurements (all from MuJoCo data).
        table: The `sim.csv` columns, one row per trajectory sample, motion time from 0.
        takeoff_index: Table row of the take-off, None without flight.
        apex_index: Table row of the flight apex, None when not reached.
        timestep_s: Physics timestep [s].
        record_stride: Physics steps per table row.
        kp_nm_per_rad: Servo stiffness per actuated joint (table order) [N·m/rad].
        kv_nms_per_rad: Servo damping per actuated joint [N·m·s/rad].
        wall_time_s: Wall-clock time of the run [s].
        jump_end_index: Last table row of the jump's measurements (the apex plus
            ``sim.apex_margin_s``, or where the run stopped before): `metrics` and the
            tracking read rows up to it, so a simulated landing does not change them.
        landing: The landing's measurements (None: no landing simulated, or no touchdown).
        jump_complete: The run reached the apex plus ``sim.apex_margin_s`` without a fall or
            a divergence: the status a run without a landing gives ``jumped``.
    """

    status: SimStatus
    reason: str
    metrics: JumpMetrics
    table: dict[str, FloatArray]
    takeoff_index: int | None
    apex_index: int | None
    timestep_s: float
    record_stride: int
    kp_nm_per_rad: FloatArray
    kv_nms_per_rad: FloatArray
    wall_time_s: float
    jump_end_index: int | None = None
    landing: LandingMetrics | None = None
    jump_complete: bool = False

    @property
    def jumped(self) -> bool:
        """True when the robot jumped (left the ground and reached the apex standing)."""
        return self.status is SimStatus.JUMPED

    @property
    def reached_apex(self) -> bool:
        """Whether the jump's measurements are complete (the calibration's criterion).

        ``jumped`` without a simulated landing; with one, whatever the landing did after the
        apex plus ``sim.apex_margin_s`` (`jump_complete`), as a run without it would say.
        """
        return self.status is SimStatus.JUMPED or self.jump_complete

    @property
    def jump_table(self) -> dict[str, FloatArray]:
        """The table's rows up to `jump_end_index` (all of it without one)."""
        if self.jump_end_index is None:
            return self.table
        end = self.jump_end_index + 1
        return {k: v[:end] for k, v in self.table.items()}
