"""The headline wording of each violation kind: every kind of the vocabulary has its own."""

from __future__ import annotations

import pytest

from jumpgen.report.verdict import VIOLATION_WORDING, violation_line, violation_text, wording_of
from jumpgen.vocabulary import ViolationKind


def test_every_kind_has_its_own_wording() -> None:
    assert set(VIOLATION_WORDING) == set(ViolationKind)


@pytest.mark.parametrize("kind", list(ViolationKind))
def test_a_saved_violation_reads_with_its_units(kind: ViolationKind) -> None:
    """As read back from plan.json: plain strings, the numbers shown with the kind's unit."""
    saved = {"kind": str(kind), "where": "l_knee", "time_s": 1.5, "duration_s": 0.25}
    saved |= {"worst": 12.5, "limit": 10.0}
    assert wording_of(str(kind)) is VIOLATION_WORDING[kind]
    assert f"12.5 {kind.unit}" in violation_text(saved)
    line = violation_line(saved)
    assert line.startswith(f"{kind} at l_knee from 1.500 s for 0.250 s: worst 12.5 {kind.unit}")
    assert line.endswith(f"allowed 10 {kind.unit} ({VIOLATION_WORDING[kind].limit_text})")


def test_a_kind_this_version_lacks_reads_generically() -> None:
    saved = {"kind": "landing", "where": "contacts", "worst": 3.0, "limit": 1.0}
    assert wording_of("landing") is wording_of("Landing")
    assert violation_text(saved) == "landing: worst 3, allowed 1"
