"""The `jumpgen optimise` command: the search on a Dask cluster, the best point as results."""

from __future__ import annotations

import argparse
import math


def cmd_optimise(args: argparse.Namespace) -> int:
    """`jumpgen optimise PROBLEM --out DIR [--scheduler ADDR] [--workers N] [--no-report]`."""
    from rich.console import Console

    from jumpgen.cli.experiment_commands import finish
    from jumpgen.cli.progress import print_summary, progress_display
    from jumpgen.cli.sweep_command import cluster_options
    from jumpgen.experiments.optimise import (
        baseline,
        load_problem,
        optimise,
        write_optimise_files,
    )
    from jumpgen.experiments.reproduce import run_one
    from jumpgen.report.optimise_figure import write_optimise_figure
    from jumpgen.results import atomic_dir, check_output
    from jumpgen.robot import load_robot

    cluster_options(args)
    if not args.no_report:
        from jumpgen import check_gl_backend

        check_gl_backend()  # the report's frames need it: refused before the search
    problem = load_problem(args.problem)
    robot = load_robot(problem.robot)
    target = check_output(
        args.out, force=args.force, protected=[problem.path, *robot.spec.files], lock=True
    )
    console = Console(stderr=True)
    opt = problem.optimiser
    budget = (opt["maxiter"] + 1) * max(5, opt["popsize"] * len(problem.keys))
    console.print(
        f"{problem.name}: {problem.scenario.cli_name}, {len(problem.keys)} parameters, "
        f"at most {budget} evaluations",
        highlight=False,
    )
    with progress_display(f"optimise {problem.name}") as progress:

        def on_generation(n: int, best: float) -> None:
            shown = "none valid yet" if math.isnan(best) else f"best {best:.3f} m"
            progress(f"{n} evaluations, {shown}")

        outcome = optimise(problem, args.scheduler, args.workers, on_generation)
        progress("the hand-set motion at the same caps")
        base = baseline(problem, robot)
        with atomic_dir(target) as tmp:
            progress("the best point's results")
            summary = run_one(
                robot, problem.config_at(outcome.best_x), problem.scenario, tmp, False
            )
            write_optimise_files(tmp, problem, outcome, base)
            finish(tmp, not args.no_report, progress)
            write_optimise_figure(tmp)
    print_summary(summary, target.path)
    best = outcome.best
    console.print(
        f"best: {best.jump_height_m:.3f} m ({'valid' if best.objective < 0 else best.reason}) at "
        + ", ".join(f"{k} = {v:.4g}" for k, v in zip(problem.keys, outcome.best_x, strict=True))
        + "; hand-set at the same caps: "
        + ("-" if base["jump_height_m"] is None else f"{base['jump_height_m']:.3f} m")
        + ("" if base["valid"] else f" ({base['reason']})"),
        highlight=False,
    )
    return 0
