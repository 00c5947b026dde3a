"""Output folders that can never destroy a user's files, swapped into place crash-safely.

The rule (docs/results-format.md, "The output folder"):

* jumpgen writes a complete results folder into a hidden temporary sibling
  (``.NAME.jumpgen-tmp-PID-XXXX``) and only then swaps it into place;
* an existing ``NAME`` is replaced only when it is empty or holds the marker file
  `MARKER` that jumpgen writes into every folder it creates; anything else is refused
  unless ``force`` is given;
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

logger = logging.getLogger(__name__)

MARKER = ".jumpgen-results"
"""File jumpgen writes into every output folder; only such a folder is replaced without --force."""

_TMP = "jumpgen-tmp"
_OLD = "jumpgen-old"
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


def written_by_jumpgen(folder: Path) -> bool:
    """Whether `folder` holds the `MARKER` file that jumpgen writes into its output folders."""
    return (folder / MARKER).is_file()


def _check_replaceable(final: Path, given: str, force: bool) -> None:
    if not final.is_dir():
        raise _fail(given, "exists and is not a folder; name a folder")
    if any(final.iterdir()) and not written_by_jumpgen(final) and not force:
        raise _fail(
            given,
            f"holds files that jumpgen did not write (no {MARKER} file); name a new or empty "
            "folder, or pass --force to replace it",
        )
    locked = _read_only_part(final)
    if locked is not None:
        raise _fail(given, f"{locked} is read-only; make it writable or name another folder")


def check_output(
    out: str | os.PathLike[str], *, force: bool = False, protected: Iterable[Path] = ()
) -> OutputTarget:
    """Check that `out` may receive results, before any work is done.

    First undoes what an interrupted earlier run left beside `out` (`recover`).

    Args:
        out: The output folder as given by the user.
        force: Allow replacing a non-empty folder that jumpgen did not write.
        protected: Files in use (robot spec, MJCF, configuration) that must not be replaced.

    Returns:
        The checked target.

    Raises:
        OutputDirError: One line naming the path, why it is refused and how to proceed.
    """
    given = os.fspath(out)
    if not given.strip():
        raise _fail(given, "an empty path; name a folder, e.g. --out results")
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
    try:
        recover(final)
    except OSError as exc:
        raise _fail(given, f"cannot clean up after an earlier run ({_os_reason(exc)})") from None
    if final.exists():
        _check_replaceable(final, given, force)
    parent = _existing_ancestor(final.parent)
    if not _can_write(parent):
        raise _fail(given, f"cannot write in {parent} (permission denied)")
    return OutputTarget(final, given, force, kept)


def _existing_ancestor(p: Path) -> Path:
    while not p.exists() and p.parent != p:
        p = p.parent
    return p


def _marker_text() -> str:
    from jumpgen import __version__

    return json.dumps(
        {
            "written_by": "jumpgen",
            "version": __version__,
            "command": " ".join(["jumpgen", *sys.argv[1:]]),
            "created_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        },
        indent=2,
    )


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
        else check_output(out, force=force, protected=protected)
    )
    final = target.path
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        tmp = _sibling(final, _TMP)
        (tmp / MARKER).write_text(_marker_text() + "\n", encoding="utf-8")
    except OSError as exc:
        raise _fail(target.given, f"cannot create it ({_os_reason(exc)})") from None
    try:
        yield tmp
        _swap_into_place(tmp, target)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        _name_the_output(exc, tmp, final)
        raise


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
