"""What the landing controller did, one row per control period (`LandingRecord`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from jumpgen.sim.landing_control import LandingStep


@dataclass
class LandingRecord:
    """The controller's periods from the touchdown, appended as the loop goes.

    Attributes:
        apex_s: Motion time the controller took over in flight (past the apex) [s].
        touchdown_s: Motion time the controller took over (the measured touchdown) [s].
        t: Motion time of each period [s].
        torques_nm: The QP's joint torques, Pinocchio joint order [N·m].
        tiers_kept: How many inequality tiers held (3: every limit met).
        n_closed: How many foot points touched the floor.
        com_error_m: The COM task's (x, z) error [m].
    """

    apex_s: float = math.nan
    touchdown_s: float = math.nan
    t: list[float] = field(default_factory=list)
    torques_nm: list[np.ndarray] = field(default_factory=list)
    tiers_kept: list[int] = field(default_factory=list)
    n_closed: list[int] = field(default_factory=list)
    com_error_m: list[np.ndarray] = field(default_factory=list)

    def add(self, t_s: float, step: LandingStep, closed: tuple[int, ...]) -> None:
        """Record one period."""
        self.t.append(t_s)
        self.torques_nm.append(step.torques_nm)
        self.tiers_kept.append(step.tiers_kept)
        self.n_closed.append(len(closed))
        self.com_error_m.append(step.com_error_m)

    def given_way_share(self, tiers: int = 3) -> float:
        """Share of the periods where a limit tier was made soft (NaN without periods)."""
        if not self.tiers_kept:
            return math.nan
        return float(np.mean(np.array(self.tiers_kept) < tiers))

    def largest_com_error_m(self) -> float:
        """The COM task's largest error over the landing [m] (NaN without periods)."""
        if not self.com_error_m:
            return math.nan
        return float(np.abs(np.array(self.com_error_m)).max())
