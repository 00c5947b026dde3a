"""Worker processes: results, errors and deaths of jobs come back to the parent."""

from __future__ import annotations

import os
from collections.abc import Callable

import pytest

from jumpgen.errors import ConfigError, JumpgenError
from jumpgen.experiments.workers import Job, run_jobs


def _square(x: int, progress: Callable[[str], None]) -> dict[str, int]:
    progress(f"squaring {x}")
    return {"x": x, "square": x * x, "pid": os.getpid()}


def _config_error(progress: Callable[[str], None]) -> None:
    raise ConfigError("slip.stroke_amplitude_m", 0.6, "a number > 0 and <= 0.5 [m]")


def _bug(progress: Callable[[str], None]) -> None:
    raise ZeroDivisionError("a bug")


def _die(progress: Callable[[str], None]) -> None:
    os._exit(3)


def test_results_come_back_by_key_from_other_processes() -> None:
    messages: list[str] = []
    jobs = [Job(f"j{x}", _square, (x,)) for x in range(5)]
    results = run_jobs(jobs, workers=2, progress=messages.append)
    assert {k: v["square"] for k, v in results.items()} == {f"j{x}": x * x for x in range(5)}
    assert all(v["pid"] != os.getpid() for v in results.values())
    assert sorted(messages) == sorted(f"squaring {x}" for x in range(5))


def test_a_jumpgen_error_keeps_its_one_line_message() -> None:
    with pytest.raises(JumpgenError, match=r"slip\.stroke_amplitude_m = 0\.6"):
        run_jobs([Job("a", _config_error, ()), Job("b", _square, (2,))], workers=2)


def test_a_bug_comes_back_with_its_traceback() -> None:
    with pytest.raises(RuntimeError, match="ZeroDivisionError: a bug"):
        run_jobs([Job("a", _bug, ())], workers=1)


def test_a_dead_worker_is_an_error_not_a_hang() -> None:
    with pytest.raises(JumpgenError, match=r"a: worker process died \(exit code 3\)"):
        run_jobs([Job("a", _die, ())], workers=1)
