"""The `jumpgen sweep` command: a study on a Dask cluster, a progress bar, a closing line."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path


def cluster_options(args: argparse.Namespace) -> None:
    """Check ``--scheduler`` and ``--workers`` before any work; quiet the cluster's logs.

    Used by sweep and optimise alike; the cluster's INFO lines stay off the terminal.

    Raises:
        StudyError: An option is not allowed (`jumpgen.experiments.sweep.check_cluster`).
    """
    import dask

    from jumpgen.experiments.sweep import check_cluster

    check_cluster(args.scheduler, args.workers)
    # workers starting and closing would bury the progress bar
    dask.config.set({"logging": {"distributed": "error"}})


def reach_scheduler(args: argparse.Namespace) -> None:
    """With ``--scheduler``: check that a Dask scheduler answers there (seconds, one line).

    Raises:
        StudyError: Nothing answers, or not a Dask scheduler
            (`jumpgen.experiments.sweep.probe_scheduler`).
    """
    from jumpgen.experiments.sweep import probe_scheduler

    if args.scheduler is not None:
        probe_scheduler(args.scheduler)


@contextmanager
def sweep_progress(label: str) -> Iterator[Callable[[int, int, int], None]]:
    """A progress bar on stderr: runs done of all, failed, estimated time left."""
    from rich.progress import TextColumn

    from jumpgen.cli.progress import counting_bar

    with counting_bar(TextColumn("failed {task.fields[failed]}")) as bar:
        task = bar.add_task(label, total=None, failed=0)

        def update(done: int, failed: int, total: int) -> None:
            bar.update(task, completed=done, total=total, failed=failed)

        yield update


def cmd_sweep(args: argparse.Namespace) -> int:
    """`jumpgen sweep STUDY --out DIR [--scheduler ADDR] [--workers N] [--keep-points]`."""
    from rich.console import Console

    from jumpgen.experiments.study import BUILTIN, load_study
    from jumpgen.experiments.sweep import check_work_folder, run_sweep
    from jumpgen.results import check_output
    from jumpgen.robot import load_spec

    cluster_options(args)
    study = load_study(args.study)
    protected = [study.path]
    for robot in dict.fromkeys(p.robot for p in study.points):
        if robot != BUILTIN:
            protected.extend(load_spec(robot).files)
    target = check_output(args.out, force=args.force, protected=protected, lock=True)
    check_work_folder(target)
    reach_scheduler(args)
    where = args.scheduler or f"a local cluster of {args.workers or 'one worker per core'}"
    console = Console(stderr=True)
    console.print(
        f"{study.name}: {len(study.points)} points x {len(study.scenarios)} scenarios "
        f"= {study.n_runs} runs on {where}",
        highlight=False,
        soft_wrap=True,
    )
    if args.dry_run:
        console.print(
            f"{study.name}: dry run: the study, its points, robots, the output folder "
            f"{args.out} and the cluster options are valid; nothing was computed or written",
            highlight=False,
            soft_wrap=True,
        )
        return 0
    with sweep_progress(study.name) as progress:
        outcome = run_sweep(study, target, args.scheduler, args.workers, args.keep_points, progress)
    console.print(
        f"{study.name}: {len(outcome.rows)} rows ({outcome.ran} run now, {outcome.shared} "
        f"shared with an identical run, {outcome.reused} reused, {outcome.failed} failed) "
        f"in {outcome.seconds:.1f} s -> "
        f"{Path(args.out) / 'sweep.parquet'}",
        highlight=False,
    )
    return 0
