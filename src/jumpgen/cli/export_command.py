"""The `jumpgen export` command: one scenario's plan as a controller file."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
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
    """`jumpgen export DIR --scenario S --rate HZ --format csv|npz [--out FILE] [--force]`."""
    from jumpgen.errors import ResultsError
    from jumpgen.planning.scenarios import parse_scenario
    from jumpgen.results.controller_export import export_track, write_track

    folder = results_folder(args.dir)
    scenario = parse_scenario(args.scenario).key
    rate = f"{args.rate:g}".replace(".", "p")
    out = Path(args.out) if args.out else folder / scenario / f"controller_{rate}hz.{args.format}"
    written = [out, out.with_name(out.name + ".json")] if args.format == "csv" else [out]
    existing = [p for p in written if p.exists()]
    if existing and not args.force:
        raise ResultsError(f"--out {existing[0]} exists; it is replaced only with --force")
    track = export_track(folder, scenario, args.rate)
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".jumpgen-export-", dir=out.parent) as tmp:
        files = write_track(track, Path(tmp) / out.name, args.format)
        for f in files:  # each file complete before it takes its name
            os.replace(f, out.parent / f.name)
    sys.stderr.write(
        f"{scenario}: {len(track.t)} samples at {args.rate:g} Hz, {len(track.joint_names)} "
        f"joints -> {', '.join(str(out.parent / f.name) for f in files)}\n"
    )
    return 0
