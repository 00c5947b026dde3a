"""The `jumpgen view` command: a results folder in the browser until Ctrl-C."""

from __future__ import annotations

import argparse
import sys
import time


def cmd_view(args: argparse.Namespace) -> int:
    """`jumpgen view DIR [DIR ...] [--host H] [--port P] [--scenario S] [--time T]`."""
    from jumpgen.cli.export_command import results_folder
    from jumpgen.planning.scenarios import parse_scenario
    from jumpgen.report.viewer import LOOPBACK, JumpViewer

    folders = [results_folder(d) for d in args.dirs]
    key = None if args.scenario is None else parse_scenario(args.scenario).key
    viewer = JumpViewer(folders, args.host, args.port, key, args.time)
    where = (
        "loopback only; --host opens it to a network"
        if args.host == LOOPBACK
        else f"open to the network on {args.host}, on purpose"
    )
    sys.stderr.write(f"jumpgen view: http://{viewer.host}:{viewer.port} ({where}); Ctrl-C stops\n")
    sys.stderr.flush()
    try:
        while True:
            time.sleep(0.5)
    finally:
        viewer.stop()
