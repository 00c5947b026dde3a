"""The paper's method is unchanged by the dynamic one: a kinematic run against main's baseline.

`jumpgen run --scenario arm-swing --no-report` (the default ``wholebody.method =
"kinematic"``) must give every number of summary.json and plan.json of the baseline folder
that main wrote before issue 24 (scripts/compare_results.py, 1e-9). Skipped where that folder
is not on the machine.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from jumpgen.cli.main import main

BASELINE = Path("/work/baseline/run-arm-swing")
COMPARE = Path(__file__).resolve().parents[3] / "scripts" / "compare_results.py"


@pytest.mark.slow
@pytest.mark.skipif(not BASELINE.is_dir(), reason=f"no baseline folder {BASELINE}")
def test_kinematic_run_equals_the_baseline(tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert main(["run", "--scenario", "arm-swing", "--no-report", "--out", str(out)]) == 0
    done = subprocess.run(
        [sys.executable, str(COMPARE), str(BASELINE), str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert " 0 differences" in done.stdout
