"""Bad input, every class of it: exit 2, one line on stderr, no traceback, nothing touched.

Each case builds its input inside a sandbox folder, runs the real `jumpgen` command in-process,
and compares every file and folder of the sandbox (hidden ones included) before and after.
Cases about permissions run with the effective user id of `nobody` (root ignores permissions);
they are skipped, with the reason, where that cannot be arranged.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from jumpgen.cli.main import main
from jumpgen.results import MARKER
from unprivileged import shared_folder, unprivileged

COMPACT = Path(__file__).resolve().parents[1] / "data" / "compact"
G1_SPEC = Path(__file__).resolve().parents[2] / "robots" / "g1" / "robot.toml"
G1_CONFIG_LINE = 'config = "../../configs/g1.toml"\n'  # relative: not valid in a copy


@dataclass(frozen=True)
class Case:
    """One bad input.

    Attributes:
        name: Test id.
        argv: The command line; ``{S}`` stands for the sandbox folder.
        needle: Text the one error line must contain.
        setup: Prepares the sandbox (beyond the common content).
        unprivileged: Run as a non-root user (the case is about permissions).
    """

    name: str
    argv: str
    needle: str
    setup: Callable[[Path], None] | None = None
    unprivileged: bool = False


def _write(rel: str, text: str | bytes, mode: int | None = None) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        p = s / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8")
        if mode is not None:
            p.chmod(mode)

    return setup


def _chmod(rel: str, mode: int) -> Callable[[Path], None]:
    return lambda s: (s / rel).chmod(mode)


def _spec_edit(old: str, new: str) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        spec = s / "my" / "robot.toml"
        text = spec.read_text(encoding="utf-8")
        assert old in text
        spec.write_text(text.replace(old, new), encoding="utf-8")

    return setup


def _g1_edit(old: str, new: str) -> Callable[[Path], None]:
    """The G1's spec (a maker's URDF) in ``g1/robot.toml``, with one edit."""

    def setup(s: Path) -> None:
        text = G1_SPEC.read_text(encoding="utf-8").replace(G1_CONFIG_LINE, "")
        assert old in text
        (s / "g1").mkdir()
        (s / "g1" / "robot.toml").write_text(text.replace(old, new), encoding="utf-8")

    return setup


def _mjcf_break(s: Path) -> None:
    mjcf = s / "my" / "compact.xml"
    mjcf.write_text(mjcf.read_text(encoding="utf-8").replace("<body ", "<bdoy ", 1))


def _sim_csv(edit: Callable[[bytes], bytes]) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        p = s / "res" / "no_swing" / "sim.csv"
        p.write_bytes(edit(p.read_bytes()))

    return setup


def _one_text_cell(data: bytes) -> bytes:
    lines = data.split(b"\n")
    cells = lines[5].split(b",")
    cells[3] = b"oops"
    lines[5] = b",".join(cells)
    return b"\n".join(lines)


def _foreign_results(s: Path) -> None:
    """A copy of real results' files in a folder jumpgen did not write (no marker)."""
    for p in (s / "res").iterdir():
        if p.is_file() and p.name != MARKER:
            shutil.copy(p, s / "u")


def _cfg(text: str) -> Callable[[Path], None]:
    return _write("c.toml", text)


PLAN = "plan --scenario arm-swing"
CASES = [
    # output folders: never a user's, the current, the home folder or the robot's own
    Case("out-dot", f"{PLAN} --out .", "current folder"),
    Case("out-dot-force", f"{PLAN} --out . --force", "current folder"),
    Case("out-empty", f"{PLAN} --out=", "empty path"),
    Case("out-parent-force", f"{PLAN} --out .. --force", "current folder"),
    Case("out-home-force", f"{PLAN} --out {{HOME}} --force", "home folder"),
    Case("out-user-folder", f"{PLAN} --out u", "did not write"),
    Case("run-user-folder", "run --scenario no-swing --out u", "did not write"),
    Case("reproduce-user-folder", "reproduce --out u", "did not write"),
    Case("out-robot-folder", f"{PLAN} --robot my/robot.toml --out my", "which this run uses"),
    Case(
        "out-robot-folder-force",
        f"{PLAN} --robot my/robot.toml --out my --force",
        "which this run uses",
    ),
    Case(
        "out-config-folder",
        f"{PLAN} --config cfgdir/c.toml --out cfgdir",
        "which this run uses",
        _write("cfgdir/c.toml", ""),
    ),
    Case("out-symlink", f"{PLAN} --out link", "symbolic link"),
    Case("out-symlink-force", f"{PLAN} --out link --force", "symbolic link"),
    Case("out-file", f"{PLAN} --out u/thesis.txt --force", "not a folder"),
    Case(
        "out-under-read-only",
        f"{PLAN} --out ro/new",
        "permission denied",
        lambda s: ((s / "ro").mkdir(), (s / "ro").chmod(0o555)),
        unprivileged=True,
    ),
    Case(
        "out-read-only-results",
        f"{PLAN} --out res",
        "read-only",
        _chmod("res", 0o555),
        unprivileged=True,
    ),
    # configuration files and values
    Case("config-missing", f"{PLAN} --config nope.toml --out o", "nope.toml"),
    Case("config-folder", f"{PLAN} --config u --out o", "--config"),
    Case(
        "config-unreadable",
        f"{PLAN} --config c.toml --out o",
        "c.toml",
        _write("c.toml", "", mode=0o000),
        unprivileged=True,
    ),
    Case("config-bad-toml", f"{PLAN} --config c.toml --out o", "valid TOML", _cfg("[slip\n")),
    Case(
        "config-unknown-key",
        f"{PLAN} --config c.toml --out o",
        "slip.stiffnes",
        _cfg("[slip]\nstiffnes = 1\n"),
    ),
    Case(
        "config-max-flight",
        f"{PLAN} --config c.toml --out o",
        "sim.max_flight_s",
        _cfg("[sim]\nmax_flight_s = 1e300\n"),
    ),
    Case(
        "config-stiffness",
        f"{PLAN} --config c.toml --out o",
        "slip.stiffness_n_per_m",
        _cfg("[slip]\nstiffness_n_per_m = 1e300\n"),
    ),
    Case(
        "config-timestep",
        "run --scenario no-swing --config c.toml --out o",
        "sim.timestep_s",
        _cfg("[sim]\ntimestep_s = 1e-9\n"),
    ),
    Case(
        "config-settle",
        "run --scenario no-swing --config c.toml --out o",
        "sim.settle_s",
        _cfg("[sim]\nsettle_s = 1e9\n"),
    ),
    Case(
        "config-no-takeoff",
        f"{PLAN} --config c.toml --out res",
        "take-off",
        _cfg("[slip]\nstroke_amplitude_m = 0.001\n"),
    ),
    # robot specs and models
    Case("spec-missing", f"{PLAN} --robot nope.toml --out o", "nope.toml"),
    Case(
        "spec-unreadable",
        f"{PLAN} --robot my/robot.toml --out o",
        "robot.toml",
        _chmod("my/robot.toml", 0o000),
        unprivileged=True,
    ),
    Case(
        "spec-misspelt-table",
        f"{PLAN} --robot my/robot.toml --out o",
        "limit",
        _spec_edit("[limits]", "[limit]"),
    ),
    Case("mjcf-error", f"{PLAN} --robot my/robot.toml --out o", "compact.xml", _mjcf_break),
    Case(
        "urdf-unknown-link",
        "robot info --robot g1/robot.toml",
        "contacts.toe.left names link 'left_foot'",
        _g1_edit('toe = { left = "left_ankle_roll_link"', 'toe = { left = "left_foot"'),
    ),
    Case(
        "urdf-contact-outside-foot",
        "robot info --robot g1/robot.toml",
        "contacts.heel.left point [-0.5, 0.0, -0.03] m lies 0.434 m outside link",
        _g1_edit("point_m = [-0.05, 0.0, -0.03]", "point_m = [-0.5, 0.0, -0.03]"),
    ),
    Case(
        "urdf-missing-package-root",
        f"{PLAN} --robot g1/robot.toml --out o",
        "no package root holds package 'g1_robots'",
        _g1_edit("package://example-robot-data/robots/", "package://g1_robots/"),
    ),
    Case(
        "urdf-package-root-not-a-folder",
        "robot info --robot g1/robot.toml",
        "package_roots entry 'ros_ws/src'",
        _g1_edit('name = "g1"', 'name = "g1"\npackage_roots = ["ros_ws/src"]'),
    ),
    Case(
        "urdf-torque-unknown-joint",
        "robot info --robot g1/robot.toml",
        "limits.torque_nm.left_knee names joint 'left_knee'",
        _g1_edit('ankle = "flat"', 'ankle = "flat"\n[limits]\ntorque_nm = { left_knee = 90.0 }'),
    ),
    Case(
        "init-out-exists",
        "robot init my/compact.xml --out u/thesis.txt",
        "u/thesis.txt exists; it is never replaced unless --force",
    ),
    Case("init-not-a-model", "robot init u/thesis.txt --out r.toml", "allowed: .urdf, .xml"),
    Case("init-model-missing", "robot init my/nope.urdf --out r.toml", "my/nope.urdf"),
    # sweeps
    Case("sweep-study-missing", "sweep nope.toml --out o", "nope.toml"),
    Case(
        "sweep-bad-key",
        "sweep s.toml --out o",
        "slip.stiffnes_n_per_m",
        _write("s.toml", '[grid]\n"slip.stiffnes_n_per_m" = [1.0]\n'),
    ),
    Case(
        "sweep-into-a-users-folder",
        "sweep s.toml --out u",
        "holds files that jumpgen did not write",
        _write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'),
    ),
    Case(
        "sweep-work-folder-not-ours",
        "sweep s.toml --out o",
        "was not written by jumpgen",
        lambda s: (
            _write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n')(s),
            _write(".o.jumpgen-sweep/notes.txt", "mine")(s),
        ),
    ),
    Case(
        "sweep-no-workers",
        "sweep s.toml --out o --workers 0",
        "--workers = 0",
        _write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'),
    ),
    # report of a results folder
    Case("report-missing", "report nope", "nope"),
    Case("report-not-results", "report u", ".jumpgen-results"),
    Case("report-foreign-results", "report u", ".jumpgen-results", _foreign_results),
    Case("report-binary-csv", "report res", "sim.csv", _sim_csv(lambda b: bytes(range(256)) * 40)),
    Case("report-text-cell", "report res", "sim.csv", _sim_csv(_one_text_cell)),
    Case("report-read-only", "report res", "res", _chmod("res", 0o555), unprivileged=True),
    # usage errors
    Case("unknown-scenario", "plan --scenario moon-jump --out o", "moon-jump"),
    Case("missing-out", "plan --scenario no-swing", "--out"),
    Case("unknown-flag", f"{PLAN} --out o --fast", "--fast"),
]


def _snapshot(folder: Path) -> dict[str, object]:
    """Every entry below `folder`: files by content, links by target, folders by mode."""
    snap: dict[str, object] = {}
    for p in sorted(folder.rglob("*")):
        rel = str(p.relative_to(folder))
        if p.is_symlink():
            snap[rel] = ("link", os.readlink(p))
        elif p.is_dir():
            snap[rel] = ("dir", p.stat().st_mode)
        else:
            snap[rel] = ("file", p.stat().st_mode, p.read_bytes())
    return snap


@pytest.fixture(scope="module")
def saved_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real `jumpgen run --scenario no-swing --no-report` results folder, made once."""
    out = tmp_path_factory.mktemp("saved") / "res"
    assert main(["run", "--scenario", "no-swing", "--no-report", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def model_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Converted makers' models, outside the sandbox (whose every file is compared)."""
    return tmp_path_factory.mktemp("model-cache")


@pytest.fixture
def sandbox(saved_run: Path, model_cache: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A folder every user may enter: a user's folder, a robot, saved results, a link."""
    monkeypatch.setenv("JUMPGEN_CACHE", str(model_cache))
    with shared_folder("jumpgen-bad-input-") as s:
        yield _fill(s, saved_run, monkeypatch)


def _fill(s: Path, saved_run: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (s / "u").mkdir()
    (s / "u" / "thesis.txt").write_text("years of work", encoding="utf-8")
    shutil.copytree(COMPACT, s / "my")
    shutil.copytree(saved_run, s / "res")
    (s / "link").symlink_to("u")
    home = s / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(s)
    return s


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if case.setup is not None:
        case.setup(sandbox)
    argv = case.argv.replace("{HOME}", os.environ["HOME"]).split(" ")
    argv = [a for a in argv if a]
    before = _snapshot(sandbox)
    assert (sandbox / "res" / MARKER).is_file()
    capsys.readouterr()
    with unprivileged(case.unprivileged):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse usage errors
            code = exc.code  # type: ignore[assignment]
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and case.needle in lines[0], err
    assert _snapshot(sandbox) == before
