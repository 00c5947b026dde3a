"""Phases of the jump on ``[0, t_takeoff]`` and after."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jumpgen.planning.trajectory import FloatArray

PHASES = ("shift", "sinking", "push_off", "tiptoe", "flight")


@dataclass(frozen=True)
class Timeline:
    """Event times of the jump.

    Attributes:
        t_start: Start of the planned motion [s] (always 0).
        t_lowest: End of sinking, COM lowest [s].
        t_tiptoe: Start of the tiptoe phase,
            ``t_takeoff - fraction (t_takeoff - t_jump)`` [s].
        t_takeoff: Take-off (ground reaction zero) [s].
        t_jump: Start of the jumping motion (the stroke) [s]; before it, the preparatory
            COM shift toward the toe (phase "shift"); 0 when there is none.
    """

    t_start: float
    t_lowest: float
    t_tiptoe: float
    t_takeoff: float
    t_jump: float = 0.0

    def phase_at(self, t: float) -> str:
        """Phase at time ``t`` [s]: "sinking", "push_off", "tiptoe" or "flight".

        Flight from take-off on; tiptoe from the tiptoe start (overriding push-off, and
        sinking should the tiptoe start before the lowest point); sinking before the lowest
        point; push-off otherwise. Times before ``t_start`` count as sinking.
        """
        return str(self.phases_at(np.array([t], dtype=float))[0])

    def phases_at(self, ts: FloatArray) -> NDArray[np.str_]:
        """Vectorised `phase_at` for an array of times [s]."""
        ts = np.asarray(ts, dtype=float)
        out = np.full(ts.shape, "push_off", dtype="<U8")
        out[ts < self.t_lowest] = "sinking"
        out[ts < self.t_jump] = "shift"
        out[ts >= self.t_tiptoe] = "tiptoe"
        out[ts >= self.t_takeoff] = "flight"
        return out


def make_timeline(
    t_lowest: float, t_takeoff: float, tiptoe_fraction: float, t_jump: float = 0.0
) -> Timeline:
    """Timeline from the SLIP events and the tiptoe share of the jumping motion.

    Args:
        t_lowest: Time of the lowest COM [s].
        t_takeoff: Take-off time [s].
        tiptoe_fraction: Share of ``[t_jump, t_takeoff]`` spent on the tiptoe, in (0, 1).
        t_jump: Start of the jumping motion (after the preparatory COM shift) [s].
    """
    t_tiptoe = t_takeoff - tiptoe_fraction * (t_takeoff - t_jump)
    return Timeline(0.0, t_lowest, t_tiptoe, t_takeoff, t_jump)
