"""Status rules evaluated on every recorded sample: take-off, apex, fall, divergence.

The rules are sequential (a take-off, then an apex in the same contact-free interval); the
simulation hands them a block of samples at a time (`Monitor.scan`), which skips a block in
one vectorised test when nothing in it can change the state (on the floor, upright, before
the motion's end), and otherwise applies the rules sample by sample on plain floats.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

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


@dataclass(frozen=True)
class SampleBatch:
    """The status rules' inputs of consecutive samples ``start .. start + len(t) - 1``.

    Attributes:
        start: Table row of the first sample.
        t: Motion time [s], (n,).
        normal_force_n: Total contact normal force (`ContactLog.summary`) [N], (n,).
        com_z: COM height [m], (n,).
        com_vz: COM vertical velocity [m/s], (n,).
        trunk_tilt_rad: Trunk tilt from the vertical [rad], (n,).
        other_contact: Something other than a foot sphere touches the ground (or a sphere
            touches another body), (n,).
    """

    start: int
    t: npt.NDArray[np.float64]
    normal_force_n: npt.NDArray[np.float64]
    com_z: npt.NDArray[np.float64]
    com_vz: npt.NDArray[np.float64]
    trunk_tilt_rad: npt.NDArray[np.float64]
    other_contact: npt.NDArray[np.bool_]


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
        self._last: tuple[int, float, float] | None = None  # (row, t [s], com_z [m])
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
        return self._rules(
            s.index, s.t, s.normal_force_n, s.com_z, s.com_vz, s.trunk_tilt_rad, s.other_contact
        )

    def scan(self, b: SampleBatch) -> int | None:
        """Apply the rules to a block of samples in order; return the row where they stop.

        Returns:
            The table row of the sample that decided the status (the run keeps it and stops),
            None when the block leaves the run going.
        """
        n = len(b.t)
        if n == 0:
            return None
        p = self._p
        quiet = (
            self.takeoff_index is None
            and self.apex_index is None
            and float(b.t[-1]) <= self._motion_end_s
            and not bool(np.any(b.normal_force_n <= p.contact_force_threshold_n))
            and not bool(np.any(b.other_contact))
            and not bool(np.any(b.trunk_tilt_rad > p.fall_tilt_rad))
            and not bool(np.any(b.com_z < self._min_com_z))
        )
        if quiet:  # every sample would only become the last one seen
            self._last = (b.start + n - 1, float(b.t[-1]), float(b.com_z[-1]))
            return None
        rows = zip(
            b.t.tolist(),
            b.normal_force_n.tolist(),
            b.com_z.tolist(),
            b.com_vz.tolist(),
            b.trunk_tilt_rad.tolist(),
            b.other_contact.tolist(),
            strict=True,
        )
        for j, (t, force, z, vz, tilt, other) in enumerate(rows):
            if self._rules(b.start + j, t, force, z, vz, tilt, other):
                return b.start + j
        return None

    def _rules(
        self,
        index: int,
        t: float,
        force: float,
        com_z: float,
        com_vz: float,
        tilt: float,
        other: bool,
    ) -> bool:
        p = self._p
        if other:
            return self._decide(SimStatus.FELL, f"non-foot contact at t = {t:.4f} s")
        if tilt > p.fall_tilt_rad:
            return self._decide(SimStatus.FELL, f"trunk tilt {tilt:.2f} rad at t = {t:.4f} s")
        if com_z < self._min_com_z:
            return self._decide(SimStatus.FELL, f"COM at {com_z:.3f} m at t = {t:.4f} s")
        self._flight(index, t, force, com_z, com_vz)
        self._last = (index, t, com_z)
        if t >= self._stop_at_s:
            return self._decide(SimStatus.JUMPED, f"apex at t = {self._apex_t():.4f} s")
        if self.takeoff_index is None and t > self._motion_end_s:
            return self._decide(SimStatus.NO_FLIGHT, "no take-off before the trajectory's end")
        in_flight = self.takeoff_index is not None and (self._until_apex or self.apex_index is None)
        if in_flight and t - self._takeoff_t > p.max_flight_s:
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

    def _flight(self, index: int, t: float, force: float, com_z: float, com_vz: float) -> None:
        airborne = force <= self._p.contact_force_threshold_n
        if self.apex_index is not None:
            return
        if not airborne:
            self.takeoff_index = None
            return
        if self.takeoff_index is None:
            if com_vz > 0.0:
                self.takeoff_index, self._takeoff_t = index, t
            return
        if com_vz < 0.0 and self._last is not None:
            last_index, last_t, last_z = self._last
            top_index, top_t = (last_index, last_t) if last_z >= com_z else (index, t)
            self.apex_index = top_index
            self._apex_s = top_t
            stop = top_t + self._p.apex_margin_s
            self._stop_at_s = stop if self._until_apex else max(stop, self._motion_end_s)
