"""One palette and naming for every table, figure and frame: scenarios, phases, roles."""

from __future__ import annotations

from collections.abc import Iterable

from jumpgen.vocabulary import ROLES, SCENARIO_KEYS, Phase, ScenarioKey

SCENARIO_ORDER: tuple[str, ...] = SCENARIO_KEYS
"""The paper's three scenarios in the order they are shown."""

SCENARIO_LABELS: dict[str, str] = {
    ScenarioKey.NO_SWING: "No Swing",
    ScenarioKey.ADD_SWING: "Add Swing",
    ScenarioKey.ARM_SWING: "Arm Swing",
}

SCENARIO_COLOURS: dict[str, str] = {
    ScenarioKey.NO_SWING: "#7f7f7f",
    ScenarioKey.ADD_SWING: "#ff7f0e",
    ScenarioKey.ARM_SWING: "#1f77b4",
}

PHASE_LABELS: dict[str, str] = {
    **{p: p.value.replace("_", "-") for p in Phase},
    Phase.SHIFT: "COM shift",
}
"""The display name of every phase (keyed by `Phase`): its value, ``-`` for ``_``."""

PHASE_COLOURS: dict[str, str] = {
    Phase.STAND: "#dadaeb",
    Phase.SHIFT: "#f0ecc0",
    Phase.SINKING: "#c6dbef",
    Phase.PUSH_OFF: "#c7e9c0",
    Phase.TIPTOE: "#fdd0a2",
    Phase.FLIGHT: "#e5e5e5",
    Phase.LANDING: "#fcbba1",
    Phase.RECOVERY: "#fde0c5",
    Phase.STANDING: "#d9f0d3",
}
"""The shading colour of every phase (keyed by `Phase`)."""

ROLE_LABELS: dict[str, str] = {role: role.capitalize() for role in ROLES}
"""The display name of each role (``Shoulder`` … ``Ankle``)."""

FALLBACK_COLOUR = "#2ca02c"
FALLBACK_PHASE_COLOUR = "#e0d8f0"


def phase_label(phase: str) -> str:
    """Return the display name of a phase (underscores as spaces if unknown)."""
    return PHASE_LABELS.get(phase, phase.replace("_", " "))


def phase_colour(phase: str) -> str:
    """Return the shading colour of a phase (a fallback colour if unknown)."""
    return PHASE_COLOURS.get(phase, FALLBACK_PHASE_COLOUR)


def scenario_label(key: str) -> str:
    """Return the display name of a scenario key (the key itself if unknown)."""
    return SCENARIO_LABELS.get(key, key)


def scenario_colour(key: str) -> str:
    """Return the colour of a scenario (a fallback colour if unknown)."""
    return SCENARIO_COLOURS.get(key, FALLBACK_COLOUR)


def ordered_scenarios(keys: Iterable[str]) -> list[str]:
    """Return scenario keys in the paper's order, unknown keys after them (sorted)."""
    keys = list(keys)
    known = [k for k in SCENARIO_ORDER if k in keys]
    return known + sorted(k for k in keys if k not in SCENARIO_ORDER)
