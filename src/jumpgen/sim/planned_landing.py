"""A planned landing as the landing controller's reference (`PlannedLanding`, `RetimedLanding`).

`PlannedLanding` is the shape of the planner's landing references (``planning.landing.
LandingReference`` of issue 25: its touchdown time, the COM (x, z), L_y and the posture
sampled at given times), so the simulation needs no import of it. The measured touchdown is
neither at the planned time nor at the planned state: `RetimedLanding` starts the plan at the
measured touchdown and adds to its COM the measured state's offset from it, decaying by the
controller's critically damped spring-damper (`ComLanding`) to the offset of the measured
feet from the planned rest, so the reference starts at the measured COM and ends over the
measured feet.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from jumpgen.sim.com_landing import ComLanding

FloatArray = npt.NDArray[np.float64]


class SampledReference(Protocol):
    """Position, velocity and acceleration at sampled times (``planning.trajectory.Samples``)."""

    @property
    def pos(self) -> FloatArray:
        """Positions, (n, ...)."""

    @property
    def vel(self) -> FloatArray:
        """Velocities, (n, ...)."""

    @property
    def acc(self) -> FloatArray:
        """Accelerations, (n, ...)."""


class PlannedLanding(Protocol):
    """The planned landing's references from its touchdown (plan time)."""

    @property
    def t_touchdown_s(self) -> float:
        """The planned touchdown [s]."""

    def com(self, ts: FloatArray) -> SampledReference:
        """COM (x, z) [m], (n, 2) each."""

    def momentum(self, ts: FloatArray) -> SampledReference:
        """L_y [kg·m²/s], (n,) each."""

    def posture(self, ts: FloatArray) -> SampledReference:
        """Every joint's target [rad] (Pinocchio joint order), (n, n_joints) each."""


@dataclass(frozen=True)
class RetimedLanding:
    """A `PlannedLanding` started at the measured touchdown, its COM corrected.

    Attributes:
        plan: The planned landing.
        shift_s: Measured minus planned touchdown time [s].
        correction: The COM's correction (x, z): the measured touchdown state's offset from the
            plan's, decaying to the measured feet's offset from the plan's rest.
    """

    plan: PlannedLanding
    shift_s: float
    correction: ComLanding

    @classmethod
    def at_touchdown(
        cls,
        plan: PlannedLanding,
        t_s: float,
        com_m: FloatArray,
        com_vel_mps: FloatArray,
        rest_m: FloatArray,
        omega_rad_s: float,
    ) -> RetimedLanding:
        """The plan started at the measured touchdown ``t_s`` [s].

        Args:
            plan: The planned landing.
            t_s: The measured touchdown [s].
            com_m: The measured COM (x, z) there [m].
            com_vel_mps: Its velocity [m/s].
            rest_m: Where the COM comes to rest over the measured feet (x, z) [m].
            omega_rad_s: The correction's natural frequency [rad/s].
        """
        t_plan = np.array([plan.t_touchdown_s])
        start = plan.com(t_plan)
        end = plan.com(np.array([plan.t_touchdown_s + 1e3]))  # held after its end
        correction = ComLanding(
            t0_s=t_s,
            pos0_m=np.asarray(com_m, dtype=float) - start.pos[0],
            vel0_mps=np.asarray(com_vel_mps, dtype=float) - start.vel[0],
            target_m=np.asarray(rest_m, dtype=float) - end.pos[0],
            omega_rad_s=omega_rad_s,
        )
        return cls(plan, t_s - plan.t_touchdown_s, correction)

    def com(self, t_s: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """COM (x, z) position [m], velocity [m/s] and acceleration [m/s²] at ``t_s``."""
        planned = self.plan.com(np.array([t_s - self.shift_s]))
        dp, dv, da = self.correction.at(t_s)
        return planned.pos[0] + dp, planned.vel[0] + dv, planned.acc[0] + da

    def momentum(self, t_s: float) -> tuple[float, float]:
        """L_y [kg·m²/s] and its rate at ``t_s``."""
        s = self.plan.momentum(np.array([t_s - self.shift_s]))
        return float(np.ravel(s.pos)[0]), float(np.ravel(s.vel)[0])

    def posture(self, t_s: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Every joint's target [rad], rate and acceleration at ``t_s``."""
        s = self.plan.posture(np.array([t_s - self.shift_s]))
        return s.pos[0], s.vel[0], s.acc[0]
