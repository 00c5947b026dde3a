"""The outcome of one simulation: `SimStatus`."""

from __future__ import annotations

from enum import StrEnum


class SimStatus(StrEnum):
    """What the simulated robot did.

    With the simulated landing (``sim.landing = "controlled"``, the default) a run goes on
    from the apex to the touchdown and ends ``landed``, ``fell``, ``bounced`` or ``unsettled``
    (docs/simulation.md, "Landing"): ``jumped`` does not occur there. Without one (``sim.landing
    = "none"``, the jump-only verification) and in a calibration's probe of the jump
    (``simulate(..., jump_only=True)``) a run that reaches the flight's apex is ``jumped``.

    Attributes:
        JUMPED: Left the ground and reached the apex of the flight without falling (a motion
            that lands after its flight: without falling until its end). Only without a
            simulated landing, or in a probe of the jump alone.
        LANDED: Touched down after the apex and stood still: the feet on the floor, the COM
            speed below `SimParams.standstill_speed_mps` and the base pitch within
            `SimParams.standstill_pitch_rad` of the stance's for `SimParams.standstill_s`.
        FELL: The trunk tilted beyond `SimParams.fall_tilt_rad`, the COM dropped below
            `SimParams.fall_com_ratio` of its standing height, something other than a
            foot sphere touched the floor (or a foot sphere touched another body), or, after
            the touchdown, the base pitch left the stance's by more than
            `SimParams.fall_pitch_rad`.
        BOUNCED: Airborne again after the touchdown, for at least `SimParams.bounce_s`.
        UNSETTLED: Neither stood still nor fell within `SimParams.landing_time_cap_s` of
            the touchdown (or never touched down within `SimParams.max_flight_s`).
        NO_FLIGHT: Never left the ground before the end of the trajectory.
        DIVERGED: MuJoCo reported an unstable acceleration (``mjWARN_BADQACC``) or the state
            became non-finite.
    """

    JUMPED = "jumped"
    LANDED = "landed"
    FELL = "fell"
    BOUNCED = "bounced"
    UNSETTLED = "unsettled"
    NO_FLIGHT = "no_flight"
    DIVERGED = "diverged"
