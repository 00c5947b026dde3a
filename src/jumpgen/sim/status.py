"""The outcome of one simulation: `SimStatus`."""

from __future__ import annotations

from enum import StrEnum


class SimStatus(StrEnum):
    """What the simulated robot did.

    Attributes:
        JUMPED: Left the ground and reached the apex of the flight without falling (a motion
            that lands after its flight: without falling until its end).
        FELL: The trunk tilted beyond `SimParams.fall_tilt_rad`, the COM dropped below
            `SimParams.fall_com_ratio` of its standing height, or something other than a
            foot sphere touched the floor (or a foot sphere touched another body).
        NO_FLIGHT: Never left the ground before the end of the trajectory.
        DIVERGED: MuJoCo reported an unstable acceleration (``mjWARN_BADQACC``) or the state
            became non-finite.
    """

    JUMPED = "jumped"
    FELL = "fell"
    NO_FLIGHT = "no_flight"
    DIVERGED = "diverged"
