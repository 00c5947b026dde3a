"""One palette and naming for every table, figure and frame: scenarios, phases, roles."""

from __future__ import annotations

from collections.abc import Iterable

from jumpgen.vocabulary import ROLES, SCENARIO_KEYS, ScenarioKey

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

PHASES: tuple[str, ...] = ("sinking", "push_off", "tiptoe", "flight")
"""Motion phases in time order (as in references.csv)."""

PHASE_LABELS: dict[str, str] = {
    "shift": "COM shift",
    "sinking": "sinking",
    "push_off": "push-off",
    "tiptoe": "tiptoe",
    "flight": "flight",
}

PHASE_COLOURS: dict[str, str] = {
    "shift": "#f0ecc0",
    "sinking": "#c6dbef",
    "push_off": "#c7e9c0",
    "tiptoe": "#fdd0a2",
    "flight": "#e5e5e5",
}

ROLE_LABELS: dict[str, str] = {role: role.capitalize() for role in ROLES}
"""The display name of each role (``Shoulder`` … ``Ankle``)."""

FALLBACK_COLOUR = "#2ca02c"
FALLBACK_PHASE_COLOUR = "#e0d8f0"


def phase_label(phase: str) -> str:
    """Return the display name of a phase (underscores as spaces if unknown)."""
    return PHASE_LABELS.get(phase, phase.replace("_", " "))


def phase_colour(phase: str) -> str:
    """Return the shading colour of a phase."""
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
