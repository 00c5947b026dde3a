"""``jumpgen optimise``: the highest jump of a scenario within power caps and the plan's checks.

A problem file names the scenario, the configuration keys to vary with their bounds, the caps
on the simulated ground-phase peak power per role, and the optimiser's settings::

    name = "arm-swing-best"
    scenario = "arm-swing"
    plan_checks = ["torque"]          # the plan's checks a candidate must pass (default: all)
    [parameters]                      # config key = [lower, upper], units of `jumpgen config`
    "arm.top_time_s" = [0.45, 0.75]
    "slip.stroke_amplitude_m" = [0.04, 0.08]
    [caps.peak_power_w]               # per role [W], the simulated ground-phase peak
    knee = 400.0
    [optimiser]                       # scipy.optimize.differential_evolution
    maxiter = 10
    popsize = 6
    seed = 0

Every candidate is one plan and simulation (no calibration: the caps take its place). Its
objective is minus the jump height; a candidate that breaks a cap, fails the plan's checks,
does not jump or fails is worse than every valid one (1 plus how far it is off). Candidates
are evaluated on the Dask cluster of `jumpgen.experiments.sweep.dask_client`, a generation
at a time (``updating="deferred"``), so the search is the same on one worker or many.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import differential_evolution

from jumpgen.config import (
    JumpgenConfig,
    config_from_dict,
    config_to_dict,
    config_value,
    load_config,
    with_value,
)
from jumpgen.config.io import check_value
from jumpgen.config.tomlfile import read_toml
from jumpgen.errors import ConfigError, JumpgenError, StudyError
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.planning.scenarios import Scenario, parse_scenario
from jumpgen.robot import ROLES, Robot, load_robot
from jumpgen.vocabulary import ViolationKind, violation_kind

INVALID = 1.0
"""Objective of an invalid candidate, plus how far it is off (every valid one is < 0)."""
OPTIMISER_KEYS = ("maxiter", "popsize", "seed", "tol")
OPTIMISER_BOUNDS: dict[str, tuple[float, float]] = {
    "maxiter": (0, 1000),
    "popsize": (1, 100),
    "seed": (0, 2**32 - 1),
    "tol": (0.0, 1.0),
}
"""Allowed ranges of the optimiser's settings (``seed``: numpy's; ``tol``: scipy's relative
tolerance on the population's spread, 0 to stop only at ``maxiter``)."""
MAX_CAP_W = 1e5
"""Largest power cap [W] (the bound of ``calibration.knee_power_target_w``)."""
MAX_EVALUATIONS = 20_000
"""Most candidates a problem may ask for (`evaluation_budget`), checked when it loads: each
is a plan and a simulation, a second or more."""


@dataclass(frozen=True)
class OptimiseProblem:
    """A validated problem file.

    Attributes:
        name: Problem name.
        path: The file (absolute).
        scenario: The scenario whose jump is maximised.
        keys: The varied configuration keys.
        bounds: (lower, upper) per key.
        caps_w: Role -> cap on the simulated ground-phase peak power [W].
        plan_checks: The kinds of plan violation that make a candidate invalid.
        base: The base configuration (nested dict).
        optimiser: ``maxiter``, ``popsize``, ``seed``, ``tol``.
        robot: Robot spec path, or None for the built-in robot.
        text: The file's text.
    """

    name: str
    path: Path
    scenario: Scenario
    keys: tuple[str, ...]
    bounds: tuple[tuple[float, float], ...]
    caps_w: Mapping[str, float]
    plan_checks: tuple[ViolationKind, ...]
    base: Mapping[str, Mapping[str, Any]]
    optimiser: Mapping[str, Any]
    robot: str | None
    text: str

    def config_at(self, x: Sequence[float]) -> JumpgenConfig:
        """The configuration of a candidate."""
        cfg = config_from_dict({k: dict(v) for k, v in self.base.items()})
        for key, value in zip(self.keys, x, strict=True):
            cfg = with_value(cfg, key, float(value))
        return cfg


def _fail(path: Path, msg: str) -> StudyError:
    return StudyError(f"optimise problem {path}: {msg}")


def _bounds(path: Path, table: Any) -> dict[str, tuple[float, float]]:
    if not isinstance(table, dict) or not table:
        raise _fail(path, 'give [parameters] with "section.key" = [lower, upper]')
    out = {}
    for key, value in table.items():
        ok = isinstance(value, list) and len(value) == 2
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        if not ok or not value[0] < value[1]:
            raise _fail(path, f"parameters.{key} = {value!r}: give [lower, upper], lower < upper")
        out[key] = (float(value[0]), float(value[1]))
    return out


def _caps(path: Path, data: Mapping[str, Any]) -> dict[str, float]:
    caps = data.get("caps", {}).get("peak_power_w", {})
    if not isinstance(caps, dict):
        raise _fail(path, "caps.peak_power_w must be a table { role = watts }")
    out = {}
    for role, value in caps.items():
        if role not in ROLES:
            raise _fail(path, f"caps.peak_power_w.{role}: not a role; roles: {', '.join(ROLES)}")
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not number or not math.isfinite(value) or not 0 < value <= MAX_CAP_W:
            raise _fail(
                path,
                f"caps.peak_power_w.{role} = {value!r}: allowed: a power > 0 and at most "
                f"{MAX_CAP_W:g} [W]",
            )
        out[role] = float(value)
    if "knee" in out:  # the baseline is calibrated to it: an allowed target, checked now
        try:
            check_value("calibration.knee_power_target_w", out["knee"])
        except ConfigError as exc:
            raise _fail(path, f"caps.peak_power_w.knee: {exc}") from None
    return out


def _plan_checks(path: Path, data: Mapping[str, Any]) -> tuple[ViolationKind, ...]:
    """The plan's checks a candidate must pass (default: every `ViolationKind`)."""
    checks = data.get("plan_checks", [str(kind) for kind in ViolationKind])
    listed = checks if isinstance(checks, list) else [None]
    kinds = [violation_kind(c) if isinstance(c, str) else None for c in listed]
    if None in kinds:
        raise _fail(path, f"plan_checks = {checks!r}: a list of {', '.join(ViolationKind)}")
    return tuple(k for k in kinds if k is not None)


def _optimiser(path: Path, data: Mapping[str, Any]) -> dict[str, Any]:
    table = data.get("optimiser", {})
    unknown = sorted(set(table) - set(OPTIMISER_KEYS))
    if unknown:
        raise _fail(path, f"unknown optimiser keys {unknown}; known: {', '.join(OPTIMISER_KEYS)}")
    out = {"maxiter": 10, "popsize": 6, "seed": 0, "tol": 0.01, **table}
    for key, (lo, hi) in OPTIMISER_BOUNDS.items():
        value = out[key]
        whole = isinstance(value, int) and not isinstance(value, bool)
        if key == "tol":
            ok = isinstance(value, int | float) and not isinstance(value, bool)
            ok = ok and math.isfinite(value) and lo <= value <= hi
            what = f"a number from {lo:g} to {hi:g}"
        else:
            ok = whole and lo <= value <= hi
            what = f"a whole number from {lo} to {hi}"
        if not ok:
            raise _fail(path, f"optimiser.{key} = {value!r}: allowed: {what}")
    return out


def evaluation_budget(optimiser: Mapping[str, Any], n_keys: int) -> int:
    """The most candidates the search evaluates.

    That is (maxiter + 1) generations of scipy's population, ``max(5, popsize x parameters)``
    members each.
    """
    return (int(optimiser["maxiter"]) + 1) * max(5, int(optimiser["popsize"]) * n_keys)


def load_problem(path: str | Path) -> OptimiseProblem:
    """Load and validate a problem file (the corners of the bounds are checked as configs).

    Raises:
        StudyError: The file is missing or malformed, or a key or bound is invalid.
    """
    p = Path(path).resolve()
    text, data = read_toml(p, lambda reason: _fail(p, reason))
    known = ("name", "scenario", "plan_checks", "parameters", "caps", "optimiser")
    unknown = sorted(set(data) - {*known, "robot", "config"})
    if unknown:
        raise _fail(p, f"unknown keys {unknown}; known: {', '.join((*known, 'robot', 'config'))}")
    try:
        scenario = parse_scenario(str(data.get("scenario", "arm-swing")))
        base_cfg = load_config(p.parent / data["config"] if "config" in data else None)
    except ConfigError as exc:
        raise _fail(p, str(exc)) from None
    bounds = _bounds(p, data.get("parameters"))
    robot = data.get("robot")
    problem = OptimiseProblem(
        name=str(data.get("name", p.stem)),
        path=p,
        scenario=scenario,
        keys=tuple(bounds),
        bounds=tuple(bounds.values()),
        caps_w=_caps(p, data),
        plan_checks=_plan_checks(p, data),
        base=config_to_dict(base_cfg),
        optimiser=_optimiser(p, data),
        robot=None if robot is None else str((p.parent / robot).resolve()),
        text=text,
    )
    budget = evaluation_budget(problem.optimiser, len(problem.keys))
    if budget > MAX_EVALUATIONS:
        raise _fail(
            p,
            f"optimiser: maxiter = {problem.optimiser['maxiter']} and popsize = "
            f"{problem.optimiser['popsize']} with {len(problem.keys)} parameters ask for "
            f"{budget} evaluations: allowed: at most {MAX_EVALUATIONS}",
        )
    for corner in (tuple(b[0] for b in problem.bounds), tuple(b[1] for b in problem.bounds)):
        try:
            problem.config_at(corner)
        except ConfigError as exc:
            raise _fail(p, f"parameters: {exc}") from None
    return problem


@dataclass(frozen=True)
class Evaluation:
    """One candidate's outcome.

    Attributes:
        objective: Minus the jump height [m] when valid, else `INVALID` plus how far off.
        jump_height_m: Simulated jump height [m] (NaN when there was none).
        peak_power_w: Role -> simulated ground-phase peak [W].
        status: The simulation status, or ``failed``.
        reason: Why the candidate is invalid ("" when valid).
        broken: What it broke, one short name each: ``knee cap``, ``plan torque check``,
            ``fell`` (the simulation's status), ``no plan`` (empty when valid).
    """

    objective: float
    jump_height_m: float
    peak_power_w: Mapping[str, float] = field(default_factory=dict)
    status: str = ""
    reason: str = ""
    broken: tuple[str, ...] = ()


def evaluate(problem: OptimiseProblem, robot: Robot, x: Sequence[float]) -> Evaluation:
    """Plan and simulate one candidate and score it (never raises: a failure is invalid)."""
    try:
        run = run_scenario(robot, problem.config_at(x), problem.scenario)
    except JumpgenError as exc:
        reason = " ".join(str(exc).split())
        return Evaluation(INVALID + 1.0, math.nan, {}, "failed", reason, ("no plan",))
    sim, feas = run.sim, run.planned.feasibility
    height = sim.metrics.jump_height_m
    peaks = dict(sim.metrics.peak_power_w)
    over = {r: peaks[r] / cap - 1.0 for r, cap in problem.caps_w.items() if peaks[r] > cap}
    reasons = [f"{r} {peaks[r]:.0f} W over its {problem.caps_w[r]:.0f} W cap" for r in over]
    kinds = sorted({v.kind for v in feas.violations if v.kind in problem.plan_checks})
    if kinds:
        reasons.append(f"plan fails its {', '.join(kinds)} check(s)")
    if not sim.reached_apex:
        reasons.append(f"{sim.status.value}: {sim.reason}")
    broken = (
        *(f"{r} cap" for r in over),
        *(f"plan {k} check" for k in kinds),
        *(() if sim.reached_apex else (sim.status.value,)),
    )
    if reasons:
        off = sum(over.values()) + (0.0 if sim.reached_apex else 1.0)
        return Evaluation(
            INVALID + off, height, peaks, sim.status.value, "; ".join(reasons), broken
        )
    return Evaluation(-height, height, peaks, sim.status.value, "")


@dataclass(frozen=True)
class Objective:
    """The picklable objective given to the optimiser: ``f(x) -> objective``."""

    problem: OptimiseProblem

    def __call__(self, x: Sequence[float]) -> float:
        """The objective of one candidate (on a worker: its robot loaded once)."""
        return Scorer(self.problem)(x).objective


@dataclass(frozen=True)
class Scorer:
    """The picklable scoring sent to the workers: ``f(x) -> Evaluation``.

    `Objective` returns its objective; the evaluation also says why a candidate is invalid.
    """

    problem: OptimiseProblem

    def __call__(self, x: Sequence[float]) -> Evaluation:
        """The evaluation of one candidate (on a worker: its robot loaded once)."""
        return evaluate(self.problem, _robot(self.problem.robot), x)


def _robot(spec: str | None) -> Robot:
    from jumpgen.experiments.study import BUILTIN
    from jumpgen.experiments.sweep import worker_robot

    return worker_robot(spec or BUILTIN)


@dataclass(frozen=True)
class SearchProgress:
    """Where a search is, reported after each generation.

    Attributes:
        generation: The generation just finished (0: the initial population).
        evaluations: Candidates evaluated so far.
        budget: The most evaluations the search makes (it may stop earlier, on ``tol``).
        valid: How many of them met the caps and checks.
        best_height_m: The best valid jump so far [m] (NaN: none valid yet).
    """

    generation: int
    evaluations: int
    budget: int
    valid: int
    best_height_m: float

    def __str__(self) -> str:
        best = (
            "none valid yet"
            if math.isnan(self.best_height_m)
            else (f"best {self.best_height_m:.3f} m")
        )
        return (
            f"generation {self.generation}, {self.evaluations} of at most {self.budget} "
            f"evaluations ({self.valid} valid), {best}"
        )


@dataclass
class History:
    """Every candidate evaluated, in order, with its generation (filled on the driver)."""

    x: list[tuple[float, ...]] = field(default_factory=list)
    objective: list[float] = field(default_factory=list)
    generation: list[int] = field(default_factory=list)
    broken: list[tuple[str, ...]] = field(default_factory=list)
    """What each candidate broke (`Evaluation.broken`; empty: valid)."""
    budget: int = 0
    on_generation: Callable[[SearchProgress], None] | None = None
    """Called after each generation with where the search is."""

    def best_height_m(self) -> float:
        """The best valid candidate's jump height so far [m] (NaN: none valid yet)."""
        valid = [-f for f in self.objective if f < 0]
        return max(valid) if valid else math.nan

    @property
    def valid(self) -> int:
        """How many candidates met the caps and checks."""
        return sum(f < 0 for f in self.objective)

    def broken_most(self) -> list[tuple[str, int]]:
        """What the candidates broke, most often first: (name, how many candidates)."""
        counts = Counter(name for names in self.broken for name in dict.fromkeys(names))
        return counts.most_common()

    def mapper(
        self, client: Any, problem: OptimiseProblem
    ) -> Callable[[Callable[[Any], float], Iterable[Any]], list[float]]:
        """A ``map(f, xs)`` for differential evolution: one generation on the cluster.

        Each candidate is scored by `Scorer` (the evaluation `f` = `Objective` takes the
        objective of), so the history keeps why each invalid one is invalid.
        """
        scorer = Scorer(problem)

        def run(fn: Callable[[Any], float], xs: Iterable[Any]) -> list[float]:
            batch = [tuple(float(v) for v in x) for x in xs]
            evs: list[Evaluation] = client.gather(client.map(scorer, batch, pure=False))
            values = [float(ev.objective) for ev in evs]
            gen = (self.generation[-1] + 1) if self.generation else 0
            self.x.extend(batch)
            self.objective.extend(values)
            self.generation.extend([gen] * len(batch))
            self.broken.extend(ev.broken for ev in evs)
            if self.on_generation is not None:
                self.on_generation(
                    SearchProgress(
                        gen, len(self.objective), self.budget, self.valid, self.best_height_m()
                    )
                )
            return values

        return run


@dataclass(frozen=True)
class OptimiseOutcome:
    """The result of a search.

    Attributes:
        best_x: The best candidate's values, in `OptimiseProblem.keys` order (the least
            invalid one when none is valid).
        best: Its evaluation (re-run on the driver).
        history: Every candidate.
        message: The optimiser's message.
    """

    best_x: tuple[float, ...]
    best: Evaluation
    history: History
    message: str

    @property
    def found(self) -> bool:
        """Whether any candidate met the caps and checks (then `best` is valid)."""
        return self.best.objective < 0

    def nothing_valid(self) -> str:
        """The plain sentence for a search without a valid candidate ("" when there is one)."""
        if self.found:
            return ""
        h = self.history
        n = len(h.objective)
        broken = ", ".join(f"{name} ({k} of {n})" for name, k in h.broken_most()[:4])
        return (
            f"no evaluation met the caps and checks: 0 valid of {n} evaluations; "
            f"broken most: {broken or 'nothing recorded'}"
        )


def optimise(
    problem: OptimiseProblem,
    scheduler: str | None = None,
    workers: int | None = None,
    on_generation: Callable[[SearchProgress], None] | None = None,
) -> OptimiseOutcome:
    """Run differential evolution on the cluster; re-evaluate the best candidate here.

    Args:
        problem: The problem.
        scheduler: A running Dask scheduler's address (None: a LocalCluster here).
        workers: LocalCluster worker processes (None: one per core).
        on_generation: Called after each generation with a `SearchProgress`.

    Raises:
        JumpgenError: The scheduler cannot be reached.
    """
    from jumpgen.experiments.sweep import dask_client

    history = History(
        budget=evaluation_budget(problem.optimiser, len(problem.keys)), on_generation=on_generation
    )
    opt = problem.optimiser
    with dask_client(scheduler, workers) as client:
        result = differential_evolution(
            Objective(problem),
            bounds=list(problem.bounds),
            maxiter=opt["maxiter"],
            popsize=opt["popsize"],
            seed=opt["seed"],
            tol=opt["tol"],
            polish=False,
            updating="deferred",
            workers=history.mapper(client, problem),
        )
    i = int(np.argmin(history.objective))
    best_x = history.x[i]
    message = str(result.message)
    if history.objective[i] >= 0:  # nothing valid: no best point to evaluate again
        least = Evaluation(history.objective[i], math.nan, broken=history.broken[i])
        return OptimiseOutcome(best_x, least, history, message)
    robot = load_robot(problem.robot)
    return OptimiseOutcome(best_x, evaluate(problem, robot, best_x), history, message)


def baseline(problem: OptimiseProblem, robot: Robot) -> dict[str, Any]:
    """The paper's hand-set motion at the same caps: the base configuration, calibrated.

    The scenario is calibrated (as in `jumpgen reproduce`) to the knee cap when there is
    one, then scored by the same rules as every candidate.
    """
    from jumpgen.experiments.calibrate import calibrate

    cfg = config_from_dict({k: dict(v) for k, v in problem.base.items()})
    if "knee" in problem.caps_w:
        cfg = with_value(cfg, "calibration.knee_power_target_w", problem.caps_w["knee"])
    try:
        run = calibrate(robot, cfg, problem.scenario).run
    except JumpgenError as exc:
        return {"jump_height_m": None, "valid": False, "reason": " ".join(str(exc).split())}
    stroke = run.cfg.slip.stroke_amplitude_m
    x = [float(config_value(run.cfg, k)) for k in problem.keys]
    ev = evaluate(problem, robot, x)
    return {
        "values": dict(zip(problem.keys, x, strict=True)),
        "stroke_amplitude_m": stroke,
        "jump_height_m": ev.jump_height_m,
        "peak_power_w": dict(ev.peak_power_w),
        "valid": ev.objective < 0,
        "reason": ev.reason,
    }


def write_optimise_files(
    folder: Path, problem: OptimiseProblem, outcome: OptimiseOutcome, base: Mapping[str, Any]
) -> None:
    """The history table, ``optimise.json`` and ``optimise.toml`` into a folder.

    Without a valid candidate, ``optimise.json`` has ``"found": false`` and ``"best": null``
    (and the folder holds no results of a point).
    """
    from jumpgen.results import write_json
    from jumpgen.results.sweep_table import HISTORY_PARQUET, OPTIMISE_JSON, write_sweep_table

    h = outcome.history
    rows = [
        {
            "evaluation": i,
            "generation": g,
            **dict(zip(problem.keys, x, strict=True)),
            "objective": f,
        }
        for i, (x, f, g) in enumerate(zip(h.x, h.objective, h.generation, strict=True))
    ]
    n_valid = sum(r["objective"] < 0 for r in rows)
    write_sweep_table(folder / HISTORY_PARQUET, rows, ())
    best = outcome.best
    write_json(
        folder / OPTIMISE_JSON,
        {
            "problem": problem.name,
            "problem_file": str(problem.path),
            "scenario": problem.scenario.key,
            "keys": list(problem.keys),
            "bounds": [list(b) for b in problem.bounds],
            "caps_peak_power_w": dict(problem.caps_w),
            "plan_checks": list(problem.plan_checks),
            "optimiser": dict(problem.optimiser),
            "evaluations": len(rows),
            "valid_evaluations": n_valid,
            "broken_most": dict(h.broken_most()),
            "found": outcome.found,
            "message": outcome.message,
            "best": None
            if not outcome.found
            else {
                "values": dict(zip(problem.keys, outcome.best_x, strict=True)),
                "jump_height_m": best.jump_height_m,
                "peak_power_w": dict(best.peak_power_w),
                "valid": best.objective < 0,
                "reason": best.reason,
            },
            "baseline": dict(base),
        },
    )
    (folder / "optimise.toml").write_text(problem.text, encoding="utf-8")
