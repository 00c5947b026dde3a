"""Bad input of the dynamic resolution's configuration (``wholebody.method``, ``[dynamic]``).

Each case runs the real `jumpgen plan` in a sandbox (the harness: `badinput`) and must exit 2
after one line naming the bad key, with the sandbox as it was.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from badinput import Case, cfg, check_case

PLAN = "plan --scenario arm-swing --config c.toml --out o"
CASES = [
    Case(
        "method-unknown",
        PLAN,
        "wholebody.method",
        cfg('[wholebody]\nmethod = "torque"\n'),
    ),
    Case(
        "dynamic-weight-negative",
        PLAN,
        "dynamic.com_weight",
        cfg("[dynamic]\ncom_weight = -1.0\n"),
    ),
    Case(
        "dynamic-torque-share-above-one",
        PLAN,
        "dynamic.torque_share",
        cfg("[dynamic]\ntorque_share = 1.5\n"),
    ),
    Case(
        "dynamic-arm-task-unknown",
        PLAN,
        "dynamic.arm_task",
        cfg('[dynamic]\narm_task = "wrist"\n'),
    ),
    Case(
        "dynamic-unknown-key",
        PLAN,
        "dynamic.com_gain",
        cfg("[dynamic]\ncom_gain = 3.0\n"),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_dynamic_input(case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, sandbox, capsys)
