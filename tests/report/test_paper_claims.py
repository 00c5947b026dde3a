"""The paper's claims against synthetic scenario entries whose verdicts are known by hand."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.report.paper_claims import (
    CLAIMS,
    PAPER_ARM_SWING_ORDER,
    ClaimContext,
    ClaimVerdict,
    check_claims,
    claim_context,
)
from jumpgen.report.paper_tables import claims_table, table_markdown
from jumpgen.vocabulary import ROLES, Role, ScenarioKey

CTX = ClaimContext(knee_target_w=400.0, knee_tolerance=0.02, tiptoe_share=0.3)

PAPER_TABLE_TWO: dict[ScenarioKey, dict[Role, float]] = {
    ScenarioKey.NO_SWING: {
        Role.SHOULDER: 0.0,
        Role.ELBOW: 0.0,
        Role.TRUNK: 80.0,
        Role.HIP: 120.0,
        Role.KNEE: 400.0,
        Role.ANKLE: 300.0,
    },
    ScenarioKey.ADD_SWING: {
        Role.SHOULDER: 500.0,
        Role.ELBOW: 80.0,
        Role.TRUNK: 420.0,
        Role.HIP: 200.0,
        Role.KNEE: 400.0,
        Role.ANKLE: 250.0,
    },
    ScenarioKey.ARM_SWING: {
        Role.SHOULDER: 350.0,
        Role.ELBOW: 200.0,
        Role.TRUNK: 100.0,
        Role.HIP: 150.0,
        Role.KNEE: 400.0,
        Role.ANKLE: 300.0,
    },
}
"""Table II of the paper (No Swing's arm fixed: 0 W)."""


def paper_like() -> dict[str, dict[str, Any]]:
    """Entries with the paper's own numbers: every claim must come out reproduced."""
    heights = {ScenarioKey.NO_SWING: 0.05, ScenarioKey.ADD_SWING: 0.04, ScenarioKey.ARM_SWING: 0.2}
    sinks = {ScenarioKey.NO_SWING: 0.08, ScenarioKey.ADD_SWING: 0.08, ScenarioKey.ARM_SWING: 0.1}
    return {
        key: {
            "jump_height_m": heights[key],
            "sink_depth_m": sinks[key],
            "tiptoe_fraction": 0.3,
            "peak_power_w": {str(r): w for r, w in PAPER_TABLE_TWO[key].items()},
        }
        for key in ScenarioKey
    }


def test_the_papers_own_numbers_reproduce_every_claim() -> None:
    checks = check_claims(paper_like(), CTX)
    assert set(checks) == {c.key for c in CLAIMS}
    assert {k: c.verdict for k, c in checks.items()} == dict.fromkeys(
        checks, ClaimVerdict.REPRODUCED
    )
    assert checks["height_ratio"].ours == "0.200 / 0.050 m = 4.00"


def test_missing_scenarios_are_not_available_not_failed() -> None:
    scen = paper_like()
    del scen[ScenarioKey.ADD_SWING]
    checks = check_claims(scen, CTX)
    assert checks["add_below_no"].verdict is ClaimVerdict.NOT_AVAILABLE
    assert checks["knee_equal"].verdict is ClaimVerdict.NOT_AVAILABLE
    assert checks["height_ratio"].verdict is ClaimVerdict.REPRODUCED


@pytest.mark.parametrize(
    ("arm", "verdict"),
    [
        (0.1501, ClaimVerdict.REPRODUCED),  # just above 3.0, the lower end
        (0.2499, ClaimVerdict.REPRODUCED),  # just below 5.0
        (0.2501, ClaimVerdict.PARTLY),
        (0.06, ClaimVerdict.PARTLY),
        (0.05, ClaimVerdict.NOT_REPRODUCED),  # equal is not higher
        (0.01, ClaimVerdict.NOT_REPRODUCED),
    ],
)
def test_height_ratio_bands(arm: float, verdict: ClaimVerdict) -> None:
    scen = paper_like()
    scen[ScenarioKey.ARM_SWING]["jump_height_m"] = arm
    assert check_claims(scen, CTX)["height_ratio"].verdict is verdict


@settings(max_examples=60, deadline=None)
@given(st.permutations(list(ROLES)))
def test_order_agreement_is_the_share_of_concordant_pairs(order: list[Role]) -> None:
    """Any ranking of Arm Swing's outputs: the verdict follows Kendall's concordant pairs."""
    scen = paper_like()
    scen[ScenarioKey.ARM_SWING]["peak_power_w"] = {
        str(r): 100.0 * (len(order) - i) for i, r in enumerate(order)
    }
    rank = {r: i for i, r in enumerate(order)}
    pairs = [
        (a, b) for i, a in enumerate(PAPER_ARM_SWING_ORDER) for b in PAPER_ARM_SWING_ORDER[i + 1 :]
    ]
    share = sum(rank[a] < rank[b] for a, b in pairs) / len(pairs)
    check = check_claims(scen, CTX)["arm_swing_order"]
    expected = (
        ClaimVerdict.REPRODUCED
        if share == 1.0
        else ClaimVerdict.PARTLY
        if share >= 2 / 3
        else ClaimVerdict.NOT_REPRODUCED
    )
    assert check.verdict is expected
    assert check.ours.startswith(" > ".join(str(r) for r in order))


def test_knee_band_is_the_calibration_tolerance() -> None:
    scen = paper_like()
    scen[ScenarioKey.ADD_SWING]["peak_power_w"][Role.KNEE] = 408.0  # +2.0 %: inside
    assert check_claims(scen, CTX)["knee_equal"].verdict is ClaimVerdict.REPRODUCED
    scen[ScenarioKey.ADD_SWING]["peak_power_w"][Role.KNEE] = 409.0
    assert check_claims(scen, CTX)["knee_equal"].verdict is ClaimVerdict.PARTLY


def test_leg_total_and_arm_share() -> None:
    scen = paper_like()
    # No Swing legs + trunk 900 W; Arm Swing 950 W (+5.6 %): reproduced.
    assert check_claims(scen, CTX)["leg_total_unchanged"].ours == "No 900 W, Arm 950 W (+6%)"
    scen[ScenarioKey.ARM_SWING]["peak_power_w"][Role.ANKLE] = 500.0  # 1150 W, +28 %
    checks = check_claims(scen, CTX)
    assert checks["leg_total_unchanged"].verdict is ClaimVerdict.NOT_REPRODUCED
    # Arm 550 W over legs + trunk 1150 W = 0.48 >= 0.29.
    assert checks["arm_carries_output"].verdict is ClaimVerdict.REPRODUCED
    scen[ScenarioKey.ARM_SWING]["peak_power_w"][Role.SHOULDER] = 50.0  # 250 / 1150 = 0.22
    assert check_claims(scen, CTX)["arm_carries_output"].verdict is ClaimVerdict.PARTLY


def test_context_and_table_from_a_summary() -> None:
    summary: dict[str, Any] = {
        "knee_power_target_w": 222.0,
        "config": {"calibration": {"tolerance": 0.05}, "tiptoe": {"fraction": 0.25}},
    }
    assert claim_context(summary) == ClaimContext(222.0, 0.05, 0.25)
    runs = {
        "kinematic": {"scenarios": paper_like()},
        "dynamic": {"scenarios": paper_like(), "knee_power_target_w": 300.0},
    }
    table = claims_table(runs)
    assert len(table.rows) == len(CLAIMS)
    assert len(table.headers) == 6 and table.headers[2].endswith(": ours")
    knee = next(
        r for r in table.rows if r[0] == next(c.paper for c in CLAIMS if c.key == "knee_equal")
    )
    # The paper's 400 W knee meets the kinematic folder's 400 W target, not a 300 W one.
    assert knee[3] == "reproduced" and knee[5] == "not reproduced"
    assert "| reproduced |" in table_markdown(table)
