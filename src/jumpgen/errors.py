"""Error hierarchy of jumpgen: every error the library raises derives from `JumpgenError`."""

from __future__ import annotations

from typing import Any


class JumpgenError(Exception):
    """Base class of every error jumpgen raises on purpose (the CLI maps it to exit code 2)."""


class ConfigError(JumpgenError):
    """A configuration value is missing, unknown, of the wrong type or out of range.

    Args:
        key: Dotted key of the offending entry, e.g. ``slip.stiffness_n_per_m``.
        value: The value that was given.
        allowed: What would have been accepted, in words.
    """

    def __init__(self, key: str, value: Any, allowed: str) -> None:
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"config: {key} = {value!r}: {allowed}")


class RobotSpecError(JumpgenError):
    """A robot spec or its MJCF model is missing, malformed or inconsistent."""


class PlanError(JumpgenError):
    """The task-space planner cannot produce references (e.g. no take-off is reached)."""


class WholeBodyError(JumpgenError):
    """The whole-body resolution failed (e.g. the motion left the reachable workspace)."""


class SimulationError(JumpgenError):
    """The physics simulation could not be set up or run."""


class CalibrationError(JumpgenError):
    """The calibration target cannot be reached in the range tried."""


class ResultsError(JumpgenError):
    """A results folder is missing files or holds malformed ones."""


class OutputDirError(JumpgenError):
    """An output folder is refused (it holds others' files, is in use, read-only, ...)."""


class StudyError(JumpgenError):
    """A study file (``jumpgen sweep``) is missing, malformed or names unknown keys."""
