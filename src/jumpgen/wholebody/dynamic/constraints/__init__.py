"""The hard constraints of the dynamic step: equalities ``A x = b`` and limits ``G x ≤ h``.

Each module is one constraint: `equation_of_motion` (the floating-base rows), `contact`
(closed points do not move), `contact_transition` (a point's normal force ramps to
zero before it opens), `centre_of_pressure` (the heel-toe margin), `friction`
(unilateral forces in the linearised pyramid), `torque_limit`, `flight_power` (no joint above
its ground peak in flight), `flight_clearance` (no foot below its take-off height while the
COM is above its own), `joint_braking` (velocity and range kept by accelerations that can
still brake in time), `trunk_tilt` (the trunk's tilt kept below the simulation's fall bound
the same way). An equality is an `Equality`; an inequality is the `Constraint` of
`jumpgen.wholebody.limits`, over the dynamic step's unknowns ``x = [q̈, f]``.
"""

from jumpgen.wholebody.dynamic.constraints.centre_of_pressure import CentreOfPressure
from jumpgen.wholebody.dynamic.constraints.contact import ContactAcceleration
from jumpgen.wholebody.dynamic.constraints.contact_transition import ContactTransition
from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.dynamic.constraints.equation_of_motion import FloatingBaseDynamics
from jumpgen.wholebody.dynamic.constraints.flight_clearance import FlightClearance
from jumpgen.wholebody.dynamic.constraints.flight_power import FlightPower
from jumpgen.wholebody.dynamic.constraints.friction import FrictionPyramid
from jumpgen.wholebody.dynamic.constraints.joint_braking import JointBraking
from jumpgen.wholebody.dynamic.constraints.torque_limit import TorqueLimit
from jumpgen.wholebody.dynamic.constraints.trunk_tilt import TrunkTilt

__all__ = [
    "CentreOfPressure",
    "ContactAcceleration",
    "ContactTransition",
    "Equality",
    "FlightClearance",
    "FlightPower",
    "FloatingBaseDynamics",
    "FrictionPyramid",
    "JointBraking",
    "TorqueLimit",
    "TrunkTilt",
]
