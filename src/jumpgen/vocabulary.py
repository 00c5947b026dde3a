"""The project's vocabulary, each word defined once (standard library only).

Any layer may import this module. Members of a `StrEnum` equal their strings, so dictionary
keys, JSON, CSV and TOML stay the plain words.
"""

from __future__ import annotations

from enum import StrEnum


class Phase(StrEnum):
    """A phase of the motion, in the order a jump goes through them.

    Attributes:
        STAND: Standing still on the whole sole (a pause, e.g. before the jump).
        SHIFT: The preparatory COM shift toward the toe.
        SINKING: The COM going down to its lowest point (SLIP compression).
        PUSH_OFF: The COM going up from the lowest point, on the whole sole.
        TIPTOE: The push on the tiptoe, heels raised, until take-off.
        FLIGHT: No contact with the floor, from take-off on.
        LANDING: Back on the floor after a flight (not planned yet).
        STANDING: Standing after a landing (not planned yet).
    """

    STAND = "stand"
    SHIFT = "shift"
    SINKING = "sinking"
    PUSH_OFF = "push_off"
    TIPTOE = "tiptoe"
    FLIGHT = "flight"
    LANDING = "landing"
    STANDING = "standing"


PREPARATION_PHASES: frozenset[Phase] = frozenset({Phase.STAND, Phase.SHIFT})
"""Phases before the jumping motion proper: the jump starts at the first phase not in it."""
