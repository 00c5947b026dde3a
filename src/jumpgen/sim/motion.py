"""What the simulation tracks: any joint motion with these samples (`ServoMotion`).

The planner's `JointTrajectory` is one; a controller file exported from saved results and
read back (`jumpgen.experiments.replay`) is another, so an exported motion replays in the
same simulator as the plan it came from.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np


class ServoMotion(Protocol):
    """A joint motion in Pinocchio conventions, sampled on one increasing time grid.

    Attributes:
        t: Time [s], (n,).
        q: Configurations (base x y z, quaternion x y z w, joints) [m, -, rad], (n, nq).
        v: Velocities (base twist in the local frame, joint rates), (n, nv).
        phase: Phase per sample (`jumpgen.vocabulary.Phase` values; the jump starts after
            the preparation phases, `PREPARATION_PHASES`).
        ends_in_flight: Whether the last segment of its phase plan is a flight.
        joint_names: Joint names in the model's order.
        joint_q_idx: Index of each joint in ``q``.
    """

    @property
    def t(self) -> np.ndarray:
        """Time [s], (n,)."""

    @property
    def q(self) -> np.ndarray:
        """Pinocchio configurations, (n, nq)."""

    @property
    def v(self) -> np.ndarray:
        """Pinocchio velocities, (n, nv)."""

    @property
    def phase(self) -> np.ndarray:
        """Phase name per sample, (n,)."""

    @property
    def ends_in_flight(self) -> bool:
        """Whether the motion ends in the air (its phase plan ends with a flight segment).

        The simulation then stops a little after the flight's apex; a motion that goes on
        on the floor after its flight (a landing) is simulated to its end.
        """

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in the model's order."""

    @property
    def joint_q_idx(self) -> Sequence[int]:
        """Index of each joint in ``q``."""
