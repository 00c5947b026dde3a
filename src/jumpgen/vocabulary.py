"""The project's vocabulary, each word defined once: roles, scenario keys, violation kinds, gravity.

Every layer may import this module (it sits left of all layers, like `jumpgen.errors`) and it
imports only the standard library. The enums are `enum.StrEnum`: a member *is* its string
(``Role.HIP == "hip"``), so dict keys, JSON, CSV and TOML are written exactly as the plain
strings were; a value read back from a file (a plain string) finds its member by equality.

- `Role`, `ROLES`: the six sagittal pitch roles of the paper, in the order of every 6-vector of
  role values (the robot spec's ``[roles]``, the reduced state ``s``, the role columns);
- `ScenarioKey`, `SCENARIO_KEYS`: the keys of the paper's three scenarios (§III), as folders,
  tables and the report name them; `jumpgen.planning.scenarios.Scenario` is the planning
  behaviour of each;
- `ViolationKind`: every way a plan's dynamics can fail (plan.json
  ``dynamics.violations[].kind``), each with the unit of its ``worst`` and ``limit``;
- `Phase`, `PREPARATION_PHASES`: the phases of the motion (`jumpgen.planning.phase_plan`
  orders them into segments);
- `GRAVITY_M_S2`: the one gravitational acceleration.
"""

from __future__ import annotations

from collections.abc import Mapping
from enum import StrEnum
from types import MappingProxyType

GRAVITY_M_S2 = 9.81
"""Gravitational acceleration [m/s²] (pointing down, −z)."""


class Role(StrEnum):
    """A sagittal pitch role: one angle of the plan, applied to the left and right joints."""

    SHOULDER = "shoulder"
    ELBOW = "elbow"
    TRUNK = "trunk"
    HIP = "hip"
    KNEE = "knee"
    ANKLE = "ankle"


ROLES: tuple[Role, ...] = tuple(Role)
"""The six roles in state order (``shoulder`` … ``ankle``)."""


class Phase(StrEnum):
    """A phase of the motion, in the order a jump goes through them.

    Attributes:
        STAND: Standing still on the whole sole (a pause, e.g. before the jump).
        SHIFT: The preparatory COM shift toward the toe.
        SINKING: The COM going down to its lowest point (SLIP compression).
        PUSH_OFF: The COM going up from the lowest point, on the whole sole.
        TIPTOE: The push on the tiptoe, heels raised, until take-off.
        FLIGHT: No contact with the floor, from take-off on.
        LANDING: Back on the floor after a flight: the impact absorbed down to the lowest COM.
        RECOVERY: After the landing's lowest point, the COM back up to the stance height.
        STANDING: Standing still after a landing.
    """

    STAND = "stand"
    SHIFT = "shift"
    SINKING = "sinking"
    PUSH_OFF = "push_off"
    TIPTOE = "tiptoe"
    FLIGHT = "flight"
    LANDING = "landing"
    RECOVERY = "recovery"
    STANDING = "standing"


PREPARATION_PHASES: frozenset[Phase] = frozenset({Phase.STAND, Phase.SHIFT})
"""Phases before the jumping motion proper: the jump starts at the first phase not in it."""


class ScenarioKey(StrEnum):
    """The key of a scenario of §III: its folder, its ``summary.json`` entry, its table row."""

    NO_SWING = "no_swing"
    ADD_SWING = "add_swing"
    ARM_SWING = "arm_swing"


SCENARIO_KEYS: tuple[ScenarioKey, ...] = tuple(ScenarioKey)
"""The three scenarios in the paper's order (No Swing, Add Swing, Arm Swing)."""


class ViolationKind(StrEnum):
    """One kind of plan violation (`jumpgen.dynamics.feasibility`); its unit is `unit`.

    ``pull``: a negative vertical ground force; ``cop``: the centre of pressure outside its
    support; ``friction``: a contact wrench error; ``torque``: a joint torque beyond its limit;
    ``flight_power``: a joint's flight power above its ground-phase peak; ``clearance``: a
    foot contact point below its take-off height in flight; ``range``: a joint outside its
    range; ``velocity``: a joint rate beyond its velocity limit; ``tilt``: the trunk tilted
    from the vertical beyond the simulation's fall bound (`jumpgen.robot.trunk`).
    """

    PULL = "pull"
    COP = "cop"
    FRICTION = "friction"
    TORQUE = "torque"
    FLIGHT_POWER = "flight_power"
    CLEARANCE = "clearance"
    RANGE = "range"
    VELOCITY = "velocity"
    TILT = "tilt"

    @property
    def unit(self) -> str:
        """The unit of a violation's ``worst`` value and its ``limit`` (`VIOLATION_UNITS`)."""
        return VIOLATION_UNITS[self]


VIOLATION_UNITS: Mapping[ViolationKind, str] = MappingProxyType(
    {
        ViolationKind.PULL: "N",
        ViolationKind.COP: "m",
        ViolationKind.FRICTION: "N",
        ViolationKind.TORQUE: "N·m",
        ViolationKind.FLIGHT_POWER: "W",
        ViolationKind.CLEARANCE: "m",
        ViolationKind.RANGE: "rad",
        ViolationKind.VELOCITY: "rad/s",
        ViolationKind.TILT: "rad",
    }
)
"""The unit of each violation kind's ``worst`` and ``limit`` (plan.json ``dynamics``)."""


def violation_kind(text: str) -> ViolationKind | None:
    """The kind a string read from a file names (None for a kind this version lacks)."""
    return next((kind for kind in ViolationKind if kind == text), None)


def violation_unit(text: str) -> str:
    """The unit of the kind a string read from a file names (``""`` for an unknown kind)."""
    kind = violation_kind(text)
    return "" if kind is None else kind.unit
