"""A design study: the configuration keys to vary, their values, the scenarios and robots.

A study file (``jumpgen sweep STUDY.toml``) looks like ``studies/arm_gain.toml``::

    name = "arm-gain"
    scenarios = ["no-swing", "add-swing", "arm-swing"]   # default: all three
    calibrate = true                  # adjust each point to its knee power target first
    robots = ["builtin"]              # "builtin" or robot spec paths (relative to this file)
    config = "../configs/base.toml"   # optional base configuration (relative to this file)
    [grid]                            # every combination of these values is one point
    "calibration.knee_power_target_w" = [150.0, 400.0, 800.0]
    "slip.stiffness_n_per_m" = { start = 3000.0, stop = 9000.0, num = 4 }
    [caps]                            # optional landing caps (jumpgen.experiments.landing_caps)
    must_land = true
    max_landing_force_bw = 12.0

Keys and units are those of ``jumpgen config``. Every point's configuration is validated when
the study is loaded, so a bad value is one line naming the key before any work starts. A study
names at least one swept key, each key once, and has at most `MAX_POINTS` points (counted
before any point is built). Caps on the landing need a simulated landing at every point
(``sim.landing = "controlled"``); the table says per row which caps it broke.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from jumpgen.config import config_from_dict, config_to_dict, load_config, with_value
from jumpgen.config.tomlfile import read_toml
from jumpgen.errors import ConfigError, StudyError
from jumpgen.experiments.landing_caps import LandingCaps, parse_landing_caps
from jumpgen.planning.scenarios import Scenario, parse_scenario

BUILTIN = "builtin"
"""The robot name that means the built-in robot."""
TOP_KEYS = ("name", "scenarios", "calibrate", "robots", "config", "grid", "caps")
RANGE_KEYS = ("start", "stop", "num")
MAX_POINTS = 10_000
"""Most points a study may have (robots x grid values): checked before any point is built.
Each point is validated when the study loads (about a millisecond each) and is one run per
scenario, a second or more each: beyond this, split the study."""


@dataclass(frozen=True)
class SweepPoint:
    """One point of a study: a robot and the values of the swept keys.

    Attributes:
        index: Position in the study's order (robots, then the grid, last key fastest).
        robot: Robot spec path (absolute), or `BUILTIN`.
        values: Swept key -> value, in the study's key order.
        config: The point's whole configuration (base plus values), as a nested dict.
    """

    index: int
    robot: str
    values: tuple[tuple[str, Any], ...]
    config: Mapping[str, Mapping[str, Any]]


@dataclass(frozen=True)
class Study:
    """A validated study.

    Attributes:
        name: Study name.
        path: The study file (absolute).
        scenarios: The scenarios run at every point.
        calibrate: Whether each run is calibrated to its knee power target first.
        keys: The swept configuration keys, in order.
        points: Every point, in order.
        text: The study file's text (saved with the results).
        caps: The caps on each run's landing (`LandingCaps`; none by default).
    """

    name: str
    path: Path
    scenarios: tuple[Scenario, ...]
    calibrate: bool
    keys: tuple[str, ...]
    points: tuple[SweepPoint, ...]
    text: str
    caps: LandingCaps = field(default_factory=LandingCaps)

    @property
    def n_runs(self) -> int:
        """Points times scenarios: the rows of a complete table."""
        return len(self.points) * len(self.scenarios)


def run_id(study: Study, point: SweepPoint, scenario: Scenario) -> str:
    """The identity of one run (point and scenario): the same work has the same id."""
    what = [point.robot, point.config, scenario.key, study.calibrate]
    return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()[:16]


def _fail(path: Path, msg: str) -> StudyError:
    return StudyError(f"study {path}: {msg}")


def _axis_values(path: Path, key: str, value: Any) -> list[Any]:
    """The values of one swept key: a list, or ``{start, stop, num}`` (evenly spaced)."""
    if isinstance(value, list):
        if not value:
            raise _fail(path, f"grid.{key} = []: give at least one value")
        return value
    if isinstance(value, dict) and set(value) == set(RANGE_KEYS):
        start, stop, num = (value[k] for k in RANGE_KEYS)
        numbers = all(
            isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
            for x in (start, stop)
        )
        whole = isinstance(num, int) and not isinstance(num, bool)
        if not numbers or not whole or not 1 <= num <= MAX_POINTS:
            raise _fail(
                path,
                f"grid.{key} = {value!r}: allowed: finite start and stop numbers and a whole "
                f"num from 1 to {MAX_POINTS} (the most points of a study)",
            )
        if num == 1:
            return [float(start)]
        return [float(start) + (float(stop) - float(start)) * i / (num - 1) for i in range(num)]
    raise _fail(
        path, f"grid.{key} = {value!r}: a list of values or {{ start = a, stop = b, num = n }}"
    )


def _grid(path: Path, table: Any, prefix: str = "") -> dict[str, list[Any]]:
    """Dotted key -> values (``[grid]`` may use dotted or quoted keys)."""
    if not isinstance(table, dict):
        raise _fail(path, "grid must be a table [grid]")
    out: dict[str, list[Any]] = {}
    for key, value in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and not set(value) <= set(RANGE_KEYS):
            inner = _grid(path, value, dotted + ".")
        else:
            inner = {dotted: _axis_values(path, dotted, value)}
        for name, values in inner.items():
            if name in out:
                raise _fail(
                    path,
                    f"grid.{name} is given twice (as a dotted key and in a table); give it once",
                )
            out[name] = values
    return out


def _count_points(path: Path, grid: Mapping[str, list[Any]], robots: int) -> int:
    """The number of points, refused above `MAX_POINTS` before any is built."""
    if not grid:
        raise _fail(
            path,
            'no [grid]: give at least one key to sweep, e.g. [grid] "slip.stiffness_n_per_m" '
            "= [4000.0, 8000.0] (jumpgen run runs a single configuration)",
        )
    n = robots * math.prod(len(v) for v in grid.values())
    if n > MAX_POINTS:
        sizes = " x ".join(str(len(v)) for v in grid.values())
        raise _fail(
            path,
            f"{n} points ({sizes} values x {robots} robot(s)): allowed: at most {MAX_POINTS} "
            "points per study; split it into smaller studies",
        )
    return n


def _robots(path: Path, data: Mapping[str, Any]) -> list[str]:
    robots = data.get("robots", [BUILTIN])
    if not isinstance(robots, list) or not robots or not all(isinstance(r, str) for r in robots):
        raise _fail(path, 'robots must be a list like ["builtin", "robots/g1/robot.toml"]')
    out = []
    for r in robots:
        if r == BUILTIN:
            out.append(BUILTIN)
            continue
        spec = (path.parent / r).resolve()
        if not spec.is_file():
            raise _fail(path, f"robots entry {r!r}: file {spec} not found")
        out.append(str(spec))
    return out


def _scenarios(path: Path, data: Mapping[str, Any]) -> tuple[Scenario, ...]:
    names = data.get("scenarios", [s.cli_name for s in Scenario])
    if not isinstance(names, list) or not names:
        raise _fail(path, 'scenarios must be a list like ["no-swing", "arm-swing"]')
    try:
        return tuple(dict.fromkeys(parse_scenario(str(n)) for n in names))
    except ConfigError as exc:
        raise _fail(path, f"scenarios: {exc}") from None


def _base_config(path: Path, data: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    base = data.get("config")
    if base is None:
        return config_to_dict(load_config(None))
    if not isinstance(base, str):
        raise _fail(path, "config must be a file name")
    try:
        return config_to_dict(load_config(path.parent / base))
    except ConfigError as exc:
        raise _fail(path, f"config = {base!r}: {exc}") from None


def _check_caps(path: Path, caps: LandingCaps, points: list[SweepPoint]) -> None:
    """Landing caps need a simulated landing at every point (else every run is over them)."""
    if not caps.any:
        return
    for point in points:
        landing = point.config["sim"]["landing"]
        if landing != "controlled":
            raise _fail(
                path,
                f"caps {caps.to_dict()} bound the landing, but point {dict(point.values)} "
                f'simulates none (sim.landing = {landing!r}): allowed: sim.landing = "controlled" '
                "(in the study's config or its grid)",
            )


def load_study(path: str | Path) -> Study:
    """Load and validate a study file; every point's configuration is built and checked.

    Raises:
        StudyError: The file is missing or malformed, or a point's configuration is invalid
            (one line naming the key and the value).
    """
    p = Path(path).resolve()
    text, data = read_toml(p, lambda reason: _fail(p, reason))
    unknown = sorted(set(data) - set(TOP_KEYS))
    if unknown:
        raise _fail(p, f"unknown keys {unknown}; known: {', '.join(TOP_KEYS)}")
    name = data.get("name", p.stem)
    calibrate = data.get("calibrate", True)
    if not isinstance(name, str) or not isinstance(calibrate, bool):
        raise _fail(p, "name must be a string and calibrate true or false")
    grid = _grid(p, data.get("grid", {}))
    robots = _robots(p, data)
    _count_points(p, grid, len(robots))
    base = _base_config(p, data)
    keys = tuple(grid)
    base_cfg = config_from_dict(json.loads(json.dumps(base)))
    points: list[SweepPoint] = []
    for robot in robots:
        for combo in itertools.product(*(grid[k] for k in keys)):
            values = tuple(zip(keys, combo, strict=True))
            try:
                cfg = base_cfg
                for key, value in values:
                    cfg = with_value(cfg, key, value)
                config = config_to_dict(cfg)
            except ConfigError as exc:
                raise _fail(p, f"point {dict(values)}: {exc}") from None
            points.append(SweepPoint(len(points), robot, values, config))
    caps = parse_landing_caps(data.get("caps", {}), lambda msg: _fail(p, msg))
    _check_caps(p, caps, points)
    return Study(name, p, _scenarios(p, data), calibrate, keys, tuple(points), text, caps)
