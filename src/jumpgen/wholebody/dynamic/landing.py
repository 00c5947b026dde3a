"""The dynamic resolution's landing: touchdown on the flight's state, the landing's targets.

After the apex the flight's step (`DynamicStepper.solve` without contacts) is checked for the
touchdown: the first step on the way down where a foot contact sphere's lowest point reaches
the floor (within the contact law's margin, `TouchdownRule.touched`). There every contact
point of both feet closes (flat feet: the flight brakes the joints toward the stance and the
feet toward flat, `FLIGHT_FOOT_PITCH_RAD`; a heel still above the floor carries no force under
MuJoCo's soft law until it comes down), the landing's references are planned from the state
at that step (`jumpgen.planning.landing.plan_landing`: the COM's spring-damper from its
touchdown velocity, the rest over the support's centre, ``L_y`` to zero, the joints to the
stance) and the ground QP, with its hard limits, tracks them to the end of the standing.

From the lowest COM point a posture task (`posture_ramp`, ``landing.stance_posture_weight``) pulls
every joint to the stance, its weight rising by a quintic over ``landing.stance_ramp_s``: the
absorption is the spring-damper's alone, and the recovery and the standing end in the stance
(joints, base pitch with the feet flat, the COM over the feet at the stance height, at rest).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.errors import WholeBodyError
from jumpgen.planning.landing import (
    LandingReference,
    LandingTarget,
    Touchdown,
    plan_landing,
    touchdown_from_flight,
)
from jumpgen.robot.model import BASE_NQ
from jumpgen.wholebody.dynamic.constraints.soft_contact import SoftContactAcceleration
from jumpgen.wholebody.dynamic.setup import DynamicSetup
from jumpgen.wholebody.dynamic.terms import StepTerms

#: The foot pitch the flight brakes the feet toward when the landing is planned (flat) [rad].
FLIGHT_FOOT_PITCH_RAD = 0.0
#: The flight ends in a WholeBodyError when no touchdown comes within this [s].
MAX_FLIGHT_S = 3.0


class LandingInfeasibleError(WholeBodyError):
    """A landing step's QP could not meet its contact constraints (the plan falls back).

    Attributes:
        time_s: The step's time [s].
    """

    def __init__(self, message: str, time_s: float) -> None:
        super().__init__(message)
        self.time_s = time_s


@dataclass(frozen=True)
class TouchdownRule:
    """When the flight's state touches the floor, and where the landing ends over the feet.

    Attributes:
        frames: Each contact point's Pinocchio frame (the sphere centre).
        radius_m: The contact spheres' radius [m].
        floor_m: Per point, the height of its lowest point at which it touches: the floor's
            height plus the contact law's margin [m].
        stance_com_m: The stance's COM (x, y, z) [m], world.
        stance_points_m: The stance's contact points (sphere centres), (n_points, 3) [m].
        mass_kg: The robot's mass [kg].
    """

    frames: tuple[int, ...]
    radius_m: float
    floor_m: np.ndarray
    stance_com_m: np.ndarray
    stance_points_m: np.ndarray
    mass_kg: float

    def points_m(self, terms: StepTerms) -> np.ndarray:
        """Every contact point's sphere centre at ``terms`` (world), (n_points, 3) [m]."""
        return np.array([terms.data.oMf[f].translation for f in self.frames])

    def touched(self, terms: StepTerms) -> bool:
        """Whether the COM falls and a sphere's lowest point is at the floor (its margin)."""
        if terms.com_velocity[2] >= 0.0:
            return False
        low = self.points_m(terms)[:, 2] - self.radius_m
        return bool(np.any(low <= self.floor_m))

    def landing_com_z_m(self) -> float:
        """The landing posture's COM height with the feet just on the floor (the stance's) [m]."""
        return float(self.stance_com_m[2])

    def target(self, terms: StepTerms, q0: np.ndarray) -> LandingTarget:
        """Rest over the support where the feet touched down.

        The stance's COM offset from the mean of the contact points, at the stance's COM
        height, and the stance's joints.
        """
        offset = self.stance_com_m[0] - float(np.mean(self.stance_points_m[:, 0]))
        support_x = float(np.mean(self.points_m(terms)[:, 0]))
        return LandingTarget(
            com_x_m=support_x + offset,
            com_z_m=float(self.stance_com_m[2]),
            posture_rad=tuple(float(a) for a in q0[BASE_NQ:]),
        )


def touchdown_rule(setup: DynamicSetup, radius_m: float) -> TouchdownRule:
    """The rule of ``setup``'s robot: its stance, mass and contact law's floor."""
    n = len(setup.point_names)
    terms = setup.model.evaluate(setup.q0, np.zeros(setup.model.model.nv), tuple(range(n)))
    law = setup.contact
    if isinstance(law, SoftContactAcceleration):
        floor = np.array([p.floor_height_m + p.margin_m for p in law.parameters])
    else:
        floor = np.zeros(n)
    return TouchdownRule(
        frames=setup.model.point_frames,
        radius_m=radius_m,
        floor_m=floor,
        stance_com_m=terms.com.copy(),
        stance_points_m=terms.contact_position.copy(),
        mass_kg=float(terms.M[0, 0]),
    )


def planned_touchdown_s(
    rule: TouchdownRule, t_takeoff_s: float, com_m: np.ndarray, vel_m_s: np.ndarray
) -> float:
    """The phase plan's touchdown: the ballistic COM from take-off at the landing height [s]."""
    return touchdown_from_flight(
        t_takeoff_s,
        (float(com_m[0]), float(com_m[2])),
        (float(vel_m_s[0]), float(vel_m_s[2])),
        rule.landing_com_z_m(),
    ).t_s


def landing_reference(
    rule: TouchdownRule, terms: StepTerms, t_s: float, setup: DynamicSetup, cfg: JumpgenConfig
) -> LandingReference:
    """The landing's references from the touchdown step's state ``terms`` at ``t_s`` [s]."""
    touchdown = Touchdown(
        t_s=t_s,
        com_m=(float(terms.com[0]), float(terms.com[2])),
        com_vel_m_s=(float(terms.com_velocity[0]), float(terms.com_velocity[2])),
        L_y=float(terms.L_y),
    )
    return plan_landing(
        touchdown,
        rule.target(terms, setup.q0),
        cfg.landing,
        rule.mass_kg,
        tuple(float(a) for a in terms.q[BASE_NQ:]),
    )


def posture_ramp(ref: LandingReference, ramp_s: float, t_s: float) -> float:
    """The landing posture task's share of its weight at ``t_s`` [s] (0 → 1) [-].

    0 on the absorption (to the lowest COM point ``ref.t_lowest_s``), then a quintic
    ``10 u³ − 15 u⁴ + 6 u⁵`` of ``u = (t − t_lowest) / ramp_s`` (``landing.stance_ramp_s``
    [s]), 1 after.
    """
    u = min(max((t_s - ref.t_lowest_s) / ramp_s, 0.0), 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
