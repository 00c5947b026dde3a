"""The column schema of every CSV file of a results folder (docs/results-format.md), in one place.

The writers (experiments, `jumpgen.sim.sim_columns`), the readers (report), the check of
docs/results-format.md and the test fixtures all take the column names, their order and
units from here. A column name may hold one placeholder, ``<joint>`` (a joint name of the
robot's MJCF), ``<site>`` (a contact-sphere site of the robot spec) or ``<point>`` (a contact
point name of the foot model, the same on both feet: ``grf_toe_z``); the columns of one
`ColumnGroup` are expanded together, item by item (``q:j1, v:j1, tau:j1, q:j2, ...``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

JOINT = "<joint>"
"""Placeholder of a joint name in a column name."""
SITE = "<site>"
"""Placeholder of a contact-sphere site name in a column name."""
POINT = "<point>"
"""Placeholder of a foot contact point name (`jumpgen.robot.foot`) in a column name."""
PLACEHOLDERS = (JOINT, SITE, POINT)

SUMMARY_JSON = "summary.json"
PLAN_JSON = "plan.json"
CONFIG_TOML = "config.toml"


def jump_measured(entry: Mapping[str, Any]) -> bool:
    """Whether a summary.json scenario entry (or sweep row) measured its jump whole.

    Its ``jump_complete``: the simulation reached the apex plus ``sim.apex_margin_s`` without
    a fall, whatever the landing did after it (``landed``, ``fell``, ...). A folder written
    before that key says it by the status ``jumped`` alone.
    """
    complete = entry.get("jump_complete")
    return bool(complete) if complete is not None else entry.get("status") == "jumped"


@dataclass(frozen=True)
class Column:
    """One documented column.

    Attributes:
        name: The column name, possibly with one placeholder (``q:<joint>``).
        unit: Its unit as docs/results-format.md writes it (``–`` for none or text).
        text: Whether the column holds text (every other column holds numbers).
    """

    name: str
    unit: str
    text: bool = False

    @property
    def placeholder(self) -> str | None:
        """``<joint>``, ``<site>`` or ``<point>`` when the name holds one, else None."""
        return next((p for p in PLACEHOLDERS if p in self.name), None)


@dataclass(frozen=True)
class ColumnGroup:
    """Columns written together: once, or once per joint / site / point (a placeholder).

    Attributes:
        columns: The columns (all with the same placeholder, or none).
    """

    columns: tuple[Column, ...]

    def __post_init__(self) -> None:
        if len({c.placeholder for c in self.columns}) != 1:
            raise ValueError(f"mixed placeholders in {[c.name for c in self.columns]}")

    def names(
        self, joints: Sequence[str], sites: Sequence[str], points: Sequence[str] = ()
    ) -> list[str]:
        """The column names with the placeholder replaced by every joint, site or point."""
        placeholder = self.columns[0].placeholder
        if placeholder is None:
            return [c.name for c in self.columns]
        items = {JOINT: joints, SITE: sites, POINT: points}[placeholder]
        return [c.name.replace(placeholder, item) for item in items for c in self.columns]


def _group(*columns: tuple[str, str]) -> ColumnGroup:
    return ColumnGroup(tuple(Column(name, unit) for name, unit in columns))


@dataclass(frozen=True)
class CsvSchema:
    """The columns of one CSV file of a scenario folder, in the order they are written.

    Attributes:
        file_name: E.g. ``sim.csv``.
        groups: The column groups in order.
        digits: Significant digits of the numbers written.
    """

    file_name: str
    groups: tuple[ColumnGroup, ...]
    digits: int

    @property
    def columns(self) -> tuple[Column, ...]:
        """Every documented column (placeholders unexpanded), in docs/results-format.md order."""
        return tuple(c for g in self.groups for c in g.columns)

    @property
    def text_columns(self) -> frozenset[str]:
        """Names of the text columns (all others are numeric)."""
        return frozenset(c.name for c in self.columns if c.text)

    def header(
        self, joints: Sequence[str] = (), sites: Sequence[str] = (), points: Sequence[str] = ()
    ) -> list[str]:
        """The column names written for a robot with these joints, sites and point names."""
        return [name for g in self.groups for name in g.names(joints, sites, points)]


BASE_COLUMNS = ("base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz")
"""Floating-base pose columns: position [m], orientation quaternion (MuJoCo order w x y z)."""
_BASE = tuple((name, "m" if name in BASE_COLUMNS[:3] else "–") for name in BASE_COLUMNS)


def joint_columns(joint: str) -> tuple[str, str, str]:
    """The ``sim.csv`` angle, rate and torque columns of one joint: ``q:``, ``v:``, ``tau:``."""
    return (f"q:{joint}", f"v:{joint}", f"tau:{joint}")


def site_force_columns(site: str) -> tuple[str, str]:
    """The x and z force columns of one contact sphere (``sim.csv``, ``trajectory.csv``)."""
    return (f"grf:{site}_x", f"grf:{site}_z")


def point_force_column(point: str) -> str:
    """The ``sim.csv`` column ``grf_<point>_z``: the vertical force on a point of both feet."""
    return f"grf_{point}_z"


def site_position_columns(site: str) -> tuple[str, str]:
    """The ``sim.csv`` x and z centre-position columns of one contact sphere."""
    return (f"pos:{site}_x", f"pos:{site}_z")


REFERENCES_CSV = CsvSchema(
    "references.csv",
    (
        _group(
            ("t", "s"),
            ("com_x", "m"),
            ("com_z", "m"),
            ("com_vx", "m/s"),
            ("com_vz", "m/s"),
            ("L_y", "kg·m²/s"),
            ("shoulder_pitch", "rad"),
            ("elbow_pitch", "rad"),
            ("foot_pitch", "rad"),
        ),
        ColumnGroup((Column("phase", "–", text=True),)),
    ),
    digits=10,
)
"""The planned task-space references (written from ``planning.references_table``)."""

TRAJECTORY_CSV = CsvSchema(
    "trajectory.csv",
    (
        _group(("t", "s"), *_BASE),
        _group((JOINT, "rad")),
        _group((f"tau:{JOINT}", "N·m")),
        _group(*((name, "N") for name in site_force_columns(SITE))),
    ),
    digits=10,
)
"""The planned joint-space motion (``JointTrajectory.mujoco_table``) with its inverse
dynamics: joint torques and the floor's force on each contact sphere (``PlannedDynamics``)."""

SIM_CSV = CsvSchema(
    "sim.csv",
    (
        _group(("t", "s"), ("com_x", "m"), ("com_z", "m"), ("com_vx", "m/s"), ("com_vz", "m/s")),
        _group(*_BASE, ("L_y", "kg·m²/s")),
        _group(
            *(
                (name, unit)
                for name, unit in zip(joint_columns(JOINT), ("rad", "rad/s", "N·m"), strict=True)
            )
        ),
        _group((point_force_column(POINT), "N")),
        _group(*((name, "N") for name in site_force_columns(SITE))),
        _group(("zmp_x", "m"), ("heel_z", "m"), ("toe_z", "m"), ("foot_pitch", "rad")),
        _group(*((name, "m") for name in site_position_columns(SITE))),
        _group(("trunk_pitch", "rad"), ("base_pitch", "rad"), ("base_pitch_rate", "rad/s")),
    ),
    digits=9,
)
"""What MuJoCo measured (built by ``jumpgen.sim.measured_columns.build_table``)."""

CONTROLLER_CSV = CsvSchema(
    "controller.csv",
    (
        _group(
            ("t", "s"),
            *_BASE,
            *((f"base_v{c}", "m/s") for c in "xyz"),
            *((f"base_w{c}", "rad/s") for c in "xyz"),
            *((f"base_a{c}", "m/s²") for c in "xyz"),
            *((f"base_wd{c}", "rad/s²") for c in "xyz"),
        ),
        _group((f"q:{JOINT}", "rad")),
        _group((f"v:{JOINT}", "rad/s")),
        _group((f"a:{JOINT}", "rad/s²")),
        _group((f"tau:{JOINT}", "N·m")),
        _group((f"contact:{SITE}", "–")),
        _group(*((f"grf:{SITE}_{c}", "N") for c in "xyz")),
        _group(*((f"pos:{SITE}_{c}", "m") for c in "xyz")),
        _group(("com_x", "m"), ("com_z", "m"), ("com_vx", "m/s"), ("com_vz", "m/s")),
        _group(("L_y", "kg·m²/s")),
        ColumnGroup((Column("phase", "–", text=True),)),
    ),
    digits=17,
)
"""A plan at a controller's rate (``jumpgen export``; 17 digits: doubles round-trip exactly).
Not a file of every scenario folder, so not in `CSV_FILES`."""

CSV_FILES = (REFERENCES_CSV, TRAJECTORY_CSV, SIM_CSV)
"""The CSV files of every scenario folder."""
