"""Caps on a simulated landing: the loads a study or an optimise problem may bound.

A study file's ``[caps]`` table, or an optimise problem's (beside ``[caps.peak_power_w]``)::

    [caps]
    must_land = true                  # the simulation's status must be "landed"
    max_landing_force_bw = 12.0       # landing.peak_force_bw: peak ground force / weight [-]
    max_landing_joint_power_w = 1500  # the largest landing.peak_power_w of any joint [W]
    max_landing_torque_share = 1.0    # the largest landing.torque_share (torque / limit) [-]

Every cap is off unless given (`LANDING_CAPS` has each one's unit and bounds). A run is over
a cap when its landing metric is above it, or when it has no such metric (no landing was
simulated, or the run failed): a load that was not measured is not shown to be within its
cap. The landing metrics are those of summary.json ``landing`` (`jumpgen.sim.landing_metrics`,
docs/results-format.md), read here from their flattened names (``landing.peak_force_bw``,
``landing.peak_power_w.<joint>``), as the sweep table holds them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from jumpgen.errors import StudyError
from jumpgen.results.sweep_table import CAPS_BROKEN, CAPS_MET

LANDED = "landed"
"""The simulation's status of a run that landed and stood still (`jumpgen.sim.SimStatus`)."""
MUST_LAND = "must_land"


@dataclass(frozen=True)
class CapSpec:
    """One numeric landing cap: what it bounds and the values it may take.

    Attributes:
        name: Its key in ``[caps]``.
        column: The landing metric, flattened (``landing.peak_force_bw``); a metric per
            joint (``landing.peak_power_w``) is bounded by its largest joint.
        what: Its words in a message (``landing force``).
        unit: The unit of the cap and the metric.
        upper: The largest allowed cap (every cap is above 0).
        per_joint: Whether the metric is one value per joint.
    """

    name: str
    column: str
    what: str
    unit: str
    upper: float
    per_joint: bool


LANDING_CAPS: tuple[CapSpec, ...] = (
    CapSpec("max_landing_force_bw", "landing.peak_force_bw", "landing force", "BW", 1000.0, False),
    CapSpec("max_landing_joint_power_w", "landing.peak_power_w", "landing power", "W", 1e5, True),
    CapSpec(
        "max_landing_torque_share", "landing.torque_share", "landing torque share", "-", 10.0, True
    ),
)
"""The numeric landing caps: peak ground force over body weight [-] (up to 1000), peak joint
power [W] (up to 100 000, the power caps' bound), peak joint torque over its limit [-] (up to
10; 1 keeps every joint within its limit)."""
CAP_KEYS = (MUST_LAND, *(c.name for c in LANDING_CAPS))


@dataclass(frozen=True)
class CapBreak:
    """One cap a run broke.

    Attributes:
        name: The cap's key (``max_landing_force_bw``, ``must_land``).
        text: What happened, in words (``landing force 11.6 BW at most 8 BW``).
        excess: How far over: the metric over its cap less 1, or 1 for a missing metric
            and for ``must_land`` [-].
    """

    name: str
    text: str
    excess: float


@dataclass(frozen=True)
class LandingCaps:
    """The landing caps of a study or problem (None: that cap is off).

    Attributes:
        must_land: The status must be ``landed``.
        max_landing_force_bw: Peak ground force over body weight [-].
        max_landing_joint_power_w: Peak power of any joint [W].
        max_landing_torque_share: Peak torque over its limit of any joint [-].
    """

    must_land: bool = False
    max_landing_force_bw: float | None = None
    max_landing_joint_power_w: float | None = None
    max_landing_torque_share: float | None = None

    @property
    def any(self) -> bool:
        """Whether any cap is on."""
        return self.must_land or any(self.value(c) is not None for c in LANDING_CAPS)

    def value(self, spec: CapSpec) -> float | None:
        """The cap of ``spec`` (None: off)."""
        value: float | None = getattr(self, spec.name)
        return value

    def to_dict(self) -> dict[str, Any]:
        """The caps that are on (sweep.json, optimise.json)."""
        out: dict[str, Any] = {MUST_LAND: True} if self.must_land else {}
        out.update({c.name: self.value(c) for c in LANDING_CAPS if self.value(c) is not None})
        return out

    def breaks(self, status: str, row: Mapping[str, Any]) -> tuple[CapBreak, ...]:
        """The caps a run broke, from its status and its flattened metrics (a sweep row).

        Args:
            status: The simulation's status (``landed``, ``fell``, ..., or ``failed``).
            row: Its metrics with flattened names (``landing.peak_force_bw``, ...).
        """
        out = []
        if self.must_land and status != LANDED:
            out.append(CapBreak(MUST_LAND, f"did not land ({status})", 1.0))
        for spec in LANDING_CAPS:
            cap = self.value(spec)
            if cap is None:
                continue
            value, where = _largest(row, spec)
            if value is None:
                out.append(CapBreak(spec.name, f"no {spec.what} measured (no landing)", 1.0))
            elif value > cap:
                at = f" at {where}" if where else ""
                unit = "" if spec.unit == "-" else f" {spec.unit}"
                text = f"{spec.what} {value:.3g}{unit}{at} over its {cap:g}{unit} cap"
                out.append(CapBreak(spec.name, text, value / cap - 1.0))
        return tuple(out)


def _largest(row: Mapping[str, Any], spec: CapSpec) -> tuple[float | None, str]:
    """The metric of ``spec`` in ``row`` (its largest joint and the joint's name)."""
    if not spec.per_joint:
        return _finite(row.get(spec.column)), ""
    prefix = spec.column + "."
    joints = {
        k[len(prefix) :]: v
        for k, v in row.items()
        if k.startswith(prefix) and _finite(v) is not None
    }
    if not joints:
        return None, ""
    joint = max(joints, key=lambda j: float(joints[j]))
    return float(joints[joint]), joint


def _finite(value: Any) -> float | None:
    number = isinstance(value, int | float) and not isinstance(value, bool)
    return float(value) if number and math.isfinite(value) else None


def parse_landing_caps(
    table: Mapping[str, Any], fail: Callable[[str], StudyError], ignore: tuple[str, ...] = ()
) -> LandingCaps:
    """The landing caps of a ``[caps]`` table, each value checked (one line on error).

    Args:
        table: The ``[caps]`` table.
        fail: Makes the error of one message (the file's name in front).
        ignore: Other keys the table may hold (``peak_power_w`` in an optimise problem).

    Raises:
        StudyError: An unknown key, or a value of the wrong kind or out of its bounds.
    """
    if not isinstance(table, Mapping):
        raise fail("caps must be a table [caps]")
    unknown = sorted(set(table) - {*CAP_KEYS, *ignore})
    if unknown:
        raise fail(f"unknown caps {unknown}; known: {', '.join((*CAP_KEYS, *ignore))}")
    must = table.get(MUST_LAND, False)
    if not isinstance(must, bool):
        raise fail(f"caps.{MUST_LAND} = {must!r}: allowed: true or false")
    values: dict[str, float] = {}
    for spec in LANDING_CAPS:
        if spec.name not in table:
            continue
        value = table[spec.name]
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not number or not math.isfinite(value) or not 0 < value <= spec.upper:
            raise fail(
                f"caps.{spec.name} = {value!r}: allowed: a number > 0 and at most "
                f"{spec.upper:g} [{spec.unit}]"
            )
        values[spec.name] = float(value)
    return LandingCaps(must_land=must, **values)


def cap_cells(caps: LandingCaps, row: Mapping[str, Any]) -> dict[str, Any]:
    """The sweep table's `CAPS_MET` and `CAPS_BROKEN` of one row (its status and metrics)."""
    broken = caps.breaks(str(row.get("status")), row)
    return {CAPS_MET: not broken, CAPS_BROKEN: "; ".join(f"{b.name}: {b.text}" for b in broken)}
