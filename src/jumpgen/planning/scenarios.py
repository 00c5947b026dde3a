"""The three compared scenarios of §III."""

from __future__ import annotations

from enum import Enum

from jumpgen.errors import ConfigError
from jumpgen.vocabulary import ScenarioKey


class Scenario(Enum):
    """No Swing (arms fixed), Add Swing (No Swing plan + arm swing), Arm Swing (Eq. 2).

    Each member's value is its key (`jumpgen.vocabulary.ScenarioKey`, the one definition the
    report shares).
    """

    NO_SWING = ScenarioKey.NO_SWING
    ADD_SWING = ScenarioKey.ADD_SWING
    ARM_SWING = ScenarioKey.ARM_SWING

    @property
    def key(self) -> str:
        """Identifier for files and tables, e.g. ``"no_swing"`` (a `ScenarioKey`)."""
        return self.value

    @property
    def cli_name(self) -> str:
        """Command-line spelling, e.g. ``"no-swing"``."""
        return self.value.replace("_", "-")

    @property
    def swings_arms(self) -> bool:
        """Whether the arm references are the swing (Add Swing, Arm Swing)."""
        return self is not Scenario.NO_SWING

    @property
    def arm_in_slip(self) -> bool:
        """Whether the swing enters the COM plan (Eq. 2): Arm Swing only."""
        return self is Scenario.ARM_SWING


def parse_scenario(name: str) -> Scenario:
    """Scenario from its CLI name or key (``"arm-swing"`` or ``"arm_swing"``).

    Raises:
        ConfigError: Unknown name; the message lists the allowed names.
    """
    for s in Scenario:
        if name in (s.cli_name, s.key):
            return s
    raise ConfigError("scenario", name, "one of " + ", ".join(s.cli_name for s in Scenario))
