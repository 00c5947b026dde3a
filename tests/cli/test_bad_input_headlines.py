"""Bad input of the keys renamed for honest headlines (the harness: `badinput`).

`calibration.feasible_plans_only` was renamed `calibration.within_joint_limits_only` (it checks
joint ranges and velocity limits, not the plan's dynamics verdict that plan.json calls
"feasible"): the old name is refused in one line that names the new one, wherever a key is
given (a config file, a study grid).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from badinput import Case, cfg, check_case, write

NEW = "renamed calibration.within_joint_limits_only"
CASES = [
    Case(
        "old-calibration-key-in-config",
        "run --scenario no-swing --config c.toml --out u2",
        NEW,
        cfg("[calibration]\nfeasible_plans_only = false\n"),
    ),
    Case(
        "old-calibration-key-in-plan-config",
        "plan --scenario no-swing --config c.toml --out u2",
        NEW,
        cfg("[calibration]\nfeasible_plans_only = true\n"),
    ),
    Case(
        "old-calibration-key-in-study-grid",
        "sweep s.toml --out u2",
        NEW,
        write(
            "s.toml",
            'name = "old"\nscenarios = ["no-swing"]\n[grid]\n'
            '"calibration.feasible_plans_only" = [true, false]\n',
        ),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_is_one_line(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)
