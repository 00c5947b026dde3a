"""Worker processes for independent jobs: they die with their parent and stop at once.

`run_jobs` runs each job in a process of its own, at most ``workers`` at a time. A job reports
progress lines and its result through one queue. The workers

* die when the parent dies, even by SIGKILL (Linux ``PR_SET_PDEATHSIG``), so a killed
  command leaves no orphan processes;
* ignore SIGINT (the parent handles Ctrl-C) and are killed by the parent on any exception,
  interrupt or SIGTERM, so an interrupted command stops in well under a second.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import logging
import multiprocessing
import os
import queue
import signal
import sys
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from multiprocessing.process import BaseProcess
from typing import Any

from jumpgen.errors import JumpgenError

logger = logging.getLogger(__name__)

_PR_SET_PDEATHSIG = 1
POLL_S = 0.1
"""How often the parent looks at its workers while waiting for messages [s]."""

JobFn = Callable[..., Any]
"""A job: called as ``fn(*args, progress=callable)`` in the worker; returns a picklable."""


@dataclass(frozen=True)
class Job:
    """One independent piece of work.

    Attributes:
        key: Name of the job (results are returned under it).
        fn: Module-level function to call in the worker.
        args: Its positional arguments (picklable).
    """

    key: str
    fn: JobFn
    args: tuple[Any, ...]


def _die_with_parent(parent_pid: int) -> None:
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(ctypes.util.find_library("c"), use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent_pid:  # the parent died before the line above
        os._exit(1)


def _worker(parent_pid: int, job: Job, messages: Any) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, HELD_SIGNALS)  # held by `_start` in the parent
    _die_with_parent(parent_pid)

    def progress(message: str) -> None:
        messages.put(("progress", job.key, message))

    try:
        messages.put(("done", job.key, job.fn(*job.args, progress=progress)))
    except JumpgenError as exc:
        messages.put(("error", job.key, str(exc)))
    except Exception:
        messages.put(("crash", job.key, traceback.format_exc()))


HELD_SIGNALS = {signal.SIGINT, signal.SIGTERM}
"""Held back while a worker is forked: Python drops an exception raised in its at-fork
handlers, so a Ctrl-C or SIGTERM arriving during the fork would be lost and the run go on."""


def _start(process: BaseProcess) -> None:
    """Start `process` with `HELD_SIGNALS` blocked; one that arrived is delivered right after."""
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, HELD_SIGNALS)
    try:
        process.start()
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _context() -> Any:
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _kill(processes: Mapping[str, BaseProcess]) -> None:
    for p in processes.values():
        if p.is_alive():
            p.kill()
    for p in processes.values():
        p.join(timeout=2.0)


def _handle(
    message: tuple[str, str, Any],
    results: dict[str, Any],
    progress: Callable[[str], None] | None,
) -> None:
    kind, key, payload = message
    if kind == "progress":
        if progress is not None:
            progress(payload)
    elif kind == "done":
        results[key] = payload
    elif kind == "error":
        raise JumpgenError(payload)
    else:
        raise RuntimeError(f"worker {key} failed:\n{payload}")


def run_jobs(
    jobs: list[Job], workers: int, progress: Callable[[str], None] | None = None
) -> dict[str, Any]:
    """Run the jobs in worker processes, at most `workers` at once, in the order given.

    Args:
        jobs: The jobs (longest first gives the shortest total time).
        workers: Processes running at once (>= 1).
        progress: Called in the parent with each progress line of any job.

    Returns:
        Job key -> the job's return value.

    Raises:
        JumpgenError: A job raised one (the others are stopped), or a worker died.
        RuntimeError: A job failed with another exception (its traceback in the message).
    """
    ctx = _context()
    messages = ctx.Queue()
    waiting = list(jobs)
    running: dict[str, BaseProcess] = {}
    results: dict[str, Any] = {}
    try:
        while waiting or running:
            while waiting and len(running) < max(1, workers):
                job = waiting.pop(0)
                p = ctx.Process(target=_worker, args=(os.getpid(), job, messages), daemon=True)
                _start(p)
                running[job.key] = p
            with contextlib.suppress(queue.Empty):
                _handle(messages.get(timeout=POLL_S), results, progress)
            for key, p in list(running.items()):
                if key in results:
                    p.join()
                    del running[key]
                elif not p.is_alive() and messages.empty():
                    p.join()
                    raise JumpgenError(f"{key}: worker process died (exit code {p.exitcode})")
    finally:
        _kill(running)
        messages.close()
    return results
