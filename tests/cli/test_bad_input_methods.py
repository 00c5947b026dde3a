"""Bad input of the two-method experiment: ``reproduce --method`` and a two-method folder.

Each case runs the real `jumpgen` command in a sandbox (the harness: `badinput`) and must exit
2 after one line naming the bad input, with the sandbox as it was.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from badinput import Case, check_case, write

from jumpgen.results import MARKER

TOP = json.dumps(
    {
        "layout": "methods",
        "methods": {
            "kinematic": {"method": "kinematic", "folder": "kinematic", "scenarios": {}},
            "dynamic": {"method": "dynamic", "folder": "dynamic", "scenarios": {}},
        },
    }
)


def _two_methods(s: Path) -> None:
    """A two-method folder's top (marker and summary.json) in ``two/``."""
    write("two/summary.json", TOP)(s)
    write(f"two/{MARKER}", '{"written_by": "jumpgen", "files": ["summary.json"]}\n')(s)


CASES = [
    Case("method-unknown", "reproduce --method fast --out o", "--method"),
    Case("method-both-spelled", "reproduce --method kinematic,dynamic --out o", "invalid choice"),
    Case("method-empty", "reproduce --method= --out o", "--method"),
    Case("method-missing-value", "reproduce --out o --method", "--method"),
    Case("method-on-run", "run --scenario no-swing --method dynamic --out o", "--method"),
    Case(
        "export-two-methods",
        "export two --scenario arm-swing --rate 500",
        "name the method's folder",
        _two_methods,
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_methods_input(case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, sandbox, capsys)
