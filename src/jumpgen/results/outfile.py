"""Single output files (``export --out FILE``, ``robot init --out FILE``) that cannot destroy.

The rule (docs/results-format.md, "Single-file outputs"), checked before any work is done
(`check_out_file`) and again just before the file takes its name:

* never a path that is not a regular file: a folder, a device (``/dev/full``), a fifo, a
  socket, or a symbolic link (its target, or the link, would be replaced);
* never a file in use: the robot model, spec or configuration the command reads (also
  through another name: a hard link or a path through a link);
* never a file of a jumpgen results folder (one holding the `MARKER` file, at any depth),
  except a controller file that ``jumpgen export`` wrote there: its inputs
  (``trajectory.csv``, ``plan.json``, the robot copy, ...) and anything a user added stay;
* an existing file is replaced only with ``force``; the folder it goes into must exist and
  be writable.

The content is written into a hidden temporary file in the same folder
(``.NAME.jumpgen-tmp-XXXX``) and then renamed over ``NAME`` (`os.replace`, atomic), so
``NAME`` holds the complete old or the complete new file; on any error the temporary file is
removed and the message names ``NAME``, never the temporary file.
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
import tempfile
import zipfile
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from jumpgen.errors import OutputDirError
from jumpgen.results.outdir import MARKER

EXPORT_WRITER = "jumpgen export"
"""The ``written_by`` of a controller file's metadata (how a replaceable export is known)."""
_SNIFF_MAX_BYTES = 50_000_000
"""A sidecar larger than this is not read to tell whether it is an export."""


@dataclass(frozen=True)
class OutFile:
    """A checked output file.

    Attributes:
        path: The absolute file (its folder resolved through links, its name kept).
        given: The path as the user gave it (for messages).
        option: The option that named it (``--out``), for messages.
        force: Whether an existing file may be replaced.
        protected: Files in use that must survive.
    """

    path: Path
    given: str
    option: str
    force: bool
    protected: tuple[Path, ...]


def shown(path: str) -> str:
    """A path as a message shows it: as given, or quoted and escaped.

    Quoted when it holds characters that cannot be printed (a non-UTF-8 name, a control
    character, leading or trailing blanks).
    """
    try:
        path.encode("utf-8")
    except UnicodeEncodeError:
        return repr(path)
    return path if path.isprintable() and path.strip() == path and path else repr(path)


def _fail(option: str, given: str, why: str) -> OutputDirError:
    return OutputDirError(f"{option} {shown(given)}: {why}")


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISFIFO, "a fifo (named pipe)"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "not a regular file"


def results_folder_of(path: Path) -> Path | None:
    """The nearest folder holding `path` that jumpgen wrote (it holds `MARKER`), or None."""
    for folder in path.parents:
        if (folder / MARKER).is_file():
            return folder
    return None


def is_export_metadata(text: str) -> bool:
    """Whether a JSON text is a controller file's metadata (``jumpgen export`` wrote it)."""
    try:
        meta = json.loads(text)
    except ValueError:
        return False
    if not isinstance(meta, dict):
        return False
    if meta.get("written_by") == EXPORT_WRITER:
        return True
    # format version 1 (before ``written_by``)
    return {"format_version", "joint_names", "contact_intervals_s"} <= set(meta)


def is_export_file(path: Path) -> bool:
    """Whether `path` is a file ``jumpgen export`` wrote.

    That is a CSV with its sidecar, the sidecar itself, or an NPZ holding the metadata.
    """
    try:
        if zipfile.is_zipfile(path):
            with zipfile.ZipFile(path) as z:
                if z.getinfo("meta.npy").file_size > _SNIFF_MAX_BYTES:
                    return False
            with np.load(path, allow_pickle=False) as npz:
                return is_export_metadata(str(npz["meta"]))
        side = path if path.suffix == ".json" else path.with_name(path.name + ".json")
        if not side.is_file() or side.stat().st_size > _SNIFF_MAX_BYTES:
            return False
        if side != path:
            with path.open("rb") as f:
                if f.read(7) != b"t,base_":
                    return False
        return is_export_metadata(side.read_text(encoding="utf-8", errors="replace"))
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return False


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or os.path.samefile(a, b)
    except OSError:
        return False


def check_out_file(
    out: str | os.PathLike[str],
    *,
    force: bool = False,
    protected: Iterable[Path] = (),
    option: str = "--out",
) -> OutFile:
    """Check that `out` may receive one output file (see the module text), before any work.

    Args:
        out: The file as given by the user.
        force: Allow replacing an existing regular file (never one the rule protects).
        protected: Files the command reads (model, spec, configuration, inputs).
        option: The option's name in messages.

    Returns:
        The checked target.

    Raises:
        OutputDirError: One line naming the path, why it is refused and what to do.
    """
    given = os.fspath(out)
    if not given.strip():
        raise _fail(option, given, "an empty path; name a file")
    absolute = Path(os.path.abspath(given))
    if given.endswith(os.sep) or absolute.parent == absolute:
        raise _fail(option, given, "is a folder; name a file")
    parent = absolute.parent
    if not parent.exists():
        raise _fail(option, given, f"folder {parent} does not exist; create it first")
    if not parent.is_dir():
        raise _fail(option, given, f"{parent} is not a folder")
    final = parent.resolve() / absolute.name
    kept = tuple(Path(p) for p in protected)
    if final.is_symlink():
        raise _fail(
            option, given, f"is a symbolic link (to {os.readlink(final)}); name a file itself"
        )
    if final.exists():
        mode = final.stat().st_mode
        if stat.S_ISDIR(mode):
            raise _fail(option, given, "is a folder; name a file")
        if not stat.S_ISREG(mode):
            raise _fail(option, given, f"is {_kind(mode)}; only a regular file is written")
        for p in kept:
            if _same_file(final, p):
                raise _fail(option, given, f"is {p}, which this command reads; name another file")
        results = results_folder_of(final)
        if results is not None and not is_export_file(final):
            raise _fail(
                option,
                given,
                f"is a file of the results folder {results}, which only a controller file "
                "that jumpgen export wrote may replace; name a new file",
            )
        if not force:
            raise OutputDirError(
                f"{option} {shown(given)} exists; it is never replaced unless --force is given"
            )
    effective = os.access in os.supports_effective_ids
    if not os.access(parent, os.W_OK | os.X_OK, effective_ids=effective):
        raise _fail(option, given, f"cannot write in {parent} (permission denied)")
    return OutFile(final, given, option, force, kept)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_file(target: OutFile) -> Iterator[Path]:
    """Yield a temporary file beside the target, renamed to it if the block succeeds.

    The rule is checked again before the rename; on any error the file is removed.

    Raises:
        OutputDirError: The target is refused now, or the file cannot be written (the
            message names the target, never the temporary file).
    """
    with atomic_files((target,)) as (tmp,):
        yield tmp


@contextlib.contextmanager
def atomic_files(targets: tuple[OutFile, ...]) -> Iterator[tuple[Path, ...]]:
    """`atomic_file` for files that belong together (a CSV and its sidecar).

    Every file is written whole before any takes its name; then they are renamed in order.
    """
    tmps: list[Path] = []
    try:
        for target in targets:
            try:
                fd, name = tempfile.mkstemp(
                    prefix=f".{target.path.name}.jumpgen-tmp-", dir=target.path.parent
                )
            except OSError as exc:
                raise _fail(
                    target.option, target.given, f"cannot write it ({exc.strerror})"
                ) from None
            os.close(fd)
            tmps.append(Path(name))
        try:
            yield tuple(tmps)
        except OSError as exc:
            hit = next(
                (t for t, p in zip(targets, tmps, strict=True) if str(p) == str(exc.filename)),
                targets[0],
            )
            raise _fail(hit.option, hit.given, f"cannot write it ({exc.strerror or exc})") from None
        for target, tmp in zip(targets, tmps, strict=True):
            check_out_file(
                target.given, force=target.force, protected=target.protected, option=target.option
            )
            final = target.path
            try:
                mode = final.stat().st_mode & 0o7777 if final.exists() else 0o666 & ~_umask()
                tmp.chmod(mode)
                os.replace(tmp, final)
            except OSError as exc:
                raise _fail(
                    target.option, target.given, f"cannot write it ({exc.strerror or exc})"
                ) from None
    except BaseException as exc:
        for tmp in tmps:
            tmp.unlink(missing_ok=True)
        if exc.args and isinstance(exc.args[0], str):
            text = exc.args[0]
            for target, tmp in zip(targets, tmps, strict=False):
                text = text.replace(str(tmp), str(target.path))
            exc.args = (text, *exc.args[1:])
        raise


def write_text_file(target: OutFile, text: str) -> Path:
    """Write `text` (UTF-8) to a checked target atomically; return its path."""
    with atomic_file(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return target.path
