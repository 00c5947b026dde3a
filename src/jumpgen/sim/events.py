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
        com_speed_mps: COM speed (norm of its velocity) [m/s].
        base_pitch_rad: Base pitch about world y [rad].
    """

    index: int
    t: float
    normal_force_n: float
    com_z: float
    com_vz: float
    trunk_tilt_rad: float
    other_contact: bool
    com_speed_mps: float = 0.0
    base_pitch_rad: float = 0.0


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
        com_speed_mps: COM speed [m/s], (n,) (None: 0, the landing rules unused).
        base_pitch_rad: Base pitch about world y [rad], (n,) (None: 0).
    """

    start: int
    t: npt.NDArray[np.float64]
    normal_force_n: npt.NDArray[np.float64]
    com_z: npt.NDArray[np.float64]
    com_vz: npt.NDArray[np.float64]
    trunk_tilt_rad: npt.NDArray[np.float64]
    other_contact: npt.NDArray[np.bool_]
    com_speed_mps: npt.NDArray[np.float64] | None = None
    base_pitch_rad: npt.NDArray[np.float64] | None = None


class Monitor:
    """Applies the status rules sample by sample and says when to stop.

    Take-off is the first sample of a contact-free interval (total sphere normal force at or
    below the threshold) that starts with the COM rising; an interval starting with the COM
    falling (lost contact while sinking) is ignored. The apex is the last sample before the COM
    vertical velocity turns negative in that interval. A motion that ends in its flight
    (``until_apex``) stops `SimParams.apex_margin_s` after the apex; one that goes on on the
    floor after the flight (a landing) runs to the motion's end, the fall rules still applied.

    With a simulated landing (``landing``) the run goes on after the apex: the touchdown is
    the first loaded sample after it; from there the base pitch must stay within
    `SimParams.fall_pitch_rad` of the stance's (else ``fell``), an airborne stretch of
    `SimParams.bounce_s` is ``bounced``, and `SimParams.standstill_s` of standing still (feet
    loaded, COM speed below `SimParams.standstill_speed_mps`, base pitch within
    `SimParams.standstill_pitch_rad` of the stance's) is ``landed``, at the standstill's
    start; `SimParams.landing_time_cap_s` after the touchdown without either is
    ``unsettled``. The row where the run without a landing would have stopped (the apex
    plus `SimParams.apex_margin_s`) is kept as `jump_end_index`: the jump's measurements end
    there, so they do not depend on the landing. With ``jump_only`` the run stops at that row
    (status ``jumped``), the rules before it those of its ``landing`` setting: a calibration's
    probe, the first rows of the run with the landing.

    Args:
        params: The status thresholds.
        standing_com_z: COM height standing [m] (the fall rule's reference).
        motion_end_s: End of the motion [s].
        until_apex: Stop after the apex (the motion's phase plan ends with the flight).
        landing: Simulate the landing after the apex (overrides ``until_apex``).
        stance_pitch_rad: Base pitch standing [rad] (the landing rules' reference).
        jump_only: Stop where the jump's measurements end (the apex plus
            `SimParams.apex_margin_s`), ``jumped``, even with a landing or a motion that lands.

    Attributes:
        status: The status once decided, else None.
        reason: Why.
        takeoff_index: Row of the take-off, None before.
        apex_index: Row of the apex, None before.
        jump_end_index: Row where the jump's measurements end, None before.
        jump_complete: Whether the run reached the apex plus `SimParams.apex_margin_s`
            without a fall (what ``jumped`` says without a landing).
        touchdown_index: Row of the touchdown (landing only), None before.
        standstill_s: Motion time the standstill started (``landed`` only) [s], NaN else.
    """

    def __init__(
        self,
        params: SimParams,
        standing_com_z: float,
        motion_end_s: float,
        until_apex: bool = True,
        landing: bool = False,
        stance_pitch_rad: float = 0.0,
        jump_only: bool = False,
    ) -> None:
        self._p = params
        self._landing = landing
        self._jump_only = jump_only
        self._until_apex = (until_apex or jump_only) and not landing
        # where the jump's measurements end: the apex + margin (with a simulated landing even
        # for a motion that lands: the controller takes over there)
        self._jump_until_apex = until_apex or landing or jump_only
        self._stance_pitch = stance_pitch_rad
        self.stance_pitch_rad = stance_pitch_rad
        self.jump_end_index: int | None = None
        self.jump_complete = False
        self.touchdown_index: int | None = None
        self.standstill_s = math.nan
        self._touchdown_t = math.nan
        self._air_since = math.nan
        self._still_since = math.nan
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
            s.index,
            s.t,
            s.normal_force_n,
            s.com_z,
            s.com_vz,
            s.trunk_tilt_rad,
            s.other_contact,
            s.com_speed_mps,
            s.base_pitch_rad,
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
        zeros = [0.0] * n
        rows = zip(
            b.t.tolist(),
            b.normal_force_n.tolist(),
            b.com_z.tolist(),
            b.com_vz.tolist(),
            b.trunk_tilt_rad.tolist(),
            b.other_contact.tolist(),
            zeros if b.com_speed_mps is None else b.com_speed_mps.tolist(),
            zeros if b.base_pitch_rad is None else b.base_pitch_rad.tolist(),
            strict=True,
        )
        for j, (t, force, z, vz, tilt, other, speed, pitch) in enumerate(rows):
            if self._rules(b.start + j, t, force, z, vz, tilt, other, speed, pitch):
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
        speed: float = 0.0,
        pitch: float = 0.0,
    ) -> bool:
        p = self._p
        if other:
            return self._fell(index, f"non-foot contact at t = {t:.4f} s")
        if tilt > p.fall_tilt_rad:
            return self._fell(index, f"trunk tilt {tilt:.2f} rad at t = {t:.4f} s")
        if com_z < self._min_com_z:
            return self._fell(index, f"COM at {com_z:.3f} m at t = {t:.4f} s")
        self._flight(index, t, force, com_z, com_vz)
        self._last = (index, t, com_z)
        if t >= self._stop_at_s and self.jump_end_index is None:
            self.jump_end_index, self.jump_complete = index, True
            if not self._landing or self._jump_only:
                return self._decide(SimStatus.JUMPED, f"apex at t = {self._apex_t():.4f} s")
        if self._landing and self.apex_index is not None:
            return self._landing_rules(index, t, force, speed, pitch)
        if self.takeoff_index is None and t > self._motion_end_s:
            return self._decide(SimStatus.NO_FLIGHT, "no take-off before the trajectory's end")
        in_flight = self.takeoff_index is not None and (self._until_apex or self.apex_index is None)
        if in_flight and t - self._takeoff_t > p.max_flight_s:
            return self._decide(SimStatus.NO_FLIGHT, "no apex within max_flight_s")
        return False

    def _fell(self, index: int, reason: str) -> bool:
        if self.jump_end_index is None:
            self.jump_end_index = index
        return self._decide(SimStatus.FELL, reason)

    def _landing_rules(
        self, index: int, t: float, force: float, speed: float, pitch: float
    ) -> bool:
        """The rules after the apex of a simulated landing (see the class docstring)."""
        p = self._p
        loaded = force > p.contact_force_threshold_n
        if self.touchdown_index is None:
            if loaded:
                self.touchdown_index, self._touchdown_t = index, t
                logger.debug("touchdown at t = %.4f s", t)
            elif t - self._takeoff_t > p.max_flight_s:
                return self._decide(SimStatus.UNSETTLED, "no touchdown within max_flight_s")
            return False
        off = abs(pitch - self._stance_pitch)
        if off > p.fall_pitch_rad:
            return self._fell(index, f"base pitch {off:.2f} rad off the stance at t = {t:.4f} s")
        if loaded:
            self._air_since = math.nan
        elif math.isnan(self._air_since):
            self._air_since = t
        elif t - self._air_since >= p.bounce_s - 1e-9:
            return self._decide(
                SimStatus.BOUNCED, f"airborne again from t = {self._air_since:.4f} s"
            )
        still = loaded and speed < p.standstill_speed_mps and off < p.standstill_pitch_rad
        if not still:
            self._still_since = math.nan
        elif math.isnan(self._still_since):
            self._still_since = t
        elif t - self._still_since >= p.standstill_s - 1e-9:
            self.standstill_s = self._still_since
            return self._decide(
                SimStatus.LANDED,
                f"touchdown at t = {self._touchdown_t:.4f} s, still from "
                f"t = {self._still_since:.4f} s",
            )
        if t - self._touchdown_t > p.landing_time_cap_s:
            return self._decide(
                SimStatus.UNSETTLED,
                f"not still {p.landing_time_cap_s:g} s after the touchdown at "
                f"t = {self._touchdown_t:.4f} s",
            )
        return False

    @property
    def touchdown_s(self) -> float:
        """Motion time of the touchdown [s] (NaN before)."""
        return self._touchdown_t

    def finish(self) -> None:
        """Decide the status when the run ends without a decision."""
        if self.status is None and self._landing and self.apex_index is not None:
            self._decide(SimStatus.UNSETTLED, "the run ended before a standstill")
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
            self._stop_at_s = stop if self._jump_until_apex else max(stop, self._motion_end_s)
