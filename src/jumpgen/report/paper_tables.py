"""Table I (motion figures) and Table II (peak power), as data and as markdown."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from jumpgen.config import JumpgenConfig
from jumpgen.config.fields import info_of
from jumpgen.errors import ResultsError
from jumpgen.report.methods import method_label, short_label, summary_method
from jumpgen.report.palette import ROLE_LABELS, ordered_scenarios, scenario_label
from jumpgen.report.paper_claims import (
    CLAIMS,
    HEIGHT_RATIO_REPRODUCED,
    ClaimContext,
    ClaimVerdict,
    check_add_below_no,
    check_claims,
    check_height_ratio,
    claim_context,
)
from jumpgen.report.verdict import Verdict, summary_verdicts
from jumpgen.results import number_or_none
from jumpgen.vocabulary import SCENARIO_KEYS, Role

PAPER_PEAK_POWER_W: dict[str, dict[str, float | None]] = {
    role: dict(zip(SCENARIO_KEYS, watts, strict=True))
    for role, watts in (
        (Role.SHOULDER, (None, 500.0, 350.0)),
        (Role.ELBOW, (None, 80.0, 200.0)),
        (Role.TRUNK, (80.0, 420.0, 100.0)),
        (Role.HIP, (120.0, 200.0, 150.0)),
        (Role.KNEE, (400.0, 400.0, 400.0)),
        (Role.ANKLE, (300.0, 250.0, 300.0)),
    )
}
"""Table II of the paper: maximum instantaneous output per pitch role [W] (– = None), the
columns No Swing, Add Swing, Arm Swing (`SCENARIO_KEYS` order)."""

PAPER_HEIGHT_RATIO = 4.0
"""The paper's claim: Arm Swing jumps "almost four times" as high as No Swing."""
DASH = "–"

Formatter = Callable[[Any], str]


@dataclass(frozen=True)
class Table:
    """A table ready to be written as markdown or HTML.

    Attributes:
        title: Heading of the table.
        headers: Column headers (with units).
        rows: Cells, already formatted as text (a newline in a cell is a line break).
        notes: Sentences shown under the table.
    """

    title: str
    headers: list[str]
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)


def number(digits: int, scale: float = 1.0) -> Formatter:
    """Return a formatter of numbers with ``digits`` decimals (after ``scale``); – for null."""

    def fmt(x: Any) -> str:
        value = number_or_none(x)
        return DASH if value is None else f"{value * scale:.{digits}f}"

    return fmt


def text(x: Any) -> str:
    """Format a free value: – for null, yes/no for booleans, str otherwise."""
    if x is None:
        return DASH
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return DASH if not math.isfinite(x) else f"{x:.4g}"
    return str(x)


TABLE_ONE_ROWS: tuple[tuple[str, str, Formatter], ...] = (
    ("Jump height [m]", "jump_height_m", number(3)),
    ("Take-off velocity [m/s]", "takeoff_velocity_mps", number(3)),
    ("Take-off horizontal velocity [m/s]", "takeoff_velocity_x_mps", number(3)),
    ("Take-off time [s]", "takeoff_time_s", number(3)),
    ("Flight time [s]", "flight_time_s", number(3)),
    ("Sink depth [m]", "sink_depth_m", number(3)),
    ("Foot clearance [m]", "foot_clearance_m", number(3)),
    ("Tiptoe fraction [–]", "tiptoe_fraction", number(2)),
    ("Heel penetration [mm]", "heel_penetration_m", number(1, 1000.0)),
    ("ZMP in support [–]", "zmp_in_support", text),
    ("Take-off pitch rate [rad/s]", "takeoff_pitch_rate_rad_s", number(3)),
    ("Largest base pitch rate [rad/s]", "peak_pitch_rate_rad_s", number(3)),
)
"""Table I: row label (with unit), summary key, formatter (after the status rows)."""

CALIBRATION_ROWS: tuple[tuple[str, str, Formatter], ...] = (
    ("Calibration parameter", "parameter", text),
    ("Calibration value", "value", text),
    ("Calibration iterations", "iterations", text),
    ("Calibration knee peak [W]", "knee_peak_w", number(0)),
    ("Calibration stop", "stop", text),
    ("Calibration binding limit", "binding_limit", text),
)
"""Rows of a calibrated scenario's ``calibration`` entry (– for an uncalibrated one, except
the parameter and its configured value)."""

PLANNED_ROWS: tuple[tuple[str, str, Formatter], ...] = (
    ("Planned jump height [m]", "jump_height_m", number(3)),
    ("Planned take-off velocity [m/s]", "takeoff_velocity_mps", number(3)),
    ("Planned take-off horizontal velocity [m/s]", "takeoff_velocity_x_mps", number(3)),
)


def count(x: Any) -> str:
    """Format the length of a list (– when missing)."""
    return str(len(x)) if isinstance(x, list) else DASH


RESIDUAL_ROWS: tuple[tuple[str, str, Formatter], ...] = (
    ("Plan: largest COM error [mm]", "com_max_m", number(1, 1000.0)),
    ("Plan: time at a joint-rate limit [s]", "limits_active_s", number(3)),
    ("Plan: joints leaving their range", "joint_limit_violations", count),
    ("Plan: joints over their velocity limit", "joint_speed_violations", count),
)


def scenario_metrics(summary: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    """Return the per-scenario metrics of a summary in display order.

    Raises:
        ResultsError: ``scenarios`` is missing, not a table, empty, or holds a non-table.
    """
    scenarios = summary.get("scenarios") if isinstance(summary, Mapping) else None
    if not isinstance(scenarios, Mapping) or not scenarios:
        raise ResultsError("summary.json: missing or empty 'scenarios' table")
    for key, value in scenarios.items():
        if not isinstance(value, Mapping):
            raise ResultsError(f"summary.json: scenarios.{key} is not a table")
    return {key: scenarios[key] for key in ordered_scenarios(scenarios)}


def _sub(metrics: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = metrics.get(key)
    return value if isinstance(value, Mapping) else {}


def _servo_cell(metrics: Mapping[str, Any]) -> str:
    tr = _sub(metrics, "tracking")
    ratio = number_or_none(tr.get("torque_ratio_max"))
    if ratio is None:
        return DASH
    return f"{ratio * 100:.0f} % ({tr.get('torque_ratio_joint') or '?'})"


def verdict_rows(verdicts: Mapping[str, Verdict]) -> list[list[str]]:
    """The first rows of Table I: the status with its qualifiers, then every broken limit."""
    return [
        ["Status", *(v.headline for v in verdicts.values())],
        ["Broken limits", *(v.limits_text(sep="\n") for v in verdicts.values())],
    ]


def table_one(
    summary: Mapping[str, Any], plans: Mapping[str, Mapping[str, Any]] | None = None
) -> Table:
    """Return Table I: the motion figures of each scenario side by side, with the verdict.

    Args:
        summary: ``summary.json``.
        plans: Scenario key -> its ``plan.json`` (the plan's dynamics verdict is read from
            there when given, else from the summary's copy).
    """
    scen = scenario_metrics(summary)
    verdicts = summary_verdicts(summary, plans)
    verdicts = {key: verdicts[key] for key in scen}
    rows = verdict_rows(verdicts)
    rows += [
        [label, *(fmt(m.get(key)) for m in scen.values())] for label, key, fmt in TABLE_ONE_ROWS
    ]
    rows.append(["Largest simulated torque / limit", *(_servo_cell(m) for m in scen.values())])
    rows += [
        [label, *(fmt(_sub(m, "planned").get(key)) for m in scen.values())]
        for label, key, fmt in PLANNED_ROWS
    ]
    rows += [
        [label, *(fmt(_sub(m, "residuals").get(key)) for m in scen.values())]
        for label, key, fmt in RESIDUAL_ROWS
    ]
    rows.append(
        [
            "Calibration",
            *(calibration_status(summary, m, verdicts[k]) for k, m in scen.items()),
        ]
    )
    rows += [
        [label, *(_calibration_cell(summary, m, key, fmt) for m in scen.values())]
        for label, key, fmt in CALIBRATION_ROWS
    ]
    headers = ["Measure", *(scenario_label(k) for k in scen)]
    notes = [*claim_notes(scen), target_note(summary)]
    title = f"Table I: jump height and motion figures (simulated), {_method_words(summary)}"
    return Table(title, headers, rows, notes)


def _method_words(summary: Mapping[str, Any]) -> str:
    return method_label(summary_method(summary))


def table_two(summary: Mapping[str, Any]) -> Table:
    """Return Table II: peak power per pitch role over the ground phase, ours beside the paper's."""
    scen = scenario_metrics(summary)
    headers = ["Joint"]
    for key in scen:
        headers += [f"{scenario_label(key)} ours [W]", f"{scenario_label(key)} paper [W]"]
    fmt = number(0)
    rows = []
    for role, label in ROLE_LABELS.items():
        row = [label]
        for key, m in scen.items():
            row += [fmt(_sub(m, "peak_power_w").get(role)), fmt(PAPER_PEAK_POWER_W[role].get(key))]
        rows.append(row)
    notes = [
        "Peak |τ·q̇| of the larger side over the ground phase (start to take-off). "
        "The paper's No Swing arms are fixed (–)."
    ]
    title = f"Table II: maximum instantaneous output of each joint, {_method_words(summary)}"
    return Table(title, headers, rows, notes)


def ratio_note(scen: Mapping[str, Mapping[str, Any]]) -> str:
    """Return the sentence comparing our Arm Swing / No Swing height ratio with the paper's."""
    check = check_height_ratio(scen, ClaimContext())
    claim = 'paper: "almost four times" (≈ 4)'
    lo, hi = HEIGHT_RATIO_REPRODUCED
    verdict = {
        ClaimVerdict.REPRODUCED: (
            "Reproduced: Arm Swing jumps about four times as high as No Swing."
        ),
        ClaimVerdict.PARTLY: (
            f"Partly reproduced: Arm Swing jumps higher than No Swing, but not "
            f"{lo:g}–{hi:g} times as high."
        ),
        ClaimVerdict.NOT_REPRODUCED: (
            "Not reproduced: Arm Swing does not jump higher than No Swing."
        ),
    }
    if check.verdict is ClaimVerdict.NOT_AVAILABLE:
        return f"Jump height ratio Arm Swing / No Swing: not available here ({claim})."
    return (
        f"Jump height ratio Arm Swing / No Swing: ours {check.ours} ({claim}). "
        f"{verdict[check.verdict]}"
    )


def add_swing_note(scen: Mapping[str, Mapping[str, Any]]) -> str:
    """Return the sentence checking the paper's 'Add Swing lower than No Swing'."""
    check = check_add_below_no(scen, ClaimContext())
    claim = "paper: Add Swing jumps lower than No Swing"
    if check.verdict is ClaimVerdict.NOT_AVAILABLE:
        return f"Add Swing vs No Swing: not available here ({claim})."
    verdict = (
        "Reproduced: Add Swing is lower."
        if check.verdict is ClaimVerdict.REPRODUCED
        else "Not reproduced: Add Swing is not lower."
    )
    return f"Add Swing vs No Swing: ours {check.ours} ({claim}). {verdict}"


def claims_table(runs: Mapping[str, Mapping[str, Any]]) -> Table:
    """The paper's claims checked on each method's scenarios (`paper_claims.CLAIMS`).

    Args:
        runs: Method -> its folder's summary.json (one column pair per method).
    """
    headers = ["The paper", "Verdict rule"]
    checks = []
    for method, summary in runs.items():
        headers += [f"{short_label(method)}: ours", f"{short_label(method)}: verdict"]
        checks.append(check_claims(scenario_metrics(summary), claim_context(summary)))
    rows = [
        [
            claim.paper,
            claim.rule,
            *(x for c in checks for x in (c[claim.key].ours, str(c[claim.key].verdict))),
        ]
        for claim in CLAIMS
    ]
    notes = [
        "Each verdict is computed from the saved summary.json by jumpgen.report.paper_claims; "
        "the rule column is this project's reading of the paper's words (docs/results.md)."
    ]
    return Table("The paper's claims, checked for each method", headers, rows, notes)


def _calibration(metrics: Mapping[str, Any]) -> Mapping[str, Any] | None:
    """The ``calibration`` entry of a scenario, None when it was not calibrated."""
    cal = metrics.get("calibration")
    return cal if isinstance(cal, Mapping) else None


def _config(summary: Mapping[str, Any], dotted: str) -> Any:
    """The value of a dotted key in the summary's ``config`` (None when not saved)."""
    section, _, name = dotted.partition(".")
    return _sub(_sub(summary, "config"), section).get(name)


def calibrated_parameter(summary: Mapping[str, Any]) -> str:
    """The dotted key the calibration adjusts (as configured; the default when not saved)."""
    key = _sub(_sub(summary, "config"), "calibration").get("parameter")
    return key if isinstance(key, str) else JumpgenConfig().calibration.parameter


def parameter_unit(dotted: str) -> str:
    """The unit of a dotted configuration key, e.g. ``m``; empty when unknown or none."""
    section, _, name = dotted.partition(".")
    for sec in dataclasses.fields(JumpgenConfig):
        if sec.name != section:
            continue
        for f in dataclasses.fields(getattr(JumpgenConfig(), section)):
            if f.name == name:
                unit = info_of(f).unit
                return "" if unit == "-" else unit
    return ""


def with_unit(value: Any, key: str) -> str:
    """A parameter value with the unit of its dotted key, e.g. ``0.05 m`` (– for null)."""
    number = number_or_none(value)
    if number is None:
        return DASH
    unit = parameter_unit(key)
    return f"{number:.4g}" + (f" {unit}" if unit else "")


def configured_value(summary: Mapping[str, Any]) -> str:
    """The calibrated parameter as configured, with its unit, e.g. ``0.05 m`` (– if unsaved)."""
    key = calibrated_parameter(summary)
    return with_unit(_config(summary, key), key)


def calibration_status(
    summary: Mapping[str, Any], metrics: Mapping[str, Any], verdict: Verdict | None = None
) -> str:
    """What was done to one scenario: ``to 400 W, reached`` / ``not reached`` / not calibrated.

    With the scenario's `verdict`, a reached target is followed by what the run broke
    (``to 400 W, reached, but plan infeasible (9 violations), servo saturated``).
    """
    cal = _calibration(metrics)
    if cal is None:
        return "not calibrated"
    out = f"to {number(0)(summary.get('knee_power_target_w'))} W"
    reached = cal.get("reached")
    if isinstance(reached, bool):
        out += ", reached" if reached else ", not reached"
    if verdict is not None and verdict.qualifiers:
        out += ", but " + ", ".join(verdict.qualifiers)
    return out


def _calibration_cell(
    summary: Mapping[str, Any], metrics: Mapping[str, Any], key: str, fmt: Formatter
) -> str:
    cal = _calibration(metrics)
    if cal is not None and key in ("stop", "binding_limit"):
        return str(cal.get(key) or DASH)
    if cal is not None and key == "value":
        parameter = cal.get("parameter")
        return with_unit(cal.get("value"), parameter if isinstance(parameter, str) else "")
    if cal is not None:
        return fmt(cal.get(key))
    if key == "parameter":
        return calibrated_parameter(summary)
    if key == "value":
        return f"{configured_value(summary)} (as configured)"
    return DASH


def target_note(summary: Mapping[str, Any]) -> str:
    """Return the sentence saying what was done to the knee peak power.

    Calibrated scenarios: the parameter, the target and those that missed it; uncalibrated
    ones: the parameter's configured value (the knee peak is then as simulated).
    """
    target = number(0)(summary.get("knee_power_target_w"))
    paper = "paper: approximately 400 W in all three"
    scen = scenario_metrics(summary)
    calibrated = {key: cal for key, m in scen.items() if (cal := _calibration(m)) is not None}
    uncalibrated = [key for key in scen if key not in calibrated]
    notes = []
    if calibrated:
        parameter = calibrated_parameter(summary)
        who = "Each scenario is" if not uncalibrated else ", ".join(calibrated) + ":"
        notes.append(
            f"{who} calibrated ({parameter}) to a knee peak power of {target} W ({paper})."
        )
        missed = [
            f"{key} (closest {number(0)(cal.get('knee_peak_w'))} W)"
            for key, cal in calibrated.items()
            if cal.get("reached") is False
        ]
        if missed:
            notes.append("Not reached within the tolerance: " + ", ".join(missed) + ".")
    if uncalibrated:
        who = "" if not calibrated else " (" + ", ".join(uncalibrated) + ")"
        notes.append(
            f"Not calibrated{who}: {calibrated_parameter(summary)} as configured = "
            f"{configured_value(summary)}; the knee peak power is as simulated, not adjusted "
            f"to the {target} W target ({paper})."
        )
    return " ".join(notes)


def claim_notes(scen: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """Return the paper's two jump-height claims next to ours, with verdicts."""
    return [ratio_note(scen), add_swing_note(scen)]


def _md_cell(cell: str) -> str:
    return cell.replace("|", "\\|").replace("\n", "<br>")


def table_markdown(table: Table) -> str:
    """Return one table as a markdown section (heading, pipe table, notes)."""
    lines = [
        f"## {table.title}",
        "",
        "| " + " | ".join(map(_md_cell, table.headers)) + " |",
        "|" + "|".join(["---"] + ["---:"] * (len(table.headers) - 1)) + "|",
    ]
    lines += ["| " + " | ".join(map(_md_cell, row)) + " |" for row in table.rows]
    if table.notes:
        lines.append("")
        lines += [f"- {note}" for note in table.notes]
    return "\n".join(lines) + "\n"


def _largest_share(shares: Any) -> str:
    """The largest value of a joint -> number mapping, with its joint."""
    if not isinstance(shares, Mapping):
        return "–"
    items = [(float(v), k) for k, v in shares.items() if v is not None and math.isfinite(v)]
    if not items:
        return "–"
    value, joint = max(items)
    return f"{value:.2f} ({joint})"


LANDING_ROWS: tuple[tuple[str, str, Formatter], ...] = (
    ("touchdown [s]", "touchdown_time_s", number(3)),
    ("touchdown v_z [m/s]", "touchdown_velocity_mps", number(2)),
    ("touchdown v_x [m/s]", "touchdown_velocity_x_mps", number(2)),
    ("peak ground force [body weights]", "peak_force_bw", number(2)),
    ("time to standstill [s]", "time_to_standstill_s", number(3)),
    ("largest torque / limit", "torque_share", _largest_share),
    ("servo saturated [share of samples]", "saturated_share", number(3)),
    ("COM drift [m]", "com_drift_m", number(3)),
    ("foot slide [m]", "foot_slide_m", number(3)),
    ("largest base pitch off the stance [rad]", "max_base_pitch_rad", number(3)),
    ("limits gave way [share of periods]", "given_way_share", number(3)),
)
"""Row label (with unit), the `landing` key, its formatter."""


def landing_table(summary: Mapping[str, Any]) -> Table | None:
    """The landing of every scenario (None when no scenario simulated one)."""
    scen = scenario_metrics(summary)
    landings = {k: m.get("landing") for k, m in scen.items()}
    if not any(isinstance(v, Mapping) for v in landings.values()):
        return None
    rows = [["status", *(text(m.get("status")) for m in scen.values())]]
    for label, key, fmt in LANDING_ROWS:
        cells = [fmt(v.get(key)) if isinstance(v, Mapping) else "–" for v in landings.values()]
        rows.append([label, *cells])
    return Table(
        title="Landing (simulated to standstill, docs/simulation.md 'Landing')",
        headers=["", *scen],
        rows=rows,
        notes=[
            "measured in MuJoCo from the touchdown to the end of the run; the torque is the "
            "largest peak |τ| over a joint's spec limit"
        ],
    )


def report_tables(
    summary: Mapping[str, Any], plans: Mapping[str, Mapping[str, Any]] | None = None
) -> list[Table]:
    """Return Table I and Table II of a summary (`plans`: as for `table_one`).

    The landing table (`landing_table`) follows when a scenario simulated its landing.
    """
    landing = landing_table(summary)
    return [table_one(summary, plans), table_two(summary), *([landing] if landing else [])]


def render_tables(
    summary: Mapping[str, Any], plans: Mapping[str, Mapping[str, Any]] | None = None
) -> str:
    """Return the markdown of ``tables.md``: Table I and Table II.

    Args:
        summary: The content of ``summary.json``.
        plans: Scenario key -> its ``plan.json`` (as for `table_one`).

    Raises:
        ResultsError: The summary has no scenarios.
    """
    robot = _sub(summary, "robot").get("name", "robot")
    head = f"# Results tables ({robot}, {_method_words(summary)})\n"
    return "\n".join([head, *(table_markdown(t) for t in report_tables(summary, plans))])


MethodRuns = Mapping[str, tuple[Mapping[str, Any], Mapping[str, Mapping[str, Any]]]]
"""Method -> (its folder's summary.json, scenario key -> its plan.json)."""


def _plan_cell(v: Verdict) -> str:
    if not v.plan_checked:
        return "not saved"
    if not v.plan_limits:
        return "feasible"
    n = v.plan_violations
    return f"infeasible ({n} violation{'s' if n != 1 else ''})"


def _calibration_short(m: Mapping[str, Any]) -> str:
    cal = _calibration(m)
    if cal is None:
        return "not calibrated"
    parameter = cal.get("parameter")
    value = with_unit(cal.get("value"), parameter if isinstance(parameter, str) else "")
    reached = "reached" if cal.get("reached") is not False else "not reached"
    stop = cal.get("stop")
    why = f", {stop}" if isinstance(stop, str) and stop and stop != "reached" else ""
    return f"{value} ({cal.get('iterations')} runs, {reached}{why})"


def methods_table(runs: MethodRuns) -> Table:
    """The methods side by side: each scenario's verdict and headline numbers per method."""
    columns: list[tuple[str, str, Mapping[str, Any], Verdict]] = []
    for method, (summary, plans) in runs.items():
        verdicts = summary_verdicts(summary, plans)
        for key, m in scenario_metrics(summary).items():
            columns.append((method, key, m, verdicts[key]))
    columns.sort(key=lambda c: SCENARIO_KEYS.index(c[1]) if c[1] in SCENARIO_KEYS else 99)
    headers = ["Measure", *(f"{scenario_label(k)}, {short_label(me)}" for me, k, _, _ in columns)]
    rows = [
        ["Method", *(method_label(me) for me, _, _, _ in columns)],
        ["Status", *(v.headline for _, _, _, v in columns)],
        ["Plan (its own checks)", *(_plan_cell(v) for _, _, _, v in columns)],
        ["Broken limits", *(v.limits_text(sep="\n") for _, _, _, v in columns)],
        ["Jump height [m]", *(number(3)(m.get("jump_height_m")) for _, _, m, _ in columns)],
        [
            "Knee peak [W]",
            *(number(0)(_sub(m, "peak_power_w").get("knee")) for _, _, m, _ in columns),
        ],
        [
            "Planned take-off velocity [m/s]",
            *(number(3)(_sub(m, "planned").get("takeoff_velocity_mps")) for _, _, m, _ in columns),
        ],
        ["Calibration", *(_calibration_short(m) for _, _, m, _ in columns)],
        [
            "Binding limit",
            *(str((_calibration(m) or {}).get("binding_limit") or DASH) for _, _, m, _ in columns),
        ],
    ]
    notes = [
        "Each method calibrates each scenario on its own knee peak (the paper's method by the "
        "bracketed search, the dynamic resolution within 10 simulations, or to the highest "
        "feasible knee peak where a limit binds first, the binding limit named).",
        *(
            f"{method_label(me)}: {' '.join(claim_notes(scenario_metrics(su)))}"
            for me, (su, _) in runs.items()
        ),
    ]
    return Table("The methods side by side", headers, rows, notes)


def render_methods_tables(robot: str, runs: MethodRuns) -> str:
    """The markdown of a two-method folder's ``tables.md``: side by side, then each method's."""
    head = f"# Results tables ({robot}): the methods side by side\n"
    return "\n".join([head, *(table_markdown(t) for t in methods_report_tables(runs))])


def methods_report_tables(runs: MethodRuns) -> list[Table]:
    """The tables of a two-method folder: side by side, the paper's claims, each method's."""
    tables = [methods_table(runs), claims_table({m: su for m, (su, _) in runs.items()})]
    for summary, plans in runs.values():
        tables += report_tables(summary, plans)
    return tables
