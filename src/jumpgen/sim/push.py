"""An external push on the robot's base, for robustness tests."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Push:
    """A constant world-frame force on the root body during a time window of the motion.

    Attributes:
        start_s: Motion time the push starts [s].
        duration_s: How long it lasts [s].
        force_n: World-frame force (x, y, z) at the root body's COM [N].
    """

    start_s: float
    duration_s: float
    force_n: tuple[float, float, float]
