"""``jumpgen sweep``: every point of a study run on a Dask cluster, resumable, one tidy table.

Each run (a point and a scenario) is one Dask task (`run_task`): plan, calibrate if the study
says so, simulate, summarise. A run that fails is a row with ``status = "failed"`` and the
error, never a crashed sweep.

Each distinct run is computed once. A task records the configuration keys its run read
(`jumpgen.experiments.run_inputs`, kept in its row file as ``_inputs``); a point whose
configuration agrees with a computed run on those keys (same robot, scenario and calibration
flag) would compute the same run, so it gets a copy of that row with its own identity and
``shared_with`` naming the computed run (No Swing does not read ``arm.top_time_s``: a sweep of
it computes No Swing once). Until a run of a kind (robot, scenario, flag) has finished, one is
computed to learn what such runs read; then one task is sent per distinct value of those keys,
and each point is checked again against the run that finishes (a run whose reads differ, for
another branch taken, is computed itself).

Rows are written one file each, as they arrive, into a work folder beside the output
(``.NAME.jumpgen-sweep``); a killed sweep leaves it behind, and the next sweep with the same
``--out`` reuses every row whose run id it still needs (and the rows of a finished sweep already
in ``NAME``). Only when every run has a row is the output written whole and swapped into place
(`jumpgen.results.atomic_dir`), like every jumpgen output.

The cluster is a `distributed.LocalCluster` on this machine (one single-threaded worker
process per core) unless a scheduler address is given (``dask scheduler`` and ``dask worker``
processes elsewhere, with jumpgen installed and the robot files at the same paths).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import shutil
import socket
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from jumpgen.config import config_from_dict
from jumpgen.errors import JumpgenError, OutputDirError, ResultsError, StudyError
from jumpgen.experiments.calibrate import calibrate
from jumpgen.experiments.landing_caps import cap_cells
from jumpgen.experiments.reproduce import versions
from jumpgen.experiments.run_inputs import input_values, same_inputs, traced_config
from jumpgen.experiments.scenario_run import run_scenario, scenario_summary, write_scenario
from jumpgen.experiments.study import BUILTIN, Study, run_id
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.results import MARKER, OutputTarget, atomic_dir, write_json
from jumpgen.results.sweep_table import (
    CAPS_MET,
    SWEEP_JSON,
    SWEEP_PARQUET,
    flatten,
    write_sweep_table,
)
from jumpgen.robot import Robot, load_robot

logger = logging.getLogger(__name__)

ROWS_DIR = "rows"
POINTS_DIR = "points"
STUDY_TOML = "study.toml"
SECONDS = "_seconds"
"""Row entry with the run's wall time [s]: kept in sweep.json, not in the table."""
INPUTS = "_inputs"
"""Row entry with ``{key: value}`` of every configuration key the run read: in rows/ only."""
SHARED = "shared_with"
"""Column: the run id whose computed run this row shares (null: computed for this row)."""
PRIVATE = (SECONDS, INPUTS)

SweepProgress = Callable[[int, int, int], None]
"""Called with (runs done, of which failed, runs in all) after every run."""


@dataclass(frozen=True)
class SweepTask:
    """One run of a sweep, as sent to a worker (plain, picklable data).

    Attributes:
        run_id: The run's identity (`jumpgen.experiments.study.run_id`).
        point: The point's index in the study.
        robot: Robot spec path, or ``"builtin"``.
        scenario: Scenario key.
        values: The swept key -> value pairs of the point.
        config: The whole configuration, as a nested dict.
        calibrate: Whether the run is calibrated to its knee power target first.
        points_dir: Where to write the run's own result folder (None: not kept).
    """

    run_id: str
    point: int
    robot: str
    scenario: str
    values: tuple[tuple[str, Any], ...]
    config: dict[str, dict[str, Any]]
    calibrate: bool
    points_dir: str | None = None


@dataclass(frozen=True)
class SweepOutcome:
    """What a sweep did.

    Attributes:
        rows: Every run's row, in table order.
        ran: Runs computed by this sweep.
        shared: Rows this sweep copied from a run that computes the same (``shared_with``).
        reused: Runs whose rows an earlier (killed or finished) sweep had written.
        failed: Rows with status ``failed``.
        seconds: Wall time of this sweep [s].
        workers: Worker processes of the cluster.
    """

    rows: list[dict[str, Any]]
    ran: int
    shared: int
    reused: int
    failed: int
    seconds: float
    workers: int


def tasks_of(study: Study, points_dir: Path | None = None) -> list[SweepTask]:
    """Every run of the study, in table order (points, then scenarios)."""
    return [
        SweepTask(
            run_id(study, point, scenario),
            point.index,
            point.robot,
            scenario.key,
            point.values,
            {k: dict(v) for k, v in point.config.items()},
            study.calibrate,
            None if points_dir is None else str(points_dir),
        )
        for point in study.points
        for scenario in study.scenarios
    ]


def worker_robot(spec: str) -> Robot:
    """The robot, loaded once per Dask worker process (kept on the worker object)."""
    path = None if spec == BUILTIN else spec
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):  # not on a worker: run directly
        return load_robot(path)
    robots = worker.__dict__.setdefault("jumpgen_robots", {})
    if spec not in robots:
        robots[spec] = load_robot(path)
    return robots[spec]  # type: ignore[no-any-return]


def _base_row(task: SweepTask) -> dict[str, Any]:
    """The identity columns of a run's row (``robot``: the spec's folder until it loads)."""
    return {
        "point": task.point,
        "run_id": task.run_id,
        "robot": task.robot if task.robot == BUILTIN else Path(task.robot).parent.name,
        "scenario": task.scenario,
        "calibrate": task.calibrate,
        **dict(task.values),
    }


@contextlib.contextmanager
def _quiet_library() -> Iterator[None]:
    """Hold back the library's warnings during a task (errors still show).

    The row says what they would (calibration messages, status reasons), and hundreds of
    workers' lines would bury the progress bar.
    """
    log = logging.getLogger("jumpgen")
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(level)


def run_task(task: SweepTask) -> dict[str, Any]:
    """Run one point and scenario; return its table row. Never raises: a failure is a row."""
    with _quiet_library():
        return _run_task(task)


def _run_task(task: SweepTask) -> dict[str, Any]:
    t0 = time.perf_counter()
    row = _base_row(task)
    row[SHARED] = None
    cfg, trace = traced_config(config_from_dict(task.config))
    try:
        robot = worker_robot(task.robot)
        row["robot"] = robot.name
        scenario = parse_scenario(task.scenario)
        if task.calibrate:
            run = calibrate(robot, cfg, scenario).run
        else:
            run = run_scenario(robot, cfg, scenario)
        summary = scenario_summary(run)
        with trace.paused():
            if task.points_dir is not None:
                write_scenario(Path(task.points_dir) / task.run_id, run)
        row["status"], row["message"] = summary.pop("status"), summary.pop("status_reason")
        row.update(flatten(summary))
    except Exception as exc:
        kind = "" if isinstance(exc, JumpgenError) else f"{type(exc).__name__}: "
        row["status"], row["message"] = "failed", kind + " ".join(str(exc).split())
        logger.info("run %s failed: %s", task.run_id, row["message"])
    row[INPUTS] = input_values(task.config, trace.keys)
    row[SECONDS] = time.perf_counter() - t0
    return row


Kind = tuple[str, str, bool]
"""Runs that can share: (robot, scenario, calibration flag)."""


def kind_of(task: SweepTask) -> Kind:
    """The kind of a run: only runs of one kind can be the same run."""
    return (task.robot, task.scenario, task.calibrate)


def _config_key(name: str, config: dict[str, dict[str, Any]]) -> bool:
    section, _, field = name.partition(".")
    return field.split("[")[0] in config.get(section, {})


def shared_row(task: SweepTask, source: dict[str, Any]) -> dict[str, Any]:
    """`source`'s row (a computed run) as the row of `task`, which would compute the same.

    The identity and swept values are `task`'s; ``shared_with`` names the computed run.
    """
    row = _base_row(task)
    skip = {*row, *PRIVATE, SHARED}
    row["robot"] = source.get("robot", row["robot"])
    row.update(
        {k: v for k, v in source.items() if k not in skip and not _config_key(k, task.config)}
    )
    row[SHARED] = source.get(SHARED) or source["run_id"]
    row[INPUTS] = source[INPUTS]
    row[SECONDS] = 0.0
    return row


@dataclass
class _Kinds:
    """What is known of each kind of run: computed rows, the keys they read, tasks running."""

    computed: dict[Kind, list[dict[str, Any]]]
    keys: dict[Kind, set[str]]
    running: dict[Kind, list[SweepTask]]

    def learn(self, task: SweepTask, row: dict[str, Any]) -> None:
        """Keep a finished row (when it says what it read) as a source of shared rows."""
        if isinstance(row.get(INPUTS), dict):
            self.computed.setdefault(kind_of(task), []).append(row)
            self.keys.setdefault(kind_of(task), set()).update(row[INPUTS])

    def source_for(self, task: SweepTask) -> dict[str, Any] | None:
        """A finished row that `task` would compute again, if any."""
        for row in self.computed.get(kind_of(task), []):
            if same_inputs(task.config, row[INPUTS]):
                return row
        return None

    def needs_run(self, task: SweepTask) -> bool:
        """Whether `task` must be sent: no running task of its kind is expected to match it."""
        kind = kind_of(task)
        running = self.running.get(kind, [])
        if kind not in self.keys:  # what this kind reads is not known yet: one at a time
            return not running
        keys = self.keys[kind]
        mine = input_values(task.config, keys)
        return not any(same_inputs(r.config, mine) for r in running)


def _distinct(
    kinds: _Kinds, pending: list[SweepTask], write: Callable[[dict[str, Any]], None]
) -> list[SweepTask]:
    """Write the shared rows now known; return the tasks to send, removed from `pending`."""
    send = []
    for task in list(pending):
        source = kinds.source_for(task)
        if source is not None:
            pending.remove(task)
            write(shared_row(task, source))
        elif kinds.needs_run(task):
            pending.remove(task)
            kinds.running.setdefault(kind_of(task), []).append(task)
            send.append(task)
    return send


def work_folder(target: OutputTarget) -> Path:
    """The folder a sweep for `target` writes its rows into until it is complete."""
    return target.path.parent / f".{target.path.name}.jumpgen-sweep"


ROW_TMP_PREFIX = ".row-"
"""A row file being written is hidden (``.row-*.json``) until renamed to ``<run_id>.json``; a
kill in between leaves it behind, and it is never read, reused or copied to the output."""


def _write_row(rows_dir: Path, row: dict[str, Any]) -> None:
    """Write one row file atomically (a kill never leaves half a row under a run's name)."""
    fd, tmp = tempfile.mkstemp(prefix=ROW_TMP_PREFIX, suffix=".json", dir=rows_dir)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(row, f)
        Path(tmp).replace(rows_dir / f"{row['run_id']}.json")
    finally:
        Path(tmp).unlink(missing_ok=True)


def _finished_rows(rows_dir: Path) -> list[Path]:
    """The row files of finished runs in `rows_dir` (not the half-written ``.row-*.json``)."""
    return sorted(p for p in rows_dir.glob("*.json") if not p.name.startswith(ROW_TMP_PREFIX))


def _read_row(path: Path) -> dict[str, Any] | None:
    try:
        row = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return row if isinstance(row, dict) and "run_id" in row else None


def check_work_folder(target: OutputTarget) -> Path:
    """The sweep's work folder for `target`, checked to be absent or jumpgen's own.

    Raises:
        OutputDirError: A folder of that name exists that jumpgen did not write (it is never
            written into, nor removed at the end).
    """
    work = work_folder(target)
    if work.exists() and not (work / MARKER).is_file():
        raise OutputDirError(
            f"--out {target.given}: {work} exists and was not written by jumpgen "
            f"(no {MARKER} file); move it away to run this sweep"
        )
    return work


def _prepare_work(target: OutputTarget) -> Path:
    """The work folder, with the rows of a finished sweep in `target` copied in."""
    work = check_work_folder(target)
    (work / ROWS_DIR).mkdir(parents=True, exist_ok=True)
    (work / MARKER).touch()
    done = target.path / ROWS_DIR
    if done.is_dir() and (target.path / MARKER).is_file():
        for row_file in _finished_rows(done):
            if not (work / ROWS_DIR / row_file.name).exists():
                shutil.copyfile(row_file, work / ROWS_DIR / row_file.name)
    return work


SCHEMES = ("tcp", "tls", "ws", "wss")
"""Address schemes of a Dask scheduler in another process (``inproc://`` is one process only)."""
CONNECT_TIMEOUT_S = 5.0
"""How long a scheduler has to answer (connect and identify itself) [s]."""


def local_cores() -> int:
    """The cores this process may run on (its CPU affinity, else the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_cluster(scheduler: str | None, workers: int | None) -> None:
    """Check the cluster options before any work: one line naming the option when wrong.

    Args:
        scheduler: ``[tcp|tls|ws|wss]://HOST:PORT`` of a running scheduler (``HOST:PORT``
            means ``tcp://``), or None for a LocalCluster here.
        workers: LocalCluster worker processes, 1 to the cores of this machine (None: one per
            core); only without `scheduler`.

    Raises:
        StudyError: Either option is not allowed.
    """
    if workers is not None:
        if scheduler is not None:
            raise StudyError(
                f"--workers = {workers} with --scheduler: --workers sizes the local cluster "
                "only; the scheduler's cluster runs its own workers (give one or the other)"
            )
        cores = local_cores()
        if not 1 <= workers <= cores:
            raise StudyError(
                f"--workers = {workers}: allowed: 1 to {cores} worker processes (the cores of "
                "this machine: more only slow every run down); for more, start a Dask "
                "cluster and give --scheduler"
            )
    if scheduler is not None:
        scheduler_host_port(scheduler)


def scheduler_host_port(address: str) -> tuple[str, int]:
    """The host and port of a scheduler address, checked.

    Raises:
        StudyError: Not ``[tcp|tls|ws|wss]://HOST:PORT`` with a port from 1 to 65535.
    """
    allowed = "allowed: tcp://HOST:PORT of a running dask scheduler (or tls://, ws://, wss://)"
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    if scheme not in SCHEMES:
        raise StudyError(f"--scheduler {address!r}: {scheme}:// is not supported; {allowed}")
    host, colon, port = rest.rpartition(":")
    host = host[1:-1] if host.startswith("[") and host.endswith("]") else host
    if not colon or not host or not port.isdigit() or not _host_ok(host):
        raise StudyError(f"--scheduler {address!r}: not HOST:PORT; {allowed}")
    if not 1 <= int(port) <= 65535:
        raise StudyError(f"--scheduler {address!r}: invalid port {port}: allowed: 1 to 65535")
    return host, int(port)


def _host_ok(host: str) -> bool:
    return all(c.isalnum() or c in ".-_:" for c in host) and "://" not in host


def probe_scheduler(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """Check that a Dask scheduler answers at `address` within `timeout_s` [s].

    Connects, asks the server who it is (Dask's ``identity`` message) and closes: a closed
    port, a server that is not Dask (an HTTP server never answers the message) or a Dask
    worker are each one line, in seconds, not a hang.

    Raises:
        StudyError: Nothing answers, or what answers is not a Dask scheduler.
    """
    import asyncio

    host, port = scheduler_host_port(address)
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as exc:
        timed_out = isinstance(exc, TimeoutError)
        reason = f"no answer within {timeout_s:g} s" if timed_out else (exc.strerror or str(exc))
        raise StudyError(
            f"--scheduler {address}: nothing answers at {host}:{port} ({reason.lower()}); "
            "is `dask scheduler` running there?"
        ) from None
    if address.startswith(("tls://", "wss://")):
        return  # needs the cluster's certificates: the client's own connection checks it
    tcp = address if "://" in address else f"tcp://{address}"

    async def identity() -> Any:
        from distributed.comm.core import connect

        comm = await connect(tcp, timeout=timeout_s)
        try:
            await comm.write({"op": "identity"})
            return await comm.read()
        finally:
            comm.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(identity(), timeout_s))
    except Exception as exc:  # the server is not Dask: a timeout, a closed or garbled comm
        what = "no answer" if isinstance(exc, TimeoutError) else type(exc).__name__
        raise StudyError(
            f"--scheduler {address}: the server at {host}:{port} is not a Dask scheduler "
            f"({what} to Dask's handshake within {timeout_s:g} s)"
        ) from None
    kind = reply.get("type") if isinstance(reply, dict) else None
    if kind != "Scheduler":
        raise StudyError(
            f"--scheduler {address}: the server at {host}:{port} is a Dask {kind or 'peer'}, "
            "not a scheduler; give the scheduler's address (tcp://HOST:8786)"
        )


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int | None) -> Iterator[Any]:
    """A Dask client: of the scheduler at `scheduler`, else of a new `LocalCluster`.

    Raises:
        StudyError: The options are not allowed (`check_cluster`), or no Dask scheduler
            answers at `scheduler` (`probe_scheduler`).
    """
    from distributed import Client, LocalCluster

    check_cluster(scheduler, workers)
    if scheduler is not None:
        probe_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S:g}s")
        except (OSError, TimeoutError) as exc:
            raise StudyError(
                f"--scheduler {scheduler}: no Dask scheduler answers there ({exc})"
            ) from None
        with client:
            yield client
        return
    n = workers or local_cores()
    cluster = LocalCluster(  # on loopback only; its HTTP server on any free port
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",
        silence_logs=logging.ERROR,
    )
    with cluster, Client(cluster) as client:
        yield client


def _compute(
    kinds: _Kinds,
    pending: list[SweepTask],
    client_of: Callable[[], Any],
    write: Callable[[dict[str, Any]], None],
) -> int:
    """Compute each distinct pending run on the cluster, sharing rows as runs finish.

    Returns:
        The worker processes of the cluster (0: none was needed).
    """
    send = _distinct(kinds, pending, write)
    if not send:
        return 0
    from distributed import as_completed

    client = client_of()
    task_of: dict[str, SweepTask] = {}

    def submit(tasks: list[SweepTask]) -> list[Any]:
        futures = [client.submit(run_task, t, key=f"jumpgen-run-{t.run_id}") for t in tasks]
        task_of.update({f.key: t for f, t in zip(futures, tasks, strict=True)})
        return futures

    done = as_completed(submit(send))
    for future in done:
        task = task_of[future.key]
        try:
            row = future.result()
        except Exception as exc:
            row = _base_row(task)
            row[SHARED] = None
            row["status"], row["message"] = "failed", f"{type(exc).__name__}: {exc}"
            row[SECONDS] = float("nan")
        kinds.running[kind_of(task)].remove(task)
        write(row)
        kinds.learn(task, row)
        for f in submit(_distinct(kinds, pending, write)):
            done.add(f)
    return len(client.scheduler_info()["workers"])


def run_sweep(
    study: Study,
    target: OutputTarget,
    scheduler: str | None = None,
    workers: int | None = None,
    keep_points: bool = False,
    progress: SweepProgress | None = None,
) -> SweepOutcome:
    """Run every run of the study not yet done, then write the output folder whole.

    Args:
        study: The study.
        target: The checked output folder.
        scheduler: Address of a running Dask scheduler (None: a LocalCluster here).
        workers: LocalCluster worker processes (None: one per core).
        keep_points: Also write each run's own result folder (``points/<run_id>``).
        progress: Called after every run.

    Returns:
        What the sweep did; the table is ``target/sweep.parquet``.

    Raises:
        JumpgenError: The scheduler cannot be reached or the output cannot be written.
    """
    t0 = time.perf_counter()
    check_cluster(scheduler, workers)
    if scheduler is not None:  # before the work folder: a wrong address changes nothing
        probe_scheduler(scheduler)
    work = _prepare_work(target)
    rows_dir = work / ROWS_DIR
    points_dir = work / POINTS_DIR if keep_points else None
    if points_dir is not None:
        points_dir.mkdir(exist_ok=True)
    tasks = tasks_of(study, points_dir)
    kinds = _Kinds({}, {}, {})
    pending = []
    for t in tasks:
        row = _read_row(rows_dir / f"{t.run_id}.json")
        if row is None:
            pending.append(t)
        else:
            kinds.learn(t, row)
    reused = len(tasks) - len(pending)
    count = {"done": reused, "failed": 0, "ran": 0, "shared": 0}
    if progress is not None:
        progress(reused, 0, len(tasks))

    def write(row: dict[str, Any]) -> None:
        _write_row(rows_dir, row)
        count["done"] += 1
        count["failed"] += row["status"] == "failed"
        count["shared" if row.get(SHARED) else "ran"] += 1
        if progress is not None:
            progress(count["done"], count["failed"], len(tasks))

    with contextlib.ExitStack() as stack:

        def client_of() -> Any:
            return stack.enter_context(dask_client(scheduler, workers))

        n_workers = _compute(kinds, pending, client_of, write)
    rows = [_read_row(rows_dir / f"{t.run_id}.json") for t in tasks]
    if any(r is None for r in rows):
        raise ResultsError(f"sweep: rows missing in {rows_dir} after every run finished")
    complete = [r for r in rows if r is not None]
    outcome = SweepOutcome(
        complete,
        count["ran"],
        count["shared"],
        reused,
        sum(r["status"] == "failed" for r in complete),
        time.perf_counter() - t0,
        n_workers,
    )
    _write_output(study, target, work, outcome, keep_points)
    return outcome


def _write_output(
    study: Study, target: OutputTarget, work: Path, outcome: SweepOutcome, keep_points: bool
) -> None:
    table_rows = [{k: v for k, v in r.items() if k not in PRIVATE} for r in outcome.rows]
    if study.caps.any:  # from each row's metrics now: a resumed sweep may change its caps
        table_rows = [{**r, **cap_cells(study.caps, r)} for r in table_rows]
    with atomic_dir(target) as tmp:
        write_sweep_table(tmp / SWEEP_PARQUET, table_rows, study.keys)
        (tmp / ROWS_DIR).mkdir()
        for row_file in _finished_rows(work / ROWS_DIR):
            shutil.copyfile(row_file, tmp / ROWS_DIR / row_file.name)
        if keep_points and (work / POINTS_DIR).is_dir():
            shutil.copytree(work / POINTS_DIR, tmp / POINTS_DIR)
        (tmp / STUDY_TOML).write_text(study.text, encoding="utf-8")
        write_json(
            tmp / SWEEP_JSON,
            {
                "study": study.name,
                "study_file": str(study.path),
                "keys": list(study.keys),
                "scenarios": [s.key for s in study.scenarios],
                "calibrate": study.calibrate,
                "points": len(study.points),
                "runs": len(outcome.rows),
                "failed": outcome.failed,
                "ran": outcome.ran,
                "shared": outcome.shared,
                "reused": outcome.reused,
                "caps": study.caps.to_dict(),
                "over_caps": sum(not r.get(CAPS_MET, True) for r in table_rows),
                "workers": outcome.workers,
                "wall_time_s": outcome.seconds,
                "run_seconds": {r["run_id"]: r.get(SECONDS) for r in outcome.rows},
                "versions": versions(),
            },
        )
    shutil.rmtree(work, ignore_errors=True)
