"""Read a results folder (docs/results-format.md) into memory, checking what the report needs."""

from __future__ import annotations

import dataclasses
import json
import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from jumpgen.config.tomlfile import what_is
from jumpgen.errors import ResultsError, RobotSpecError
from jumpgen.report.methods import is_methods_summary, method_folders, methods_hint
from jumpgen.report.paper_tables import scenario_metrics
from jumpgen.results import (
    BASE_COLUMNS,
    MARKER,
    PLAN_JSON,
    REFERENCES_CSV,
    SIM_CSV,
    SUMMARY_JSON,
    TRAJECTORY_CSV,
    CsvSchema,
    number_or_none,
    read_csv,
    written_by_jumpgen,
)
from jumpgen.results.robot_files import ROBOT_DIR, SPEC_NAME
from jumpgen.results.schema import joint_columns, jump_measured, point_force_column
from jumpgen.robot import RobotSpec, load_spec
from jumpgen.vocabulary import PREPARATION_PHASES, Phase

logger = logging.getLogger(__name__)

Columns = dict[str, np.ndarray]
FloatArray = npt.NDArray[np.float64]
WRITER = "written by jumpgen reproduce or jumpgen run"
SIM_COLUMNS = (
    "t",
    "com_x",
    "com_z",
    *BASE_COLUMNS,
    "L_y",
    "zmp_x",
    "heel_z",
    "toe_z",
    "foot_pitch",
)
"""The sim.csv columns the report draws besides the joints' and the contact points'
``grf_<point>_z`` (a subset of `SIM_CSV`)."""
REF_COLUMNS = ("t", "com_x", "com_z", "L_y", "foot_pitch")
"""The references.csv columns the report draws (a subset of `REFERENCES_CSV`)."""
SEGMENT_KEYS = ("phase", "t_start_s", "t_end_s", "contacts", "kind")
"""The keys of each plan.json ``phase_plan`` entry."""
REPORT_FILES = ("tables.md", "report.html")
"""Files `jumpgen report` writes into the results folder."""
REPORT_DIRS = ("figures", "frames")
"""Sub-folders `jumpgen report` writes (and overwrites the files of)."""
MAX_LISTED = 5
"""Most missing column names an error message lists."""


@dataclass(frozen=True)
class PhaseSpan:
    """One segment of the phase plan: its phase (as in references.csv) and time span [s].

    Attributes:
        phase: The phase name.
        start_s: Start [s].
        end_s: End [s].
        contacts: The contact points closed in it (empty in flight).
    """

    phase: str
    start_s: float
    end_s: float
    contacts: tuple[str, ...] = ()

    @property
    def airborne(self) -> bool:
        """Whether no contact point is closed (a flight segment)."""
        return not self.contacts


def plan_spans(plan: Mapping[str, Any]) -> list[PhaseSpan]:
    """The segments of plan.json ``phase_plan`` as spans, in order."""
    return [
        PhaseSpan(
            str(s["phase"]),
            float(s["t_start_s"]),
            float(s["t_end_s"]),
            tuple(str(c) for c in s["contacts"]),
        )
        for s in plan["phase_plan"]
    ]


def planned_touchdown_s(plan: Mapping[str, Any]) -> float | None:
    """The start of the plan's planned landing (its ``landing`` segment) [s], None without."""
    return next((s.start_s for s in plan_spans(plan) if s.phase == Phase.LANDING), None)


@dataclass(frozen=True)
class LandingEvents:
    """The simulated landing of one scenario, from summary.json and sim.csv.

    Attributes:
        status: The run's status (``landed``, ``fell``, ``bounced``, ``unsettled``, ...).
        touchdown_s: The measured touchdown (summary.json ``landing.touchdown_time_s``) [s].
        still_s: Where the standstill starts (the touchdown plus ``time_to_standstill_s``),
            None when it did not land [s].
        end_s: Where the run stopped: the status's time (the monitor ends the recording at
            the row that decides it; for ``landed`` the standstill's end) [s].
    """

    status: str
    touchdown_s: float
    still_s: float | None
    end_s: float


def landing_events(metrics: Mapping[str, Any], sim: Columns) -> LandingEvents | None:
    """The landing of a scenario's summary entry and sim.csv (None: none simulated)."""
    landing = metrics.get("landing")
    if not isinstance(landing, Mapping) or not len(sim["t"]):
        return None
    touchdown = _finite(landing.get("touchdown_time_s"), None)
    if touchdown is None:
        return None
    to_still = _finite(landing.get("time_to_standstill_s"), None)
    return LandingEvents(
        status=str(metrics.get("status")),
        touchdown_s=float(touchdown),
        still_s=None if to_still is None else float(touchdown) + float(to_still),
        end_s=float(sim["t"][-1]),
    )


@dataclass(frozen=True)
class ScenarioData:
    """Everything saved for one scenario.

    Attributes:
        key: Scenario key, e.g. ``arm_swing``.
        metrics: ``summary.json`` scenarios entry.
        plan: ``plan.json``.
        references: ``references.csv`` columns (planned task space).
        trajectory: ``trajectory.csv`` columns (planned joint space).
        sim: ``sim.csv`` columns (measured).
    """

    key: str
    metrics: Mapping[str, Any]
    plan: Mapping[str, Any]
    references: Columns
    trajectory: Columns
    sim: Columns

    @property
    def landing(self) -> LandingEvents | None:
        """The simulated landing's events (summary.json ``landing``), None without one."""
        return landing_events(self.metrics, self.sim)

    @property
    def phase_spans(self) -> list[PhaseSpan]:
        """The segments of the phase plan (plan.json ``phase_plan``) as they were simulated.

        The flight starts at the simulated take-off (the planned one if there was none): the
        ground segment before it ends there (earlier ones are cut there), and the last segment
        runs to the end of the simulation. With a simulated landing (`landing`) the flight
        ends at the measured touchdown, and the planned landing's segments (landing,
        recovery, standing) follow it shifted by the measured touchdown's offset from the
        planned one (as the landing controller retimes them); a plan that ends in flight gets
        one ``landing`` span from the touchdown. Without a simulated landing the segments
        after the flight are left out. Empty spans are left out.
        """
        planned = plan_spans(self.plan)
        first_air = next((k for k, s in enumerate(planned) if s.airborne), None)
        t_plan = planned[first_air].start_s if first_air is not None else planned[-1].end_s
        takeoff = _finite(self.metrics.get("takeoff_time_s"), float(t_plan))
        sim_end = float(self.sim["t"][-1]) if len(self.sim["t"]) else 0.0
        end = max(sim_end, takeoff)
        landing = self.landing
        after = [] if first_air is None else planned[first_air + 1 :]
        before = planned if first_air is None else planned[: first_air + 1]
        touchdown = end if landing is None else max(min(landing.touchdown_s, end), takeoff)
        spans = []
        for s, nxt in zip(before, [*before[1:], None], strict=True):
            if s.airborne:
                lo, hi = takeoff, touchdown
            else:
                leaves = nxt is not None and nxt.airborne
                lo, hi = s.start_s, takeoff if leaves else min(s.end_s, takeoff)
            spans.append(PhaseSpan(s.phase, lo, hi, s.contacts))
        if landing is not None and after:
            shift = touchdown - after[0].start_s
            spans += [
                PhaseSpan(s.phase, s.start_s + shift, min(s.end_s + shift, end), s.contacts)
                for s in after
            ]
        elif landing is not None and first_air is not None:
            spans.append(PhaseSpan(str(Phase.LANDING), touchdown, end, planned[0].contacts))
        if spans:
            spans[-1] = dataclasses.replace(spans[-1], end_s=end)
        return [span for span in spans if span.end_s > span.start_s]

    @property
    def phase_times(self) -> dict[str, float]:
        """Start of the first span of each phase (`phase_spans`) [s], and ``end``."""
        spans = self.phase_spans
        out: dict[str, float] = {}
        for span in spans:
            out.setdefault(span.phase, span.start_s)
        out["end"] = spans[-1].end_s if spans else 0.0
        return out

    @property
    def jump_start_s(self) -> float:
        """Start of the jumping motion: the first span after the preparation phases [s]."""
        prep = {str(p) for p in PREPARATION_PHASES}
        spans = self.phase_spans
        return next((s.start_s for s in spans if s.phase not in prep), spans[0].start_s)

    @property
    def takeoff_s(self) -> float | None:
        """Simulated take-off time [s], None without a flight."""
        t = _finite(self.metrics.get("takeoff_time_s"), None)
        return None if t is None else float(t)

    def apex_index(self) -> int | None:
        """Row of sim.csv with the highest COM after take-off, None without a flight."""
        if self.takeoff_s is None:
            return None
        after = np.flatnonzero(self.sim["t"] >= self.takeoff_s)
        if after.size == 0:
            return None
        return int(after[np.argmax(self.sim["com_z"][after])])


@dataclass(frozen=True)
class Results:
    """A loaded results folder.

    Attributes:
        folder: The results folder.
        summary: ``summary.json``.
        spec: The robot spec named by the summary.
        scenarios: Scenario key -> its data, in display order: those whose simulation
            recorded the motion (at least 2 rows of sim.csv), which the figures draw.
        unrecorded: Scenario key -> its status and reason, for those whose simulation
            recorded nothing to draw (e.g. diverged while settling); tables still list them.
    """

    folder: Path
    summary: Mapping[str, Any]
    spec: RobotSpec
    scenarios: dict[str, ScenarioData]
    unrecorded: dict[str, str] = field(default_factory=dict)


def _finite(x: Any, default: Any) -> Any:
    """A saved number (`number_or_none`), `default` when it is undefined."""
    value = number_or_none(x)
    return default if value is None else value


def _missing(folder: Path, rel: str) -> ResultsError:
    return ResultsError(f"results folder {folder}: missing {rel} ({WRITER})")


def _is_file(folder: Path, rel: str) -> bool:
    """Whether ``folder/rel`` is a file (a folder that cannot be searched is an error)."""
    try:
        return (folder / rel).is_file()
    except OSError as exc:
        raise ResultsError(
            f"results folder {folder}: cannot look up {rel} ({exc.strerror or exc})"
        ) from None


def _read_json(folder: Path, rel: str) -> dict[str, Any]:
    path = folder / rel
    if not _is_file(folder, rel):
        raise _missing(folder, rel)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ResultsError(
            f"results folder {folder}: cannot read {rel} ({exc.strerror or exc})"
        ) from None
    except (ValueError, RecursionError) as exc:
        # ValueError covers json.JSONDecodeError and UnicodeDecodeError.
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ResultsError(f"results folder {folder}: {rel} is not valid JSON ({reason})") from None
    if not isinstance(data, dict):
        raise ResultsError(f"results folder {folder}: {rel} is not a JSON object")
    return data


def _writable(path: Path) -> bool:
    """Whether this process may write `path` (a folder: create files in it)."""
    mode = os.W_OK | (os.X_OK if path.is_dir() else 0)
    if os.access in os.supports_effective_ids:
        return os.access(path, mode, effective_ids=True)
    return os.access(path, mode)  # pragma: no cover - platforms without faccessat


def check_writable(folder: Path) -> None:
    """Check that the report can be written into `folder` before anything is drawn.

    The folder itself, the report's files (``tables.md``, ``report.html``) and its
    sub-folders (``figures/``, ``frames/``) with the files in them, where they exist,
    must be writable by this process (its effective user).

    Raises:
        ResultsError: Something the report would write is read-only or in the way.
    """
    if not _writable(folder):
        raise ResultsError(
            f"results folder {folder}: read-only, the report cannot be written into it "
            "(make it writable, or copy the folder and report the copy)"
        )
    paths = [folder / name for name in REPORT_FILES]
    for name in REPORT_DIRS:
        sub = folder / name
        if sub.exists() and not sub.is_dir():
            raise ResultsError(
                f"results folder {folder}: {name} is not a folder (the report writes {name}/)"
            )
        if sub.is_dir():
            paths += [sub, *sorted(sub.iterdir())]
    for path in paths:
        if path.exists() and not _writable(path):
            rel = path.relative_to(folder).as_posix()
            what = "write into it" if path.is_dir() else "overwrite it"
            raise ResultsError(
                f"results folder {folder}: {rel} is read-only, the report cannot {what}"
            )


def load_summary(folder: Path, writable: bool = True) -> dict[str, Any]:
    """Read and check ``folder/summary.json``.

    Args:
        folder: The results folder.
        writable: Also check (with `check_writable`) that the report can be written there.

    Raises:
        ResultsError: The folder or the file is missing, the file is malformed, or (with
            `writable`) jumpgen did not write the folder (no `MARKER`: the report never
            overwrites others' files) or the report's outputs cannot be written.
    """
    try:
        if not folder.is_dir():
            kind = what_is(folder)
            found = kind if kind.startswith("not found") else f"is {kind}, not a folder"
            raise ResultsError(f"results folder {folder}: {found} ({WRITER})")
        if writable and not written_by_jumpgen(folder):
            raise ResultsError(
                f"results folder {folder}: has no {MARKER} file, so jumpgen did not write it; "
                "the report writes only into folders jumpgen wrote (re-run the experiment)"
            )
        if writable:
            check_writable(folder)
    except OSError as exc:
        raise ResultsError(f"results folder {folder}: {exc.strerror or exc}") from None
    summary = _read_json(folder, SUMMARY_JSON)
    if is_methods_summary(summary):
        raise ResultsError(methods_hint(folder, summary))
    try:
        scenario_metrics(summary)
    except ResultsError as exc:
        raise ResultsError(f"results folder {folder}: {exc}") from None
    return summary


def load_methods_summary(folder: Path, writable: bool = True) -> dict[str, Any] | None:
    """The top summary.json of a two-method folder, None when `folder` is not one.

    Raises:
        ResultsError: As `load_summary` (the folder, the marker, the file); a method's
            folder it names is missing.
    """
    try:
        summary = _read_json(folder, SUMMARY_JSON)
    except ResultsError:
        load_summary(folder, writable)  # the reason, as for any results folder
        raise
    if not is_methods_summary(summary):
        return None
    if writable and not written_by_jumpgen(folder):
        load_summary(folder, writable)  # refused with the reason
    for method, sub in method_folders(folder, summary).items():
        if not sub.is_dir():
            raise ResultsError(f"results folder {folder}: no folder {sub.name}/ ({method})")
    return summary


def _read_columns(
    folder: Path, rel: str, schema: CsvSchema, required: tuple[str, ...], min_rows: int = 2
) -> Columns:
    path = folder / rel
    if not _is_file(folder, rel):
        raise _missing(folder, rel)
    cols = read_csv(path, text_columns=schema.text_columns)
    lacking = [c for c in required if c not in cols]
    if lacking:
        more = len(lacking) - MAX_LISTED
        listed = f"{lacking[:MAX_LISTED]}" + (f" and {more} more" if more > 0 else "")
        raise ResultsError(f"results folder {folder}: {rel} lacks columns {listed}")
    t = cols["t"]
    if len(t) < min_rows:
        raise ResultsError(f"results folder {folder}: {rel} has fewer than {min_rows} rows")
    if not (np.all(np.isfinite(t)) and np.all(np.diff(t) >= 0.0)):
        raise ResultsError(
            f"results folder {folder}: {rel} column t is not finite and non-decreasing [s]"
        )
    return cols


def _segment_ok(s: Any) -> bool:
    return (
        isinstance(s, Mapping)
        and all(k in s for k in SEGMENT_KEYS)
        and all(_finite(s[k], None) is not None for k in ("t_start_s", "t_end_s"))
        and isinstance(s["contacts"], list)
    )


def _check_plan(folder: Path, rel: str, plan: Mapping[str, Any]) -> None:
    segments = plan.get("phase_plan")
    ok = isinstance(segments, list) and bool(segments) and all(map(_segment_ok, segments))
    if not ok:
        raise ResultsError(
            f"results folder {folder}: {rel} lacks phase_plan, a list of segments "
            f"{{{', '.join(SEGMENT_KEYS)}}} (times in s)"
        )


def load_scenario(
    folder: Path, key: str, metrics: Mapping[str, Any], spec: RobotSpec
) -> ScenarioData:
    """Read the four files of one scenario.

    A simulation that did not jump (fell, diverged) may have recorded nothing: its sim.csv
    may hold a header only, and the report draws what there is.

    Raises:
        ResultsError: A file is missing or lacks what the report draws.
    """
    joints = spec.pitch_joints
    plan = _read_json(folder, f"{key}/{PLAN_JSON}")
    _check_plan(folder, f"{key}/{PLAN_JSON}", plan)
    points = tuple(point_force_column(p) for p in spec.sites)
    sim_cols = (*SIM_COLUMNS, *points, *(c for j in joints for c in joint_columns(j)))
    return ScenarioData(
        key=key,
        metrics=metrics,
        plan=plan,
        references=_read_columns(
            folder, f"{key}/{REFERENCES_CSV.file_name}", REFERENCES_CSV, REF_COLUMNS
        ),
        trajectory=_read_columns(
            folder,
            f"{key}/{TRAJECTORY_CSV.file_name}",
            TRAJECTORY_CSV,
            ("t", *BASE_COLUMNS, *joints),
        ),
        sim=_read_columns(
            folder,
            f"{key}/{SIM_CSV.file_name}",
            SIM_CSV,
            sim_cols,
            min_rows=2 if jump_measured(metrics) else 0,
        ),
    )


def summary_spec(folder: Path, summary: Mapping[str, Any]) -> RobotSpec:
    """Return the robot spec saved in the results folder (``robot.spec`` of summary.json).

    The robot files travel with the results (``robot/``), so a moved folder is drawn on the
    robot that produced it.

    Raises:
        ResultsError: The copy is missing or does not load.
    """
    robot = summary.get("robot")
    rel = robot.get("spec") if isinstance(robot, Mapping) else None
    if not isinstance(rel, str) or not rel:
        raise ResultsError(
            f"results folder {folder}: summary.json names no robot.spec (the copy of the robot "
            "files that jumpgen saves with its results); run the experiment again"
        )
    if Path(rel).is_absolute() or ".." in Path(rel).parts:
        raise ResultsError(f"results folder {folder}: robot.spec = {rel!r} leaves the folder")
    path = Path(folder) / rel
    if not path.is_file():
        raise ResultsError(f"results folder {folder}: {rel} (the robot spec) is missing")
    try:
        return load_spec(path)
    except RobotSpecError as exc:
        raise ResultsError(f"results folder {folder}: {rel}: {exc}") from None


def load_results(folder: Path, writable: bool = True) -> Results:
    """Read a whole results folder.

    Args:
        folder: Folder written by ``jumpgen reproduce`` or ``jumpgen run``.
        writable: Also check that the report can be written there (see `check_writable`).

    Raises:
        ResultsError: A file is missing or malformed, or (with `writable`) the report's
            outputs cannot be written (the message names the file).
    """
    folder = Path(folder)
    summary = load_summary(folder, writable)
    spec = summary_spec(folder, summary)
    loaded = [
        load_scenario(folder, key, metrics, spec)
        for key, metrics in scenario_metrics(summary).items()
    ]
    scenarios = {s.key: s for s in loaded if len(s.sim["t"]) >= 2}
    unrecorded = {
        s.key: f"{s.metrics.get('status')}: {s.metrics.get('status_reason') or 'no reason saved'}"
        for s in loaded
        if s.key not in scenarios
    }
    return Results(folder, summary, spec, scenarios, unrecorded)


@dataclass(frozen=True)
class PlanOnly:
    """A folder written by ``jumpgen plan``: one planned scenario, no simulation.

    Attributes:
        folder: The folder.
        spec: The robot spec saved with the plan (``robot/robot.toml``).
        key: Scenario key (plan.json ``scenario``).
        plan: ``plan.json``.
        references: ``references.csv`` columns (planned task space).
        trajectory: ``trajectory.csv`` columns (planned joint space and dynamics).
    """

    folder: Path
    spec: RobotSpec
    key: str
    plan: Mapping[str, Any]
    references: Columns
    trajectory: Columns


def is_plan_only(folder: Path) -> bool:
    """Whether `folder` holds a plan alone (``jumpgen plan``: plan.json, no summary.json)."""
    folder = Path(folder)
    return not _is_file(folder, SUMMARY_JSON) and _is_file(folder, PLAN_JSON)


def load_plan_only(folder: Path) -> PlanOnly:
    """Read a folder written by ``jumpgen plan`` (plan.json, references.csv, trajectory.csv).

    Raises:
        ResultsError: A file is missing or lacks what the viewer draws.
    """
    folder = Path(folder)
    plan = _read_json(folder, PLAN_JSON)
    _check_plan(folder, PLAN_JSON, plan)
    key = plan.get("scenario")
    if not isinstance(key, str) or not key:
        raise ResultsError(f"results folder {folder}: {PLAN_JSON} names no scenario")
    rel = Path(ROBOT_DIR, SPEC_NAME).as_posix()
    if not _is_file(folder, rel):
        raise ResultsError(f"results folder {folder}: {rel} (the robot spec) is missing")
    try:
        spec = load_spec(folder / rel)
    except RobotSpecError as exc:
        raise ResultsError(f"results folder {folder}: {rel}: {exc}") from None
    joints = spec.pitch_joints
    references = _read_columns(
        folder, REFERENCES_CSV.file_name, REFERENCES_CSV, (*REF_COLUMNS, "phase")
    )
    trajectory = _read_columns(
        folder, TRAJECTORY_CSV.file_name, TRAJECTORY_CSV, ("t", *BASE_COLUMNS, *joints)
    )
    return PlanOnly(folder, spec, key, plan, references, trajectory)
