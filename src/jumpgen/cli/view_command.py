"""The `jumpgen view` command: a results folder in the browser until Ctrl-C."""

from __future__ import annotations

import argparse
import sys
import time

OPTIONS = {"host": "--host", "port": "--port", "scenario": "--scenario", "start_s": "--time"}
"""The `JumpViewer` argument behind each command-line option, for the error line."""


def cmd_view(args: argparse.Namespace) -> int:
    """`jumpgen view DIR [DIR ...] [--host H] [--port P] [--scenario S] [--time T]`."""
    from jumpgen.cli.export_command import results_folder
    from jumpgen.planning.scenarios import parse_scenario
    from jumpgen.report.viewer import JumpViewer, ViewerError, reach

    folders = [results_folder(d) for d in args.dirs]
    key = None if args.scenario is None else parse_scenario(args.scenario).key
    try:
        viewer = JumpViewer(folders, args.host, args.port, key, args.time)
    except ViewerError as exc:
        value = exc.value
        if exc.setting == "scenario":  # the key back to the name the user typed
            value = parse_scenario(str(value)).cli_name
        raise ViewerError(OPTIONS.get(exc.setting, exc.setting), value, exc.reason) from None
    where = {
        "loopback": "loopback only; --host opens it to a network",
        "every": "open to the network on every interface, on purpose",
    }.get(reach(viewer.addresses), f"open to the network on {args.host}, on purpose")
    sys.stderr.write(f"jumpgen view: {viewer.url} ({where}); Ctrl-C stops\n")
    sys.stderr.flush()
    try:
        while True:
            time.sleep(0.5)
    finally:
        viewer.stop()
