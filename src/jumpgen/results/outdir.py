"""Output folders that can never destroy a user's files, swapped into place crash-safely.

The rule (docs/results-format.md, "The output folder"):

* jumpgen writes a complete results folder into a hidden temporary sibling
  (``.NAME.jumpgen-tmp-PID-XXXX``) and only then swaps it into place;
* an existing ``NAME`` is replaced only when it is empty or holds a valid marker file
  `MARKER` (JSON, ``"written_by": "jumpgen"``) that jumpgen writes into every folder it
  creates, and holds no file but those the marker lists as written by jumpgen (a user's
  notes, exported controller files); anything else is refused, naming the files, unless
  ``force`` is given;
* one command at a time writes a given ``NAME``: `atomic_dir`, and a command's
  `check_output` (``lock=True``, before its work), take a lock on it (an ``flock`` on a file
  in ``$TMPDIR/jumpgen-locks-UID``, held until the output is swapped in or the command
  ends); a second command is refused at once, naming the first's PID;
* never, even with ``force``: the current folder or one of its ancestors, the home folder or
  one of its ancestors, a folder holding a file in use (robot spec, MJCF, configuration), a
  symbolic link, or a read-only folder.

The swap is an atomic exchange of the two folders (``renameat2(RENAME_EXCHANGE)`` on Linux),
so ``NAME`` always holds the complete old or the complete new results; where the exchange is
not supported it is two renames, and a crash between them leaves the old results in
``.NAME.jumpgen-old-PID-XXXX``, which the next run restores before doing anything else
(`recover`). Leftover temporary folders of processes that no longer run are removed then too.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import datetime
import errno
import fcntl
import hashlib
import json
import logging
import os
import re
import shutil
import sys
import tempfile
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

from jumpgen.errors import OutputDirError
from jumpgen.robot.spec import non_utf8_shown

logger = logging.getLogger(__name__)

MARKER = ".jumpgen-results"
"""File jumpgen writes into every output folder; only such a folder is replaced without --force."""

_TMP = "jumpgen-tmp"
_OLD = "jumpgen-old"
_STAGE = ".jumpgen-stage-"
"""Prefix of the folder inside a results folder where `staged_files` writes (e.g. a report)."""
_HELD: dict[Path, int] = {}
"""Output folders this process holds the lock of -> the lock file's descriptor."""
_RENAME_EXCHANGE = 2


@dataclass(frozen=True)
class OutputTarget:
    """A checked output folder.

    Attributes:
        path: The absolute folder that will hold the results.
        given: The path as the user gave it (for messages).
        force: Whether a folder that jumpgen did not write may be replaced.
        protected: Files in use that must survive (robot spec, MJCF, configuration).
    """

    path: Path
    given: str
    force: bool
    protected: tuple[Path, ...]


def _fail(given: str, why: str) -> OutputDirError:
    return OutputDirError(f"--out {given!r}: {why}")


def _is_within(inner: Path, outer: Path) -> bool:
    return inner == outer or outer in inner.parents


def _final_path(given: str) -> Path:
    """Absolute path of `given`, its parent resolved through links, its last part kept."""
    absolute = Path(os.path.abspath(given))
    if absolute.parent == absolute:  # the filesystem root
        return absolute
    return absolute.parent.resolve() / absolute.name


def _holds_protected(final: Path, protected: Iterable[Path]) -> Path | None:
    for p in protected:
        if _is_within(p.resolve(), final):
            return p
    return None


def _read_only_part(final: Path) -> Path | None:
    """The first folder in `final` (itself included) that this process cannot change."""
    for root, dirs, _files in os.walk(final):
        if not _can_write(Path(root)):
            return Path(root)
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(root, d))]
    return None


def _can_write(folder: Path) -> bool:
    """Whether this process (its effective user) may create and remove entries in `folder`."""
    effective = os.access in os.supports_effective_ids
    return os.access(folder, os.W_OK | os.X_OK, effective_ids=effective)


def read_marker(folder: Path) -> dict[str, object] | None:
    """The `MARKER` of `folder` if it is a valid one (JSON, ``"written_by": "jumpgen"``)."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != "jumpgen":
        return None
    return data


def written_by_jumpgen(folder: Path) -> bool:
    """Whether `folder` holds a valid `MARKER` file (jumpgen writes one into its outputs).

    An empty file, or one that is not jumpgen's JSON, does not count.
    """
    return (folder / MARKER).is_file() and read_marker(folder) is not None


def _listing(folder: Path) -> list[str]:
    """Every file below `folder` but the marker, as sorted POSIX paths relative to it."""
    return sorted(
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if not p.is_dir() and p.relative_to(folder).as_posix() != MARKER
    )


def users_files(folder: Path) -> list[str]:
    """Files of a jumpgen results folder that jumpgen did not write (not in its marker).

    A user's notes, controller files written by ``jumpgen export``; empty for a marker of
    an earlier jumpgen that listed no files (its folders are replaced as before).
    """
    marker = read_marker(folder)
    files = None if marker is None else marker.get("files")
    if not isinstance(files, list):
        return []
    ours = set(files)
    return [f for f in _listing(folder) if f not in ours and not f.startswith(_STAGE)]


def _shown(names: list[str], most: int = 4) -> str:
    more = f" and {len(names) - most} more" if len(names) > most else ""
    return ", ".join(names[:most]) + more


def _check_replaceable(final: Path, given: str, force: bool) -> None:
    if not final.is_dir():
        raise _fail(given, "exists and is not a folder; name a folder")
    if not force and any(final.iterdir()):
        if not written_by_jumpgen(final):
            why = "no" if not (final / MARKER).exists() else "an empty or invalid"
            raise _fail(
                given,
                f"holds files that jumpgen did not write ({why} {MARKER} file); name a new or "
                "empty folder, or pass --force to replace it",
            )
        theirs = users_files(final)
        if theirs:
            raise _fail(
                given,
                f"holds files that jumpgen did not write: {_shown(theirs)} (not in its "
                f"{MARKER} list); move them out, name another folder, or pass --force to "
                "replace the folder with them",
            )
    locked = _read_only_part(final)
    if locked is not None:
        raise _fail(given, f"{locked} is read-only; make it writable or name another folder")


def check_output(
    out: str | os.PathLike[str],
    *,
    force: bool = False,
    protected: Iterable[Path] = (),
    lock: bool = False,
) -> OutputTarget:
    """Check that `out` may receive results, before any work is done.

    First undoes what an interrupted earlier run left beside `out` (`recover`).

    Args:
        out: The output folder as given by the user.
        force: Allow replacing a non-empty folder that jumpgen did not write.
        protected: Files in use (robot spec, MJCF, configuration) that must not be replaced.
        lock: Also take the folder's lock (`take_lock`) for this process, held until
            `atomic_dir` has swapped the output in (or `release`); a command checks with the
            lock, before its work, so that a second command on the folder is refused at once.

    Returns:
        The checked target.

    Raises:
        OutputDirError: One line naming the path, why it is refused and how to proceed.
    """
    given = os.fspath(out)
    if not given.strip():
        raise _fail(given, "an empty path; name a folder, e.g. --out results")
    shown = non_utf8_shown(given)
    if shown is not None:
        raise OutputDirError(
            f"--out '{shown}': the name is not valid UTF-8 (MuJoCo reads the robot's model "
            "files by UTF-8 names); name a folder with a UTF-8 name"
        )
    final = _final_path(given)
    if final.is_symlink():
        raise _fail(given, f"is a symbolic link (to {os.readlink(final)}); name the folder itself")
    here = Path.cwd().resolve()
    home = Path.home().resolve()
    if _is_within(here, final):
        raise _fail(
            given,
            "is the current folder or holds it; jumpgen replaces its output folder as a whole, "
            "so name a new folder, e.g. --out results",
        )
    if _is_within(home, final):
        raise _fail(given, "is the home folder or holds it; name a new folder inside it")
    kept = tuple(Path(p) for p in protected)
    hit = _holds_protected(final, kept)
    if hit is not None:
        raise _fail(given, f"holds {hit}, which this run uses; name another folder")
    parent = _existing_ancestor(final.parent)
    if not parent.is_dir():
        raise _fail(given, f"{parent} is a file, not a folder; name a folder")
    held = final in _HELD
    if lock:
        take_lock(final, given)
    try:
        try:
            recover(final)
        except OSError as exc:
            raise _fail(
                given, f"cannot clean up after an earlier run ({_os_reason(exc)})"
            ) from None
        if final.exists():
            _check_replaceable(final, given, force)
        if not _can_write(parent):
            raise _fail(given, f"cannot write in {parent} (permission denied)")
    except OutputDirError:
        if not held:
            release(final)
        raise
    return OutputTarget(final, given, force, kept)


def _lock_file(final: Path) -> Path:
    """The lock file of an output folder (outside it and its parent: nothing there changes)."""
    folder = Path(tempfile.gettempdir()) / f"jumpgen-locks-{os.geteuid()}"
    folder.mkdir(mode=0o700, exist_ok=True)
    digest = hashlib.sha256(os.fsencode(final)).hexdigest()[:32]
    return folder / f"{digest}.lock"


def final_path(given: str) -> Path:
    """The absolute output folder of a path as given (its parent resolved through links)."""
    return _final_path(given)


def take_lock(final: Path, given: str, option: str = "--out") -> None:
    """Take the lock of output folder `final` for this process (kept until `release`).

    Args:
        final: The folder (as `final_path` gives it).
        given: The path as the user gave it (for messages).
        option: The option or argument that named it (for messages; ``""``: none).

    Raises:
        OutputDirError: Another process holds it (naming its PID and command), or the lock
            file cannot be opened.
    """
    if final in _HELD:
        return

    def fail(why: str) -> OutputDirError:
        return OutputDirError(f"{option} {given!r}: {why}" if option else f"{given}: {why}")

    try:
        path = _lock_file(final)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    except OSError as exc:
        raise fail(f"cannot take its lock ({_os_reason(exc)})") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = _lock_holder(fd)
        os.close(fd)
        raise fail(
            f"another jumpgen command is writing it now ({holder}); wait until it ends or "
            "name another folder"
        ) from None
    except OSError as exc:
        os.close(fd)
        raise fail(f"cannot take its lock ({_os_reason(exc)})") from None
    text = json.dumps({"pid": os.getpid(), "command": " ".join(["jumpgen", *sys.argv[1:]])})
    os.ftruncate(fd, 0)
    os.pwrite(fd, text.encode("utf-8", "backslashreplace"), 0)
    _HELD[final] = fd


def _lock_holder(fd: int) -> str:
    try:
        data = json.loads(os.pread(fd, 65536, 0).decode("utf-8", "replace"))
        return f"PID {int(data['pid'])}: {data['command']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "its PID unknown"


def release(final: Path) -> None:
    """Release the lock of output folder `final` if this process holds it."""
    fd = _HELD.pop(final, None)
    if fd is not None:
        os.close(fd)  # closing releases the flock


def release_all() -> None:
    """Release every output-folder lock this process holds (the command has ended)."""
    for final in list(_HELD):
        release(final)


def _existing_ancestor(p: Path) -> Path:
    while not p.exists() and p.parent != p:
        p = p.parent
    return p


def _marker_text(files: list[str] | None = None) -> str:
    from jumpgen import __version__

    data: dict[str, object] = {
        "written_by": "jumpgen",
        "version": __version__,
        "command": " ".join(["jumpgen", *sys.argv[1:]]),
        "created_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
    if files is not None:
        data["files"] = files
    return json.dumps(data, indent=2, ensure_ascii=False)


def _replace_text(path: Path, text: str) -> None:
    """Write `path` whole or not at all (a temporary sibling renamed over it)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text + "\n")
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def record_files(folder: Path, files: Iterable[str]) -> None:
    """Add `files` (relative to `folder`) to the marker's list of files jumpgen wrote.

    Raises:
        OSError: The marker cannot be rewritten.
    """
    marker = read_marker(folder) or {}
    listed = marker.get("files")
    if not isinstance(listed, list):
        return  # an earlier jumpgen's marker: it lists nothing
    marker["files"] = sorted({*listed, *files})
    _replace_text(folder / MARKER, json.dumps(marker, indent=2, ensure_ascii=False))


def mark_folder(folder: Path) -> None:
    """Write the `MARKER` into a folder jumpgen wrote inside its output, listing its files.

    For the sub-folders of an output that are results folders of their own (a method's
    folder of ``jumpgen reproduce``): the report and the other commands accept them.

    Raises:
        OSError: The marker cannot be written.
    """
    _replace_text(folder / MARKER, _marker_text(_listing(folder)))


@contextlib.contextmanager
def atomic_dir(
    out: str | os.PathLike[str] | OutputTarget,
    *,
    force: bool = False,
    protected: Iterable[Path] = (),
) -> Iterator[Path]:
    """Yield a fresh temporary folder that replaces ``out`` only if the block succeeds.

    The temporary folder already holds the `MARKER` file. On any exception (or signal turned
    into one) it is removed and ``out`` is left exactly as it was.

    Args:
        out: The output folder, or a target already checked with `check_output`.
        force: As in `check_output` (ignored for a checked target).
        protected: As in `check_output` (ignored for a checked target).

    Raises:
        OutputDirError: ``out`` is refused (see `check_output`) or cannot be created.
    """
    target = (
        out
        if isinstance(out, OutputTarget)
        else check_output(out, force=force, protected=protected, lock=True)
    )
    final = target.path
    take_lock(final, target.given)  # held already after check_output(lock=True)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        tmp = _sibling(final, _TMP)
        (tmp / MARKER).write_text(_marker_text() + "\n", encoding="utf-8")
    except OSError as exc:
        release(final)
        raise _fail(target.given, f"cannot create it ({_os_reason(exc)})") from None
    try:
        try:
            yield tmp
            (tmp / MARKER).write_text(_marker_text(_listing(tmp)) + "\n", encoding="utf-8")
        except OSError as exc:
            raise _write_error(exc, tmp, target.given) from None
        _swap_into_place(tmp, target)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        _name_the_output(exc, tmp, final)
        raise
    finally:
        release(final)


def _newest_file(folder: Path) -> Path | None:
    """The file below `folder` changed last (the one being written when a write failed)."""
    files = [p for p in folder.rglob("*") if p.is_file() and not p.is_symlink()]
    return max(files, key=lambda p: p.stat().st_mtime_ns, default=None)


def _write_error(exc: OSError, tmp: Path, given: str) -> OutputDirError:
    """One line naming the output and the file an operating-system error hit."""
    where = Path(os.fsdecode(exc.filename)) if exc.filename else _newest_file(tmp) or tmp
    try:
        rel = where.relative_to(tmp).as_posix()
    except ValueError:
        return _fail(given, f"cannot write {where} ({exc.strerror or exc})")
    return _fail(given, f"cannot write {rel} in it ({exc.strerror or exc}); nothing was replaced")


@contextlib.contextmanager
def staged_files(folder: Path) -> Iterator[Path]:
    """Yield a fresh folder whose files replace their namesakes in `folder` on success.

    For commands that add files to a results folder (``jumpgen report``): everything is
    written into ``folder/.jumpgen-stage-PID-XXXX`` first; only when the block succeeds is
    each file moved over its namesake (one atomic rename per file, so every file is whole:
    the old or the new one) and listed in the marker. On any error the stage is removed and
    `folder` is as it was; a stage left by a killed process is removed by `recover`.

    Raises:
        ResultsError: A write failed (naming the file), or the files cannot be moved in.
    """
    from jumpgen.errors import ResultsError

    stage = Path(tempfile.mkdtemp(prefix=f"{_STAGE}{os.getpid()}-", dir=folder))
    try:
        try:
            yield stage
        except OSError as exc:
            where = Path(os.fsdecode(exc.filename)) if exc.filename else _newest_file(stage)
            rel = "" if where is None else _relative(where, stage)
            raise ResultsError(
                f"results folder {folder}: cannot write {rel or 'the report'} "
                f"({exc.strerror or exc}); nothing was replaced"
            ) from None
        written = _listing(stage)
        try:
            for rel in written:
                dest = folder / rel
                dest.parent.mkdir(parents=True, exist_ok=True)
                os.replace(stage / rel, dest)
            record_files(folder, written)
        except OSError as exc:
            raise ResultsError(
                f"results folder {folder}: cannot move the new files in ({_os_reason(exc)})"
            ) from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _relative(path: Path, folder: Path) -> str:
    try:
        return path.relative_to(folder).as_posix()
    except ValueError:
        return str(path)


def _name_the_output(exc: BaseException, tmp: Path, final: Path) -> None:
    """Say `final`, not the temporary folder that no longer exists, in an error's message."""
    if exc.args and isinstance(exc.args[0], str) and str(tmp) in exc.args[0]:
        exc.args = (exc.args[0].replace(str(tmp), str(final)), *exc.args[1:])


def _sibling(final: Path, kind: str) -> Path:
    """A new hidden folder beside `final`, named for it, `kind` and this process."""
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.{kind}-{os.getpid()}-", dir=final.parent))
    tmp.chmod(0o777 & ~_umask())  # as a plain mkdir would (mkdtemp makes it private)
    return tmp


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _os_reason(exc: OSError) -> str:
    where = f": {exc.filename}" if exc.filename else ""
    return f"{exc.strerror or exc}{where}"


def _swap_into_place(tmp: Path, target: OutputTarget) -> None:
    final = target.path
    if final.exists() or final.is_symlink():
        _check_replaceable(final, target.given, target.force)  # again: it may have changed
        if _exchange(tmp, final):
            shutil.rmtree(tmp, ignore_errors=True)  # now the old results
            logger.info("wrote %s", final)
            return
        old = _sibling(final, _OLD)
        old.rmdir()  # only its unique name is needed
        os.replace(final, old)
        os.replace(tmp, final)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, final)
    logger.info("wrote %s", final)


def _exchange(a: Path, b: Path) -> bool:
    """Atomically exchange two folders; False where the system cannot (then nothing moved)."""
    if not sys.platform.startswith("linux"):
        return False
    libc = ctypes.CDLL(ctypes.util.find_library("c"), use_errno=True)
    renameat2 = getattr(libc, "renameat2", None)
    if renameat2 is None:
        return False
    at_fdcwd = -100
    rc = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


_DEBRIS = re.compile(rf"^\.(?P<name>.+)\.(?P<kind>{_TMP}|{_OLD})-(?P<pid>\d+)-[^/]+$")


def _process_alive(pid: int) -> bool:
    if pid == os.getpid():
        return False  # a folder of ours from before we started cannot exist: an old PID
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _debris(final: Path) -> list[tuple[str, Path]]:
    """Leftover temporary and old folders of `final` whose process no longer runs."""
    if not final.parent.is_dir():
        return []
    found = []
    for entry in final.parent.iterdir():
        m = _DEBRIS.match(entry.name)
        if m is None or m["name"] != final.name or entry.is_symlink() or not entry.is_dir():
            continue
        if not _process_alive(int(m["pid"])):
            found.append((m["kind"], entry))
    return sorted(found, key=lambda kind_path: kind_path[1].stat().st_mtime, reverse=True)


def recover(final: Path) -> None:
    """Undo what a crashed run left beside `final`: restore old results, remove debris.

    If `final` is missing but a crash left the old results aside (between the two renames of
    the fallback swap), they are moved back. Temporary folders of dead processes are removed.

    Raises:
        OSError: The restore or the removal failed.
    """
    debris = _debris(final)
    if final.is_dir() and not final.is_symlink():
        for stage in final.glob(f"{_STAGE}*"):
            pid = stage.name[len(_STAGE) :].split("-", 1)[0]
            if stage.is_dir() and pid.isdigit() and not _process_alive(int(pid)):
                shutil.rmtree(stage)
                logger.info("removed %s, left by an interrupted earlier command", stage)
    if not (final.exists() or final.is_symlink()):
        for kind, path in debris:
            if kind == _OLD:  # the newest first
                os.replace(path, final)
                logger.warning("restored %s from an interrupted earlier run", final)
                break
    for _kind, path in debris:
        if path.exists():
            shutil.rmtree(path)
            logger.info("removed %s, left by an interrupted earlier run", path)
