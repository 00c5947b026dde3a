"""Entry point of the `jumpgen` command: dispatch, logging, and error-to-exit-code mapping."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from collections.abc import Callable, Sequence
from types import FrameType

from jumpgen.cli.parser import build_parser
from jumpgen.errors import JumpgenError


def _cmd_config(args: argparse.Namespace) -> int:
    from jumpgen.config import default_config, dump_config

    sys.stdout.write(dump_config(default_config()) + "\n")
    return 0


def _commands() -> dict[str, Callable[[argparse.Namespace], int]]:
    from jumpgen.cli import commands
    from jumpgen.cli.export_command import cmd_export
    from jumpgen.cli.optimise_command import cmd_optimise
    from jumpgen.cli.replay_command import cmd_replay
    from jumpgen.cli.sweep_command import cmd_sweep
    from jumpgen.cli.view_command import cmd_view

    return {
        "config": _cmd_config,
        "robot": commands.cmd_robot,
        "plan": commands.cmd_plan,
        "run": commands.cmd_run,
        "reproduce": commands.cmd_reproduce,
        "report": commands.cmd_report,
        "sweep": cmd_sweep,
        "optimise": cmd_optimise,
        "export": cmd_export,
        "replay": cmd_replay,
        "view": cmd_view,
    }


class OnceFilter(logging.Filter):
    """Let each distinct log message through once.

    The calibration plans a scenario dozens of times; the same planning warning would
    otherwise repeat for every evaluation.
    """

    def __init__(self) -> None:
        super().__init__()
        self.seen: set[tuple[str, int, str]] = set()

    def filter(self, record: logging.LogRecord) -> bool:
        """True the first time a (logger, level, message) is seen."""
        key = (record.name, record.levelno, record.getMessage())
        if key in self.seen:
            return False
        self.seen.add(key)
        return True


def _setup_logging() -> None:
    """Warnings to stderr, each distinct one once (unless the host configured logging)."""
    root = logging.getLogger()
    if root.handlers:
        return
    handler = logging.StreamHandler()
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    handler.addFilter(OnceFilter())
    root.addHandler(handler)
    root.setLevel(logging.WARNING)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that every clean-up runs (like Ctrl-C)."""


def _raise_terminated(signum: int, frame: FrameType | None) -> None:
    raise Terminated


def _one_line(text: str) -> str:
    """One line; a path's undecodable bytes (surrogates) shown escaped."""
    shown = text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    return " ".join(shown.split())


def _unnamed(args: argparse.Namespace) -> str:
    """What an operating-system error that names no file was about: the output, if any."""
    out = getattr(args, "out", None) or getattr(args, "dir", None)
    return f" (writing {out})" if out else ""


def _release_output_locks() -> None:
    """Release the output-folder locks the command took (`jumpgen.results.outdir.lock`)."""
    outdir = sys.modules.get("jumpgen.results.outdir")
    if outdir is not None:
        outdir.release_all()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the `jumpgen` command; return its exit code.

    Returns:
        0 on success, 2 on any `JumpgenError` or operating-system error (one line on stderr),
        130 on Ctrl-C and 143 on SIGTERM (after the temporary output is removed).
    """
    from jumpgen.cli.progress import start_command_clock

    start_command_clock()
    args = build_parser().parse_args(argv)
    _setup_logging()
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        return _commands()[args.command](args)
    except JumpgenError as exc:
        sys.stderr.write(f"jumpgen {args.command}: error: {_one_line(str(exc))}\n")
        return 2
    except OSError as exc:
        where = f": {exc.filename}" if exc.filename else _unnamed(args)
        text = _one_line(f"{exc.strerror or exc}{where}")
        sys.stderr.write(f"jumpgen {args.command}: error: {text}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("jumpgen: interrupted\n")
        return 130
    except Terminated:
        sys.stderr.write("jumpgen: terminated\n")
        return 143
    finally:
        _release_output_locks()
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    raise SystemExit(main())
