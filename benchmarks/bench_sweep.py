"""Throughput of ``jumpgen sweep`` on a LocalCluster: 1 against 2 workers, and its overhead.

Runs one small uncalibrated study (8 runs: 4 points x 2 scenarios) three ways in this
process, each into a fresh temporary folder:
- ``direct_s``: every run called in a loop here (`run_task`, the robot loaded once);
- ``sweep_1_s`` / ``sweep_2_s``: the whole sweep (cluster start, tasks, rows, table, swap)
  with one and with two worker processes.

Prints one JSON object with those times and
- ``runs_per_min_1`` / ``runs_per_min_2`` (a run is a point and a scenario),
  ``points_per_min_1`` / ``points_per_min_2``, and ``scaling`` = sweep_1_s / sweep_2_s
  (2.0 would be perfect on two cores);
- ``overhead_per_run_s`` = (sweep_1_s - direct_s) / runs: what the cluster, the row files
  and the table add per run on one worker (cluster start-up included).

Usage: python benchmarks/bench_sweep.py --json [--repeats N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from jumpgen.experiments.study import load_study
from jumpgen.experiments.sweep import run_sweep, run_task, tasks_of
from jumpgen.results import check_output

STUDY = """name = "bench"
scenarios = ["no-swing", "arm-swing"]
calibrate = false
[grid]
"slip.stroke_amplitude_m" = [0.05, 0.06]
"slip.stiffness_n_per_m" = [4000.0, 8000.0]
"""


def _direct(study_path: Path) -> float:
    tasks = tasks_of(load_study(study_path))
    run_task(tasks[0])  # load the robot and warm the imports, as a worker's first run does
    t0 = time.perf_counter()
    for task in tasks:
        run_task(task)
    return time.perf_counter() - t0


def _sweep(study_path: Path, workers: int, folder: Path) -> float:
    t0 = time.perf_counter()
    out = run_sweep(
        load_study(study_path), check_output(str(folder / f"out{workers}")), None, workers
    )
    assert out.failed == 0 and out.ran == len(out.rows)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        study = Path(tmp) / "bench.toml"
        study.write_text(STUDY, encoding="utf-8")
        loaded = load_study(study)
        runs, points = len(tasks_of(loaded)), len(loaded.points)
        direct, one, two = [], [], []
        for k in range(args.repeats):
            folder = Path(tmp) / f"r{k}"
            folder.mkdir()
            direct.append(_direct(study))
            one.append(_sweep(study, 1, folder))
            two.append(_sweep(study, 2, folder))
    d, s1, s2 = (statistics.median(x) for x in (direct, one, two))
    result = {
        "runs": runs,
        "points": points,
        "direct_s": round(d, 3),
        "sweep_1_s": round(s1, 3),
        "sweep_2_s": round(s2, 3),
        "runs_per_min_1": round(60 * runs / s1, 1),
        "runs_per_min_2": round(60 * runs / s2, 1),
        "points_per_min_1": round(60 * points / s1, 1),
        "points_per_min_2": round(60 * points / s2, 1),
        "scaling": round(s1 / s2, 2),
        "overhead_per_run_s": round((s1 - d) / runs, 3),
    }
    print(json.dumps(result, indent=None if args.json else 2))


if __name__ == "__main__":
    main()
