"""Status rules evaluated on every recorded sample: take-off, apex, fall, divergence."""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from jumpgen.config.params import SimParams
from jumpgen.sim.status import SimStatus

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Sample:
    """The few numbers of one sample the rules look at.

    Attributes:
        index: Table row.
        t: Motion time [s].
        normal_force_n: Total normal force on the foot spheres [N].
        com_z: COM height [m].
        com_vz: COM vertical velocity [m/s].
        trunk_tilt_rad: Trunk tilt from the vertical [rad].
        other_contact: Something other than a foot sphere touches the ground (or a sphere
            touches another body).
    """

    index: int
    t: float
    normal_force_n: float
    com_z: float
    com_vz: float
    trunk_tilt_rad: float
    other_contact: bool


class Monitor:
    """Applies the status rules sample by sample and says when to stop.

    Take-off is the first sample of a contact-free interval (total sphere normal force at or
    below the threshold) that starts with the COM rising; an interval starting with the COM
    falling (lost contact while sinking) is ignored. The apex is the last sample before the COM
    vertical velocity turns negative in that interval. A motion that ends in its flight
    (``until_apex``) stops `SimParams.apex_margin_s` after the apex; one that goes on on the
    floor after the flight (a landing) runs to the motion's end, the fall rules still applied.

    Args:
        params: The status thresholds.
        standing_com_z: COM height standing [m] (the fall rule's reference).
        motion_end_s: End of the motion [s].
        until_apex: Stop after the apex (the motion's phase plan ends with the flight).

    Attributes:
        status: The status once decided, else None.
        reason: Why.
        takeoff_index: Row of the take-off, None before.
        apex_index: Row of the apex, None before.
    """

    def __init__(
        self,
        params: SimParams,
        standing_com_z: float,
        motion_end_s: float,
        until_apex: bool = True,
    ) -> None:
        self._p = params
        self._until_apex = until_apex
        self.diverge_speed = params.diverge_speed
        self._min_com_z = params.fall_com_ratio * standing_com_z
        self._motion_end_s = motion_end_s
        self._stop_at_s = math.inf
        self._takeoff_t = math.nan
        self._apex_s = math.nan
        self._last: Sample | None = None
        self.status: SimStatus | None = None
        self.reason = ""
        self.takeoff_index: int | None = None
        self.apex_index: int | None = None

    def _decide(self, status: SimStatus, reason: str) -> bool:
        self.status, self.reason = status, reason
        logger.debug("simulation %s: %s", status.value, reason)
        return True

    def diverged(self, t: float, what: str) -> bool:
        """Record a divergence at motion time `t`; always returns True (stop)."""
        return self._decide(SimStatus.DIVERGED, f"{what} at t = {t:.4f} s")

    def update(self, s: Sample) -> bool:
        """Apply the rules to one sample; return True when the run should stop."""
        p = self._p
        if s.other_contact:
            return self._decide(SimStatus.FELL, f"non-foot contact at t = {s.t:.4f} s")
        if s.trunk_tilt_rad > p.fall_tilt_rad:
            return self._decide(
                SimStatus.FELL, f"trunk tilt {s.trunk_tilt_rad:.2f} rad at t = {s.t:.4f} s"
            )
        if s.com_z < self._min_com_z:
            return self._decide(SimStatus.FELL, f"COM at {s.com_z:.3f} m at t = {s.t:.4f} s")
        self._flight(s)
        self._last = s
        if s.t >= self._stop_at_s:
            return self._decide(SimStatus.JUMPED, f"apex at t = {self._apex_t():.4f} s")
        if self.takeoff_index is None and s.t > self._motion_end_s:
            return self._decide(SimStatus.NO_FLIGHT, "no take-off before the trajectory's end")
        in_flight = self.takeoff_index is not None and (self._until_apex or self.apex_index is None)
        if in_flight and s.t - self._takeoff_t > p.max_flight_s:
            return self._decide(SimStatus.NO_FLIGHT, "no apex within max_flight_s")
        return False

    def finish(self) -> None:
        """Decide the status when the run ends without a decision."""
        if self.status is None:
            if self.apex_index is not None:
                self._decide(SimStatus.JUMPED, f"apex at t = {self._apex_t():.4f} s")
            else:
                self._decide(SimStatus.NO_FLIGHT, "no apex before the end of the run")

    def _apex_t(self) -> float:
        return self._apex_s

    def _flight(self, s: Sample) -> None:
        airborne = s.normal_force_n <= self._p.contact_force_threshold_n
        if self.apex_index is not None:
            return
        if not airborne:
            self.takeoff_index = None
            return
        if self.takeoff_index is None:
            if s.com_vz > 0.0:
                self.takeoff_index, self._takeoff_t = s.index, s.t
            return
        if s.com_vz < 0.0 and self._last is not None:
            top = self._last if self._last.com_z >= s.com_z else s
            self.apex_index = top.index
            self._apex_s = top.t
            stop = top.t + self._p.apex_margin_s
            self._stop_at_s = stop if self._until_apex else max(stop, self._motion_end_s)
