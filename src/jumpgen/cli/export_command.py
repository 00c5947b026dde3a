"""The `jumpgen export` command: one scenario's plan as a controller file."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def results_folder(given: str) -> Path:
    """A folder jumpgen wrote, else the one-line error ``jumpgen report`` gives too."""
    from jumpgen.errors import ResultsError
    from jumpgen.results import MARKER, written_by_jumpgen

    folder = Path(given)
    if not folder.is_dir() or not written_by_jumpgen(folder):
        raise ResultsError(f"{folder}: not a jumpgen results folder (no {MARKER} file)")
    return folder


def cmd_export(args: argparse.Namespace) -> int:
    """`jumpgen export DIR --scenario S --rate HZ [--format F] [--out FILE] [flags]`.

    Flags: ``--force``, ``--upsample``, ``--allow-infeasible`` (docs/results-format.md).
    """
    from jumpgen.errors import ResultsError
    from jumpgen.planning.scenarios import parse_scenario
    from jumpgen.report.methods import methods_hint, read_methods_summary
    from jumpgen.results.controller_export import (
        RATE_ALLOWED,
        export_track,
        sidecar_of,
        write_track,
    )
    from jumpgen.results.outfile import check_out_file

    folder = results_folder(args.dir)
    scenario = parse_scenario(args.scenario).key
    top = read_methods_summary(folder)
    if top is not None:
        raise ResultsError(
            methods_hint(folder, top) + " (e.g. jumpgen export "
            f"{folder / next(iter(top['methods']))} --scenario {args.scenario})"
        )
    if not (folder / scenario / "trajectory.csv").is_file():
        if (folder / "trajectory.csv").is_file():
            raise ResultsError(
                f"{folder} is a `jumpgen plan` folder: its plan was never simulated, so there "
                "are no verified servo gains to export; export a `jumpgen run` or `reproduce` "
                "folder"
            )
        there = sorted(p.parent.name for p in folder.glob("*/trajectory.csv"))
        raise ResultsError(
            f"{folder} holds no {scenario} plan (no {scenario}/trajectory.csv); it holds: "
            f"{', '.join(there) or 'none'}"
        )
    if not math.isfinite(args.rate) or args.rate <= 0:
        raise ResultsError(f"--rate = {args.rate:g}: allowed: {RATE_ALLOWED}")
    rate = f"{args.rate:g}".replace(".", "p")
    out = (
        args.out
        if args.out is not None
        else str(folder / scenario / f"controller_{rate}hz.{args.format}")
    )
    target = check_out_file(out, force=args.force)
    if args.format == "csv":
        side = sidecar_of(target)
        check_out_file(side.given, force=args.force)
    track = export_track(
        folder,
        scenario,
        args.rate,
        allow_infeasible=args.allow_infeasible,
        upsample=args.upsample,
    )
    files = write_track(track, target, args.format)
    verdict = track.meta["verdict"]
    state = "feasible plan" if verdict["feasible"] else "INFEASIBLE plan (--allow-infeasible)"
    sys.stderr.write(
        f"{scenario}: {len(track.t)} samples at {args.rate:g} Hz, {len(track.joint_names)} "
        f"joints, {state} -> {', '.join(str(f) for f in files)}\n"
        f"{scenario}: {landing_line(track.meta['landing'])}\n"
    )
    return 0


def landing_line(landing: dict[str, object]) -> str:
    """One line on the export's landing (its metadata's ``landing``)."""
    if landing.get("planned") is True:
        phases = landing.get("phases")
        names = ", ".join(str(p["phase"]) for p in phases) if isinstance(phases, list) else ""
        return (
            f"landing planned: touchdown {float(str(landing['touchdown_s'])):.3f} s, "
            f"{names} to {float(str(landing['end_s'])):.3f} s"
        )
    return f"no landing: {landing.get('note')}"
