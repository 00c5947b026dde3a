"""The whole-body ground step of another source tree and of this one, in one process.

A shared machine's load moves `bench_wholebody.py`'s ratio from run to run; this compares two
trees under the same load: at every sample of the default Arm Swing plan it times the old
tree's `GroundStepper.step`, then this tree's (the order swapped every pass), both steppers
integrating their own state. Prints one JSON object: the median step of each [µs], their
ratio ``new_over_old``, and the largest difference of their rates [rad/s] (0 unless a step
meets a limit, where the QP solvers may differ at their precision).

The old tree is copied into a temporary folder as the package ``jumpgen_old`` (its imports
rewritten), so both import side by side. Example, against a commit::

    git archive <commit> src | tar -x -C /tmp/old
    python benchmarks/ab_wholebody_step.py --old-src /tmp/old/src --json
"""

from __future__ import annotations

import argparse
import importlib
import json
import re
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

OLD = "jumpgen_old"


def _copy_as_old(src: Path, into: Path) -> None:
    """Copy ``src/jumpgen`` to ``into/jumpgen_old`` with its imports renamed."""
    shutil.copytree(src / "jumpgen", into / OLD)
    for path in (into / OLD).rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        text = re.sub(r"\bjumpgen\.", f"{OLD}.", text)
        text = re.sub(r"\bfrom jumpgen import\b", f"from {OLD} import", text)
        text = re.sub(r"^(\s*)import jumpgen$", rf"\1import {OLD}", text, flags=re.MULTILINE)
        path.write_text(text, encoding="utf-8")


def _module(package: str, name: str) -> ModuleType:
    return importlib.import_module(f"{package}.{name}")


def _setup(package: str) -> tuple[Any, Any, Any, Any]:
    """The stepper module, problem, configuration and samples of the default Arm Swing."""
    cfg = _module(package, "config").default_config()
    robot = _module(package, "robot").load_robot()
    body = _module(package, "wholebody.body_model").planning_body(robot, cfg)
    scenario = _module(package, "planning.scenarios").Scenario.ARM_SWING
    refs = _module(package, "planning.references").plan_references(body, cfg, scenario)
    problem = _module(package, "wholebody.problem").build_problem(robot, cfg)
    rs = _module(package, "wholebody.reference_samples").sample_references(
        refs, cfg.wholebody.rate_hz, hold_arms=False
    )
    return _module(package, "wholebody.ground_phase"), problem, cfg, rs


def _lockstep(
    old: tuple[Any, ...], new: tuple[Any, ...], times: tuple[list[int], list[int]], flip: bool
) -> float:
    """One pass of both steppers; returns the largest difference of their rates."""
    (gp_old, p_old, cfg_old, rs_old), (gp_new, p_new, cfg_new, rs_new) = old, new
    a = gp_old.GroundStepper(p_old, cfg_old, rs_old)
    b = gp_new.GroundStepper(p_new, cfg_new, rs_new)
    s_a, s_b, rs = p_old.s0.copy(), p_new.s0.copy(), rs_new
    dt, clock = 1.0 / cfg_new.wholebody.rate_hz, time.perf_counter_ns
    # the stepper that runs first alternates between passes (cache effects fall on both)
    order = ((1, b), (0, a)) if flip else ((0, a), (1, b))
    for k in range(len(rs.t)):
        rates = {}
        for which, stepper in order:
            t0 = clock()
            rates[which] = stepper.step(k, s_b if which else s_a)
            times[which].append(clock() - t0)
        d_a, d_b = rates[0], rates[1]
        s_a, s_b = s_a + dt * d_a, s_b + dt * d_b
    return float(np.abs(a.rates - b.rates).max())


def main() -> None:
    """Run the comparison and print the JSON figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old-src", type=Path, required=True, help="a tree's src/ (holding jumpgen/)")
    ap.add_argument("--passes", type=int, default=12)
    ap.add_argument("--json", action="store_true", help="print JSON only (the default output)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        _copy_as_old(args.old_src, Path(tmp))
        sys.path.insert(0, tmp)
        old, new = _setup(OLD), _setup("jumpgen")
        times: tuple[list[int], list[int]] = ([], [])
        diff = max(_lockstep(old, new, times, bool(i % 2)) for i in range(args.passes))
    old_us, new_us = (statistics.median(t) / 1e3 for t in times)
    out = {
        "old_us": round(old_us, 2),
        "new_us": round(new_us, 2),
        "new_over_old": round(new_us / old_us, 3),
        "max_rate_diff_rad_s": float(f"{diff:.2g}"),
        "passes": args.passes,
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
