"""What happened to a scenario, in words: the status with every broken limit beside it.

One source for every headline (tables.md, report.html, the `run`/`reproduce` summary table,
the viewer, `jumpgen plan`): a scenario that "jumped" while its plan is infeasible or its servo
saturated is never shown as "jumped" alone.

Drawn from the saved files only:

* the plan's dynamics verdict, ``dynamics`` of ``<scenario>/plan.json`` (also copied into the
  scenario's ``summary.json`` entry): each violation's kind, where, worst value and what was
  allowed, with its unit (`VIOLATION_WORDING`, the units of `jumpgen.vocabulary.ViolationKind`);
* the simulation's servo saturation, ``tracking.torque_ratio_max`` and
  ``tracking.torque_ratio_joint`` of ``summary.json``: a joint whose simulated torque reached
  `SATURATION_RATIO` of its limit asked for more than its motor gives (MuJoCo clips it).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from jumpgen.results import PLAN_JSON, number_or_none
from jumpgen.vocabulary import ViolationKind, violation_kind, violation_unit

DIGITS = 3
"""Significant digits of the values shown (whole numbers from 100 on)."""
SATURATION_RATIO = 0.999
"""A simulated joint torque at this share of its limit or more: the servo saturated [-]."""


@dataclass(frozen=True)
class ViolationWording:
    """How one kind of plan violation reads.

    The unit of its worst value and limit is the kind's (`ViolationKind.unit`).

    Attributes:
        template: The headline, with ``{where}`` (the joint or contact point, empty for the
            contacts as a whole), ``{worst}`` and ``{limit}`` (each with its unit), e.g.
            ``{where}torque {worst} > {limit}``.
        limit_text: What the limit is, shown in the plan printout.
        worst_text: Said after the worst value in the plan printout (what it measures).
    """

    template: str
    limit_text: str
    worst_text: str = ""


VIOLATION_WORDING: dict[ViolationKind, ViolationWording] = {
    ViolationKind.PULL: ViolationWording(
        "the floor would pull: vertical force {worst} < {limit}", "the floor cannot pull"
    ),
    ViolationKind.COP: ViolationWording(
        "CoP {worst} outside its support (kept {limit} inside heel and toe)",
        "the margin the CoP keeps inside heel and toe",
        " outside the support narrowed by the margin",
    ),
    ViolationKind.FRICTION: ViolationWording(
        "friction: contact wrench error {worst} > {limit}",
        "the wrench tolerance",
    ),
    ViolationKind.TORQUE: ViolationWording(
        "{where}torque {worst} > {limit}", "the joint's torque limit"
    ),
    ViolationKind.FLIGHT_POWER: ViolationWording(
        "{where}flight power {worst} > {limit} (its ground peak)",
        "its role's ground-phase peak",
    ),
    ViolationKind.CLEARANCE: ViolationWording(
        "{where}below its take-off height in flight: {worst} < {limit}",
        "no foot lower than at take-off while the COM is above its take-off height",
        " from its take-off height",
    ),
    ViolationKind.RANGE: ViolationWording(
        "{where}outside its range: {worst} beyond {limit}",
        "the range end it crossed",
        " (the farthest angle)",
    ),
    ViolationKind.VELOCITY: ViolationWording(
        "{where}rate {worst} > {limit}", "the joint's velocity limit"
    ),
    ViolationKind.TILT: ViolationWording(
        "{where}tilt from the vertical {worst} > {limit}",
        "the simulation's fall bound on the trunk tilt (sim.fall_tilt_rad)",
    ),
}
"""Each kind of `jumpgen.dynamics.feasibility.DynamicViolation`: its wording."""
_UNKNOWN = ViolationWording("{where}{kind}: worst {worst}, allowed {limit}", "allowed")


def quantity(value: float | None, unit: str, digits: int = DIGITS) -> str:
    """A value with its unit, e.g. ``306 N·m``, ``0.0898 m`` (– when missing).

    Args:
        value: The number.
        unit: Its unit (empty for none).
        digits: Significant digits (whole numbers above ``10**digits`` are shown whole).
    """
    if value is None or not math.isfinite(value):
        return "–"
    text = f"{value:.0f}" if abs(value) >= 10 ** (digits - 1) else f"{value:.{digits}g}"
    return f"{text} {unit}" if unit else text


def wording_of(kind: str) -> ViolationWording:
    """The reading of a violation kind (a generic one for a kind this version lacks)."""
    known = violation_kind(kind)
    return _UNKNOWN if known is None else VIOLATION_WORDING.get(known, _UNKNOWN)


def violation_text(v: Mapping[str, Any]) -> str:
    """A violation as the headlines show it, e.g. ``waist_pitch torque 306 N·m > 150 N·m``.

    Args:
        v: One entry of plan.json ``dynamics.violations``.
    """
    kind = str(v.get("kind"))
    k = wording_of(kind)
    where = str(v.get("where", ""))
    return k.template.format(
        where="" if where in ("", "contacts") else f"{where} ",
        kind=kind,
        worst=quantity(number_or_none(v.get("worst")), violation_unit(kind)),
        limit=quantity(number_or_none(v.get("limit")), violation_unit(kind)),
    )


def violation_line(v: Mapping[str, Any]) -> str:
    """A violation with its time and both bounds in units (one line of `jumpgen plan`).

    E.g. ``torque at waist_pitch from 1.626 s for 0.206 s: worst 306 N·m, allowed 150 N·m
    (the joint's torque limit)``.
    """
    kind = str(v.get("kind"))
    k = wording_of(kind)
    t0 = number_or_none(v.get("time_s"))
    dt = number_or_none(v.get("duration_s"))
    worst = number_or_none(v.get("worst"))
    limit = number_or_none(v.get("limit"))
    when = "" if t0 is None else f" from {t0:.3f} s for {0.0 if dt is None else dt:.3f} s"
    unit = violation_unit(kind)
    return (
        f"{kind} at {v.get('where', '?')}{when}: worst {quantity(worst, unit)}{k.worst_text}, "
        f"allowed {quantity(limit, unit)} ({k.limit_text})"
    )


def _grouped(violations: Sequence[Mapping[str, Any]]) -> list[str]:
    """Violation texts, left/right twins with the same numbers merged (``l_knee/r_knee``)."""
    first: dict[tuple[str, str], Mapping[str, Any]] = {}
    wheres: dict[tuple[str, str], list[str]] = {}
    for v in violations:
        key = (str(v.get("kind")), violation_text({**v, "where": ""}))
        first.setdefault(key, v)
        where = str(v.get("where", ""))
        if where not in wheres.setdefault(key, []):
            wheres[key].append(where)
    return [violation_text({**first[key], "where": "/".join(wheres[key])}) for key in first]


@dataclass(frozen=True)
class Verdict:
    """What happened to one scenario and every limit it broke.

    Attributes:
        status: The simulation status (``jumped``, ``fell``, ...), or ``planned`` for a plan
            without a simulation.
        plan_checked: Whether the plan's dynamics verdict was saved (older folders lack it).
        plan_limits: Each broken limit of the plan, as text (left/right twins merged).
        plan_violations: How many violations plan.json lists (before merging twins).
        servo_checked: Whether the simulated torques were compared with their limits.
        servo_limits: The saturated servo, as text (empty when none saturated).
        torque_ratio_max: Largest simulated |torque| / limit [-] (NaN: unknown).
    """

    status: str
    plan_checked: bool
    plan_limits: tuple[str, ...]
    plan_violations: int
    servo_checked: bool
    servo_limits: tuple[str, ...]
    torque_ratio_max: float = math.nan

    @property
    def saturated(self) -> bool:
        """Whether a servo reached its torque limit in the simulation."""
        return bool(self.servo_limits)

    @property
    def limits(self) -> tuple[str, ...]:
        """Every broken limit: the plan's (prefixed ``plan:``) then the servo's."""
        return tuple(f"plan: {t}" for t in self.plan_limits) + tuple(
            f"servo: {t}" for t in self.servo_limits
        )

    @property
    def qualifiers(self) -> tuple[str, ...]:
        """Short words that must follow the status: ``plan infeasible``, ``servo saturated``.

        A folder that saved no verdict (older ones) gets none here; `limits_text` says so.
        """
        out = []
        if self.plan_limits:
            n = self.plan_violations
            out.append(f"plan infeasible ({n} violation{'s' if n != 1 else ''})")
        if self.saturated:
            out.append("servo saturated")
        return tuple(out)

    @property
    def headline(self) -> str:
        """The status with its qualifiers; the bare status only when nothing was broken.

        E.g. ``jumped, but plan infeasible (9 violations), servo saturated`` (the count is
        plan.json's, as `jumpgen plan` prints it).
        """
        if not self.qualifiers:
            return self.status
        return f"{self.status}, but " + ", ".join(self.qualifiers)

    def limits_text(self, sep: str = "; ") -> str:
        """Every broken limit joined by `sep` (``none`` when nothing was broken)."""
        if not self.limits:
            return "none" if self.plan_checked else "plan dynamics not saved"
        unsaved = () if self.plan_checked else ("plan dynamics not saved",)
        return sep.join((*unsaved, *self.limits))

    def full(self) -> str:
        """The headline with every broken limit, one sentence."""
        if not self.limits:
            return self.headline
        return f"{self.headline}: {self.limits_text()}"


def _mapping(x: Any) -> Mapping[str, Any]:
    return x if isinstance(x, Mapping) else {}


def dynamics_verdict(
    dynamics: Mapping[str, Any] | None,
) -> tuple[bool, tuple[str, ...], int]:
    """(checked, broken limits as text, violations) of plan.json ``dynamics``."""
    if not isinstance(dynamics, Mapping) or not isinstance(dynamics.get("violations"), list):
        return False, (), 0
    violations = [v for v in dynamics["violations"] if isinstance(v, Mapping)]
    return True, tuple(_grouped(violations)), len(violations)


def servo_verdict(tracking: Mapping[str, Any] | None) -> tuple[bool, tuple[str, ...], float]:
    """(checked, saturated servo as text, largest torque ratio) of summary.json ``tracking``."""
    ratio = number_or_none(_mapping(tracking).get("torque_ratio_max"))
    if ratio is None:
        return False, (), math.nan
    joint = str(_mapping(tracking).get("torque_ratio_joint") or "a joint")
    if ratio < SATURATION_RATIO:
        return True, (), ratio
    return True, (f"{joint} torque at {ratio * 100:.0f} % of its limit (saturated)",), ratio


def scenario_verdict(metrics: Mapping[str, Any], plan: Mapping[str, Any] | None = None) -> Verdict:
    """The verdict of one scenario.

    Args:
        metrics: Its ``summary.json`` scenarios entry (status, ``tracking``, ``dynamics``);
            for a plan without a simulation, an empty mapping.
        plan: Its ``plan.json``; its ``dynamics`` is used when given (else the summary's).
    """
    dynamics = _mapping(plan).get("dynamics") if plan is not None else None
    if dynamics is None:
        dynamics = metrics.get("dynamics")
    checked, limits, n = dynamics_verdict(dynamics)
    servo_checked, servo, ratio = servo_verdict(metrics.get("tracking"))
    status = str(metrics.get("status") or ("planned" if plan is not None else "–"))
    return Verdict(status, checked, limits, n, servo_checked, servo, ratio)


def read_plans(folder: Path, keys: Sequence[str]) -> dict[str, Mapping[str, Any]]:
    """The ``plan.json`` of each scenario key that has one in `folder` (unreadable: left out)."""
    plans: dict[str, Mapping[str, Any]] = {}
    for key in keys:
        path = Path(folder) / key / PLAN_JSON
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(data, Mapping):
            plans[key] = data
    return plans


def summary_verdicts(
    summary: Mapping[str, Any], plans: Mapping[str, Mapping[str, Any]] | None = None
) -> dict[str, Verdict]:
    """Scenario key -> verdict of every scenario of a summary (plans by key, when read)."""
    scenarios = _mapping(summary.get("scenarios"))
    plans = plans or {}
    return {key: scenario_verdict(_mapping(m), plans.get(key)) for key, m in scenarios.items()}
