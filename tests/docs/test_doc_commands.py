"""Every shell command written in README.md and docs/*.md runs as written (`doc_commands`).

The commands are extracted from the files, so a command is tested the day it is written:

* a bare ``jumpgen <sub-command>`` in prose names a sub-command that exists;
* a synopsis (with ``DIR``-style placeholders) parses: its sub-command and every option exist,
  with a value where the option takes one;
* every other command runs in a sandbox folder (copies of ``robots/``, ``configs/`` and
  ``studies/``, its own ``HOME`` and model cache), producers before consumers: a command
  that reads ``results/`` runs after the documented command that writes it, and a command
  whose input no documented command writes fails. Each must exit 0. The commands run in this
  process (`jumpgen.cli.main.main` with the words the shell would pass), so that forty Python
  start-ups are not paid; the viewer runs as a child process.

The commands form independent chains (`doc_chains`): commands that name the same folder or file
(as output or input, by its first path component) are one chain, run in doc order (producers
first) in one sandbox of their own, so a command that changes a folder in place (``jumpgen
report results/``, ``jumpgen export results/kinematic/``) runs before the commands written
after it that read that folder, as in one sandbox. The chains share nothing, so each is one
xdist group (``make test``'s ``--dist loadgroup``) and the two workers run the longest two at
once. A chain runs once per session, in the first worker that needs it (`computed_once`); the
tables quoted from a run read its chain's sandbox. ``jumpgen view`` only reads: a view of
folders of two chains (``jumpgen view results/ results-g1/``) waits for both chains and runs
in a sandbox of its own holding their folders (as links); it is scheduled after every other
test, when the chains are done.

Three kinds of command run with one change, said here and in the failure message:

* ``make run`` runs its recipe (``jumpgen reproduce --out results``, read from the Makefile);
  ``make test`` is the command running this test, and is only checked to exist.
* ``jumpgen sweep`` and ``jumpgen optimise`` on the shipped studies would run 72 calibrated
  simulations or a 15-generation search (12 min and more on 2 cores): they run with
  ``--dry-run``, which loads and checks the study (every point's configuration, the robots,
  the output folder, the scheduler address) and counts its runs, writing nothing. Their
  computations are tested on small studies in tests/experiments. A documented ``jumpgen
  report`` of a sweep folder reads a real sweep of one point written here.
* ``jumpgen view`` is a server: it must print its address and serve the page (HTTP 200),
  and then stop on SIGINT; it runs with ``--port 0`` when the command names no port, so a
  busy port 8080 on the machine does not fail the test.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
import traceback
import urllib.request
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import pytest
from doc_commands import METAVAR, ROOT, DocCommand, all_commands

from computed_once import computed_once
from jumpgen.cli.main import main
from jumpgen.cli.parser import build_parser

COMMANDS = all_commands()
RUNS = [c for c in COMMANDS if c.kind == "run"]
SANDBOX_FOLDERS = ("robots", "configs", "studies", "home")
HEAVY = ("sweep", "optimise")
"""Sub-commands run with ``--dry-run`` (see the module docstring)."""
VIEW_GUARD_S = 120.0
ONE_POINT_STUDY = 'scenarios = ["no-swing"]\n[grid]\n"slip.stiffness_n_per_m" = [5600.0]\n'


@dataclass(frozen=True)
class Outcome:
    """What one command did: its exit code and what it printed on stderr."""

    command: str
    code: int
    stderr: str


def _make_recipe(target: str) -> str:
    """The jumpgen command of a Makefile target (``$(BIN)/`` and ``$(OUT)`` resolved)."""
    make = (ROOT / "Makefile").read_text(encoding="utf-8")
    out = re.search(r"^OUT \?= (\S+)$", make, flags=re.M)
    recipe = re.search(rf"^{target}:.*\n\t(.*)$", make, flags=re.M)
    assert out and recipe, f"Makefile has no {target} target with a recipe"
    return recipe.group(1).replace("$(BIN)/", "").replace("$(OUT)", out.group(1))


def _as_run(c: DocCommand) -> str:
    """The command line that the sandbox runs for `c` (see the module docstring)."""
    if c.text == "make run":
        return _make_recipe("run")
    words = c.words()
    if words[1] in HEAVY:
        return c.runnable + " --dry-run"
    if words[1] == "view" and "--port" not in words:
        return c.runnable + " --port 0"
    return c.runnable


def _key(line: str) -> str:
    """Commands that differ only in a trailing ``/`` of a folder are one command."""
    return " ".join(w.rstrip("/") for w in shlex.split(line))


def _outputs(line: str) -> set[str]:
    words = shlex.split(line)
    outs = {words[i + 1] for i, w in enumerate(words[:-1]) if w in ("--out", ">")}
    if "--dry-run" in words:
        return set()
    return {o.rstrip("/") for o in outs}


def _root(path: str) -> str:
    """A path's first component (an absolute path stays whole): what a chain is joined by."""
    return path if path.startswith("/") else path.split("/")[0]


def _inputs(line: str) -> set[str]:
    """Path-like words of `line` that are not in the sandbox's copies and not its own outputs."""
    words = shlex.split(line)
    found = set()
    for i, w in enumerate(words[2:], start=2):
        if w.startswith("-") or words[i - 1] in ("--out", ">") or "://" in w:
            continue
        if ("/" in w or w.endswith((".toml", ".urdf", ".xml"))) and _root(w) not in SANDBOX_FOLDERS:
            found.add(w.rstrip("/"))
    return found - _outputs(line)


def _ordered(lines: list[str]) -> list[str]:
    """`lines` with every producer before its consumers (doc order otherwise)."""
    producers = {out: line for line in lines for out in _outputs(line)}
    done: list[str] = []

    def visit(line: str, stack: tuple[str, ...]) -> None:
        if line in done:
            return
        assert line not in stack, f"commands depend on each other in a circle: {stack}"
        for need in sorted(_inputs(line)):
            if need in producers:
                visit(producers[need], (*stack, line))
        done.append(line)

    for line in lines:
        visit(line, ())
    return done


def _written(line: str) -> set[str]:
    """What `line` writes, as first path components (a dry-run sweep: what the sweep writes)."""
    return {_root(p) for p in _outputs(line.replace(" --dry-run", ""))}


def _touched(line: str, written: set[str]) -> set[str]:
    """The first path components `line` writes or reads: its outputs, its path-like inputs, and
    every word naming what a documented command writes (``jumpgen export export-res``)."""
    named = {_root(w.rstrip("/")) for w in shlex.split(line)[2:]} & written
    return _written(line) | {_root(p) for p in _inputs(line)} | named


def _is_view(line: str) -> bool:
    return shlex.split(line)[1] == "view"


@dataclass(frozen=True)
class Chain:
    """Documented commands joined by the folders they name, in run order (one sandbox).

    Attributes:
        name: The chain's first folder or file (``results-g1``), or ``no-files``.
        lines: The command lines, producers first, doc order otherwise.
        folders: The first path components the lines write or read.
    """

    name: str
    lines: tuple[str, ...]
    folders: frozenset[str]

    @property
    def group(self) -> str:
        """The chain's xdist group, also its folder's name (``/tmp/kin-arm``: ``tmp-kin-arm``)."""
        return "doc-chain-" + re.sub(r"[^A-Za-z0-9._-]+", "-", self.name).strip("-")


def _chains(lines: list[str]) -> list[Chain]:
    """`lines` (not the views of two chains' folders) split into chains, in run order each."""
    ordered = _ordered(lines)
    written = {root for line in lines for root in _written(line)}
    groups: list[tuple[set[str], list[str]]] = []
    for line in ordered:
        if _is_view(line):
            continue
        touched = _touched(line, written)
        joined = [g for g in groups if g[0] & touched or not (g[0] or touched)]
        merged: tuple[set[str], list[str]] = (set(touched), [])
        for g in joined:
            merged[0].update(g[0])
            merged[1].extend(g[1])
            groups.remove(g)
        merged[1].append(line)
        groups.append(merged)
    for line in ordered:  # a view of one chain's folders runs in that chain, in doc order
        if _is_view(line):
            own = [g for g in groups if _touched(line, written) <= g[0]]
            if own:
                own[0][1].append(line)
    chains = []
    for folders, members in groups:
        in_order = tuple(sorted(members, key=ordered.index))
        name = min(_touched(in_order[0], written) or {"no-files"})
        chains.append(Chain(name, in_order, frozenset(folders)))
    return chains


def _sandbox(root: Path) -> Path:
    root.mkdir()
    for folder in ("robots", "configs", "studies"):
        shutil.copytree(ROOT / folder, root / folder)
    (root / "home").mkdir()
    return root


def _env(sandbox: Path) -> dict[str, str]:
    bin_dir = str(Path(sys.executable).parent)
    return {
        **os.environ,
        "HOME": str(sandbox / "home"),
        "JUMPGEN_CACHE": str(sandbox / "home" / "cache"),
        "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
        "PATH": bin_dir + os.pathsep + os.environ.get("PATH", ""),
    }


def _run_in_process(line: str, sandbox: Path) -> Outcome:
    """`line` run by `jumpgen.cli.main.main` in this process, in the sandbox.

    The same code and words as the shell would run (``shlex``), without a Python start-up per
    command; ``> FILE`` sends standard output into FILE as the shell would.
    """
    words = shlex.split(line)
    target = None
    if ">" in words:
        target = sandbox / words[words.index(">") + 1]
        words = words[: words.index(">")]
    err = io.StringIO()
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(sandbox)
        for key, value in _env(sandbox).items():
            mp.setenv(key, value)
        out: IO[str] = target.open("w", encoding="utf-8") if target else io.StringIO()
        with out, contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(words[1:])
            except SystemExit as exc:  # usage errors
                code = int(exc.code or 0)
    return Outcome(line, code, err.getvalue())


def _run_view(line: str, sandbox: Path) -> Outcome:
    """Start the viewer, fetch its page, stop it with SIGINT; the outcome of all three."""
    proc = subprocess.Popen(
        ["bash", "-c", "exec " + line],
        cwd=sandbox,
        env=_env(sandbox),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    assert proc.stderr is not None
    lines: list[str] = []
    try:
        deadline = time.monotonic() + VIEW_GUARD_S
        url = None
        while url is None and time.monotonic() < deadline:
            text = proc.stderr.readline()
            if not text:
                break
            lines.append(text)
            found = re.search(r"http://\S+?(?=[\s;,)]|$)", text)
            url = found.group(0) if found else None
        if url is None:
            return Outcome(line, proc.poll() or -1, "".join(lines) + "(no address printed)")
        local = re.sub(r"//(0\.0\.0\.0|\[::\])", "//127.0.0.1", url)
        with urllib.request.urlopen(local, timeout=30) as page:
            status = page.status
        proc.send_signal(signal.SIGINT)
        _, rest = proc.communicate(timeout=60)
        lines.append(rest)
        code = 0 if status == 200 and proc.returncode in (0, 130) else 1
        return Outcome(line, code, "".join(lines) + f"(page status {status})")
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()


def _one_point_sweep(sandbox: Path, out: str) -> None:
    """A real sweep folder of one point under the name a documented `report` reads."""
    study = sandbox / "home" / "one_point.toml"
    study.write_text(ONE_POINT_STUDY, encoding="utf-8")
    outcome = _run_in_process(f"jumpgen sweep {study} --out {out} --workers 1", sandbox)
    assert outcome.code == 0, outcome.stderr


LINES = list(dict.fromkeys(_as_run(c) for c in RUNS if c.text != "make test"))
WRITTEN = {root for line in LINES for root in _written(line)}
CHAINS = _chains(list({_key(line): line for line in LINES}.values()))
LONG_POLES = ("results-g1", "results")
"""The chains that take minutes, run first: the G1 reproduction (467 s with the machine loaded,
of a whole chain of 646 s in CI), then `make run` (133 s), measured with `JUMPGEN_DOC_TIMES`."""
SWEEP_OUTPUTS = {
    out
    for line in LINES
    if shlex.split(line)[1] == "sweep"
    for out in _outputs(line.replace(" --dry-run", ""))
}


RAISED = -1
"""The exit code recorded for a command whose run raised (its traceback is the stderr)."""


def _outcome(line: str, sandbox: Path) -> Outcome:
    """`line` run in the sandbox; an exception is this command's failure, not the chain's.

    A chain that raised would be run again by each of its later tests (`computed_once` keeps
    no result of a computation that raised): one command failing, e.g. a viewer that times
    out on a loaded machine, would cost the whole chain once per test. Recorded as an outcome
    (exit code `RAISED`, the traceback on stderr), it fails its own test only, with the
    traceback in the message, and the chain's other commands are checked as usual.
    """
    run = _run_view if shlex.split(line)[1] == "view" else _run_in_process
    try:
        return run(line, sandbox)
    except Exception:
        return Outcome(line, RAISED, traceback.format_exc())


def _run_chain(chain: Chain, folder: Path) -> dict[str, Any]:
    """Every line of `chain` run in order in a sandbox in `folder`: outcome by command key."""
    sandbox = _sandbox(folder / "sandbox")
    outcomes: dict[str, Any] = {}
    for line in chain.lines:
        words = shlex.split(line)
        if words[1] == "report" and words[2].rstrip("/") in SWEEP_OUTPUTS:
            _one_point_sweep(sandbox, words[2])
        started = time.monotonic()
        outcomes[_key(line)] = dataclasses.asdict(_outcome(line, sandbox))
        if os.environ.get("JUMPGEN_DOC_TIMES"):  # where the time goes, for the benchmarks doc
            with open(os.environ["JUMPGEN_DOC_TIMES"], "a", encoding="utf-8") as log:
                log.write(f"{time.monotonic() - started:7.1f} s  [{chain.name}]  {line}\n")
    return outcomes


@dataclass(frozen=True)
class ChainRun:
    """The sandbox a chain's commands ran in, and each one's outcome by command key."""

    sandbox: Path
    outcomes: dict[str, Outcome]


class DocChains:
    """The chains of this session, each run once (in whichever worker first needs it)."""

    def __init__(self, tmp_path_factory: pytest.TempPathFactory) -> None:
        self._factory = tmp_path_factory

    def run(self, chain: Chain) -> ChainRun:
        """`chain` run (or read, when another worker ran it)."""
        folder, outcomes = computed_once(self._factory, chain.group, lambda f: _run_chain(chain, f))
        return ChainRun(folder / "sandbox", {k: Outcome(**v) for k, v in outcomes.items()})

    def of(self, folder: str) -> Chain:
        """The chain that writes or reads `folder` (a first path component)."""
        return next(c for c in CHAINS if folder in c.folders)

    def outcome(self, line: str) -> Outcome:
        """The outcome of documented command `line` (run in its chain, or on its own)."""
        chain = _chain_of(line)
        if chain is not None:
            return self.run(chain).outcomes[_key(line)]
        return self._view_across(line)

    def _view_across(self, line: str) -> Outcome:
        """A view of several chains' folders, in a sandbox linking to each chain's folder."""
        sandbox = _sandbox(self._factory.mktemp("doc-view") / "sandbox")
        for folder in sorted(_touched(line, WRITTEN)):
            (sandbox / folder).symlink_to(self.run(self.of(folder)).sandbox / folder)
        return _run_view(line, sandbox)


@pytest.fixture(scope="session")
def doc_chains(tmp_path_factory: pytest.TempPathFactory) -> DocChains:
    """The documented commands' chains, each run on first use (see the module docstring)."""
    return DocChains(tmp_path_factory)


def _chain_of(line: str) -> Chain | None:
    """The chain that runs documented command `line` (None: a view across chains)."""
    return next((c for c in CHAINS if _key(line) in {_key(x) for x in c.lines}), None)


def _group_of(command: DocCommand) -> Any:
    """The xdist group of `command`'s test: its chain's, or last (a view across chains)."""
    chain = _chain_of(_as_run(command))
    if chain is not None:
        return pytest.mark.xdist_group(chain.group)
    if command.text == "make test":
        return []  # not run: its file's group (conftest.py)
    return [pytest.mark.xdist_group("doc-view-across"), pytest.mark.runs_last]


def _long_poles_first(command: DocCommand) -> int:
    chain = _chain_of(_as_run(command))
    name = chain.name if chain is not None else ""
    return LONG_POLES.index(name) if name in LONG_POLES else len(LONG_POLES)


@pytest.mark.slow
@pytest.mark.parametrize(
    "command",
    [pytest.param(c, id=c.id, marks=_group_of(c)) for c in sorted(RUNS, key=_long_poles_first)],
)
def test_documented_command_runs(command: DocCommand, doc_chains: DocChains) -> None:
    if command.text == "make test":
        assert "make test" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")
        return
    outcome = doc_chains.outcome(_as_run(command))
    assert outcome.code == 0, (
        f"{command.id}: `{command.text}` (run as `{outcome.command}`) exited "
        f"{outcome.code}:\n{outcome.stderr[-3000:]}"
    )


def _height(s: dict[str, Any]) -> str:
    return f"{s['jump_height_m']:.3f}"


def _knee(s: dict[str, Any]) -> str:
    return f"{s['peak_power_w']['knee']:.0f}"


def _stroke(s: dict[str, Any]) -> str:
    return f"{s['calibration']['value']:.4f} ({s['calibration']['iterations']})"


def _feasible(s: dict[str, Any]) -> str:
    return "yes" if s["dynamics"]["feasible"] else "no"


def _takeoff_ms(s: dict[str, Any]) -> str:
    return f"{1000 * s['tracking']['takeoff_time_error_s']:+.0f}"


def _takeoff_velocity_pct(s: dict[str, Any]) -> str:
    return f"{100 * s['tracking']['takeoff_velocity_error']:+.1f}"


def _com_error_mm(s: dict[str, Any]) -> str:
    return f"{1000 * s['tracking']['com_error_max_m']:.1f}"


def _saturation_pct(s: dict[str, Any]) -> str:
    return f"{100 * s['tracking']['saturation_share']:.2f}"


@dataclass(frozen=True)
class QuotedTable:
    """A table of a doc quoting one documented run: the first rows after `anchor` named so.

    Attributes:
        doc: The markdown file, relative to the repository root.
        anchor: Text just before the table (the command that made the run).
        folder: The run's results folder in the sandbox.
        rows: Row label -> the cell of a scenario's `summary.json` entry, as the doc writes it.
        method: The whole-body method whose numbers the table quotes (a `reproduce` folder
            holds both: its summary.json ``methods``; a folder of one method must be that one).
    """

    doc: str
    anchor: str
    folder: str
    rows: dict[str, Callable[[dict[str, Any]], str]]
    method: str = "kinematic"

    def scenarios(self, sandbox: Path) -> list[dict[str, Any]]:
        """The quoted method's summary entries of the run, in table order."""
        summary = json.loads((sandbox / self.folder / "summary.json").read_text())
        if summary.get("layout") == "methods":
            summary = summary["methods"][self.method]
        entries = summary["scenarios"]
        assert all(entries[k]["method"] == self.method for k in entries), self.folder
        return [entries[k] for k in ("no_swing", "add_swing", "arm_swing")]


QUOTED_TABLES = [
    QuotedTable(
        "docs/results.md",
        "`make run` (= `jumpgen reproduce --out results`)",
        "results",
        {
            "jump height (apex COM − standing COM) [m]": _height,
            "knee peak [W] (target 400 ± 2 %)": _knee,
            "calibrated `slip.stroke_amplitude_m` [m] (simulations)": _stroke,
            "sink depth [m]": lambda s: f"{s['sink_depth_m']:.3f}",
            "tiptoe fraction of the jumping motion (planned 0.30)": (
                lambda s: f"{s['tiptoe_fraction']:.2f}"
            ),
        },
    ),
    QuotedTable(
        "docs/results.md",
        "The dynamic resolution in the same `make run` (`results/dynamic/summary.json`)",
        "results",
        {
            "plan feasible (plan.json `dynamics`)": _feasible,
            "jump height (apex COM − standing COM) [m]": _height,
            "knee peak [W] (target 400 ± 2 %)": _knee,
            "calibrated `slip.stroke_amplitude_m` [m] (simulations)": _stroke,
            "calibration stop": lambda s: str(s["calibration"]["stop"]),
            "take-off time, simulated − planned [ms]": _takeoff_ms,
            "take-off velocity, simulated vs planned [%]": _takeoff_velocity_pct,
            "largest COM error against the plan [mm]": _com_error_mm,
            "longest airborne interval before take-off [ms]": (
                lambda s: f"{1000 * s['tracking']['airborne_longest_s']:.0f}"
            ),
            "servo saturation, share of the ground samples [%]": _saturation_pct,
            "largest planned torque / limit": (
                lambda s: f"{s['dynamics']['torque_ratio_max']:.2f}"
            ),
            "sink depth [m]": lambda s: f"{s['sink_depth_m']:.3f}",
            "tiptoe fraction of the jumping motion (planned 0.30)": (
                lambda s: f"{s['tiptoe_fraction']:.2f}"
            ),
        },
        method="dynamic",
    ),
    QuotedTable(
        "docs/results.md",
        "`jumpgen reproduce --config configs/zmp_ramp.toml --method kinematic "
        "--out results-zmp-ramp`",
        "results-zmp-ramp",
        {
            "calibrated stroke [m] (simulations)": _stroke,
            "knee peak [W]": _knee,
            "jump height [m]": _height,
        },
    ),
    QuotedTable(
        "docs/robots.md",
        "`jumpgen reproduce --robot robots/g1/robot.toml --out results-g1`",
        "results-g1",
        {
            "jump height [m]": _height,
            "knee peak [W] (target 222 ± 2 %)": _knee,
            "calibrated stroke [m] (simulations)": _stroke,
        },
    ),
    QuotedTable(
        "docs/robots.md",
        "The dynamic scenarios of the same `jumpgen reproduce --robot robots/g1/robot.toml "
        "--out results-g1` (`results-g1/dynamic/summary.json`)",
        "results-g1",
        {
            "jump height [m]": _height,
            "knee peak [W] (target 222 ± 2 %)": _knee,
            "calibrated stroke [m] (simulations)": _stroke,
            "plan feasible (plan.json `dynamics`)": _feasible,
            "take-off time, simulated − planned [ms]": _takeoff_ms,
            "take-off velocity, simulated vs planned [%]": _takeoff_velocity_pct,
            "largest COM error against the plan [mm]": _com_error_mm,
            "servo saturation, share of the ground samples [%]": _saturation_pct,
        },
        method="dynamic",
    ),
]
"""The doc tables whose numbers are checked against the run they name."""


@pytest.mark.slow
@pytest.mark.parametrize(
    "table",
    [
        pytest.param(
            t,
            id=f"{t.folder}-{t.method}",
            marks=pytest.mark.xdist_group(
                next(c for c in CHAINS if _root(t.folder) in c.folders).group
            ),
        )
        for t in QUOTED_TABLES
    ],
)
def test_docs_quote_the_run_they_name(table: QuotedTable, doc_chains: DocChains) -> None:
    """A table's numbers are the summary.json of the documented run it names."""
    text = (ROOT / table.doc).read_text(encoding="utf-8")
    assert table.anchor in text, f"{table.doc} no longer names {table.anchor}"
    after = text[text.index(table.anchor) :]
    scenarios = table.scenarios(doc_chains.run(doc_chains.of(_root(table.folder))).sandbox)
    for label, cell in table.rows.items():
        row = re.search(rf"^\| {re.escape(label)} \|(.*)\|$", after, flags=re.M)
        assert row, f"{table.doc} has no row '{label}' after {table.anchor}"
        quoted = [c.strip().split(" (not")[0] for c in row.group(1).split("|")]
        assert quoted == [cell(s) for s in scenarios], f"{table.doc} row '{label}'"


def _subcommands() -> dict[str, object]:
    parser = build_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return dict(action.choices)  # type: ignore[arg-type]


NAMES = [c for c in COMMANDS if c.kind == "name"]


@pytest.mark.parametrize("command", NAMES, ids=[c.id for c in NAMES])
def test_named_subcommand_exists(command: DocCommand) -> None:
    words = command.text.split()
    subs = _subcommands()
    assert words[1] in subs, f"{command.id}: `{command.text}`: no such sub-command"
    if len(words) == 3:
        robot = subs["robot"]
        action = next(a for a in robot._actions if a.dest == "robot_command")  # type: ignore[attr-defined]
        assert words[2] in action.choices, f"{command.id}: `{command.text}`: no such command"


SYNOPSES = [c for c in COMMANDS if c.kind == "synopsis"]


def _subparser(words: list[str]) -> argparse.ArgumentParser:
    """The parser of the sub-command that `words` (without ``jumpgen``) name."""
    parser: argparse.ArgumentParser = build_parser()
    for w in words:
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs or w not in subs[0].choices:
            return parser
        parser = subs[0].choices[w]
    return parser


def _filled(text: str) -> list[str]:
    """A synopsis with every option given: each placeholder an allowed value of its option."""
    words = []
    for w in text.replace("[", " ").replace("]", " ").split()[1:]:
        if w != "...":
            words.append(w.split("|")[0])
    actions = {o: a for a in _subparser(words)._actions for o in a.option_strings}
    for i, w in enumerate(words[1:], start=1):
        action = actions.get(words[i - 1])
        if action is None or not METAVAR.match(w):
            continue
        if action.choices:
            words[i] = str(next(iter(action.choices)))
        elif action.type in (int, float):
            words[i] = "1"
    return words


@pytest.mark.parametrize("command", SYNOPSES, ids=[c.id for c in SYNOPSES])
def test_synopsis_parses(command: DocCommand, capsys: pytest.CaptureFixture[str]) -> None:
    try:
        build_parser().parse_args(_filled(command.text))
    except SystemExit:
        pytest.fail(f"{command.id}: `{command.text}` does not parse: {capsys.readouterr().err}")


@pytest.mark.parametrize("command", RUNS, ids=[c.id for c in RUNS])
def test_runnable_command_parses_with_its_options(
    command: DocCommand, capsys: pytest.CaptureFixture[str]
) -> None:
    if command.text.startswith("make "):
        target = command.text.split()[1]
        make = (ROOT / "Makefile").read_text(encoding="utf-8")
        assert re.search(rf"^{target}:", make, flags=re.M), f"no make target {target}"
        return
    words = shlex.split(command.with_options)
    words = words[: words.index(">")] if ">" in words else words
    try:
        build_parser().parse_args(words[1:])
    except SystemExit:
        pytest.fail(f"{command.id}: `{command.text}` does not parse: {capsys.readouterr().err}")
