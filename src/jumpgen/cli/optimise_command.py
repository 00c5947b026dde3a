"""The `jumpgen optimise` command: the search on a Dask cluster, the best point as results."""

from __future__ import annotations

import argparse


def cmd_optimise(args: argparse.Namespace) -> int:
    """`jumpgen optimise PROBLEM --out DIR [--scheduler ADDR] [--workers N] [--no-report]`.

    With a valid candidate, DIR is the best point's results folder with the search beside it;
    without one, DIR holds the search only (history, optimise.json, its figure) and the
    command says what broke most.
    """
    from rich.console import Console

    from jumpgen.cli.experiment_commands import finish
    from jumpgen.cli.progress import command_elapsed_s, print_summary, search_display
    from jumpgen.cli.sweep_command import cluster_options, reach_scheduler
    from jumpgen.experiments.optimise import (
        baseline,
        evaluation_budget,
        load_problem,
        optimise,
        write_optimise_files,
    )
    from jumpgen.experiments.reproduce import run_one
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
    reach_scheduler(args)
    console = Console(stderr=True)
    budget = evaluation_budget(problem.optimiser, len(problem.keys))
    console.print(
        f"{problem.name}: {problem.scenario.cli_name}, {len(problem.keys)} parameters, "
        f"at most {budget} evaluations",
        highlight=False,
    )
    if args.dry_run:
        console.print(
            f"{problem.name}: dry run: the problem, its bounds, caps, checks, the robot, the "
            f"output folder {args.out} and the cluster options are valid; nothing was "
            "computed or written",
            highlight=False,
            soft_wrap=True,
        )
        return 0
    with search_display(f"optimise {problem.name}", budget) as progress:
        outcome = optimise(problem, args.scheduler, args.workers, progress)
        progress("the hand-set motion at the same caps")
        base = baseline(problem, robot)
        from jumpgen.report.optimise_figure import write_optimise_figure  # matplotlib: late

        summary = None
        with atomic_dir(target) as tmp:
            if outcome.found:
                progress("the best point's results")
                summary = run_one(
                    robot, problem.config_at(outcome.best_x), problem.scenario, tmp, False
                )
            write_optimise_files(tmp, problem, outcome, base)
            if summary is not None:
                finish(tmp, not args.no_report, progress)
            write_optimise_figure(tmp)
    if summary is not None:
        print_summary(summary, target.path, timing=False)
    hand_set = ("-" if base["jump_height_m"] is None else f"{base['jump_height_m']:.3f} m") + (
        "" if base["valid"] else f" ({base['reason']})"
    )
    if outcome.found:
        console.print(
            f"best: {outcome.best.jump_height_m:.3f} m (valid) at "
            + ", ".join(f"{k} = {v:.4g}" for k, v in zip(problem.keys, outcome.best_x, strict=True))
            + f"; hand-set at the same caps: {hand_set}",
            highlight=False,
        )
    else:
        console.print(
            f"{problem.name}: {outcome.nothing_valid()}. Wrote the search only (history, "
            f"optimise.json, figure) to {target.path}: no results folder, as there is no best "
            f"point; hand-set at the same caps: {hand_set}",
            highlight=False,
            soft_wrap=True,
        )
    from jumpgen.report.durations import format_duration  # the report layer: matplotlib, late

    console.print(f"wall time of the command {format_duration(command_elapsed_s())}")
    return 0
