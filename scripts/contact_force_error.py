"""Per contact point: the plan's normal force against MuJoCo's, from one results folder.

Usage: python scripts/contact_force_error.py RUN_DIR [--scenario no_swing]

RUN_DIR is a `jumpgen run` / `reproduce` folder of the dynamic method (``<scenario>/
trajectory.csv`` holds the planned ``grf:<point>_z``, ``sim.csv`` the simulated ones on the same
1 kHz grid, ``plan.json`` the phase times). Prints, per point, the largest |planned −
simulated| normal force from 0.5 s (after the settling's transient) to the tiptoe start and
from there to 5 ms before the planned take-off, and the rows on which a toe carries < 1 N on the
tiptoe (a hop). docs/simulation.md "Servo damping" quotes it.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

SETTLED_S = 0.5
TAKEOFF_MARGIN_S = 0.005
UNLOADED_N = 1.0


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """The numeric columns of a CSV file by header name (non-numeric columns are skipped)."""
    with path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    out: dict[str, np.ndarray] = {}
    for k, name in enumerate(rows[0]):
        try:
            out[name] = np.array([float(r[k]) for r in rows[1:]])
        except ValueError:
            continue
    return out


def main() -> int:
    """Print the per-point force errors of one scenario of RUN_DIR."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--scenario", default="no_swing")
    args = parser.parse_args()
    folder = args.run_dir / args.scenario
    plan = read_columns(folder / "trajectory.csv")
    sim = read_columns(folder / "sim.csv")
    info = json.loads((folder / "plan.json").read_text(encoding="utf-8"))
    n = min(len(plan["t"]), len(sim["t"]))
    t = sim["t"][:n]
    if not np.allclose(plan["t"][:n] - plan["t"][0], t, atol=1e-9):
        raise SystemExit("trajectory.csv and sim.csv are not on the same time grid")
    tiptoe, takeoff = float(info["phase_times_s"]["tiptoe"]), float(info["takeoff_time_s"])
    windows = {
        "to the tiptoe": (t >= SETTLED_S) & (t < tiptoe),
        "on the tiptoe": (t >= tiptoe) & (t < takeoff - TAKEOFF_MARGIN_S),
    }
    points = [c[4:-2] for c in plan if c.startswith("grf:") and c.endswith("_z")]
    for point in points:
        planned, simulated = plan[f"grf:{point}_z"][:n], sim[f"grf:{point}_z"][:n]
        cells = [
            f"{name} {np.abs(planned[w] - simulated[w]).max(initial=0.0):7.1f} N"
            for name, w in windows.items()
        ]
        on_tiptoe = windows["on the tiptoe"] & (planned > UNLOADED_N)
        hops = int((simulated[on_tiptoe] < UNLOADED_N).sum())
        print(f"{point:8s} largest |planned - simulated|: {', '.join(cells)}; unloaded rows {hops}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
