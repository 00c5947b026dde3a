"""The output-folder rule: never replace others' files, swap crash-safely, recover debris."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from jumpgen.errors import OutputDirError
from jumpgen.results import MARKER, atomic_dir, check_output, outdir, recover, written_by_jumpgen


def _tree(folder: Path) -> dict[str, bytes]:
    """Every file below `folder` (relative path -> bytes): what 'byte-identical' compares."""
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def _write(out: Path, text: str, **kwargs: object) -> None:
    with atomic_dir(out, **kwargs) as tmp:  # type: ignore[arg-type]
        (tmp / "result.txt").write_text(text, encoding="utf-8")


@pytest.fixture
def in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Work in a folder of our own, with the home folder elsewhere."""
    work = tmp_path / "work"
    work.mkdir()
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.chdir(work)
    monkeypatch.setenv("HOME", str(home))
    return work


def test_new_folder_gets_the_results_and_the_marker(in_tmp: Path) -> None:
    _write(in_tmp / "out", "new")
    assert (in_tmp / "out" / "result.txt").read_text() == "new"
    assert written_by_jumpgen(in_tmp / "out")
    assert sorted(p.name for p in in_tmp.iterdir()) == ["out"]  # no debris


def test_jumpgen_folder_is_replaced_whole(in_tmp: Path) -> None:
    with atomic_dir(in_tmp / "out") as tmp:
        (tmp / "result.txt").write_text("first", encoding="utf-8")
        (tmp / "stale.txt").write_text("only the first run writes it", encoding="utf-8")
    assert json.loads((in_tmp / "out" / MARKER).read_text())["files"] == [
        "result.txt",
        "stale.txt",
    ]
    _write(in_tmp / "out", "second")
    assert sorted(_tree(in_tmp / "out")) == [MARKER, "result.txt"]
    assert (in_tmp / "out" / "result.txt").read_text() == "second"
    assert sorted(p.name for p in in_tmp.iterdir()) == ["out"]


def test_files_jumpgen_did_not_write_are_refused_by_name_and_kept(in_tmp: Path) -> None:
    """A user's notes or a controller export in earlier results: not in the marker's list."""
    _write(in_tmp / "out", "first")
    (in_tmp / "out" / "notes.txt").write_text("mine")
    (in_tmp / "out" / "s").mkdir()
    (in_tmp / "out" / "s" / "controller_500hz.csv").write_text("t,q\n")
    before = _tree(in_tmp / "out")
    with pytest.raises(OutputDirError, match=r"notes\.txt, s/controller_500hz\.csv"):
        _write(in_tmp / "out", "second")
    assert _tree(in_tmp / "out") == before
    _write(in_tmp / "out", "second", force=True)
    assert sorted(_tree(in_tmp / "out")) == [MARKER, "result.txt"]


@pytest.mark.parametrize("marker", ["", "{}", '{"written_by": "me"}', "\xff"])
def test_an_invalid_marker_is_not_jumpgens(in_tmp: Path, marker: str) -> None:
    (in_tmp / "out").mkdir()
    (in_tmp / "out" / MARKER).write_text(marker, encoding="latin-1")
    (in_tmp / "out" / "data.csv").write_text("1")
    assert not written_by_jumpgen(in_tmp / "out")
    with pytest.raises(OutputDirError, match=r"an empty or invalid \.jumpgen-results file"):
        _write(in_tmp / "out", "x")
    assert (in_tmp / "out" / "data.csv").read_text() == "1"


def test_a_marker_of_an_earlier_jumpgen_lists_no_files(in_tmp: Path) -> None:
    """Folders written before the marker listed its files are replaced as they were."""
    (in_tmp / "out").mkdir()
    (in_tmp / "out" / MARKER).write_text('{"written_by": "jumpgen", "version": "0.0.9"}')
    (in_tmp / "out" / "old.txt").write_text("1")
    _write(in_tmp / "out", "x")
    assert sorted(_tree(in_tmp / "out")) == [MARKER, "result.txt"]


def test_one_writer_at_a_time(in_tmp: Path) -> None:
    """A second process naming the same folder is refused at once, naming the first."""
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from jumpgen.results import check_output; "
            "check_output('out', lock=True); print('held', flush=True); time.sleep(60)",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "held\n"
        with pytest.raises(OutputDirError, match=rf"writing it now \(PID {holder.pid}: "):
            check_output(in_tmp / "out", lock=True)
        with pytest.raises(OutputDirError, match=rf"writing it now \(PID {holder.pid}: "):
            _write(in_tmp / "out", "x")  # atomic_dir takes the lock too
        check_output(in_tmp / "out")  # a check alone (no lock) is only a question
        assert sorted(p.name for p in in_tmp.iterdir()) == []
    finally:
        holder.kill()
        holder.wait()
    check_output(in_tmp / "out", lock=True)  # the lock died with its holder
    outdir.release_all()


def test_a_file_in_the_path_is_named(in_tmp: Path) -> None:
    (in_tmp / "afile").write_text("x")
    with pytest.raises(OutputDirError, match=r"afile is a file, not a folder"):
        check_output("afile/sub")


def test_empty_folder_is_used(in_tmp: Path) -> None:
    (in_tmp / "out").mkdir()
    _write(in_tmp / "out", "x")
    assert written_by_jumpgen(in_tmp / "out")


def test_failed_block_leaves_the_old_results_and_no_debris(in_tmp: Path) -> None:
    _write(in_tmp / "out", "old")
    before = _tree(in_tmp / "out")
    with pytest.raises(KeyboardInterrupt), atomic_dir(in_tmp / "out") as tmp:
        (tmp / "result.txt").write_text("half")
        raise KeyboardInterrupt
    assert _tree(in_tmp / "out") == before
    assert sorted(p.name for p in in_tmp.iterdir()) == ["out"]


def test_user_folder_is_refused_and_kept(in_tmp: Path) -> None:
    user = in_tmp / "u"
    user.mkdir()
    (user / "thesis.txt").write_text("years of work")
    with pytest.raises(OutputDirError, match=r"did not write.*--force"):
        _write(user, "x")
    assert _tree(user) == {"thesis.txt": b"years of work"}


def test_force_replaces_a_user_folder(in_tmp: Path) -> None:
    user = in_tmp / "u"
    user.mkdir()
    (user / "notes.txt").write_text("disposable")
    _write(user, "x", force=True)
    assert sorted(_tree(user)) == [MARKER, "result.txt"]


@pytest.mark.parametrize("force", [False, True])
@pytest.mark.parametrize("given", [".", "..", "", "  ", "HOME", "HOME/..", "/"])
def test_never_current_home_or_ancestors(in_tmp: Path, given: str, force: bool) -> None:
    given = given.replace("HOME", os.environ["HOME"])
    with pytest.raises(OutputDirError) as err:
        check_output(given, force=force)
    assert len(str(err.value).splitlines()) == 1 and repr(given) in str(err.value)


@pytest.mark.parametrize("force", [False, True])
def test_never_a_folder_holding_files_in_use(in_tmp: Path, force: bool) -> None:
    robot = in_tmp / "my"
    (robot / "sub").mkdir(parents=True)
    spec = robot / "sub" / "robot.toml"
    spec.write_text("name = 'r'")
    (robot / MARKER).write_text("{}")  # even a jumpgen folder: the spec is in use
    for out in (robot, robot / "sub"):
        with pytest.raises(OutputDirError, match="which this run uses"):
            check_output(out, force=force, protected=[spec])
    assert spec.read_text() == "name = 'r'"


@pytest.mark.parametrize("force", [False, True])
def test_never_through_a_symlink(in_tmp: Path, force: bool) -> None:
    target = in_tmp / "real"
    target.mkdir()
    (target / "keep.txt").write_text("k")
    (in_tmp / "link").symlink_to(target)
    with pytest.raises(OutputDirError, match="symbolic link"):
        _write(in_tmp / "link", "x", force=force)
    assert _tree(target) == {"keep.txt": b"k"} and (in_tmp / "link").is_symlink()


def test_a_file_is_not_a_folder(in_tmp: Path) -> None:
    (in_tmp / "f").write_text("data")
    with pytest.raises(OutputDirError, match="not a folder"):
        _write(in_tmp / "f", "x", force=True)
    assert (in_tmp / "f").read_text() == "data"


def _debris_names(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".jumpgen-" in p.name)


def _dead_pid() -> int:
    """A process id that no process has (the child we waited for is gone)."""
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    os.waitpid(pid, 0)
    return pid


def test_recover_restores_old_results_after_a_crash_between_the_renames(in_tmp: Path) -> None:
    """The state a SIGKILL between the fallback swap's two renames leaves, then the next run."""
    _write(in_tmp / "out", "old")
    before = _tree(in_tmp / "out")
    pid = _dead_pid()
    os.replace(in_tmp / "out", in_tmp / f".out.jumpgen-old-{pid}-abc")  # first rename done
    new = in_tmp / f".out.jumpgen-tmp-{pid}-def"
    new.mkdir()
    (new / "result.txt").write_text("new, complete")  # second rename never happened
    recover(in_tmp / "out")
    assert _tree(in_tmp / "out") == before
    assert _debris_names(in_tmp) == []


def test_next_run_removes_debris_of_dead_runs_only(in_tmp: Path) -> None:
    _write(in_tmp / "out", "old")
    dead, alive = _dead_pid(), os.getppid()
    for name in (f".out.jumpgen-tmp-{dead}-a", f".out.jumpgen-old-{dead}-b"):
        (in_tmp / name).mkdir()
        (in_tmp / name / "half.csv").write_text("1,2")
    running = in_tmp / f".out.jumpgen-tmp-{alive}-c"  # a run still going: left alone
    running.mkdir()
    other = in_tmp / f".other.jumpgen-tmp-{dead}-d"  # another output's debris: not ours
    other.mkdir()
    _write(in_tmp / "out", "new")
    assert (in_tmp / "out" / "result.txt").read_text() == "new"
    assert _debris_names(in_tmp) == sorted([running.name, other.name])


def test_fallback_swap_without_exchange(in_tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(outdir, "_exchange", lambda a, b: False)
    _write(in_tmp / "out", "old")
    _write(in_tmp / "out", "new")
    assert (in_tmp / "out" / "result.txt").read_text() == "new"
    assert sorted(p.name for p in in_tmp.iterdir()) == ["out"]


def test_exchange_swaps_two_folders(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "x").write_text("a")
    (b / "x").write_text("b")
    if not outdir._exchange(a, b):
        pytest.skip("renameat2(RENAME_EXCHANGE) is not supported on this filesystem")
    assert (a / "x").read_text() == "b" and (b / "x").read_text() == "a"


def test_new_folder_has_the_usual_permissions(in_tmp: Path) -> None:
    mask = os.umask(0o022)
    try:
        _write(in_tmp / "out", "x")
    finally:
        os.umask(mask)
    assert (in_tmp / "out").stat().st_mode & 0o777 == 0o755
